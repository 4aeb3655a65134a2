// walkcompass — zipped exports, extracted with libzip (Debian libzip-dev).
#include "zip_export.hpp"

#include <stdlib.h>
#if WALKCOMPASS_HAVE_LIBZIP
#include <zip.h>
#endif

#include <filesystem>
#include <fstream>
#include <memory>
#include <system_error>
#include <vector>

#include "csv.hpp"
#include "walkcompass/io/input_error.hpp"

namespace walkcompass::io::detail {

namespace fs = std::filesystem;

#if WALKCOMPASS_HAVE_LIBZIP
namespace {

struct ZipCloser {
  void operator()(zip_t* z) const noexcept { zip_discard(z); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* f) const noexcept { zip_fclose(f); }
};

std::string zip_error_text(int code) {
  zip_error_t e;
  zip_error_init_with_code(&e, code);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}

// A safe relative path for an entry name, or empty when it must be refused.
fs::path safe_entry(const std::string& name) {
  std::string n = name;
  for (char& c : n)
    if (c == '\\') c = '/';
  const fs::path p = fs::path(n).lexically_normal();
  if (p.empty() || p.is_absolute() || n.front() == '/') return {};
  for (const auto& part : p)
    if (part == "..") return {};
  return p;
}

}  // namespace
#endif

bool is_zip_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  std::ifstream f(path, std::ios::binary);
  char sig[4] = {};
  f.read(sig, 4);
  return f.gcount() == 4 && sig[0] == 'P' && sig[1] == 'K' && sig[2] == 3 && sig[3] == 4;
}

ExtractedZip::ExtractedZip(const std::string& zip) : zip_(zip) {
#if !WALKCOMPASS_HAVE_LIBZIP
  throw InputError(zip, 0, "this walkcompass was built without libzip and cannot read zip "
                           "archives: unzip it and give the folder");
#else
  int err = 0;
  std::unique_ptr<zip_t, ZipCloser> za(zip_open(zip.c_str(), ZIP_RDONLY, &err));
  if (!za) throw InputError(zip, 0, "cannot read the zip archive: " + zip_error_text(err));
  const zip_int64_t n = zip_get_num_entries(za.get(), 0);
  if (n < 0) throw InputError(zip, 0, "cannot read the zip archive's directory");
  if (n > kMaxEntries)
    throw InputError(zip, 0, "zip archive of " + std::to_string(n) + " entries (more than " +
                                 std::to_string(kMaxEntries) + "): not a recording export");
  std::string tmpl = (fs::temp_directory_path() / "walkcompass-zip-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw InputError(zip, 0, "cannot create a temporary directory");
  dir_ = tmpl;
  try {
    long long total = 0;
    std::vector<char> buf(1 << 16);
    for (zip_int64_t i = 0; i < n; ++i) {
      const char* raw = zip_get_name(za.get(), static_cast<zip_uint64_t>(i), 0);
      if (!raw) continue;
      const std::string name = raw;
      if (name.empty()) continue;
      const fs::path rel = safe_entry(name);
      if (rel.empty())
        throw InputError(zip, 0,
                         "zip entry '" + printable(name, 200) + "' is outside the archive: refused");
      if (name.back() == '/' || name.back() == '\\') {
        fs::create_directories(fs::path(dir_) / rel);
        continue;
      }
      const fs::path out = fs::path(dir_) / rel;
      fs::create_directories(out.parent_path());
      std::unique_ptr<zip_file_t, ZipFileCloser> zf(
          zip_fopen_index(za.get(), static_cast<zip_uint64_t>(i), 0));
      if (!zf)
        throw InputError(zip, 0, "cannot extract '" + name + "': " +
                                     zip_strerror(za.get()));
      std::ofstream f(out, std::ios::binary | std::ios::trunc);
      if (!f) throw InputError(zip, 0, "cannot write the extracted '" + name + "'");
      for (;;) {
        const zip_int64_t got = zip_fread(zf.get(), buf.data(), buf.size());
        if (got < 0)
          throw InputError(zip, 0, "cannot extract '" + name + "': " + zip_file_strerror(zf.get()));
        if (got == 0) break;
        total += got;
        if (total > kMaxBytes)
          throw InputError(zip, 0, "zip archive extracts to more than 4 GiB: not a recording export");
        f.write(buf.data(), static_cast<std::streamsize>(got));
      }
      f.close();
      if (!f) throw InputError(zip, 0, "cannot write the extracted '" + name + "' (disk full?)");
      ++files_;
    }
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    throw;
  }
  // An export zipped as its folder: the one subdirectory (macOS adds __MACOSX beside it).
  root_ = dir_;
  std::vector<fs::path> dirs;
  bool files_at_top = false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.path().filename() == "__MACOSX") continue;
    if (e.is_directory(ec))
      dirs.push_back(e.path());
    else
      files_at_top = true;
  }
  if (!files_at_top && dirs.size() == 1) root_ = dirs.front().string();
#endif
}

ExtractedZip::~ExtractedZip() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string ExtractedZip::rename_paths(const std::string& text) const {
  std::string out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = text.find(dir_, from);
    if (at == std::string::npos) break;
    out.append(text, from, at - from);
    out += zip_ + "!";
    from = at + dir_.size();
  }
  out.append(text, from, std::string::npos);
  return out;
}

}  // namespace walkcompass::io::detail
