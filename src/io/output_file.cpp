// walkcompass — output files written beside their target and renamed when complete.
#include "walkcompass/io/output_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

#include "walkcompass/io/input_error.hpp"

namespace walkcompass::io {

namespace fs = std::filesystem;

namespace {

// Temporary files not yet committed, for remove_pending_outputs() (a signal handler may read
// them at any time: fixed slots of C strings, set and cleared atomically). 256 files open at
// once is far more than any command writes (batch: one per job).
constexpr int kSlots = 256;
std::array<std::atomic<char*>, kSlots> g_pending{};
std::atomic<unsigned> g_counter{0};

int register_pending(const std::string& temp) {
  char* copy = strdup(temp.c_str());
  if (!copy) return -1;
  for (int i = 0; i < kSlots; ++i) {
    char* expected = nullptr;
    if (g_pending[i].compare_exchange_strong(expected, copy)) return i;
  }
  std::free(copy);
  return -1;  // not removed on a signal, still removed by the destructor
}

void unregister_pending(int slot) noexcept {
  if (slot < 0) return;
  std::free(g_pending[slot].exchange(nullptr));
}

std::string errno_text(int err) { return err != 0 ? std::strerror(err) : "I/O error or disk full"; }

extern "C" void remove_outputs_and_reraise(int sig) {
  remove_pending_outputs();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

fs::path resolved(const std::string& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  if (ec) c = fs::absolute(p, ec).lexically_normal();
  return c;
}

// True when `p` is `dir` or below it (both resolved).
bool at_or_below(const fs::path& p, const fs::path& dir) {
  const fs::path rel = p.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

bool starts_with_bytes(const fs::path& file, std::string_view prefix) {
  std::ifstream f(file, std::ios::binary);
  std::string head(prefix.size(), '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  return f.gcount() == static_cast<std::streamsize>(prefix.size()) && head == prefix;
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  const fs::file_status st = fs::status(path_, ec);
  if (fs::is_directory(st)) throw OutputError(path_, "is a directory, not a file");
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    // A device, a pipe (/dev/stdout, a FIFO): written directly, never replaced by a file.
    direct_ = true;
    temp_ = path_;
    errno = 0;
    file_.open(path_, std::ios::binary | std::ios::trunc);
    if (!file_) {
      done_ = true;
      throw OutputError(path_, "cannot write: " + errno_text(errno));
    }
    return;
  }
  const fs::path target(path_);
  const unsigned n = g_counter.fetch_add(1);
  temp_ = (target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                   std::to_string(::getpid()) + "." + std::to_string(n)))
              .string();
  slot_ = register_pending(temp_);
  errno = 0;
  file_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!file_) {
    const int err = errno;
    unregister_pending(slot_);
    slot_ = -1;
    done_ = true;
    throw OutputError(path_, "cannot write: " + errno_text(err));
  }
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() noexcept {
  if (done_) return;
  done_ = true;
  if (file_.is_open()) file_.close();
  if (direct_) return;
  std::error_code ec;
  fs::remove(temp_, ec);
  unregister_pending(slot_);
  slot_ = -1;
}

void OutputFile::commit() {
  if (done_) throw OutputError(path_, "internal: output committed twice or discarded");
  errno = 0;
  file_.flush();
  const bool written = static_cast<bool>(file_);
  int err = errno;
  file_.close();
  if (!written || !file_) {
    if (err == 0) err = errno;
    discard();
    throw OutputError(path_, "write failed (" + errno_text(err) + ")" +
                                 (direct_ ? "" : ": nothing written"));
  }
  if (direct_) {
    done_ = true;
    return;
  }
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) {
    discard();
    throw OutputError(path_, "cannot replace: " + ec.message() + " (nothing written)");
  }
  done_ = true;
  unregister_pending(slot_);
  slot_ = -1;
}

std::ostream& OutputSet::add(const std::string& path) {
  files_.push_back(std::make_unique<OutputFile>(path));
  return files_.back()->stream();
}

void OutputSet::commit() {
  // Every file closed and checked before any is renamed: a failure leaves all targets as they
  // were.
  for (auto& f : files_) {
    errno = 0;
    f->stream().flush();
    if (!f->stream()) {
      const int err = errno;
      const std::string path = f->path();
      files_.clear();
      throw OutputError(path, "write failed (" + errno_text(err) + "): nothing written");
    }
  }
  for (auto& f : files_) f->commit();
  files_.clear();
}

void remove_pending_outputs() noexcept {
  for (auto& slot : g_pending)
    if (const char* p = slot.load()) ::unlink(p);
}

void remove_outputs_on_signal() {
  struct sigaction sa {};
  sa.sa_handler = remove_outputs_and_reraise;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

void check_output_not_input(const std::string& output, const std::vector<std::string>& inputs,
                            std::string_view own_prefix) {
  if (output.empty() || output == "-") return;
  static constexpr std::array<const char*, 6> kTraceFiles = {
      "accelerometer.csv", "gyroscope.csv", "magnetometer.csv",
      "truth.csv",         "steps.csv",     "meta.json"};
  const fs::path out = resolved(output);
  std::error_code ec;
  const bool out_exists = fs::exists(out, ec);
  for (const auto& input : inputs) {
    if (input.empty() || input == "-") continue;
    const fs::path in = resolved(input);
    const auto refuse = [&](const std::string& why) {
      throw InputError(output, 0, why + ": write the output elsewhere (nothing was read or written)");
    };
    if (out == in || (out_exists && fs::equivalent(out, in, ec)))
      refuse("is the recording " + input + " itself");
    if (!fs::is_directory(in, ec)) {
      if (out == resolved(input + ".meta.json"))
        refuse("is the meta.json beside the recording " + input);
      continue;
    }
    if (!at_or_below(out, in)) continue;
    const std::string name = out.filename().string();
    if (out.parent_path() == in)
      for (const char* t : kTraceFiles)
        if (name == t) refuse("is in the recording " + input + " and named like its file " + t);
    if (out_exists && !starts_with_bytes(out, own_prefix))
      refuse("exists inside the recording " + input +
             " and is not an output of this command (it may be one of the recording's files)");
  }
}

}  // namespace walkcompass::io
