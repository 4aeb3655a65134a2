// walkcompass — zipped exports (phyphox and Sensor Logger share zips): extracted to a temporary
// directory and read there like the folder (docs/formats.md, "Zipped exports"). Private.
#pragma once

#include <string>

namespace walkcompass::io::detail {

/// True when `path` is a regular file that starts with a zip signature ("PK\3\4").
[[nodiscard]] bool is_zip_file(const std::string& path);

/// A zip archive extracted into a fresh temporary directory, removed with it. Bounded: at most
/// kMaxEntries entries and kMaxBytes extracted; entry names that are absolute or climb out
/// ("..") are refused. Throws InputError(zip, 0, why) for an archive that cannot be read.
class ExtractedZip {
 public:
  static constexpr long long kMaxEntries = 10000;
  static constexpr long long kMaxBytes = 4LL << 30;  ///< 4 GiB

  explicit ExtractedZip(const std::string& zip);
  ExtractedZip(const ExtractedZip&) = delete;
  ExtractedZip& operator=(const ExtractedZip&) = delete;
  ~ExtractedZip();

  /// The recording inside: the extracted directory, or its one subdirectory when the export
  /// was zipped as a folder (macOS's __MACOSX ignored).
  [[nodiscard]] const std::string& root() const noexcept { return root_; }
  [[nodiscard]] const std::string& dir() const noexcept { return dir_; }
  [[nodiscard]] std::size_t files() const noexcept { return files_; }
  /// `text` with the temporary directory replaced by "ZIP!" (so messages name the archive).
  [[nodiscard]] std::string rename_paths(const std::string& text) const;

 private:
  std::string zip_;
  std::string dir_;
  std::string root_;
  std::size_t files_ = 0;
};

}  // namespace walkcompass::io::detail
