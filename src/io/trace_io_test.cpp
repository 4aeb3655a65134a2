// Tests of the trace reader/writer (format v1), the CSV machinery and the basic value types.
#include "walkcompass/io/trace_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "csv.hpp"

namespace fs = std::filesystem;
using walkcompass::InputError;
using walkcompass::Leg;
using walkcompass::Placement;
using walkcompass::SensorKind;
using walkcompass::SensorSample;
using walkcompass::StepEvent;
using walkcompass::Trace;
using walkcompass::TraceMeta;
using walkcompass::TruthRow;
using walkcompass::Vec3;
namespace io = walkcompass::io;

namespace {

/// A fresh directory under the system temp dir, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() /
            ("walkcompass_trace_io_test_" + std::to_string(stamp) + "_" +
             std::to_string(counter.fetch_add(1)));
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
  void write(const std::string& name, const std::string& content) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream f(p, std::ios::binary);
    f << content;
  }

 private:
  fs::path path_;
};

const std::string kAcc = "t,x,y,z\n0,0.1,0.2,9.8\n0.01,0.2,0.3,9.7\n0.02,0.3,0.4,9.6\n";

/// Runs read_trace with --strict and returns the InputError it must throw (without strict,
/// bad rows are counted: bad_input_test.cpp).
InputError read_error(const std::string& dir) {
  try {
    io::ReadOptions strict;
    strict.strict = true;
    (void)io::read_trace(dir, strict);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "read_trace(" << dir << ") did not throw InputError";
  return InputError("", 0, "");
}

/// Checks file, line and that what() has the "FILE:LINE: " form and mentions `needle`.
void expect_error(const InputError& e, const std::string& file, std::size_t line,
                  const std::string& needle) {
  EXPECT_EQ(e.file(), file);
  EXPECT_EQ(e.line(), line) << e.what();
  const std::string w = e.what();
  const std::string prefix = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
  EXPECT_EQ(w.rfind(prefix, 0), 0U) << w;
  EXPECT_NE(w.find(needle), std::string::npos) << "'" << needle << "' not in: " << w;
}

Trace sample_trace() {
  Trace t;
  t.meta.dataset = "unit";
  t.meta.trace = "round_trip";
  t.meta.device = "Test Phone";
  t.meta.os = "android";
  t.meta.placement_label = "pocket";
  t.meta.placement = Placement::pocket;
  t.meta.placement_detail = "FrontPocket";
  t.meta.magnetic_disturbance = false;
  t.meta.environment = "indoor";
  t.meta.location = walkcompass::GeoLocation{45.218, 5.807, 200.0};
  t.meta.date_year = 2016.4224;
  t.meta.truth_kind = "mocap";
  t.meta.licence = "CC0";
  t.meta.notes = "quotes \" and unicode \xC3\xA9 survive";
  for (int i = 0; i < 500; ++i) {
    const double ti = 0.005 * i;
    t.accelerometer.push_back({SensorKind::accelerometer, ti,
                               Vec3(std::sin(ti) * 1.2345678901, -0.000123456789, 9.80665 + ti)});
    if (i % 2 == 0) {
      t.gyroscope.push_back({SensorKind::gyroscope, ti + 0.001, Vec3(1e-7, -2.5, 3.0 * ti)});
    }
    if (i % 5 == 0) {
      t.magnetometer.push_back({SensorKind::magnetometer, ti, Vec3(-18.073, 12.21, -36.78)});
    }
  }
  for (int i = 0; i < 20; ++i) {
    TruthRow r;
    r.t = 0.1 * i;
    r.walk_heading_deg = 355.28 - i;
    r.valid = i % 3 != 0;
    if (i != 4) r.local = Vec3(-0.9584, 0.2761, -0.0721);
    if (i != 5) r.device_heading_deg = 68.5 + i;
    t.truth.push_back(r);
  }
  t.has_truth = true;
  t.steps = {0.5, 1.0, 1.0, 1.5333333};
  t.has_steps = true;
  return t;
}

void expect_samples_near(const std::vector<SensorSample>& a, const std::vector<SensorSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_NEAR(a[i].t, b[i].t, 1e-6);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a[i].v[k], b[i].v[k], 1e-6 * std::max(1.0, std::abs(b[i].v[k])));
    }
  }
}

}  // namespace

// ---- types / trace --------------------------------------------------------------------------

TEST(Types, NamesRoundTrip) {
  for (const Placement p : {Placement::unknown, Placement::palm, Placement::pocket,
                            Placement::swing, Placement::ear}) {
    EXPECT_EQ(walkcompass::placement_from_string(walkcompass::to_string(p)), p);
  }
  EXPECT_EQ(walkcompass::placement_from_string("bag"), Placement::unknown);
  EXPECT_EQ(walkcompass::placement_from_string("hand"), Placement::unknown);
  EXPECT_EQ(walkcompass::placement_from_string(""), Placement::unknown);
  EXPECT_EQ(walkcompass::to_string(Leg::primary), "primary");
  EXPECT_EQ(walkcompass::to_string(Leg::secondary), "secondary");
  EXPECT_EQ(walkcompass::to_string(SensorKind::accelerometer), "accelerometer");
  EXPECT_EQ(walkcompass::to_string(SensorKind::gyroscope), "gyroscope");
  EXPECT_EQ(walkcompass::to_string(SensorKind::magnetometer), "magnetometer");
}

TEST(Trace, MergedSamplesIsStableAccelGyroMag) {
  Trace t;
  t.magnetometer = {{SensorKind::magnetometer, 0.0, Vec3(7, 0, 0)},
                    {SensorKind::magnetometer, 1.0, Vec3(8, 0, 0)}};
  t.gyroscope = {{SensorKind::gyroscope, 0.0, Vec3(4, 0, 0)},
                 {SensorKind::gyroscope, 1.0, Vec3(5, 0, 0)},
                 {SensorKind::gyroscope, 1.0, Vec3(6, 0, 0)}};
  t.accelerometer = {{SensorKind::accelerometer, 0.0, Vec3(1, 0, 0)},
                     {SensorKind::accelerometer, 0.5, Vec3(2, 0, 0)},
                     {SensorKind::accelerometer, 1.0, Vec3(3, 0, 0)}};
  const auto m = walkcompass::merged_samples(t);
  ASSERT_EQ(m.size(), 8U);
  const double expected[] = {1, 4, 7, 2, 3, 5, 6, 8};
  for (std::size_t i = 0; i < m.size(); ++i) EXPECT_EQ(m[i].v.x(), expected[i]) << i;
  EXPECT_TRUE(walkcompass::merged_samples(Trace{}).empty());
}

TEST(InputErrorTest, WhatFormat) {
  const InputError a("dir/f.csv", 12, "bad thing");
  EXPECT_STREQ(a.what(), "dir/f.csv:12: bad thing");
  EXPECT_EQ(a.message(), "bad thing");
  const InputError b("dir/f.csv", 0, "whole file");
  EXPECT_STREQ(b.what(), "dir/f.csv: whole file");
}

// ---- CSV machinery --------------------------------------------------------------------------

TEST(Csv, ParseDouble) {
  double v = 0;
  EXPECT_TRUE(walkcompass::io::detail::parse_double("1.5", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(walkcompass::io::detail::parse_double(" -2e-3 ", v));
  EXPECT_EQ(v, -2e-3);
  EXPECT_TRUE(walkcompass::io::detail::parse_double("+7", v));
  EXPECT_EQ(v, 7.0);
  for (const char* bad : {"", "abc", "1.5x", "nan", "inf", "-inf", "1e999", "1,2", "--1"}) {
    EXPECT_FALSE(walkcompass::io::detail::parse_double(bad, v)) << bad;
  }
}

TEST(Csv, StreamingReaderOneRowAtATime) {
  std::istringstream in("\xEF\xBB\xBFt,x,y,z\r\n0,1,2,3\r\n0.5,4,5,6");  // BOM, CRLF, no final NL
  walkcompass::io::InputSummary summary;
  walkcompass::io::detail::SampleReader r(
      walkcompass::io::detail::CsvReader::from_stream("<stdin>", in), SensorKind::gyroscope,
      summary, /*strict=*/false);
  SensorSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.kind, SensorKind::gyroscope);
  EXPECT_EQ(s.t, 0.0);
  EXPECT_EQ(s.v, Vec3(1, 2, 3));
  EXPECT_EQ(r.csv().line(), 2U);
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.t, 0.5);
  EXPECT_EQ(s.v, Vec3(4, 5, 6));
  EXPECT_FALSE(r.next(s));
  EXPECT_EQ(r.csv().rows(), 2U);
}

TEST(Csv, StreamingReaderReportsLine) {
  std::istringstream in("t,x,y,z\n0,1,2,3\n0.1,1,oops,3\n");
  walkcompass::io::InputSummary summary;
  walkcompass::io::detail::SampleReader r(
      walkcompass::io::detail::CsvReader::from_stream("<stdin>", in), SensorKind::accelerometer,
      summary, /*strict=*/true);
  SensorSample s;
  ASSERT_TRUE(r.next(s));
  try {
    (void)r.next(s);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    expect_error(e, "<stdin>", 3, "'oops'");
  }
}

TEST(Csv, HeaderWithOptionalGroups) {
  auto r = walkcompass::io::detail::CsvReader::from_string("truth.csv", "t,a,b,c\n1,2,3,4\n");
  try {
    (void)r.read_header({"t", "a", "b", "c", "d", "e"}, {2, 5, 6});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    expect_error(e, "truth.csv", 1, "missing column 'd'");
    expect_error(e, "truth.csv", 1, "t,a[,b,c,d[,e]]");
  }
}

// ---- read_trace: good input -----------------------------------------------------------------

TEST(ReadTrace, MinimalAccelerometerOnly) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  const Trace t = io::read_trace(d.str());
  EXPECT_EQ(t.path, d.str());
  ASSERT_EQ(t.accelerometer.size(), 3U);
  EXPECT_EQ(t.accelerometer[1].t, 0.01);
  EXPECT_EQ(t.accelerometer[1].v, Vec3(0.2, 0.3, 9.7));
  EXPECT_EQ(t.accelerometer[1].kind, SensorKind::accelerometer);
  EXPECT_TRUE(t.gyroscope.empty());
  EXPECT_TRUE(t.magnetometer.empty());
  EXPECT_FALSE(t.has_truth);
  EXPECT_FALSE(t.has_steps);
  EXPECT_TRUE(t.meta.dataset.empty());
  EXPECT_EQ(t.meta.placement, Placement::unknown);
  EXPECT_FALSE(t.meta.location.has_value());
}

TEST(ReadTrace, CrlfBomNoFinalNewlineEqualTimesAndBlanks) {
  TempDir d;
  d.write("accelerometer.csv",
          "\xEF\xBB\xBFt,x,y,z\r\n0,1,2,3\r\n0,1,2,3\r\n 0.5 , -1e-3 ,+2,3.25\r\n1,1,2,3");
  d.write("gyroscope.csv", "t,x,y,z\n0,1,2,3\n\n\n");  // trailing blank lines are fine
  d.write("steps.csv", "\xEF\xBB\xBFt\r\n0.5\r\n0.5\r\n");
  d.write("truth.csv", "t,walk_heading_deg,valid\r\n0,10,1\r\n0.1,20,0");
  io::InputSummary summary;
  io::ReadOptions opt;
  opt.summary = &summary;
  const Trace t = io::read_trace(d.str(), opt);
  // The repeated accelerometer time (line 3) is rejected and counted; equal steps are fine.
  ASSERT_EQ(t.accelerometer.size(), 3U);
  EXPECT_EQ(t.accelerometer[1].t, 0.5);
  EXPECT_EQ(t.accelerometer[1].v, Vec3(-1e-3, 2, 3.25));
  EXPECT_EQ(t.accelerometer[2].t, 1.0);
  ASSERT_NE(summary.find("accelerometer"), nullptr);
  EXPECT_EQ(summary.find("accelerometer")->rejected, 1U);
  EXPECT_EQ(summary.find("accelerometer")->reasons.at(0).reason, "duplicated timestamp");
  EXPECT_EQ(summary.find("accelerometer")->reasons.at(0).lines, std::vector<std::size_t>{3});
  EXPECT_EQ(t.gyroscope.size(), 1U);
  ASSERT_EQ(t.steps.size(), 2U);
  ASSERT_EQ(t.truth.size(), 2U);
  EXPECT_TRUE(t.truth[0].valid);
  EXPECT_FALSE(t.truth[1].valid);
  EXPECT_FALSE(t.truth[1].local.has_value());
  EXPECT_FALSE(t.truth[1].device_heading_deg.has_value());
}

TEST(ReadTrace, HeaderOnlyOptionalFilesAreEmpty) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("gyroscope.csv", "t,x,y,z\n");
  d.write("steps.csv", "t\n");
  d.write("truth.csv", "t,walk_heading_deg,valid\n");
  const Trace t = io::read_trace(d.str());
  EXPECT_TRUE(t.gyroscope.empty());
  EXPECT_TRUE(t.has_steps);
  EXPECT_TRUE(t.steps.empty());
  EXPECT_TRUE(t.has_truth);
  EXPECT_TRUE(t.truth.empty());
}

TEST(ReadTrace, TruthWithLocalAndDeviceHeading) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("truth.csv",
          "t,walk_heading_deg,valid,local_x,local_y,local_z,device_heading_deg\n"
          "0,355.28,0,-0.9584,0.2761,-0.0721,68.5\n"
          "0.1,355.3,1,,,,\n");
  const Trace t = io::read_trace(d.str());
  ASSERT_EQ(t.truth.size(), 2U);
  ASSERT_TRUE(t.truth[0].local.has_value());
  EXPECT_EQ(*t.truth[0].local, Vec3(-0.9584, 0.2761, -0.0721));
  ASSERT_TRUE(t.truth[0].device_heading_deg.has_value());
  EXPECT_EQ(*t.truth[0].device_heading_deg, 68.5);
  EXPECT_FALSE(t.truth[1].local.has_value());
  EXPECT_FALSE(t.truth[1].device_heading_deg.has_value());
  EXPECT_TRUE(t.truth[1].valid);

  d.write("truth.csv", "t,walk_heading_deg,valid,local_x,local_y,local_z\n0,1,1,0,1,0\n");
  const Trace t6 = io::read_trace(d.str());
  ASSERT_EQ(t6.truth.size(), 1U);
  EXPECT_EQ(*t6.truth[0].local, Vec3(0, 1, 0));
  EXPECT_FALSE(t6.truth[0].device_heading_deg.has_value());
}

TEST(ReadTrace, LargeFileAcrossReadBlocks) {
  TempDir d;
  std::string acc = "t,x,y,z\n";
  constexpr int kRows = 40000;  // ~1 MB: several read blocks, rows split across block edges
  for (int i = 0; i < kRows; ++i) {
    acc += std::to_string(i) + ".5," + std::to_string(-i) + ",0.125,9.75\n";
    if (i == 20000) acc += "20000.75," + std::string(300000, ' ') + "1,2,3\n";  // > a block
  }
  d.write("accelerometer.csv", acc);
  const Trace t = io::read_trace(d.str());
  ASSERT_EQ(t.accelerometer.size(), static_cast<std::size_t>(kRows + 1));
  for (int i = 0; i < kRows; ++i) {
    const auto& s = t.accelerometer[static_cast<std::size_t>(i <= 20000 ? i : i + 1)];
    ASSERT_EQ(s.t, i + 0.5) << i;
    ASSERT_EQ(s.v, Vec3(-i, 0.125, 9.75)) << i;
  }
  EXPECT_EQ(t.accelerometer[20001].v, Vec3(1, 2, 3));
  acc += "1,1,2,3\n";
  d.write("accelerometer.csv", acc);
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), kRows + 3, "backwards");
}

// ---- meta.json ------------------------------------------------------------------------------

TEST(Meta, AllFields) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("meta.json", R"({
  "dataset": "inria-attitude",
  "trace": "Guillaume_Nexus5_Dist_Texting",
  "source": {"repo": "https://example.org", "commit": "abc", "path": "x"},
  "licence": "CeCILL 2.1",
  "device": "Nexus 5", "os": "android",
  "placement": "palm",
  "placement_detail": "Texting",
  "magnetic_disturbance": true,
  "environment": "indoor",
  "location": {"lat": 45.218, "lon": 5.807, "alt_m": 200},
  "date": 2016.4224,
  "truth": "mocap",
  "notes": "n",
  "some_future_field": [1, 2, 3]
})");
  const TraceMeta m = io::read_trace(d.str()).meta;
  EXPECT_EQ(m.dataset, "inria-attitude");
  EXPECT_EQ(m.trace, "Guillaume_Nexus5_Dist_Texting");
  EXPECT_EQ(m.licence, "CeCILL 2.1");
  EXPECT_EQ(m.device, "Nexus 5");
  EXPECT_EQ(m.os, "android");
  EXPECT_EQ(m.placement_label, "palm");
  EXPECT_EQ(m.placement, Placement::palm);
  EXPECT_EQ(m.placement_detail, "Texting");
  ASSERT_TRUE(m.magnetic_disturbance.has_value());
  EXPECT_TRUE(*m.magnetic_disturbance);
  EXPECT_EQ(m.environment, "indoor");
  ASSERT_TRUE(m.location.has_value());
  EXPECT_DOUBLE_EQ(m.location->lat_deg, 45.218);
  EXPECT_DOUBLE_EQ(m.location->lon_deg, 5.807);
  EXPECT_DOUBLE_EQ(m.location->alt_m, 200.0);
  ASSERT_TRUE(m.date_year.has_value());
  EXPECT_DOUBLE_EQ(*m.date_year, 2016.4224);
  EXPECT_EQ(m.truth_kind, "mocap");
  EXPECT_EQ(m.notes, "n");
  EXPECT_EQ(io::read_meta(d.str()).dataset, "inria-attitude");
}

TEST(Meta, OptionalNullAndUnknownPlacement) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("meta.json", "\xEF\xBB\xBF{\"placement\": \"bag\", \"magnetic_disturbance\": null}");
  const TraceMeta m = io::read_meta(d.str());
  EXPECT_EQ(m.placement_label, "bag");
  EXPECT_EQ(m.placement, Placement::unknown);
  EXPECT_FALSE(m.magnetic_disturbance.has_value());
  EXPECT_FALSE(m.location.has_value());
  EXPECT_FALSE(m.date_year.has_value());
  d.write("meta.json", "{}");
  EXPECT_TRUE(io::read_meta(d.str()).dataset.empty());
  TempDir empty;
  EXPECT_TRUE(io::read_meta(empty.str()).dataset.empty());  // no meta.json at all
}

TEST(Meta, MalformedJsonNamesFileAndLine) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("meta.json", "{\n  \"dataset\": \"x\",\n  \"trace\": oops\n}\n");
  const InputError e = read_error(d.str());
  expect_error(e, d.file("meta.json"), 3, "malformed JSON");
  EXPECT_THROW((void)io::read_meta(d.str()), InputError);
}

// Found by fuzz/fuzz_meta: nlohmann's out_of_range (not a parse_error) escaped read_meta.
TEST(Meta, NumberBeyondDoubleIsAnInputError) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  for (const char* json : {R"({"location": {"lat": 1e400, "lon": 5}})", R"({"date": -1e400})"}) {
    d.write("meta.json", json);
    const InputError e = read_error(d.str());
    expect_error(e, d.file("meta.json"), 0, "malformed JSON");
    EXPECT_THROW((void)io::read_meta(d.str()), InputError);
  }
}

TEST(Meta, WrongTypes) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  const std::pair<const char*, const char*> cases[] = {
      {"[1, 2]", "JSON object"},
      {R"({"date": "2016"})", "'date'"},
      {R"({"dataset": 3})", "'dataset'"},
      {R"({"magnetic_disturbance": "yes"})", "'magnetic_disturbance'"},
      {R"({"location": [45, 5]})", "'location'"},
      {R"({"location": {"lat": 45}})", "'location'"},
      {R"({"location": {"lat": 45, "lon": "5"}})", "'lon'"},
      {"", "malformed JSON"},
  };
  for (const auto& [json, needle] : cases) {
    d.write("meta.json", json);
    try {
      (void)io::read_meta(d.str());
      ADD_FAILURE() << "no throw for " << json;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), d.file("meta.json"));
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(d.file("meta.json"), 0), 0U) << e.what();
    }
  }
}

// The site policy (docs/bad-input.md, "Site"): impossible values are refused naming meta.json
// and the field, so that no NaN reaches an output; the edges are accepted.
TEST(Meta, ImpossibleSiteValuesAreRefusedNamingTheField) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  const std::pair<const char*, const char*> cases[] = {
      {R"({"date": 1e308})", "field 'date' is 1e+308: must be a decimal year between 1900"},
      {R"({"date": -1e308})", "field 'date' is -1e+308"},
      {R"({"date": 1899.9})", "field 'date' is 1899.9"},
      {R"({"location": {"lat": 999, "lon": 5}})", "field 'location.lat' is 999: must be degrees north"},
      {R"({"location": {"lat": 45, "lon": 999}})", "field 'location.lon' is 999: must be degrees east"},
      {R"({"location": {"lat": 45, "lon": 5, "alt_m": 1e9}})", "field 'location.alt_m' is 1e+09"},
      {R"({"location": {"lat": 45, "lon": 5, "alt_m": -5000}})", "field 'location.alt_m' is -5000"},
  };
  for (const auto& [json, needle] : cases) {
    d.write("meta.json", json);
    try {
      (void)io::read_meta(d.str());
      ADD_FAILURE() << "no throw for " << json;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), d.file("meta.json"));
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  d.write("meta.json", R"({"date": 2100, "location": {"lat": -90, "lon": 360, "alt_m": 850000}})");
  const TraceMeta m = io::read_meta(d.str());
  ASSERT_TRUE(m.date_year && m.location);
  EXPECT_EQ(*m.date_year, 2100.0);
  EXPECT_EQ(m.location->lat_deg, -90.0);
}

// A date outside the magnetic model's span is used with a warning that says so; inside, none.
TEST(Meta, DatesOutsideTheModelGetOneWarning) {
  EXPECT_FALSE(io::site_date_warning(2026.5).has_value());
  EXPECT_FALSE(io::site_date_warning(2025.0).has_value());
  const auto w = io::site_date_warning(2019.5);
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->find("date 2019.500 is outside the validity of WMM-2025 (2025.0 to 2030.0)"),
            std::string::npos)
      << *w;
  EXPECT_TRUE(io::site_date_warning(2031.0).has_value());
}

// ---- read_trace: errors ---------------------------------------------------------------------

TEST(ReadTraceErrors, MissingDirectory) {
  TempDir d;
  const std::string missing = d.file("does_not_exist");
  expect_error(read_error(missing), missing, 0, "no such");
}

TEST(ReadTraceErrors, MissingAccelerometer) {
  TempDir d;
  d.write("gyroscope.csv", "t,x,y,z\n0,1,2,3\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 0, "missing file");
}

TEST(ReadTraceErrors, EmptyFile) {
  TempDir d;
  d.write("accelerometer.csv", "");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 0, "empty file");
  d.write("accelerometer.csv", kAcc);
  d.write("gyroscope.csv", "");
  expect_error(read_error(d.str()), d.file("gyroscope.csv"), 0, "empty file");
  d.write("gyroscope.csv", "\r\n\r\n");
  expect_error(read_error(d.str()), d.file("gyroscope.csv"), 0, "empty file");
}

TEST(ReadTraceErrors, AccelerometerHeaderOnly) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 0, "no data rows");
}

TEST(ReadTraceErrors, WrongHeader) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,Y,z\n0,1,2,3\n");
  const InputError e = read_error(d.str());
  expect_error(e, d.file("accelerometer.csv"), 1, "expected 'y', found 'Y'");
  expect_error(e, d.file("accelerometer.csv"), 1, "column 3");

  d.write("accelerometer.csv", "t,x,y\n0,1,2\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 1, "missing column 'z'");

  d.write("accelerometer.csv", "t,x,y,z,w\n0,1,2,3,4\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 1, "unexpected column 'w'");

  d.write("accelerometer.csv", "0,1,2,3\n0.1,1,2,3\n");  // no header at all
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 1, "expected 't', found '0'");

  d.write("accelerometer.csv", kAcc);
  d.write("steps.csv", "time\n1\n");
  expect_error(read_error(d.str()), d.file("steps.csv"), 1, "expected 't', found 'time'");
  fs::remove(d.file("steps.csv"));

  d.write("truth.csv", "t,walk_heading_deg,valid,local_x\n0,1,1,0\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 1, "missing columns 'local_y,local_z'");
  d.write("truth.csv", "t,heading,valid\n0,1,1\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 1,
               "expected 'walk_heading_deg', found 'heading'");
}

TEST(ReadTraceErrors, WrongFieldCount) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.1,1,2\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 3, "expected 4 fields");
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.1,1,2,3,4\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 3, "found 5");
}

TEST(ReadTraceErrors, BlankLineInTheMiddle) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n\n0.1,1,2,3\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 3, "empty line");
}

TEST(ReadTraceErrors, MalformedNumber) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.1,1,2.5.3,3\n");
  const InputError e = read_error(d.str());
  expect_error(e, d.file("accelerometer.csv"), 3, "malformed number '2.5.3'");
  expect_error(e, d.file("accelerometer.csv"), 3, "column 'y'");
  d.write("accelerometer.csv", "t,x,y,z\n0,1,,3\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 2, "empty field in column 'y'");
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\r\n1,1,2,3\r\r\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 3, "malformed number");
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,1e999\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 2, "out of range '1e999'");
  d.write("accelerometer.csv", kAcc);
  d.write("truth.csv", "t,walk_heading_deg,valid\n0,abc,1\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 2, "malformed number 'abc'");
}

TEST(ReadTraceErrors, NonFinite) {
  TempDir d;
  for (const char* v : {"nan", "NaN", "inf", "-inf", "Infinity"}) {
    d.write("accelerometer.csv", std::string("t,x,y,z\n0,1,2,3\n0.1,1,") + v + ",3\n");
    expect_error(read_error(d.str()), d.file("accelerometer.csv"), 3,
                 std::string("non-finite value '") + v + "'");
  }
  d.write("accelerometer.csv", kAcc);
  d.write("magnetometer.csv", "t,x,y,z\nnan,1,2,3\n");
  expect_error(read_error(d.str()), d.file("magnetometer.csv"), 2, "non-finite");
}

TEST(ReadTraceErrors, TimeBackwards) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.5,1,2,3\n0.25,1,2,3\n");
  const InputError e = read_error(d.str());
  expect_error(e, d.file("accelerometer.csv"), 4, "time goes backwards");
  expect_error(e, d.file("accelerometer.csv"), 4, "0.25");
  expect_error(e, d.file("accelerometer.csv"), 4, "0.5");
  d.write("accelerometer.csv", kAcc);
  d.write("gyroscope.csv", "t,x,y,z\n1,1,2,3\n0.9,1,2,3\n");
  expect_error(read_error(d.str()), d.file("gyroscope.csv"), 3, "backwards");
  fs::remove(d.file("gyroscope.csv"));
  d.write("truth.csv", "t,walk_heading_deg,valid\n0,1,1\n0.2,1,1\n0.1,1,1\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 4, "backwards");
  fs::remove(d.file("truth.csv"));
  d.write("steps.csv", "t\n1\n2\n1.5\n");
  expect_error(read_error(d.str()), d.file("steps.csv"), 4, "backwards");
}

TEST(ReadTraceErrors, TruthValidNotZeroOne) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  for (const char* v : {"2", "yes", "", "0.5", "-1"}) {
    d.write("truth.csv", std::string("t,walk_heading_deg,valid\n0,1,1\n0.1,1,") + v + "\n");
    expect_error(read_error(d.str()), d.file("truth.csv"), 3, "'valid' must be 0 or 1");
  }
}

TEST(ReadTraceErrors, TruthLocalPartlyEmpty) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("truth.csv", "t,walk_heading_deg,valid,local_x,local_y,local_z\n0,1,1,0.5,,0.5\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 2, "empty field in column 'local_y'");
}

TEST(ReadTraceErrors, TruthImplausibleRejected) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  const std::string head = "t,walk_heading_deg,valid,local_x,local_y,local_z,device_heading_deg\n";
  d.write("truth.csv", head + "0,1,1,0,1,0,5\n0.1,1,1,0,2,0,5\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 3, "unit vector");
  d.write("truth.csv", head + "0,1,1,0,1,0,5\n0.1,1,1,0,1,0,5\n0.2,-3,1,0,1,0,5\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 4, "walk_heading_deg must be in [0, 360]");
  d.write("truth.csv", head + "0,1,1,0,1,0,400\n");
  expect_error(read_error(d.str()), d.file("truth.csv"), 2, "device_heading_deg must be in [0, 360]");
}

TEST(ReadTrace, TruthImplausibleRowsCounted) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("truth.csv",
          "t,walk_heading_deg,valid,local_x,local_y,local_z\n0,1,1,0,1,0\n0.1,1,1,0.5,0.5,0\n"
          "0.2,2,1,0.6,0.8,0\n");
  io::InputSummary summary;
  io::ReadOptions o;
  o.summary = &summary;
  const Trace t = io::read_trace(d.str(), o);
  ASSERT_EQ(t.truth.size(), 2U);  // the row of length 0.71 is left out
  EXPECT_EQ(t.truth[1].t, 0.2);
  const io::StreamSummary* s = summary.find("truth");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->rejected, 1U);
}

// ---- writing --------------------------------------------------------------------------------

TEST(WriteTrace, RoundTrip) {
  TempDir d;
  const std::string dir = d.file("nested/out");
  const Trace in = sample_trace();
  io::write_trace(in, dir);
  const Trace out = io::read_trace(dir);
  EXPECT_EQ(out.path, dir);
  expect_samples_near(out.accelerometer, in.accelerometer);
  expect_samples_near(out.gyroscope, in.gyroscope);
  expect_samples_near(out.magnetometer, in.magnetometer);
  ASSERT_TRUE(out.has_truth);
  ASSERT_EQ(out.truth.size(), in.truth.size());
  for (std::size_t i = 0; i < in.truth.size(); ++i) {
    EXPECT_NEAR(out.truth[i].t, in.truth[i].t, 1e-6);
    EXPECT_NEAR(out.truth[i].walk_heading_deg, in.truth[i].walk_heading_deg, 1e-6);
    EXPECT_EQ(out.truth[i].valid, in.truth[i].valid);
    ASSERT_EQ(out.truth[i].local.has_value(), in.truth[i].local.has_value()) << i;
    if (in.truth[i].local) {
      EXPECT_TRUE(out.truth[i].local->isApprox(*in.truth[i].local, 1e-9));
    }
    ASSERT_EQ(out.truth[i].device_heading_deg.has_value(),
              in.truth[i].device_heading_deg.has_value());
    if (in.truth[i].device_heading_deg) {
      EXPECT_NEAR(*out.truth[i].device_heading_deg, *in.truth[i].device_heading_deg, 1e-9);
    }
  }
  ASSERT_TRUE(out.has_steps);
  ASSERT_EQ(out.steps.size(), in.steps.size());
  for (std::size_t i = 0; i < in.steps.size(); ++i) EXPECT_NEAR(out.steps[i], in.steps[i], 1e-6);

  const TraceMeta& m = out.meta;
  EXPECT_EQ(m.dataset, in.meta.dataset);
  EXPECT_EQ(m.trace, in.meta.trace);
  EXPECT_EQ(m.device, in.meta.device);
  EXPECT_EQ(m.os, in.meta.os);
  EXPECT_EQ(m.placement_label, "pocket");
  EXPECT_EQ(m.placement, Placement::pocket);
  EXPECT_EQ(m.placement_detail, in.meta.placement_detail);
  EXPECT_EQ(m.magnetic_disturbance, std::optional<bool>(false));
  EXPECT_EQ(m.environment, in.meta.environment);
  ASSERT_TRUE(m.location.has_value());
  EXPECT_EQ(m.location->lat_deg, 45.218);
  EXPECT_EQ(m.location->lon_deg, 5.807);
  EXPECT_EQ(m.location->alt_m, 200.0);
  EXPECT_EQ(m.date_year, in.meta.date_year);
  EXPECT_EQ(m.truth_kind, in.meta.truth_kind);
  EXPECT_EQ(m.licence, in.meta.licence);
  EXPECT_EQ(m.notes, in.meta.notes);

  // The first data row uses 6 decimals for t.
  std::ifstream f(fs::path(dir) / "accelerometer.csv");
  std::string header;
  std::string row;
  std::getline(f, header);
  std::getline(f, row);
  EXPECT_EQ(header, "t,x,y,z");
  EXPECT_EQ(row.substr(0, 9), "0.000000,");
}

TEST(WriteTrace, OptionalPartsAbsentAndStaleFilesRemoved) {
  TempDir d;
  io::write_trace(sample_trace(), d.str());
  Trace small;
  small.accelerometer = {{SensorKind::accelerometer, 0.0, Vec3(0, 0, 9.81)}};
  small.meta.placement = Placement::swing;  // no label: the enum name is written
  io::write_trace(small, d.str());
  EXPECT_FALSE(fs::exists(d.file("gyroscope.csv")));
  EXPECT_FALSE(fs::exists(d.file("magnetometer.csv")));
  EXPECT_FALSE(fs::exists(d.file("truth.csv")));
  EXPECT_FALSE(fs::exists(d.file("steps.csv")));
  EXPECT_TRUE(fs::exists(d.file("meta.json")));
  const Trace back = io::read_trace(d.str());
  EXPECT_EQ(back.accelerometer.size(), 1U);
  EXPECT_FALSE(back.has_truth);
  EXPECT_FALSE(back.has_steps);
  EXPECT_EQ(back.meta.placement, Placement::swing);
  EXPECT_FALSE(back.meta.magnetic_disturbance.has_value());
  EXPECT_FALSE(back.meta.location.has_value());
  EXPECT_FALSE(back.meta.date_year.has_value());

  small.has_steps = true;  // has_steps with no steps: header-only steps.csv
  io::write_trace(small, d.str());
  const Trace back2 = io::read_trace(d.str());
  EXPECT_TRUE(back2.has_steps);
  EXPECT_TRUE(back2.steps.empty());
}

TEST(StepCsv, HeaderAndRows) {
  std::ostringstream out;
  io::write_step_header(out);
  EXPECT_EQ(out.str(), std::string(io::kStepCsvHeader) + ",north_x,north_y,north_z,north_source,step_period,impact,flags,local_sigma_deg\n");

  StepEvent e;
  e.t = 12.345678;
  e.step = 7;
  e.leg = Leg::secondary;
  e.placement = Placement::pocket;
  e.step_period = 0.55;
  e.impact = 4.25;
  e.flags = walkcompass::kStepWarmingUp | walkcompass::kStepNoGyroscope;
  std::ostringstream a;
  io::write_step_row(a, e);
  EXPECT_EQ(a.str(), "12.3457,7,secondary,pocket,,,,,,,,,,,0.5500,4.2500,3,\n");

  e.local = Vec3(0.6, -0.8, 0.0);
  e.heading_deg = 123.4;
  e.heading_sigma_deg = 5.0;
  e.compass_heading_deg = 120.0;
  e.local_sigma_deg = 7.25;
  e.leg = Leg::primary;
  std::ostringstream b;
  io::write_step_row(b, e);
  const std::string row = b.str();
  EXPECT_EQ(row.rfind("12.3457,7,primary,pocket,0.60000,-0.80000,0.00000,123.4", 0), 0U) << row;
  // Same number of fields as the header.
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(commas(row), commas(out.str()));
  EXPECT_NE(row.find(",7.25\n"), std::string::npos) << row;  // local_sigma_deg, last
}

// ---- find_traces ----------------------------------------------------------------------------

TEST(FindTraces, RecursiveSorted) {
  TempDir d;
  d.write("b/t2/accelerometer.csv", kAcc);
  d.write("a/deep/er/t1/accelerometer.csv", kAcc);
  d.write("a/t0/accelerometer.csv", kAcc);
  d.write("c/not_a_trace/gyroscope.csv", kAcc);
  d.write("c/file.txt", "x");
  const auto found = io::find_traces(d.str());
  ASSERT_EQ(found.size(), 3U);
  EXPECT_EQ(found[0], (fs::path(d.str()) / "a/deep/er/t1").string());
  EXPECT_EQ(found[1], (fs::path(d.str()) / "a/t0").string());
  EXPECT_EQ(found[2], (fs::path(d.str()) / "b/t2").string());
  EXPECT_TRUE(io::is_trace_dir(found[0]));
  EXPECT_FALSE(io::is_trace_dir(d.file("c/not_a_trace")));
  for (const auto& p : found) EXPECT_NO_THROW((void)io::read_trace(p));
}

TEST(FindTraces, RootItselfAndEmpty) {
  TempDir d;
  EXPECT_TRUE(io::find_traces(d.str()).empty());
  d.write("accelerometer.csv", kAcc);
  const auto found = io::find_traces(d.str());
  ASSERT_EQ(found.size(), 1U);
  EXPECT_EQ(found[0], d.str());
  EXPECT_EQ(io::find_traces(d.str() + "/"), found);
  EXPECT_THROW((void)io::find_traces(d.file("missing")), InputError);
}

// ---- committed sample -----------------------------------------------------------------------

#ifdef WALKCOMPASS_SOURCE_DIR
TEST(Sample, CommittedSampleReads) {
  const std::string root = WALKCOMPASS_SOURCE_DIR "/data/sample";
  if (!fs::is_directory(root)) GTEST_SKIP() << root << " does not exist";
  const auto traces = io::find_traces(root);
  if (traces.empty()) GTEST_SKIP() << "no trace under " << root;
  for (const auto& p : traces) {
    const Trace t = io::read_trace(p);
    EXPECT_FALSE(t.accelerometer.empty()) << p;
    const auto merged = walkcompass::merged_samples(t);
    EXPECT_EQ(merged.size(), t.accelerometer.size() + t.gyroscope.size() + t.magnetometer.size());
    for (std::size_t i = 1; i < merged.size(); ++i) ASSERT_LE(merged[i - 1].t, merged[i].t) << p;
  }
}
#endif

// ---- bad input matrix (docs/bad-input.md): counted by default, an error with --strict --------

namespace {

struct Read {
  Trace trace;
  io::InputSummary summary;
};

/// read_trace without strict, with its summary.
Read read_counting(const std::string& dir) {
  Read r;
  io::ReadOptions o;
  o.summary = &r.summary;
  r.trace = io::read_trace(dir, o);
  return r;
}

/// The one reason `stream` rejected rows for; checks its count, first lines and that
/// read = used + rejected.
void expect_rejected(const io::InputSummary& s, const std::string& stream, const std::string& reason,
                     std::size_t count, const std::vector<std::size_t>& lines) {
  const io::StreamSummary* st = s.find(stream);
  ASSERT_NE(st, nullptr) << stream;
  EXPECT_EQ(st->read, st->used + st->rejected);
  EXPECT_EQ(st->rejected, count);
  ASSERT_EQ(st->reasons.size(), 1U) << st->reasons.front().reason;
  EXPECT_EQ(st->reasons[0].reason, reason) << st->reasons[0].example;
  EXPECT_EQ(st->reasons[0].count, count);
  EXPECT_EQ(st->reasons[0].lines, lines);
}

bool has_warning(const io::InputSummary& s, const std::string& needle) {
  return std::any_of(s.warnings.begin(), s.warnings.end(),
                     [&](const std::string& w) { return w.find(needle) != std::string::npos; });
}

/// n accelerometer rows at `rate` Hz from t0: "t,0.1,0.2,9.8".
std::string acc_rows(double t0, int n, double rate) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    s += std::to_string(t0 + i / rate) + ",0.1,0.2,9.8\n";
  }
  return s;
}

/// One bad-row case: `text` written as `file` (beside kAcc when it is not the accelerometer).
/// Without strict, `kept` samples of that sensor remain and `count` rows are rejected for
/// `reason`, the first at `lines`; with strict the read fails at lines[0] saying `needle`.
struct BadRows {
  std::string file;
  std::string text;
  std::size_t kept;
  std::string reason;
  std::size_t count;
  std::vector<std::size_t> lines;
  std::string needle;
};

void expect_bad_rows(const BadRows& c) {
  TempDir d;
  if (c.file != "accelerometer.csv") d.write("accelerometer.csv", kAcc);
  d.write(c.file, c.text);
  const Read r = read_counting(d.str());
  const std::string stream = c.file.substr(0, c.file.find('.'));
  const auto& v = stream == "gyroscope"      ? r.trace.gyroscope
                  : stream == "magnetometer" ? r.trace.magnetometer
                                             : r.trace.accelerometer;
  EXPECT_EQ(v.size(), c.kept);
  expect_rejected(r.summary, stream, c.reason, c.count, c.lines);
  expect_error(read_error(d.str()), d.file(c.file), c.lines.front(), c.needle);
}

}  // namespace

TEST(BadInput, EmptyFileIsAnErrorEvenWithoutStrict) {
  TempDir d;
  d.write("accelerometer.csv", "");
  EXPECT_THROW((void)read_counting(d.str()), InputError);
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 0, "empty file");
}

TEST(BadInput, HeaderOnlyIsAnErrorEvenWithoutStrict) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n");
  try {
    (void)read_counting(d.str());
    FAIL() << "no throw";
  } catch (const InputError& e) {
    expect_error(e, d.file("accelerometer.csv"), 0, "header only");
  }
  // A header-only gyroscope is no gyroscope.
  d.write("accelerometer.csv", kAcc);
  d.write("gyroscope.csv", "t,x,y,z\n");
  EXPECT_TRUE(read_counting(d.str()).trace.gyroscope.empty());
}

TEST(BadInput, EveryRowRejectedIsAnError) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\nnan,1,2,3\n0.1,x,2,3\n");
  try {
    (void)read_counting(d.str());
    FAIL() << "no throw";
  } catch (const InputError& e) {
    expect_error(e, d.file("accelerometer.csv"), 0, "all 2 rows of accelerometer.csv were rejected");
  }
}

TEST(BadInput, TruncatedLastLine) {
  expect_bad_rows({"accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.01,1,2,3\n0.02,1,2", 2,
                   "truncated last line", 1, {4}, "expected 4 fields"});
  // A complete last line without a line end is fine.
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.01,1,2,3");
  EXPECT_EQ(read_counting(d.str()).summary.rejected(), 0U);
}

TEST(BadInput, BomAndCrlfAreAccepted) {
  TempDir d;
  d.write("accelerometer.csv", "\xEF\xBB\xBFt,x,y,z\r\n0,1,2,3\r\n0.01,1,2,3\r\n");
  d.write("gyroscope.csv", "\xEF\xBB\xBFt,x,y,z\r\n0,1,2,3\r\n");
  const Read r = read_counting(d.str());
  EXPECT_EQ(r.trace.accelerometer.size(), 2U);
  EXPECT_EQ(r.trace.gyroscope.size(), 1U);
  EXPECT_EQ(r.summary.rejected(), 0U);
  EXPECT_EQ(r.summary.find("accelerometer")->used, 2U);
}

TEST(BadInput, DecimalCommasInTheCommaSeparatedTraceAreRejectedWithAHint) {
  // "0,5" makes two fields: never read as 0.5, never silently as two numbers.
  expect_bad_rows({"accelerometer.csv", "t,x,y,z\n0,1,2,3\n0,01,1,2,3\n0,02,1,2,3\n", 1,
                   "wrong field count", 2, {3, 4}, "decimal commas?"});
  // A semicolon-separated file is refused as a whole, saying why.
  TempDir d;
  d.write("accelerometer.csv", "t;x;y;z\n0;1;2;3\n");
  expect_error(read_error(d.str()), d.file("accelerometer.csv"), 1, "separated by ';' or tabs");
}

TEST(BadInput, ExtraColumns) {
  expect_bad_rows({"accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.01,1,2,3,4\n0.02,1,2,3\n", 2,
                   "wrong field count", 1, {3}, "found 5"});
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z,w\n0,1,2,3,4\n");  // in the header: the file is wrong
  EXPECT_THROW((void)read_counting(d.str()), InputError);
}

TEST(BadInput, MissingColumns) {
  expect_bad_rows({"accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.01,1,2\n0.02,1\n0.03,1,2,3\n", 2,
                   "wrong field count", 2, {3, 4}, "found 3"});
  TempDir d;
  d.write("accelerometer.csv", "t,x,y\n0,1,2\n");
  EXPECT_THROW((void)read_counting(d.str()), InputError);
}

TEST(BadInput, NaN) {
  expect_bad_rows({"gyroscope.csv", "t,x,y,z\n0,1,2,3\n0.01,NaN,2,3\n0.02,1,nan,3\n0.03,1,2,3\n", 2,
                   "non-finite value", 2, {3, 4}, "non-finite value 'NaN'"});
}

TEST(BadInput, Inf) {
  expect_bad_rows({"accelerometer.csv",
                   "t,x,y,z\n0,1,2,3\n0.01,1,2,inf\n0.02,-Infinity,2,3\n0.03,1,2,3\n", 2,
                   "non-finite value", 2, {3, 4}, "non-finite value 'inf'"});
}

TEST(BadInput, FirstFiveLineNumbersAndTheCount) {
  TempDir d;
  std::string acc = "t,x,y,z\n0,1,2,3\n";
  for (int i = 1; i <= 8; ++i) acc += "0." + std::to_string(i) + ",1,oops,3\n";
  acc += "1,1,2,3\n";
  d.write("accelerometer.csv", acc);
  const Read r = read_counting(d.str());
  expect_rejected(r.summary, "accelerometer", "malformed number", 8, {3, 4, 5, 6, 7});
  std::ostringstream out;
  io::print_summary(out, r.summary, "> ");
  EXPECT_NE(out.str().find("> accelerometer: read 10, used 2, rejected 8"), std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("8 x malformed number, lines 3, 4, 5, 6, 7, ...: malformed number "
                           "'oops' in column 'y'"),
            std::string::npos)
      << out.str();
}

TEST(BadInput, OutOfOrder) {
  expect_bad_rows({"accelerometer.csv", "t,x,y,z\n0,1,2,3\n0.02,1,2,3\n0.01,1,2,3\n0.03,1,2,3\n",
                   3, "time goes backwards", 1, {4}, "time goes backwards"});
}

TEST(BadInput, DuplicatedTimestampsKeepTheFirst) {
  expect_bad_rows({"magnetometer.csv",
                   "t,x,y,z\n0,1,2,3\n0.01,1,2,3\n0.01,7,7,7\n0.02,1,2,3\n", 3,
                   "duplicated timestamp", 1, {4}, "duplicated timestamp"});
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n0,1,2,3\n0,7,7,7\n");
  EXPECT_EQ(read_counting(d.str()).trace.accelerometer.at(0).v, Vec3(1, 2, 3));  // the first
}

TEST(BadInput, BlankLineInTheMiddleIsCounted) {
  expect_bad_rows({"accelerometer.csv", "t,x,y,z\n0,1,2,3\n\n0.01,1,2,3\n", 2, "blank line", 1,
                   {3}, "empty line in the middle"});
}

TEST(BadInput, TruthAndStepsRowsAreCountedToo) {
  TempDir d;
  d.write("accelerometer.csv", kAcc);
  d.write("truth.csv", "t,walk_heading_deg,valid\n0,1,1\n0.1,1,2\n0.2,x,1\n0.3,1,0\n");
  d.write("steps.csv", "t\n1\n0.5\n2\n");
  const Read r = read_counting(d.str());
  EXPECT_EQ(r.trace.truth.size(), 2U);
  EXPECT_EQ(r.trace.steps.size(), 2U);
  EXPECT_EQ(r.summary.find("truth")->rejected, 2U);
  expect_rejected(r.summary, "steps", "time goes backwards", 1, {3});
}

TEST(BadInput, GapLongerThanASecondIsWarned) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n" + acc_rows(0, 200, 100) + acc_rows(4.5, 200, 100));
  const Read r = read_counting(d.str());
  EXPECT_EQ(r.summary.rejected(), 0U);
  EXPECT_TRUE(has_warning(r.summary, "accelerometer: 1 gap longer than 1 s (largest 2.51 s), "
                                     "after t = 1.99 s"))
      << (r.summary.warnings.empty() ? "" : r.summary.warnings[0]);
}

TEST(BadInput, RateChangeIsWarned) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n" + acc_rows(0, 600, 100) + acc_rows(6, 600, 50));
  const Read r = read_counting(d.str());
  EXPECT_TRUE(has_warning(r.summary, "accelerometer: sampling rate changes 1 time"))
      << (r.summary.warnings.empty() ? "" : r.summary.warnings[0]);
  EXPECT_TRUE(has_warning(r.summary, "100 Hz -> 50 Hz after t = 5.12 s"))
      << (r.summary.warnings.empty() ? "" : r.summary.warnings[0]);
  // Steady rate: no warning.
  d.write("accelerometer.csv", "t,x,y,z\n" + acc_rows(0, 1200, 100));
  EXPECT_TRUE(read_counting(d.str()).summary.warnings.empty());
}

TEST(BadInput, ClockJumpBackIsWarnedAndItsRowsCounted) {
  TempDir d;
  d.write("accelerometer.csv",
          "t,x,y,z\n" + acc_rows(10, 100, 100) + acc_rows(2, 3, 100) + acc_rows(11, 10, 100));
  const Read r = read_counting(d.str());
  EXPECT_EQ(r.trace.accelerometer.size(), 110U);
  expect_rejected(r.summary, "accelerometer", "time goes backwards", 3, {102, 103, 104});
  EXPECT_TRUE(has_warning(r.summary, "accelerometer: clock jumps back by 8.99 s at "))
      << (r.summary.warnings.empty() ? "" : r.summary.warnings[0]);
  EXPECT_EQ(std::count_if(r.summary.warnings.begin(), r.summary.warnings.end(),
                          [](const std::string& w) { return w.find("clock jumps") != std::string::npos; }),
            1);
}

TEST(BadInput, SaturationIsWarned) {
  TempDir d;
  std::string acc = "t,x,y,z\n";
  for (int i = 0; i < 300; ++i) {
    const double z = (i % 50 < 3) ? 19.6133 : 9.8 + 0.01 * (i % 7);  // clips at +2 g, 6 runs of 3
    acc += std::to_string(i / 100.0) + ",0.1,0.2," + std::to_string(z) + "\n";
  }
  d.write("accelerometer.csv", acc);
  const Read r = read_counting(d.str());
  EXPECT_TRUE(has_warning(r.summary, "accelerometer z saturated: 18 samples at 19.6133 m/s^2 in 6 "
                                     "runs (longest 3)"))
      << (r.summary.warnings.empty() ? "" : r.summary.warnings[0]);
  // A phone at rest repeats its values too, far below any range: not saturation.
  d.write("accelerometer.csv", "t,x,y,z\n" + acc_rows(0, 300, 100));
  EXPECT_TRUE(read_counting(d.str()).summary.warnings.empty());
}

TEST(BadInput, StreamSamplesCountsAndWarnsLikeReadTrace) {
  TempDir d;
  d.write("accelerometer.csv", "t,x,y,z\n" + acc_rows(0, 200, 100) + "x,1,2,3\n" +
                                   acc_rows(4.5, 200, 100));
  io::InputSummary s;
  io::ReadOptions o;
  o.summary = &s;
  std::size_t n = 0;
  const auto counts = io::stream_samples(d.str(), [&](const SensorSample&) { ++n; }, o);
  EXPECT_EQ(n, 400U);
  EXPECT_EQ(counts.samples[0], 400U);
  expect_rejected(s, "accelerometer", "malformed number", 1, {202});
  EXPECT_TRUE(has_warning(s, "1 gap longer than 1 s"));
  o.strict = true;
  EXPECT_THROW((void)io::stream_samples(d.str(), [](const SensorSample&) {}, o), InputError);
}
