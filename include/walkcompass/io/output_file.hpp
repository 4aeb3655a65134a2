// walkcompass — writing an output file safely: to a temporary file beside the target, renamed
// over it only when complete (docs/bad-input.md, "Outputs").
//
// A failed, interrupted or --strict-rejected run therefore leaves an earlier result untouched
// and never a truncated file that looks finished; every write and the close are checked.
#pragma once

#include <cstddef>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace walkcompass::io {

/// An output could not be written (what() is "PATH: why"): no such directory, permission, a
/// full disk. Not bad input: the CLI exits 1 for it, 2 for bad input.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& why)
      : std::runtime_error(path + ": " + why), path_(path) {}
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
};

/// One output file being written. The data goes to a hidden temporary file in the target's
/// directory (".NAME.tmp.PID.N"); commit() renames it over the target. Destroyed without a
/// commit (an exception, a failed run), the temporary file is removed and the target is as it
/// was. While open, the temporary file is registered for remove_pending_outputs() (the CLI
/// calls it on SIGINT/SIGTERM). A target that exists and is not a regular file (a device or a
/// pipe: /dev/stdout, a FIFO) is written directly, never replaced.
class OutputFile {
 public:
  /// Opens the temporary file for `path`. Throws OutputError when it cannot be
  /// created (no such directory, permission, `path` is a directory).
  explicit OutputFile(std::string path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  [[nodiscard]] std::ostream& stream() noexcept { return file_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] const std::string& temp_path() const noexcept { return temp_; }

  /// Closes the temporary file, checking that every write succeeded (a full disk, an I/O
  /// error), then renames it over the target. Throws OutputError on failure (the
  /// temporary file is then removed and the target untouched).
  void commit();

 private:
  void discard() noexcept;
  std::string path_;
  std::string temp_;
  std::ofstream file_;
  int slot_ = -1;  // index in the registry of pending temporary files
  bool done_ = false;
  bool direct_ = false;  // the target is a device or a pipe: written in place
};

/// Writes several files of one output (e.g. a trace directory) as a unit: each one goes to its
/// temporary file; commit() renames them all only when every one was written completely.
class OutputSet {
 public:
  /// Starts the file `path` of the set; the returned stream stays valid until commit().
  std::ostream& add(const std::string& path);
  /// Closes and checks every file, then renames each over its target (OutputError on failure,
  /// every temporary file removed).
  void commit();

 private:
  std::vector<std::unique_ptr<OutputFile>> files_;
};

/// Removes every temporary output file not yet committed. Async-signal-safe (unlink only): the
/// CLI calls it from its SIGINT/SIGTERM handler before exiting.
void remove_pending_outputs() noexcept;

/// Installs SIGINT and SIGTERM handlers that call remove_pending_outputs() and then end the
/// process as the signal would have (default action re-raised). For programs, never called by
/// the library itself.
void remove_outputs_on_signal();

/// Refuses an output path that is one of the inputs, before anything is read: throws
/// InputError(output, 0, why) when `output` is (or resolves to) a recording in `inputs`, the
/// meta.json beside a one-file recording, a file in a recording directory named as a trace
/// file (accelerometer.csv, gyroscope.csv, magnetometer.csv, truth.csv, steps.csv, meta.json),
/// or an existing file at or below a recording directory whose first bytes are not `own_prefix`
/// (an output of this command may be replaced; anything else might be an input).
void check_output_not_input(const std::string& output, const std::vector<std::string>& inputs,
                            std::string_view own_prefix);

}  // namespace walkcompass::io
