// Tests of the output files written beside their target and renamed when complete, and of the
// refusal of an output that is an input (walkcompass/io/output_file.hpp).
#include "walkcompass/io/output_file.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::io {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() / ("walkcompass_output_file_test_" + std::to_string(stamp) +
                                         "_" + std::to_string(counter.fetch_add(1)));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(OutputFile, CommitReplacesTheTargetAndLeavesNoTemporaryFile) {
  TempDir d;
  put(d.file("out.csv"), "old\n");
  {
    OutputFile f(d.file("out.csv"));
    f.stream() << "new\n";
    EXPECT_TRUE(fs::exists(f.temp_path()));
    EXPECT_EQ(fs::path(f.temp_path()).parent_path(), d.path());
    EXPECT_EQ(slurp(d.file("out.csv")), "old\n");  // untouched until the commit
    f.commit();
  }
  EXPECT_EQ(slurp(d.file("out.csv")), "new\n");
  EXPECT_EQ(entries(d.path()), 1u);
}

TEST(OutputFile, WithoutCommitTheEarlierResultStays) {
  TempDir d;
  put(d.file("out.csv"), "old\n");
  {
    OutputFile f(d.file("out.csv"));
    f.stream() << "half a resu";
  }  // e.g. an exception: discarded
  EXPECT_EQ(slurp(d.file("out.csv")), "old\n");
  EXPECT_EQ(entries(d.path()), 1u);
}

TEST(OutputFile, PendingFilesAreRemovedAsOnASignal) {
  TempDir d;
  OutputFile f(d.file("out.csv"));
  f.stream() << "x";
  remove_pending_outputs();
  EXPECT_FALSE(fs::exists(f.temp_path()));
}

TEST(OutputFile, UnwritableTargetsNameThePath) {
  TempDir d;
  try {
    OutputFile f(d.file("no_dir/out.csv"));
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), d.file("no_dir/out.csv"));
    EXPECT_NE(std::string(e.what()).find("cannot write: No such file or directory"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(OutputFile f(d.path().string()), OutputError);  // a directory
}

TEST(OutputFile, AFullDeviceIsAWriteError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  OutputFile f("/dev/full");  // not a regular file: written directly, never replaced
  f.stream() << std::string(1 << 16, 'x');
  try {
    f.commit();
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(OutputSet, AFailedFileLeavesEveryTargetAsItWas) {
  TempDir d;
  put(d.file("a.csv"), "old a\n");
  fs::create_directory(d.file("b.csv"));  // cannot be replaced by a file
  {
    OutputSet set;
    set.add(d.file("a.csv")) << "new a\n";
    EXPECT_THROW(set.add(d.file("b.csv")), OutputError);
  }
  EXPECT_EQ(slurp(d.file("a.csv")), "old a\n");
  EXPECT_EQ(entries(d.path()), 2u);
}

TEST(OutputSet, WriteTraceReplacesAllFilesOrNone) {
  TempDir d;
  Trace t;
  t.accelerometer = {{SensorKind::accelerometer, 0.0, Vec3(0, 0, 9.8)},
                     {SensorKind::accelerometer, 0.01, Vec3(0, 0.1, 9.8)}};
  write_trace(t, d.path().string());
  const std::string acc = slurp(d.file("accelerometer.csv"));
  EXPECT_EQ(acc.rfind("t,x,y,z\n", 0), 0u);
  // meta.json cannot be written: accelerometer.csv must not change either.
  fs::remove(d.file("meta.json"));
  fs::create_directory(d.file("meta.json"));
  t.accelerometer.push_back({SensorKind::accelerometer, 0.02, Vec3(0, 0.2, 9.8)});
  EXPECT_THROW(write_trace(t, d.path().string()), OutputError);
  EXPECT_EQ(slurp(d.file("accelerometer.csv")), acc);
  EXPECT_EQ(entries(d.path()), 2u);
}

InputError refusal(const std::string& out, const std::string& in, std::string_view prefix = "") {
  try {
    check_output_not_input(out, {in}, prefix);
  } catch (const InputError& e) {
    return e;
  }
  return InputError("", 0, "not refused");
}

TEST(CheckOutputNotInput, TheRecordingAndItsFilesAreRefused) {
  TempDir d;
  const std::string trace = d.file("trace");
  fs::create_directory(trace);
  put(trace + "/accelerometer.csv", "t,x,y,z\n");
  put(trace + "/notes.txt", "mine\n");
  put(d.file("walk.txt"), "data\n");
  EXPECT_NE(refusal(trace, trace).message().find("is the recording"), std::string::npos);
  EXPECT_NE(refusal(trace + "/", trace).message().find("is the recording"), std::string::npos);
  for (const char* name : {"accelerometer.csv", "gyroscope.csv", "meta.json", "truth.csv"})
    EXPECT_NE(refusal(trace + "/" + name, trace).message().find(std::string("named like its file ") + name),
              std::string::npos)
        << name;
  EXPECT_NE(refusal(trace + "/notes.txt", trace, kStepCsvHeader).message().find("not an output"),
            std::string::npos);
  EXPECT_NE(refusal(d.file("walk.txt"), d.file("walk.txt")).message().find("is the recording"),
            std::string::npos);
  EXPECT_NE(refusal(d.file("walk.txt.meta.json"), d.file("walk.txt")).message().find("beside"),
            std::string::npos);
  EXPECT_EQ(refusal(trace + "/accelerometer.csv", trace).file(), trace + "/accelerometer.csv");
}

TEST(CheckOutputNotInput, OtherPathsAndEarlierOutputsAreAccepted) {
  TempDir d;
  const std::string trace = d.file("trace");
  fs::create_directory(trace);
  put(trace + "/accelerometer.csv", "t,x,y,z\n");
  put(trace + "/steps_out.csv", std::string(kStepCsvHeader) + ",north_x\n");
  EXPECT_NO_THROW(check_output_not_input("-", {trace}, kStepCsvHeader));
  EXPECT_NO_THROW(check_output_not_input(d.file("out.csv"), {trace}, kStepCsvHeader));
  EXPECT_NO_THROW(check_output_not_input(trace + "/new.csv", {trace}, kStepCsvHeader));
  EXPECT_NO_THROW(check_output_not_input(trace + "/steps_out.csv", {trace}, kStepCsvHeader));
  // A trace written below the recording (convert RECORDING -o RECORDING/wc) is no input.
  EXPECT_NO_THROW(check_output_not_input(trace + "/wc/accelerometer.csv", {trace}, ""));
}

}  // namespace
}  // namespace walkcompass::io
