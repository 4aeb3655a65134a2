// walkcompass fuzzing — turns one fuzz input into the files of a recording (docs/fuzzing.md).
//
// Directory formats: byte 0 is a bit mask of which of the format's files exist (bit i: names[i]);
// the rest of the input is split on '\0' into the files' contents, in the order of `names`
// (missing chunks are empty files). Single-file formats: the whole input is the file.
// The files live in one private temporary directory per process (under /dev/shm when it exists),
// rewritten for every input and removed at exit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace walkcompass::fuzz {

inline constexpr char kSeparator = '\0';

class FuzzDir {
 public:
  /// `names`: the format's files, relative to the directory (sub-folders allowed: "meta/time.csv").
  explicit FuzzDir(std::vector<std::string> names) : names_(std::move(names)) {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::string base = fs::is_directory("/dev/shm", ec) ? "/dev/shm" : fs::temp_directory_path().string();
    std::string tmpl = base + "/walkcompass-fuzz-XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    root_ = tmpl;
    dir_ = root_ + "/rec";
  }
  ~FuzzDir() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  FuzzDir(const FuzzDir&) = delete;
  FuzzDir& operator=(const FuzzDir&) = delete;

  /// The recording directory (exists after write()).
  [[nodiscard]] const std::string& dir() const noexcept { return dir_; }
  /// The full path of names[i].
  [[nodiscard]] std::string path(std::size_t i) const { return dir_ + "/" + names_[i]; }

  /// Directory formats: mask byte, then the '\0'-separated contents.
  void write(const std::uint8_t* data, std::size_t size) {
    reset();
    if (size == 0) return;
    const unsigned mask = data[0];
    std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
    for (std::size_t i = 0; i < names_.size(); ++i) {
      const std::size_t cut = rest.find(kSeparator);
      const std::string_view chunk = rest.substr(0, cut);
      rest = cut == std::string_view::npos ? std::string_view{} : rest.substr(cut + 1);
      if (i < 8 && (mask & (1u << i)) != 0) put(path(i), chunk);
    }
  }
  /// Single-file formats: the whole input is names[0].
  void write_single(const std::uint8_t* data, std::size_t size) {
    reset();
    put(path(0), std::string_view(reinterpret_cast<const char*>(data), size));
  }

 private:
  void reset() {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::create_directories(dir_, ec);
  }
  static void put(const std::string& file, std::string_view content) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(fs::path(file).parent_path(), ec);
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (f == nullptr) {
      std::perror(file.c_str());
      std::abort();
    }
    if (!content.empty()) std::fwrite(content.data(), 1, content.size(), f);
    std::fclose(f);
  }

  std::vector<std::string> names_;
  std::string root_;
  std::string dir_;
};

}  // namespace walkcompass::fuzz
