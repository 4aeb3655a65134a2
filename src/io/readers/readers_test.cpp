// Tests of the recording readers: the committed fixtures (data/formats), synthetic files in the
// exact formats (phyphox, IPIN, Sensor Logger, MS ILC), and, when ../shared is present, the
// same walk as converted in the corpus.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::io {
namespace {

namespace fs = std::filesystem;

const std::string kSource = WALKCOMPASS_SOURCE_DIR;
const std::string kFixtures = kSource + "/data/formats";
const std::string kShared = kSource + "/../shared/data";

/// A fresh temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("wc_readers_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string str() const { return path_.string(); }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream f(path, std::ios::binary);
  f << text;
}

bool has_note(const ReadReport& r, const std::string& needle) {
  for (const auto& n : r.notes)
    if (n.find(needle) != std::string::npos) return true;
  return false;
}

/// The error of a strict read (without strict, bad rows are counted: bad_input_test.cpp).
std::string read_error(const std::string& path, std::optional<RecordingFormat> f = {}) {
  try {
    ReadOptions o;
    o.format = f;
    o.strict = true;
    (void)read_recording(path, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// ---- known samples: a synthetic walk in the walkcompass conventions ---------------------------

struct Truth {
  double t;
  Vec3 acc, grav, gyro, mag;
};

std::vector<Truth> known_samples(std::size_t n, double rate) {
  std::vector<Truth> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate;
    Truth s;
    s.t = t;
    s.grav = Vec3(0.8 * std::sin(0.5 * t), 2.0 + 0.5 * std::cos(0.3 * t), 9.4);
    s.acc = s.grav + Vec3(0.3 * std::sin(11.0 * t), 1.2 * std::sin(12.6 * t), 2.0 * std::cos(12.6 * t));
    s.gyro = Vec3(0.2 * std::sin(6.3 * t), -0.1 + 0.05 * t, 0.4 * std::cos(6.3 * t));
    s.mag = Vec3(20.0 + std::sin(t), -5.0, -38.0 + std::cos(t));
    out.push_back(s);
  }
  return out;
}

/// phyphox's number style: 4.838885784E0, -2.137442800E-2.
std::string phy(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9E", v);
  std::string s(buf);
  const std::size_t e = s.find('E');
  std::string mant = s.substr(0, e);
  int ex = std::stoi(s.substr(e + 1));
  return mant + "E" + std::to_string(ex);
}

// ---- detection ------------------------------------------------------------------------------

TEST(Recording, FormatNames) {
  for (const auto f : recording_formats()) {
    EXPECT_EQ(recording_format_from_string(to_string(f)), f);
  }
  EXPECT_EQ(recording_format_from_string("Sensor_Logger"), RecordingFormat::sensor_logger);
  EXPECT_FALSE(recording_format_from_string("xlsx").has_value());
}

TEST(Recording, DetectsCommittedFixtures) {
  EXPECT_EQ(detect_format(kSource + "/data/sample"), RecordingFormat::walkcompass);
  EXPECT_EQ(detect_format(kFixtures + "/inria-android/Guillaume_Nexus5_Dist_Texting"),
            RecordingFormat::inria_android);
  EXPECT_EQ(detect_format(kFixtures + "/inria-ios/Guillaume_iPhone5_Dist_Texting"),
            RecordingFormat::inria_ios);
  EXPECT_EQ(detect_format(kFixtures + "/ms-ilc/5dda333c9191710006b5732a.txt"), RecordingFormat::ms_ilc);
  EXPECT_EQ(detect_format(kFixtures + "/ms-ilc/LICENSE"), RecordingFormat::unknown);
  EXPECT_EQ(detect_format(kFixtures), RecordingFormat::unknown);
  EXPECT_EQ(detect_format(kSource + "/no/such/path"), RecordingFormat::unknown);
}

TEST(Recording, MissingAndUnknownPathsAreInputErrors) {
  EXPECT_NE(read_error(kSource + "/no/such/path").find("no such file or directory"), std::string::npos);
  EXPECT_NE(read_error(kFixtures).find("not a recording walkcompass can read"), std::string::npos);
  EXPECT_NE(read_error(kFixtures + "/ms-ilc", RecordingFormat::ms_ilc).find("one file"), std::string::npos);
}

TEST(Recording, WalkcompassTraceIsReadAsIs) {
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace a = read_recording(kSource + "/data/sample", o);
  const Trace b = read_trace(kSource + "/data/sample");
  EXPECT_EQ(rep.format, RecordingFormat::walkcompass);
  ASSERT_EQ(a.accelerometer.size(), b.accelerometer.size());
  EXPECT_EQ(a.accelerometer.back().v, b.accelerometer.back().v);
  EXPECT_EQ(a.truth.size(), b.truth.size());
}

// ---- Inria fixtures (CeCILL 2.1, cut from the benchmark) --------------------------------------

TEST(InriaReader, AndroidFixture) {
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(kFixtures + "/inria-android/Guillaume_Nexus5_Dist_Texting", o);
  EXPECT_EQ(rep.format, RecordingFormat::inria_android);
  ASSERT_EQ(t.accelerometer.size(), 400u);
  EXPECT_EQ(t.gyroscope.size(), 400u);
  EXPECT_EQ(t.magnetometer.size(), 100u);
  EXPECT_DOUBLE_EQ(t.accelerometer.front().t, 0.527246198);  // phone clock, unchanged
  EXPECT_DOUBLE_EQ(t.accelerometer.front().v.x(), -0.39593506);
  EXPECT_DOUBLE_EQ(t.accelerometer.front().v.z(), 9.527695);
  EXPECT_DOUBLE_EQ(t.gyroscope.front().v.y(), 0.058181763);
  EXPECT_DOUBLE_EQ(t.magnetometer.front().v.z(), -37.88452);
  EXPECT_EQ(t.meta.device, "Nexus 5");
  EXPECT_EQ(t.meta.os, "android");
  ASSERT_TRUE(t.meta.date_year.has_value());
  EXPECT_NEAR(*t.meta.date_year, 2016.42, 0.01);
  EXPECT_FALSE(t.has_truth);
  EXPECT_TRUE(rep.notes.empty());  // Android m/s^2, Android axes: nothing to convert
}

TEST(InriaReader, IosFixture) {
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(kFixtures + "/inria-ios/Guillaume_iPhone5_Dist_Texting", o);
  EXPECT_EQ(rep.format, RecordingFormat::inria_ios);
  ASSERT_EQ(t.accelerometer.size(), 300u);
  // 59077.4794 0.0503 -0.1475 -0.9690, BootTime = 59077.4503
  EXPECT_NEAR(t.accelerometer.front().t, 59077.4794 - 59077.4503, 1e-9);
  EXPECT_NEAR(t.accelerometer.front().v.x(), -0.0503 * 9.80665, 1e-12);
  EXPECT_NEAR(t.accelerometer.front().v.y(), 0.1475 * 9.80665, 1e-12);
  EXPECT_NEAR(t.accelerometer.front().v.z(), 0.9690 * 9.80665, 1e-12);  // face up-ish: +z
  EXPECT_NEAR(t.gyroscope.front().v.x(), 0.0760, 1e-12);                // gyroscope unchanged
  EXPECT_LT(t.magnetometer.size(), 300u);  // rows repeating the previous value dropped
  for (std::size_t i = 1; i < t.magnetometer.size(); ++i)
    EXPECT_NE(t.magnetometer[i].v, t.magnetometer[i - 1].v);
  EXPECT_TRUE(has_note(rep, "g -> m/s^2"));
  EXPECT_TRUE(has_note(rep, "iOS sign convention converted"));
  EXPECT_TRUE(has_note(rep, "repeated the previous row"));
  EXPECT_EQ(t.meta.os, "ios");
}

TEST(InriaReader, BadNumberNamesFileAndLine) {
  TempDir d;
  write(d.file("accelerometer.txt"), "0.1 1 2 9.8\n0.2 1 2,5 9.8\n");
  write(d.file("timeAlignment.txt"), "  -3.3400000e+00\n");
  const std::string err = read_error(d.str());
  EXPECT_NE(err.find(d.file("accelerometer.txt") + ":2: decimal comma in '2,5'"), std::string::npos)
      << err;
}

// ---- MS ILC (MIT): fixture + synthetic --------------------------------------------------------

TEST(MsIlcReader, Fixture) {
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(kFixtures + "/ms-ilc/5dda333c9191710006b5732a.txt", o);
  EXPECT_EQ(rep.format, RecordingFormat::ms_ilc);
  ASSERT_GT(t.accelerometer.size(), 40u);
  EXPECT_EQ(t.accelerometer.size(), t.gyroscope.size());
  EXPECT_EQ(t.accelerometer.size(), t.magnetometer.size());
  EXPECT_DOUBLE_EQ(t.accelerometer.front().t, 0.0);
  EXPECT_DOUBLE_EQ(t.accelerometer.front().v.z(), 16.99057);
  EXPECT_DOUBLE_EQ(t.gyroscope.front().v.x(), 0.13110352);
  EXPECT_DOUBLE_EQ(t.magnetometer.front().v.y(), 31.454468);
  EXPECT_EQ(t.meta.device, "OPPO PBCM10");
  ASSERT_TRUE(t.has_truth);
  EXPECT_EQ(t.meta.truth_kind, "waypoints");
  // First segment (79.35647, 201.2664) -> (80.631226, 207.5349): bearing 11.49 deg.
  EXPECT_NEAR(t.truth.front().walk_heading_deg, 11.49, 0.01);
  EXPECT_FALSE(t.truth.front().valid);  // within 2 s of the first waypoint
}

TEST(MsIlcReader, SyntheticWaypointsGiveSegmentHeadings) {
  TempDir d;
  std::string s = "#\tstartTime:1600000000000\n#\tBrand:X\tModel:Y\n";
  s += "1600000000000\tTYPE_WAYPOINT\t0\t0\n";
  s += "1600000010000\tTYPE_WAYPOINT\t0\t10\n";  // 10 m north in 10 s
  s += "1600000020000\tTYPE_WAYPOINT\t10\t10\n";  // then 10 m east
  for (int i = 0; i <= 1000; ++i) {  // 50 Hz for 20 s
    const long long ms = 1600000000000LL + 20LL * i;
    s += std::to_string(ms) + "\tTYPE_ACCELEROMETER\t0.1\t0.2\t9.8\t3\n";
    s += std::to_string(ms) + "\tTYPE_GYROSCOPE\t0.01\t0.02\t0.03\t3\n";
    s += std::to_string(ms) + "\tTYPE_WIFI\tssid\tbssid\t-50\t2412\t" + std::to_string(ms) + "\n";
  }
  write(d.file("trace.txt"), s);
  const Trace t = read_recording(d.file("trace.txt"));
  EXPECT_EQ(t.accelerometer.size(), 1001u);
  EXPECT_TRUE(t.magnetometer.empty());
  ASSERT_EQ(t.truth.size(), 201u);
  EXPECT_NEAR(t.truth[50].walk_heading_deg, 0.0, 1e-9);
  EXPECT_TRUE(t.truth[50].valid);
  EXPECT_FALSE(t.truth[10].valid);   // 1 s: too close to the first waypoint
  EXPECT_FALSE(t.truth[95].valid);   // 9.5 s: too close to the second
  EXPECT_NEAR(t.truth[150].walk_heading_deg, 90.0, 1e-9);
  EXPECT_TRUE(t.truth[150].valid);
}

TEST(MsIlcReader, MalformedLine) {
  TempDir d;
  write(d.file("t.txt"), "#\tstartTime:1\n1000\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n1020\tTYPE_ACCELEROMETER\t1\tx\t3\t3\n");
  const std::string err = read_error(d.file("t.txt"));
  EXPECT_NE(err.find(":3: malformed"), std::string::npos) << err;
}

// Found by fuzz/fuzz_ms_ilc: times far apart made the 10 Hz truth grid exhaust memory, and
// unix_ms - start overflowed int64 (undefined; the sanitizer build aborts).
TEST(MsIlcReader, TimesFarApartAreAnErrorNotAHugeTruthGrid) {
  TempDir d;
  write(d.file("t.txt"),
        "1000\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n"
        "1000000000000\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n"
        "1000\tTYPE_WAYPOINT\t0\t0\n2000\tTYPE_WAYPOINT\t5\t5\n");
  EXPECT_NE(read_error(d.file("t.txt")).find("more than a day"), std::string::npos);
  EXPECT_THROW((void)read_recording(d.file("t.txt")), InputError);  // not a bad row: refused
  write(d.file("u.txt"),
        "-9223372036854775807\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n"
        "9223372036854775807\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n");
  const Trace t = read_recording(d.file("u.txt"));  // absurd, but one can look at it
  ASSERT_EQ(t.accelerometer.size(), 2u);
  EXPECT_GT(t.accelerometer[1].t, 1e16);
}

// Found by fuzz/fuzz_ms_ilc: a startTime far beyond any date was cast to time_t (undefined; the
// sanitizer build aborts). A date outside the years 1900-9999 is no date.
TEST(MsIlcReader, StartTimeBeyondAnyDateGivesNoDate) {
  TempDir d;
  const std::string body = "1000\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n1020\tTYPE_ACCELEROMETER\t1\t2\t3\t3\n";
  for (const char* start : {"1.5e105", "-1e300", "2.6e17", "nan"}) {
    write(d.file("t.txt"), std::string("#\tstartTime:") + start + "\n" + body);
    const Trace t = read_recording(d.file("t.txt"));
    EXPECT_FALSE(t.meta.date_year.has_value()) << start;
    EXPECT_EQ(t.accelerometer.size(), 2u);
  }
  write(d.file("t.txt"), "#\tstartTime:1573190000000\n" + body);  // 8 Nov 2019
  const Trace t = read_recording(d.file("t.txt"));
  ASSERT_TRUE(t.meta.date_year.has_value());
  EXPECT_NEAR(*t.meta.date_year, 2019.85, 0.01);
}

// Found by fuzz/fuzz_inria_ios: 1e308 g is finite but -inf m/s^2 once converted; the row is bad.
TEST(InriaReader, ValueOverflowingInTheConversionIsABadRow) {
  TempDir d;
  const std::string src = kFixtures + "/inria-ios/Guillaume_iPhone5_Dist_Texting";
  for (const auto& e : fs::directory_iterator(src)) fs::copy_file(e.path(), d.file(e.path().filename().string()));
  const Trace good = read_recording(d.str());
  std::ofstream(d.file("accelerometer.txt"), std::ios::app) << "99999.0 0.1 0.1 -0.97e308\n";
  InputSummary summary;
  ReadOptions o;
  o.summary = &summary;
  const Trace t = read_recording(d.str(), o);
  EXPECT_EQ(t.accelerometer.size(), good.accelerometer.size());
  for (const auto& s : t.accelerometer) ASSERT_TRUE(s.v.allFinite());
  ASSERT_NE(summary.find("accelerometer"), nullptr);
  EXPECT_EQ(summary.find("accelerometer")->rejected, 1u);
  EXPECT_NE(read_error(d.str()).find("out of range once converted"), std::string::npos);
}

// Found by review alongside GenericCsv.SensorTimesTooFarApart... (docs/fuzzing.md): without a
// BootTime the iOS reader shifts t = 0 to the first sample of any sensor; an accelerometer at
// 1e308 s and a gyroscope at -1e308 s overflowed to an infinite time in the accepted Trace.
TEST(InriaReader, SensorTimesTooFarApartToShiftAreAnError) {
  TempDir d;
  write(d.file("description.txt"), "[Time]\n");
  write(d.file("accelerometer.txt"), "1e308 0.0 0.0 -1.0\n1.5e308 0.0 0.0 -1.0\n");
  write(d.file("gyroscope.txt"), "-1e308 0.1 0.1 0.1\n");
  ReadOptions o;
  o.format = RecordingFormat::inria_ios;
  std::string what = "no error";
  try {
    (void)read_recording(d.str(), o);
  } catch (const InputError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find(": sensor times 1e+308 s and -1e+308 s are too far apart"), std::string::npos)
      << what;
}

// ---- IPIN (no licence: synthetic file in its exact format) ------------------------------------

// Found alongside MsIlcReader.TimesFarApart...: the same truth grid from POSI landmarks.
TEST(IpinReader, SensorTimesSpanningYearsAreAnError) {
  TempDir d;
  write(d.file("log.txt"),
        "POSI;0.5;1;49.46;11.11;-2;100\nPOSI;20.5;2;49.4602;11.11;-2;100\n"
        "ACCE;0.0;0.0;0.1;0.2;9.8;3\nACCE;1000000000.0;1000000000.0;0.1;0.2;9.8;3\n");
  EXPECT_NE(read_error(d.file("log.txt")).find("more than a day"), std::string::npos)
      << read_error(d.file("log.txt"));
  // not a bad row but a recording that cannot be right: tolerant reading refuses it too
  EXPECT_THROW((void)read_recording(d.file("log.txt")), InputError);
}

TEST(IpinReader, SyntheticLogfile) {
  TempDir d;
  std::string s =
      "% LogFile created by the 'GetSensorData' App for Android.\n"
      "% Phone used for this logfile:\n"
      "% Manufacturer:            \tsamsung\n"
      "% Model:                   \tSM-G930F\n"
      "% Accelerometer data: \t'ACCE;AppTimestamp(s);SensorTimestamp(s);Acc_X(m/s^2);Acc_Y(m/s^2);Acc_Z(m/s^2);Accuracy(integer)'\n"
      "% POSI Reference:    \t\t'POSI;Timestamp(s);Counter;Latitude(degrees); Longitude(degrees);floor ID(0,1,2..4);Building ID(0,1,2..3);'\n";
  // landmarks: start, 20 m north after 20 s, then 20 m east after 40 s
  const double lat0 = 49.46, lon0 = 11.11;
  const double dlat = 20.0 / 6371008.8 * 180.0 / 3.14159265358979323846;
  const double dlon = dlat / std::cos(lat0 * 3.14159265358979323846 / 180.0);
  char buf[256];
  std::snprintf(buf, sizeof buf, "POSI;0.5000;1;%.12f;%.12f;-2;100\n", lat0, lon0);
  s += buf;
  for (int i = 0; i < 2500; ++i) {  // 50 Hz, 50 s; app clock = sensor clock - 1000 + delay
    const double sensor = 1000.0 + 0.02 * i;
    const double delay = 0.002 + 0.001 * (i % 7);
    std::snprintf(buf, sizeof buf, "ACCE;%.4f;%.4f;0.10000;0.20000;9.80000;3\n", sensor - 1000.0 + delay, sensor);
    s += buf;
    std::snprintf(buf, sizeof buf, "GYRO;%.4f;%.4f;0.01000;0.02000;0.03000;3\n", sensor - 1000.0 + delay + 0.0003, sensor);
    s += buf;
    std::snprintf(buf, sizeof buf, "MAGN;%.4f;%.4f;20.00000;-5.00000;-38.00000;3\n", sensor - 1000.0 + delay + 0.0005, sensor);
    s += buf;
    if (i % 50 == 0) {
      std::snprintf(buf, sizeof buf, "AHRS;%.4f;%.4f;1.0;2.0;3.0;0.1;0.2;0.3;3\n", sensor - 1000.0 + delay, sensor);
      s += buf;
    }
    if (i == 1000) {
      std::snprintf(buf, sizeof buf, "POSI;20.5000;2;%.12f;%.12f;-2;100\n", lat0 + dlat, lon0);
      s += buf;
    }
    if (i == 2000) {
      std::snprintf(buf, sizeof buf, "POSI;40.5000;3;%.12f;%.12f;-2;100\n", lat0 + dlat, lon0 + dlon);
      s += buf;
    }
  }
  write(d.file("IPIN_trial.txt"), s);
  EXPECT_EQ(detect_format(d.file("IPIN_trial.txt")), RecordingFormat::ipin);
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(d.file("IPIN_trial.txt"), o);
  ASSERT_EQ(t.accelerometer.size(), 2500u);
  EXPECT_EQ(t.gyroscope.size(), 2500u);
  EXPECT_EQ(t.magnetometer.size(), 2500u);
  // sensor clock moved onto the app clock with the least delay (2 ms)
  EXPECT_NEAR(t.accelerometer.front().t, 0.002, 1e-9);
  EXPECT_NEAR(t.accelerometer[1].t - t.accelerometer[0].t, 0.02, 1e-9);  // sensor intervals kept
  EXPECT_EQ(t.accelerometer.front().t, t.gyroscope.front().t);          // one sensor clock
  EXPECT_DOUBLE_EQ(t.accelerometer.front().v.z(), 9.8);
  EXPECT_DOUBLE_EQ(t.magnetometer.front().v.x(), 20.0);
  EXPECT_EQ(t.meta.device, "samsung SM-G930F");
  ASSERT_TRUE(t.has_truth);
  EXPECT_EQ(t.meta.truth_kind, "landmarks");
  ASSERT_GT(t.truth.size(), 350u);
  EXPECT_NEAR(t.truth[100].walk_heading_deg, 0.0, 0.01);
  EXPECT_TRUE(t.truth[100].valid);
  EXPECT_NEAR(t.truth[300].walk_heading_deg, 90.0, 0.01);
  EXPECT_TRUE(t.truth[300].valid);
  EXPECT_FALSE(t.truth[455].valid);  // after the last landmark
  ASSERT_TRUE(t.meta.location.has_value());
  EXPECT_NEAR(t.meta.location->lat_deg, lat0, 1e-9);
}

// ---- phyphox (no licence: synthetic export in its exact format) -------------------------------

std::string phyphox_csv(const std::vector<Truth>& k, const std::string& q, const std::string& unit,
                        int which, double t_offset) {
  std::string s = "\"Time (s)\",\"" + q + " x (" + unit + ")\",\"" + q + " y (" + unit + ")\",\"" +
                  q + " z (" + unit + ")\"\n";
  for (const auto& x : k) {
    const Vec3 v = which == 0 ? x.acc : which == 1 ? x.gyro : which == 2 ? x.mag : Vec3(x.acc - x.grav);
    s += phy(x.t + t_offset) + "," + phy(v.x()) + "," + phy(v.y()) + "," + phy(v.z()) + "\n";
  }
  return s;
}

TEST(PhyphoxReader, SyntheticExportFolder) {
  TempDir d;
  const auto k = known_samples(500, 50.0);
  const std::string dir = d.file("Walk");
  write(dir + "/Accelerometer.csv", phyphox_csv(k, "Acceleration", "m/s^2", 0, 0.0));
  write(dir + "/Gyroscope.csv", phyphox_csv(k, "Gyroscope", "rad/s", 1, 0.003));
  write(dir + "/Magnetometer.csv", phyphox_csv(k, "Magnetic field", "\xC2\xB5T", 2, 0.007));
  write(dir + "/Linear Acceleration.csv", phyphox_csv(k, "Linear Acceleration", "m/s^2", 3, 0.001));
  write(dir + "/Location.csv",
        "\"Time (s)\",\"Latitude (\xC2\xB0)\",\"Longitude (\xC2\xB0)\",\"Height (m)\",\"Velocity (m/s)\","
        "\"Direction (\xC2\xB0)\",\"Horizontal Accuracy (m)\",\"Vertical Accuracy (m)\"\n"
        "0.000000000E0,3.211382500E1,1.189504700E2,0.000000000E0,0.000000000E0,0.000000000E0,6.697063446E1,0.000000000E0\n"
        "1.000000000E0,3.211392219E1,1.189494862E2,7.744152038E0,4.799999893E-1,3.177999878E2,3.790092468E0,2.500000000E0\n");
  EXPECT_EQ(detect_format(dir), RecordingFormat::phyphox);
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(dir, o);
  ASSERT_EQ(t.accelerometer.size(), 500u);
  ASSERT_EQ(t.gyroscope.size(), 500u);
  ASSERT_EQ(t.magnetometer.size(), 500u);
  for (std::size_t i : {std::size_t{0}, std::size_t{123}, std::size_t{499}}) {
    EXPECT_NEAR(t.accelerometer[i].t, k[i].t, 1e-9);
    EXPECT_NEAR((t.accelerometer[i].v - k[i].acc).norm(), 0.0, 1e-8);
    EXPECT_NEAR(t.gyroscope[i].t, k[i].t + 0.003, 1e-9);
    EXPECT_NEAR((t.gyroscope[i].v - k[i].gyro).norm(), 0.0, 1e-8);
    EXPECT_NEAR((t.magnetometer[i].v - k[i].mag).norm(), 0.0, 1e-7);
  }
  ASSERT_TRUE(t.meta.location.has_value());
  EXPECT_NEAR(t.meta.location->lat_deg, 32.11392219, 1e-8);  // the accurate fix
  bool linear_ignored = false;
  for (const auto& n : rep.ignored) linear_ignored |= n.find("Linear Acceleration.csv") != std::string::npos;
  EXPECT_TRUE(linear_ignored);
}

TEST(PhyphoxReader, RawDataFile) {
  TempDir d;
  const auto k = known_samples(200, 100.0);
  std::string s = "\"Time (s)\",\"Acceleration x (m/s^2)\",\"Acceleration y (m/s^2)\",\"Acceleration z (m/s^2)\",\"Absolute acceleration (m/s^2)\"\n";
  for (const auto& x : k)
    s += phy(x.t) + "," + phy(x.acc.x()) + "," + phy(x.acc.y()) + "," + phy(x.acc.z()) + "," + phy(x.acc.norm()) + "\n";
  write(d.file("Raw Data.csv"), s);
  EXPECT_EQ(detect_format(d.file("Raw Data.csv")), RecordingFormat::phyphox_raw);
  EXPECT_EQ(detect_format(d.str()), RecordingFormat::phyphox_raw);
  const Trace t = read_recording(d.str());
  ASSERT_EQ(t.accelerometer.size(), 200u);
  EXPECT_TRUE(t.gyroscope.empty());
  EXPECT_NEAR((t.accelerometer[77].v - k[77].acc).norm(), 0.0, 1e-8);
}

TEST(PhyphoxReader, LinearAccelerationOnlyIsRefused) {
  TempDir d;
  const auto k = known_samples(20, 100.0);
  write(d.file("Raw Data.csv"), phyphox_csv(k, "Linear Acceleration", "m/s^2", 3, 0.0));
  EXPECT_NE(read_error(d.file("Raw Data.csv")).find("gravity"), std::string::npos);
}

TEST(PhyphoxReader, BadRowNamesLine) {
  TempDir d;
  write(d.file("Raw Data.csv"),
        "\"Time (s)\",\"Acceleration x (m/s^2)\",\"Acceleration y (m/s^2)\",\"Acceleration z (m/s^2)\"\n"
        "0.000000000E0,1.0E0,2.0E0,9.0E0\n1.0E-2,1.0E0,2.0E0\n");
  const std::string err = read_error(d.file("Raw Data.csv"));
  EXPECT_NE(err.find(":3: expected 4 fields"), std::string::npos) << err;
}

// ---- Sensor Logger (no sample exists: synthetic exports, round trip) --------------------------

constexpr long long kEpochNs = 1700000000123456789LL;

std::string sl_axis(const std::vector<Truth>& k, int which, double sign, double dt) {
  std::string s = "time,seconds_elapsed,z,y,x\n";
  char buf[200];
  for (const auto& x : k) {
    const Vec3 v = sign * (which == 0 ? x.acc : which == 1 ? Vec3(x.acc - x.grav) : which == 2 ? x.grav
                             : which == 3 ? x.gyro : x.mag);
    const auto ns = kEpochNs + static_cast<long long>(std::llround((x.t + dt) * 1e9));
    std::snprintf(buf, sizeof buf, "%lld,%.9f,%.12g,%.12g,%.12g\n", ns, x.t + dt + 0.5, v.z(), v.y(), v.x());
    s += buf;
  }
  return s;
}

std::string sl_metadata(const std::string& platform) {
  return "version,device name,recording epoch time,recording time,recording timezone,platform,"
         "appVersion,device id,sensors,sampleRateMs\n"
         "3,Test Phone," + std::to_string(kEpochNs / 1000000) + ",2023-11-14_22-13-20,UTC," + platform +
         ",1.30.0,abc,Accelerometer|Gravity|Gyroscope|Magnetometer,10\n";
}

void expect_round_trip(const Trace& t, const std::vector<Truth>& k, double tol) {
  ASSERT_EQ(t.accelerometer.size(), k.size());
  ASSERT_EQ(t.gyroscope.size(), k.size());
  ASSERT_EQ(t.magnetometer.size(), k.size());
  for (std::size_t i = 0; i < k.size(); i += 37) {
    EXPECT_NEAR(t.accelerometer[i].t, k[i].t, 1e-8);
    EXPECT_NEAR((t.accelerometer[i].v - k[i].acc).norm(), 0.0, tol) << i;
    EXPECT_NEAR((t.gyroscope[i].v - k[i].gyro).norm(), 0.0, 1e-9) << i;
    EXPECT_NEAR((t.magnetometer[i].v - k[i].mag).norm(), 0.0, 1e-9) << i;
  }
}

TEST(SensorLoggerReader, AndroidRoundTrip) {
  TempDir d;
  const auto k = known_samples(400, 100.0);
  write(d.file("Metadata.csv"), sl_metadata("android"));
  write(d.file("Accelerometer.csv"), sl_axis(k, 1, 1.0, 0.0));
  write(d.file("TotalAcceleration.csv"), sl_axis(k, 0, 1.0, 0.0));
  write(d.file("Gravity.csv"), sl_axis(k, 2, 1.0, 0.0));
  write(d.file("Gyroscope.csv"), sl_axis(k, 3, 1.0, 0.0));
  write(d.file("Magnetometer.csv"), sl_axis(k, 4, 1.0, 0.0));
  write(d.file("Orientation.csv"), "time,seconds_elapsed,qz,qy,qx,qw,roll,pitch,yaw\n");
  EXPECT_EQ(detect_format(d.str()), RecordingFormat::sensor_logger);
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(d.str(), o);
  expect_round_trip(t, k, 1e-9);
  EXPECT_EQ(t.meta.os, "android");
  EXPECT_EQ(t.meta.device, "Test Phone");
  EXPECT_TRUE(has_note(rep, "z,y,x reordered"));
  EXPECT_FALSE(has_note(rep, "iOS"));
}

TEST(SensorLoggerReader, IosRoundTrip) {
  TempDir d;
  const auto k = known_samples(400, 100.0);
  write(d.file("Metadata.csv"), sl_metadata("ios"));
  write(d.file("Accelerometer.csv"), sl_axis(k, 1, -1.0, 0.0));  // iOS: user acceleration, opposite sign
  write(d.file("Gravity.csv"), sl_axis(k, 2, -1.0, 0.0));
  write(d.file("Gyroscope.csv"), sl_axis(k, 3, 1.0, 0.0));
  write(d.file("Magnetometer.csv"), sl_axis(k, 4, 1.0, 0.0));
  EXPECT_EQ(detect_format(d.str()), RecordingFormat::sensor_logger);
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(d.str(), o);
  expect_round_trip(t, k, 1e-9);
  EXPECT_EQ(t.meta.os, "ios");
  EXPECT_TRUE(has_note(rep, "iOS sign convention converted"));
  EXPECT_TRUE(has_note(rep, "gravity added back"));
}

// Location.csv gives the site (so headings are from true north, as with phyphox): the median of
// the fixes within 50 m, its altitude; a bad row and a fix off the Earth are skipped and said.
TEST(SensorLoggerReader, LocationCsvGivesTheSite) {
  TempDir d;
  const auto k = known_samples(400, 100.0);
  write(d.file("Metadata.csv"), sl_metadata("android"));
  write(d.file("TotalAcceleration.csv"), sl_axis(k, 0, 1.0, 0.0));
  write(d.file("Magnetometer.csv"), sl_axis(k, 4, 1.0, 0.0));
  write(d.file("Location.csv"),
        "time,seconds_elapsed,bearingAccuracy,speedAccuracy,verticalAccuracy,horizontalAccuracy,"
        "speed,bearing,altitude,longitude,latitude\n"
        "1700000000123456789,0.1,0,0,3,5,1.2,90,210.5,5.80,45.20\n"
        "1700000001123456789,1.1,0,0,3,4,1.2,90,211.5,5.81,45.21\n"
        "1700000002123456789,2.1,0,0,3,3,1.2,90,212.5,5.82,45.22\n"
        "1700000003123456789,3.1,0,0,3,120,1.2,90,900,9.00,50.00\n"
        "1700000004123456789,4.1,0,0,3,5,1.2,90,abc,x,45.2\n"
        "1700000005123456789,5.1,0,0,3,5,1.2,90,200,5.8,999\n");
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(d.str(), o);
  ASSERT_TRUE(t.meta.location.has_value());
  EXPECT_DOUBLE_EQ(t.meta.location->lat_deg, 45.21);
  EXPECT_DOUBLE_EQ(t.meta.location->lon_deg, 5.81);
  EXPECT_DOUBLE_EQ(t.meta.location->alt_m, 211.5);
  ASSERT_TRUE(t.meta.date_year.has_value());
  EXPECT_TRUE(has_note(rep, "Location.csv: 4 GPS fixes -> meta location"));
  EXPECT_TRUE(has_note(rep, "2 rows not numbers or not on the Earth: skipped"));
  for (const auto& ig : rep.ignored) EXPECT_EQ(ig.find("Location.csv"), std::string::npos) << ig;
}

// Without latitude/longitude columns Location.csv is listed as not used, and there is no site.
TEST(SensorLoggerReader, LocationCsvWithoutCoordinatesIsNotUsed) {
  TempDir d;
  const auto k = known_samples(200, 100.0);
  write(d.file("Metadata.csv"), sl_metadata("android"));
  write(d.file("TotalAcceleration.csv"), sl_axis(k, 0, 1.0, 0.0));
  write(d.file("Location.csv"), "time,seconds_elapsed,speed\n1700000000123456789,0.1,1.2\n");
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(d.str(), o);
  EXPECT_FALSE(t.meta.location.has_value());
  bool listed = false;
  for (const auto& ig : rep.ignored) listed = listed || ig.find("Location.csv: no latitude") == 0;
  EXPECT_TRUE(listed);
}

// Without Metadata.csv (and so without TotalAcceleration.csv, Android only) the platform is
// decided from the data: gravity against the magnetic dip the model gives at Location.csv's
// site. Both signs come back exact; without a site it is refused naming meta.json's "os".
std::string sl_location() {
  return "time,seconds_elapsed,horizontalAccuracy,altitude,longitude,latitude\n"
         "1700000000123456789,0.1,5,200,5.81,45.21\n";
}

TEST(SensorLoggerReader, PlatformWithoutMetadataIsDecidedFromTheData) {
  for (const double sign : {1.0, -1.0}) {
    TempDir d;
    const auto k = known_samples(400, 100.0);
    write(d.file("Accelerometer.csv"), sl_axis(k, 1, sign, 0.0));
    write(d.file("Gravity.csv"), sl_axis(k, 2, sign, 0.0));
    write(d.file("Gyroscope.csv"), sl_axis(k, 3, 1.0, 0.0));
    write(d.file("Magnetometer.csv"), sl_axis(k, 4, 1.0, 0.0));
    write(d.file("Location.csv"), sl_location());
    ReadReport rep;
    ReadOptions o;
    o.report = &rep;
    const Trace t = read_recording(d.str(), o);
    expect_round_trip(t, k, 1e-9);
    EXPECT_EQ(t.meta.os, sign > 0 ? "android" : "ios");
    EXPECT_TRUE(has_note(rep, sign > 0 ? "platform: not stated (no Metadata.csv platform): android, decided from the data"
                                       : "platform: not stated (no Metadata.csv platform): ios, decided from the data"));
  }
}

TEST(SensorLoggerReader, PlatformNotDecidableIsRefusedNamingWhatToGive) {
  TempDir d;
  const auto k = known_samples(200, 100.0);
  write(d.file("Accelerometer.csv"), sl_axis(k, 1, 1.0, 0.0));
  write(d.file("Gravity.csv"), sl_axis(k, 2, 1.0, 0.0));
  write(d.file("Magnetometer.csv"), sl_axis(k, 4, 1.0, 0.0));
  try {
    (void)read_recording(d.str());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("platform not stated (no Metadata.csv) and no Location.csv"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("{\"os\": \"android\"}"), std::string::npos) << e.what();
  }
  // meta.json in the folder gives it.
  write(d.file("meta.json"), "{\"os\": \"android\"}");
  ReadReport rep;
  ReadOptions o;
  o.report = &rep;
  const Trace t = read_recording(d.str(), o);
  EXPECT_EQ(t.meta.os, "android");
  EXPECT_TRUE(has_note(rep, "platform: android, from"));
}

TEST(SensorLoggerReader, IosGravityAtOtherTimesIsInterpolated) {
  TempDir d;
  const auto k = known_samples(400, 100.0);
  write(d.file("Metadata.csv"), sl_metadata("ios"));
  write(d.file("Accelerometer.csv"), sl_axis(k, 1, -1.0, 0.0));
  // Gravity sampled 4 ms later: interpolated back onto the accelerometer's times.
  auto g = k;
  for (auto& x : g) {
    x.t += 0.004;
    x.grav = Vec3(0.8 * std::sin(0.5 * x.t), 2.0 + 0.5 * std::cos(0.3 * x.t), 9.4);
  }
  write(d.file("Gravity.csv"), sl_axis(g, 2, -1.0, -0.004));
  {  // sl_axis adds dt to t: write gravity at t + 4 ms
    std::string s = "time,seconds_elapsed,z,y,x\n";
    char buf[200];
    for (const auto& x : g) {
      const Vec3 v = -x.grav;
      std::snprintf(buf, sizeof buf, "%lld,%.9f,%.12g,%.12g,%.12g\n",
                    kEpochNs + static_cast<long long>(std::llround(x.t * 1e9)), x.t, v.z(), v.y(), v.x());
      s += buf;
    }
    write(d.file("Gravity.csv"), s);
  }
  const Trace t = read_recording(d.str());
  ASSERT_EQ(t.accelerometer.size(), k.size());
  for (std::size_t i = 10; i + 10 < k.size(); i += 41)
    EXPECT_NEAR((t.accelerometer[i].v - k[i].acc).norm(), 0.0, 1e-4) << i;
}

TEST(SensorLoggerReader, AccelerometerWithoutGravityAloneIsRefused) {
  TempDir d;
  const auto k = known_samples(10, 100.0);
  write(d.file("Metadata.csv"), sl_metadata("android"));
  write(d.file("Accelerometer.csv"), sl_axis(k, 1, 1.0, 0.0));
  EXPECT_NE(read_error(d.str()).find("without gravity"), std::string::npos);
}

// Found by fuzz/fuzz_sensor_logger: a float time beyond int64 was cast (undefined), and times
// at the ends of int64 overflowed the subtraction of the first time.
TEST(SensorLoggerReader, TimesOutsideInt64AreAnErrorAndExtremesDoNotOverflow) {
  TempDir d;
  write(d.file("Metadata.csv"), sl_metadata("android"));
  write(d.file("TotalAcceleration.csv"), "time,seconds_elapsed,z,y,x\n1.7e19,0,9.8,0,0\n");
  EXPECT_NE(read_error(d.str()).find("out of range"), std::string::npos) << read_error(d.str());
  write(d.file("TotalAcceleration.csv"),
        "time,seconds_elapsed,z,y,x\n-9223372036854775807,0,9.8,0,0\n9223372036854775807,1,9.8,0,0\n");
  write(d.file("Gyroscope.csv"), "time,seconds_elapsed,z,y,x\n-9223372036854775808,0,0,0,0\n");
  try {
    const Trace t = read_recording(d.str());
    ASSERT_EQ(t.accelerometer.size(), 2u);
    EXPECT_GT(t.accelerometer[1].t - t.accelerometer[0].t, 1e10);
  } catch (const InputError&) {  // refusing it is fine too; overflowing is not
  }
}

// ---- the same walk as converted in the corpus (../shared; skipped when absent) ---------------

/// Finds where `corpus` starts inside `reader` (same values within tol) and checks that every
/// corpus sample is the next reader sample with one constant clock offset. Returns the offset
/// corpus t - reader t.
double expect_same_samples(const std::vector<SensorSample>& reader,
                           const std::vector<SensorSample>& corpus, double tol, const char* what) {
  EXPECT_FALSE(corpus.empty()) << what;
  if (corpus.empty()) return 0.0;
  const auto close = [&](const Vec3& a, const Vec3& b) { return (a - b).cwiseAbs().maxCoeff() <= tol; };
  std::size_t start = reader.size();
  for (std::size_t k = 0; k + corpus.size() <= reader.size(); ++k) {
    bool ok = true;
    for (std::size_t i = 0; i < 20 && i < corpus.size() && ok; ++i) ok = close(reader[k + i].v, corpus[i].v);
    if (ok) {
      start = k;
      break;
    }
  }
  EXPECT_LT(start, reader.size()) << what << ": corpus samples not found in the reader's";
  if (start >= reader.size()) return 0.0;
  const double offset = corpus.front().t - reader[start].t;
  std::size_t bad_v = 0, bad_t = 0;
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    const SensorSample& r = reader[start + i];
    if (!close(r.v, corpus[i].v)) ++bad_v;
    if (std::abs(corpus[i].t - r.t - offset) > 2e-4) ++bad_t;
  }
  EXPECT_EQ(bad_v, 0u) << what;
  EXPECT_EQ(bad_t, 0u) << what;
  EXPECT_NEAR(corpus.back().v.x(), reader[start + corpus.size() - 1].v.x(), tol) << what;
  return offset;
}

bool have_corpus(const std::string& dir) { return fs::is_directory(kShared + "/" + dir); }

#define SKIP_WITHOUT_SHARED(dir)                                                              \
  if (!have_corpus(dir)) GTEST_SKIP() << "skipped: " << kShared << "/" << (dir)                \
                                      << " absent (the shared corpus and raw formats are not here)"

TEST(ReadersVsCorpus, InriaAndroid) {
  SKIP_WITHOUT_SHARED("formats/inria-android");
  SKIP_WITHOUT_SHARED("real/inria-attitude/Guillaume_Nexus5_Dist_Texting");
  const Trace r = read_recording(kShared + "/formats/inria-android/Guillaume_Nexus5_Dist_Texting");
  const Trace c = read_trace(kShared + "/real/inria-attitude/Guillaume_Nexus5_Dist_Texting");
  const double oa = expect_same_samples(r.accelerometer, c.accelerometer, 6e-5, "accelerometer");
  const double og = expect_same_samples(r.gyroscope, c.gyroscope, 6e-6, "gyroscope");
  const double om = expect_same_samples(r.magnetometer, c.magnetometer, 6e-4, "magnetometer");
  // corpus t = phone t + timeAlignment (-3.34 s) + a small refinement: one offset for all
  EXPECT_NEAR(oa, -3.34, 0.05);
  EXPECT_NEAR(og, oa, 3e-4);
  EXPECT_NEAR(om, oa, 3e-4);
  EXPECT_EQ(r.meta.device, c.meta.device);
}

TEST(ReadersVsCorpus, InriaIos) {
  SKIP_WITHOUT_SHARED("formats/inria-ios");
  SKIP_WITHOUT_SHARED("real/inria-attitude/Guillaume_iPhone5_Dist_Texting");
  const Trace r = read_recording(kShared + "/formats/inria-ios/Guillaume_iPhone5_Dist_Texting");
  const Trace c = read_trace(kShared + "/real/inria-attitude/Guillaume_iPhone5_Dist_Texting");
  const double oa = expect_same_samples(r.accelerometer, c.accelerometer, 6e-5, "accelerometer");
  const double og = expect_same_samples(r.gyroscope, c.gyroscope, 6e-5, "gyroscope");
  const double om = expect_same_samples(r.magnetometer, c.magnetometer, 6e-4, "magnetometer");
  EXPECT_NEAR(oa, -0.48, 0.05);
  EXPECT_NEAR(og, oa, 3e-4);
  EXPECT_NEAR(om, oa, 3e-4);
}

TEST(ReadersVsCorpus, MsIlc) {
  SKIP_WITHOUT_SHARED("formats/ms-ilc");
  SKIP_WITHOUT_SHARED("real/ms-ilc/site1_B1_5dda333c9191710006b5732a");
  const Trace r = read_recording(kShared + "/formats/ms-ilc/5dda333c9191710006b5732a.txt");
  const Trace c = read_trace(kShared + "/real/ms-ilc/site1_B1_5dda333c9191710006b5732a");
  EXPECT_EQ(r.accelerometer.size(), c.accelerometer.size());
  EXPECT_EQ(r.gyroscope.size(), c.gyroscope.size());
  EXPECT_EQ(r.magnetometer.size(), c.magnetometer.size());
  EXPECT_NEAR(expect_same_samples(r.accelerometer, c.accelerometer, 6e-5, "accelerometer"), 0.0, 1e-4);
  EXPECT_NEAR(expect_same_samples(r.gyroscope, c.gyroscope, 6e-6, "gyroscope"), 0.0, 1e-4);
  EXPECT_NEAR(expect_same_samples(r.magnetometer, c.magnetometer, 6e-4, "magnetometer"), 0.0, 1e-4);
  ASSERT_EQ(r.truth.size(), c.truth.size());
  std::size_t valid = 0;
  for (std::size_t i = 0; i < r.truth.size(); ++i) {
    EXPECT_NEAR(r.truth[i].t, c.truth[i].t, 1e-9);
    EXPECT_EQ(r.truth[i].valid, c.truth[i].valid) << "t = " << c.truth[i].t;
    if (c.truth[i].valid) {
      ++valid;
      EXPECT_NEAR(r.truth[i].walk_heading_deg, c.truth[i].walk_heading_deg, 0.006);
    }
  }
  EXPECT_GT(valid, 50u);
}

TEST(ReadersVsCorpus, Phyphox) {
  SKIP_WITHOUT_SHARED("formats/phyphox");
  SKIP_WITHOUT_SHARED("real/nju-pdr/Pocket-Walk-09-001");
  const Trace r = read_recording(kShared + "/formats/phyphox/Pocket-Walk-09-001");
  const Trace c = read_trace(kShared + "/real/nju-pdr/Pocket-Walk-09-001");
  // The corpus keeps the first 180 s on the same clock (t0 = 0).
  EXPECT_NEAR(expect_same_samples(r.accelerometer, c.accelerometer, 6e-5, "accelerometer"), 0.0, 1e-4);
  EXPECT_NEAR(expect_same_samples(r.gyroscope, c.gyroscope, 6e-6, "gyroscope"), 0.0, 1e-4);
  EXPECT_NEAR(expect_same_samples(r.magnetometer, c.magnetometer, 6e-4, "magnetometer"), 0.0, 1e-4);
}

TEST(ReadersVsCorpus, IpinFormatSampleReads) {
  SKIP_WITHOUT_SHARED("formats/ipin");
  // No corpus conversion of this (held-out) trial: parse only.
  const Trace r = read_recording(kShared + "/formats/ipin/IPIN2023_T3_TrainingTrial27_repetition04.txt");
  EXPECT_EQ(r.accelerometer.size(), 7317u);
  EXPECT_EQ(r.gyroscope.size(), 7317u);
  EXPECT_EQ(r.magnetometer.size(), 7317u);
  EXPECT_NEAR(r.accelerometer.front().v.x(), -2.74144, 1e-12);
  EXPECT_LT(std::abs(r.accelerometer.front().t), 0.1);
  EXPECT_TRUE(r.has_truth);
}

}  // namespace
}  // namespace walkcompass::io
