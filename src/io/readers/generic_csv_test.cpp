// Tests of the CSV reader driven by a column map (--columns; docs/formats.md "Any CSV file").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "walkcompass/io/recording.hpp"

namespace walkcompass::io {
namespace {

namespace fs = std::filesystem;

/// A name prefix unique to this process (tests of several builds may run at once).
const std::string& unique_prefix() {
  static const std::string p = [] {
    std::random_device rd;
    return "wc_csv_" + std::to_string(rd()) + std::to_string(rd()) + "_";
  }();
  return p;
}

/// One CSV file in the temporary directory, removed at the end of the test.
struct CsvFile {
  explicit CsvFile(const std::string& text, const std::string& name = "walk.csv") {
    path = (fs::temp_directory_path() /
            (unique_prefix() + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
             "_" + name))
               .string();
    std::ofstream(path, std::ios::binary) << text;
  }
  ~CsvFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  std::string path;
};

struct Read {
  Trace trace;
  ReadReport report;
  InputSummary summary;
};

Read read(const std::string& path, const std::string& map, bool strict = false) {
  Read r;
  ReadOptions o;
  o.columns = parse_column_map(map);
  o.report = &r.report;
  o.summary = &r.summary;
  o.strict = strict;
  r.trace = read_recording(path, o);
  return r;
}

std::string error_of(const std::string& path, const std::string& map, bool strict = false) {
  try {
    (void)read(path, map, strict);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string map_error(const std::string& map) {
  try {
    (void)parse_column_map(map);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool mentions(const std::vector<std::string>& lines, const std::string& needle) {
  for (const auto& l : lines)
    if (l.find(needle) != std::string::npos) return true;
  return false;
}

TEST(ColumnMap, KeysColumnsUnitsAndSigns) {
  const ColumnMap m = parse_column_map(" t = Time (ms):ms , ax=-acc x:g, ay=acc y ,az=3,gx=g1:deg/s,gy=g2,gz=g3");
  ASSERT_TRUE(m.columns[0]);
  EXPECT_EQ(m.columns[0]->name, "Time (ms)");
  EXPECT_EQ(m.time_unit, "ms");
  EXPECT_TRUE(m.columns[1]->negate);
  EXPECT_EQ(m.columns[1]->name, "acc x");
  EXPECT_EQ(m.columns[3]->number, 3u);
  EXPECT_EQ(m.acc_unit, "g");
  EXPECT_EQ(m.gyro_unit, "deg/s");
  EXPECT_EQ(m.mag_unit, "uT");
  EXPECT_FALSE(m.columns[7]);
}

TEST(ColumnMap, ErrorsSayWhatIsWrong) {
  EXPECT_NE(map_error("t=a,ax=b,ay=c").find("--columns: ax, ay and az are required"), std::string::npos);
  EXPECT_NE(map_error("ax=b,ay=c,az=d").find("no time column"), std::string::npos);
  EXPECT_NE(map_error("t=a,ax=b,ay=c,az=d,acc=e").find("unknown key 'acc' (keys: t, ax, ay, az, gx"),
            std::string::npos);
  EXPECT_NE(map_error("t=a:min,ax=b,ay=c,az=d").find("unknown unit 'min' for t (s, ms, us, ns)"),
            std::string::npos);
  EXPECT_NE(map_error("t=a,ax=b:g,ay=c:m/s^2,az=d").find("one unit for the three axes"), std::string::npos);
  EXPECT_NE(map_error("t=a,ax=b,ay=c,az=d,gx=e").find("gx, gy, gz: give all three axes or none"),
            std::string::npos);
  EXPECT_NE(map_error("t=a,ax=b,ay=c,az=d,t=e").find("key 't' given twice"), std::string::npos);
  EXPECT_NE(map_error("t=0,ax=1,ay=2,az=3").find("numbered from 1"), std::string::npos);
  EXPECT_NE(map_error("t,ax=1,ay=2,az=3").find("'t' is not KEY=COLUMN"), std::string::npos);
  // A ':' that is not followed by a unit of the key is an error, not part of a name.
  EXPECT_NE(map_error("t=a,ax=b:x,ay=c,az=d").find("unknown unit 'x' for ax (m/s^2, g)"), std::string::npos);
}

TEST(GenericCsv, UnitsSignsAndClock) {
  const CsvFile f(
      "stamp_ms,ax,ay,az,wx,wy,wz,bx,by,bz,other\n"
      "1700000000100,0.1,-0.2,1.0,90,0,-180,10000,0,-20000,a\n"
      "1700000000110,0.1,-0.2,1.0,90,0,-180,10000,0,-20000,b\n");
  const Read r = read(f.path, "t=stamp_ms:ms,ax=ax:g,ay=-ay,az=az,gx=wx:deg/s,gy=wy,gz=wz,mx=bx:nT,my=by,mz=bz");
  ASSERT_EQ(r.trace.accelerometer.size(), 2u);
  EXPECT_EQ(r.trace.accelerometer[0].t, 0.0);
  EXPECT_EQ(r.trace.accelerometer[1].t, 0.01);  // exactly the double of "0.01"
  EXPECT_NEAR(r.trace.accelerometer[0].v.x(), 0.980665, 1e-12);
  EXPECT_NEAR(r.trace.accelerometer[0].v.y(), 2 * 0.980665, 1e-12);  // sign flipped
  EXPECT_NEAR(r.trace.accelerometer[0].v.z(), 9.80665, 1e-12);
  EXPECT_NEAR(r.trace.gyroscope[0].v.x(), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(r.trace.gyroscope[0].v.z(), -std::numbers::pi, 1e-12);
  EXPECT_NEAR(r.trace.magnetometer[0].v.x(), 10.0, 1e-12);
  EXPECT_NEAR(r.trace.magnetometer[0].v.z(), -20.0, 1e-12);
  EXPECT_EQ(r.report.format, RecordingFormat::csv);
  EXPECT_NE(r.report.clock.find("column 'stamp_ms' in ms, minus the first row's (1700000000100 ms)"),
            std::string::npos)
      << r.report.clock;
  EXPECT_TRUE(mentions(r.report.notes, "accelerometer: g -> m/s^2"));
  EXPECT_TRUE(mentions(r.report.notes, "gyroscope: deg/s -> rad/s"));
  EXPECT_TRUE(mentions(r.report.notes, "magnetometer: nT -> uT"));
  EXPECT_TRUE(mentions(r.report.notes, "ay = -'ay': sign flipped"));
  EXPECT_TRUE(mentions(r.report.ignored, "columns not in --columns: 'other'"));
  EXPECT_EQ(r.summary.rejected(), 0u);
}

TEST(GenericCsv, HeaderNamesIgnoreCaseQuotesAndBlanks) {
  const CsvFile f("\xEF\xBB\xBF\"Time\", \"Acc X\" ,Acc Y,Acc Z\r\n0.5,1,2,3\r\n0.6,1,2,3\r\n");
  const Read r = read(f.path, "t=time,ax=acc x,ay=ACC Y,az=Acc Z");
  ASSERT_EQ(r.trace.accelerometer.size(), 2u);
  EXPECT_EQ(r.trace.accelerometer[0].t, 0.0);  // the clock starts at the first sample
  EXPECT_NEAR(r.trace.accelerometer[1].t, 0.1, 1e-12);
  EXPECT_EQ(r.trace.accelerometer[1].v, Vec3(1, 2, 3));
  EXPECT_TRUE(r.trace.gyroscope.empty());
}

TEST(GenericCsv, ColumnNumbersWithAndWithoutHeader) {
  const CsvFile bare("0,1,2,3,9\n0.01,1,2,3,9\n");
  const Read a = read(bare.path, "t=1,ax=2,ay=3,az=4");
  EXPECT_EQ(a.trace.accelerometer.size(), 2u);  // no header: the first line is data
  const CsvFile headed("time,a,b,c,d\n0,1,2,3,9\n0.01,1,2,3,9\n");
  const Read b = read(headed.path, "t=1,ax=2,ay=3,az=-5");
  ASSERT_EQ(b.trace.accelerometer.size(), 2u);  // a first line that is not numbers: a header
  EXPECT_EQ(b.trace.accelerometer[0].v, Vec3(1, 2, -9));
  EXPECT_TRUE(mentions(b.report.ignored, "'d'") || mentions(b.report.ignored, "'c'"));
  EXPECT_NE(error_of(bare.path, "t=1,ax=2,ay=3,az=6").find(":1: az=6: the file has 5 columns"),
            std::string::npos);
}

TEST(GenericCsv, SemicolonsAndDecimalCommas) {
  const CsvFile f("t;x;y;z\n0,00;0,5;-1,25;9,81\n0,01;0,5;-1,25;9,81\n");
  const Read r = read(f.path, "t=t,ax=x,ay=y,az=z");
  ASSERT_EQ(r.trace.accelerometer.size(), 2u);
  EXPECT_EQ(r.trace.accelerometer[0].v, Vec3(0.5, -1.25, 9.81));
  EXPECT_EQ(r.trace.accelerometer[1].t, 0.01);
  EXPECT_TRUE(mentions(r.report.notes, "separated by semicolons"));
}

TEST(GenericCsv, InterleavedSensorsLeaveCellsEmpty) {
  const CsvFile f(
      "t,ax,ay,az,gx,gy,gz\n"
      "0.00,0,0,9.8,,,\n"
      "0.00,,,,0.1,0.2,0.3\n"
      "0.01,0,0,9.8,,,\n"
      "0.02,,,,0.1,0.2,0.3\n");
  const Read r = read(f.path, "t=t,ax=ax,ay=ay,az=az,gx=gx,gy=gy,gz=gz");
  EXPECT_EQ(r.trace.accelerometer.size(), 2u);
  EXPECT_EQ(r.trace.gyroscope.size(), 2u);
  EXPECT_EQ(r.summary.rejected(), 0u);
  EXPECT_EQ(r.summary.find("gyroscope")->used, 2u);
}

TEST(GenericCsv, BadRowsAreCountedWithLineAndColumn) {
  const CsvFile f(
      "t,ax,ay,az,gx,gy,gz\n"
      "0.00,0,0,9.8,0,0,0\n"
      "0.01,0,NaN,9.8,0,0,0\n"   // 3: accelerometer non-finite; the gyroscope sample is kept
      "0.02,0,0,9.8,0,,0\n"      // 4: gyroscope one empty cell of three
      "0.03,0,0,9.8,0,0\n"       // 5: a field missing: the whole row
      "x,0,0,9.8,0,0,0\n"        // 6: bad time: the whole row
      "0.01,0,0,9.8,0,0,0\n"     // 7: accelerometer: backwards; gyroscope: 0.01 again
      "0.04,0,0,9.8,0,0,0\n"
      "0.04,1,1,9.8,1,1,1\n"     // 9: duplicated timestamp
      "\n"
      "0.05,0,0,9.8,0,0,0\n"     // after a blank line (10)
      "0.06,0,0");               // 12: truncated last line
  const Read r = read(f.path, "t=t,ax=ax,ay=ay,az=az,gx=gx,gy=gy,gz=gz");
  EXPECT_EQ(r.trace.accelerometer.size(), 4u);  // lines 2, 4, 8, 11
  EXPECT_EQ(r.trace.gyroscope.size(), 4u);      // lines 2, 3, 8, 11
  std::ostringstream out;
  print_summary(out, r.summary, "> ");
  const std::string s = out.str();
  for (const char* needle :
       {"> accelerometer: read 11, used 4, rejected 7", "> gyroscope: read 11, used 4, rejected 7",
        "non-finite value, line 3: non-finite value 'NaN' in column 'ay' (ay)",
        "empty field, line 4: empty field in column 'gy' (gy)",
        "wrong field count, line 5: expected 7 fields, found 6",
        "malformed number, line 6: malformed number 'x' in column 't' (t)",
        "time goes backwards, line 7: time goes backwards: t = 0.01 after t = 0.02",
        "duplicated timestamp, line 9: ", "2 x duplicated timestamp, lines 7, 9: ", "blank line, line 10: empty line in the middle",
        "truncated last line, line 12: "})
    EXPECT_NE(s.find(needle), std::string::npos) << needle << "\n" << s;
  EXPECT_NE(error_of(f.path, "t=t,ax=ax,ay=ay,az=az,gx=gx,gy=gy,gz=gz", true)
                .find(":3: non-finite value 'NaN' in column 'ay' (ay)"),
            std::string::npos);
}

TEST(GenericCsv, WholeFileErrors) {
  const CsvFile empty("");
  EXPECT_NE(error_of(empty.path, "t=t,ax=x,ay=y,az=z").find("empty file"), std::string::npos);
  const CsvFile header("t,x,y,z\n");
  EXPECT_NE(error_of(header.path, "t=t,ax=x,ay=y,az=z").find("no data rows (header only)"),
            std::string::npos);
  const CsvFile f("t,x,y,z\n0,1,2,3\n");
  EXPECT_NE(error_of(f.path, "t=time,ax=x,ay=y,az=z")
                .find(":1: t=time: no column 'time' in the header (its columns: 't', 'x', 'y', 'z')"),
            std::string::npos);
  const CsvFile nothing("t,x,y,z,g1,g2,g3\n0,,,,1,2,3\n");
  EXPECT_NE(error_of(nothing.path, "t=t,ax=x,ay=y,az=z,gx=g1,gy=g2,gz=g3").find("no accelerometer sample"),
            std::string::npos);
  ReadOptions o;
  o.format = RecordingFormat::csv;
  EXPECT_THROW((void)read_recording(f.path, o), InputError);  // csv needs a map
}

// Found by review while adding fuzz_generic_csv (docs/fuzzing.md): integer times at the ends of
// int64 overflowed in `t - first t` (undefined); two finite times 1e308 apart made an infinite
// t, and 1e308 g an infinite acceleration (non-finite samples in an accepted Trace); sensors
// whose first times lie 1e308 apart overflowed in the shift to t = 0 at the first sample.
TEST(GenericCsv, IntegerTimesAtTheEndsOfInt64DoNotOverflow) {
  const CsvFile f("-9223372036854775808,0,0,9.8\n9223372036854775807,0,0,9.8\n");
  const Read r = read(f.path, "t=1:ns,ax=2,ay=3,az=4");
  ASSERT_EQ(r.trace.accelerometer.size(), 2u);
  EXPECT_EQ(r.trace.accelerometer[0].t, 0.0);
  EXPECT_DOUBLE_EQ(r.trace.accelerometer[1].t, 18446744073.709551615);
}

TEST(GenericCsv, ValuesAndTimesOutOfRangeOnceConvertedAreBadRows) {
  const CsvFile f(
      "-1e308,0,0,1\n"
      "1e308,0,0,1\n"         // 2: 1e308 - (-1e308) s: beyond a double
      "-9e307,1e308,0,1\n"    // 3: 1e308 g: beyond a double in m/s^2
      "-8e307,0,0,1\n");
  const Read r = read(f.path, "t=1,ax=2:g,ay=3,az=4");
  ASSERT_EQ(r.trace.accelerometer.size(), 2u);
  for (const auto& s : r.trace.accelerometer) EXPECT_TRUE(std::isfinite(s.t) && s.v.allFinite());
  std::ostringstream out;
  print_summary(out, r.summary, "> ");
  const std::string text = out.str();
  for (const char* needle :
       {"> accelerometer: read 4, used 2, rejected 2", "2 x number out of range, lines 2, 3: ",
        "time 1e308 is out of range relative to the first row's"})
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  EXPECT_NE(error_of(f.path, "t=1,ax=2:g,ay=3,az=4", true).find(":2: time 1e308 is out of range"),
            std::string::npos);
  const CsvFile g("0,1e308,0,1\n");
  EXPECT_NE(error_of(g.path, "t=1,ax=2:g,ay=3,az=4", true)
                .find(":1: accelerometer: a value is out of range once converted to m/s^2"),
            std::string::npos);
}

TEST(GenericCsv, SensorTimesTooFarApartToShiftAreAnError) {
  // the accelerometer starts at 1e308 s, the gyroscope at -1e308 s: t = 0 at the gyroscope's
  // first sample would put the accelerometer at 2e308 s
  const CsvFile f("0,,,,,,\n1e308,0,0,9.8,,,\n-1e308,,,,0,0,0\n");
  EXPECT_NE(error_of(f.path, "t=1,ax=2,ay=3,az=4,gx=5,gy=6,gz=7")
                .find(": sensor times 1e+308 s and -1e+308 s are too far apart to subtract"),
            std::string::npos)
      << error_of(f.path, "t=1,ax=2,ay=3,az=4,gx=5,gy=6,gz=7");
}

TEST(GenericCsv, MetaJsonBesideTheFileGivesWhatTheFormatDoesNotSay) {
  const CsvFile f("t,x,y,z\n0,1,2,3\n0.01,1,2,3\n");
  const CsvFile meta(R"({"dataset": "mine", "placement": "pocket", "date": 2024.5,
                        "location": {"lat": 45.2, "lon": 5.8, "alt_m": 200}})",
                     "walk.csv.meta.json");
  ASSERT_EQ(meta.path, f.path + ".meta.json");
  const Read r = read(f.path, "t=t,ax=x,ay=y,az=z");
  EXPECT_EQ(r.trace.meta.dataset, "mine");
  EXPECT_EQ(r.trace.meta.placement, Placement::pocket);
  ASSERT_TRUE(r.trace.meta.date_year);
  EXPECT_DOUBLE_EQ(*r.trace.meta.date_year, 2024.5);
  ASSERT_TRUE(r.trace.meta.location);
  EXPECT_TRUE(mentions(r.report.notes, "walk.csv.meta.json (walkcompass meta.json beside the recording)"));
  EXPECT_EQ(r.trace.meta.trace, fs::path(f.path).stem().string());  // not set by meta.json: the reader's
}

}  // namespace
}  // namespace walkcompass::io
