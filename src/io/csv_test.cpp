// Tests of the fast number path of the CSV reader (src/io/csv.cpp): parse_plain_decimal and
// parse_finite give bit for bit what std::from_chars gives, and CsvReader::next_numbers (the
// one-pass row scan the sensor files are read with) reads the same samples and reports the same
// bad rows, line numbers and messages as the line-by-line path.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "csv.hpp"
#include "walkcompass/io/input_summary.hpp"

namespace {

namespace detail = walkcompass::io::detail;
using walkcompass::InputError;
using walkcompass::SensorKind;
using walkcompass::SensorSample;

/// What std::from_chars makes of exactly `s`: "bits" of a finite value read to the end, else
/// "reject".
std::string reference(const std::string& s) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v)) return "reject";
  return std::to_string(std::bit_cast<std::uint64_t>(v));
}

std::string via_parse_finite(const std::string& s) {
  double v = 0.0;
  if (!detail::parse_finite(s.data(), s.data() + s.size(), v)) return "reject";
  return std::to_string(std::bit_cast<std::uint64_t>(v));
}

/// parse_plain_decimal alone: the bits when it takes the text whole, else "fallback".
std::string via_fast_path(const std::string& s) {
  double v = 0.0;
  const char* end = detail::parse_plain_decimal(s.data(), s.data() + s.size(), v);
  if (end != s.data() + s.size()) return "fallback";
  return std::to_string(std::bit_cast<std::uint64_t>(v));
}

/// A random decimal: optional '-', `whole` digits, optionally '.' and `frac` digits.
std::string random_decimal(std::mt19937_64& rng, int whole, int frac) {
  std::uniform_int_distribution<int> digit(0, 9);
  std::string s;
  if (rng() % 2 == 0) s += '-';
  for (int i = 0; i < whole; ++i) s += static_cast<char>('0' + digit(rng));
  if (frac > 0) {
    s += '.';
    for (int i = 0; i < frac; ++i) s += static_cast<char>('0' + digit(rng));
  }
  return s;
}

}  // namespace

TEST(CsvFastNumber, EdgeCasesMatchFromChars) {
  const std::vector<std::string> cases = {
      "0", "0.0", "-0", "-0.0", "00000", "-000.000", "1", "-1", "0.1", "0.2", "0.3", "1.5",
      "0.004955", "0.0356869758", "9.839732189", "-0.05331040766", "-0.0001158406963",
      "123456789.123456789",                      // 18 digits, > 2^53: from_chars
      "1234567.123456789",                        // 16 digits, < 2^53: fast
      "1234567890123456789",                      // 19 digits, > 2^53: from_chars
      "9007199254740992", "-9007199254740992",    // 2^53: fast
      "9007199254740993", "9007199254740991",     // 2^53 + 1 (from_chars), 2^53 - 1
      "0.9007199254740993", "900719925474.0992",
      "0.0000000000000000001",                    // 20 digits: from_chars
      "0.000000000000000001",                     // 19 digits, 10^-18
      "1.0000000000000000000000",                 // 23 digits: from_chars
      "12345678901234567890",                     // 20 digits: from_chars
      "1.7976931348623157", "2.2250738585072014", "4.9406564584124654",
      "0.30000000000000004", "0.1000000000000000055511151231257827",
      "3.141592653589793", "2.718281828459045", "1e5", "1E5", "1.5e-3", "-2.5E+10", "1e",
      "1e+", "1e-400", "1e400", "-1e400", "1e-320", "4.9e-324", "1.7976931348623157e308",
      "1.8e308", ".5", "-.5", "5.", "-5.", ".", "-", "", "+1", "+-1", "--1", "-+1", "1.2.3",
      "1..2", "1,5", " 1", "1 ", "\t1", "1\r", "inf", "-inf", "nan", "infinity", "NaN",
      "0x10", "0x1p3", "1_000", "١", "12a", "a12",
  };
  for (const auto& s : cases) {
    EXPECT_EQ(via_parse_finite(s), reference(s)) << "'" << s << "'";
    const std::string fast = via_fast_path(s);
    if (fast != "fallback") {
      EXPECT_EQ(fast, reference(s)) << "'" << s << "'";
    }
  }
  // Which of them the fast path takes itself (the rest go to std::from_chars).
  for (const char* s : {"0", "-0.0", "0.004955", "-0.0001158406963", "1234567.123456789",
                        "9007199254740992", "0.000000000000000001"})
    EXPECT_NE(via_fast_path(s), "fallback") << s;
  for (const char* s : {"1234567890123456789", "9007199254740993", "0.0000000000000000001",
                        "123456789.123456789", "1e5", ".5", "5.", "+1", "inf", "nan", ""})
    EXPECT_EQ(via_fast_path(s), "fallback") << s;
  // -0.0 keeps its sign, as from_chars.
  double v = 1.0;
  ASSERT_TRUE(detail::parse_finite("-0.0", "-0.0" + 4, v));
  EXPECT_TRUE(std::signbit(v));
}

TEST(CsvFastNumber, StopsAtTheFirstOtherCharacter) {
  const std::string s = "1.5e3";
  double v = 0.0;
  const char* end = detail::parse_plain_decimal(s.data(), s.data() + s.size(), v);
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(*end, 'e');
  EXPECT_EQ(v, 1.5);
  EXPECT_EQ(via_parse_finite(s), reference(s));  // the whole text: 1500 by from_chars
}

TEST(CsvFastNumber, RandomDecimalsMatchFromChars) {
  std::mt19937_64 rng(20261217);
  std::size_t fast = 0;
  for (int whole = 1; whole <= 24; ++whole) {
    for (int frac = 0; frac <= 24; ++frac) {
      for (int rep = 0; rep < 400; ++rep) {
        const std::string s = random_decimal(rng, whole, frac);
        const std::string want = reference(s);
        ASSERT_EQ(via_parse_finite(s), want) << "'" << s << "'";
        const std::string f = via_fast_path(s);
        if (f != "fallback") {
          ASSERT_EQ(f, want) << "'" << s << "'";
          ++fast;
        }
        // Inside a longer line (the eight-byte loads see the bytes after the number): the
        // same number, the same decision, and it stops at the separator.
        for (const char* tail : {",12345678,9", "\n0.01,1", "e", ",0.0356869758,9.839732189\n"}) {
          const std::string line = s + tail;
          double v = 0.0;
          const char* end = detail::parse_plain_decimal(line.data(), line.data() + line.size(), v);
          if (f == "fallback") {
            ASSERT_EQ(end, nullptr) << "'" << line << "'";
          } else {
            ASSERT_EQ(end, line.data() + s.size()) << "'" << line << "'";
            ASSERT_EQ(std::to_string(std::bit_cast<std::uint64_t>(v)), want) << "'" << line << "'";
          }
        }
      }
    }
  }
  EXPECT_GT(fast, 50000U);  // the fast path was exercised, not only the fallback
}

TEST(CsvFastNumber, RandomDoublesPrintedMatchFromChars) {
  // Doubles as the trace writer prints them (%.10g) and at 17 significant digits (every bit),
  // in fixed notation: the forms the sensor files hold.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mag(-8.0, 4.0);
  char buf[64];
  for (int i = 0; i < 200000; ++i) {
    const double x = (rng() % 2 == 0 ? -1.0 : 1.0) * std::pow(10.0, mag(rng));
    for (const int digits : {6, 10, 17}) {
      const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, digits);
      const std::string s(buf, r.ptr);
      ASSERT_EQ(via_parse_finite(s), reference(s)) << "'" << s << "'";
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 10);
    const std::string s(buf, r.ptr);
    ASSERT_EQ(via_parse_finite(s), reference(s)) << "'" << s << "'";
  }
}

TEST(CsvFastNumber, ParseDoubleKeepsItsRules) {
  double v = 0.0;
  EXPECT_TRUE(detail::parse_double(" +0.25\t", v));
  EXPECT_EQ(v, 0.25);
  EXPECT_TRUE(detail::parse_double("+-0.25", v));  // one '+' skipped, then from_chars' '-'
  EXPECT_EQ(v, -0.25);
  for (const char* bad : {"++1", "+", " ", "1.5 x", "0.5,", "1e999", "nan"})
    EXPECT_FALSE(detail::parse_double(bad, v)) << bad;
}

// ---- next_numbers against the line-by-line path -------------------------------------------

namespace {

struct Read {
  std::vector<SensorSample> samples;
  std::string summary;  // print_summary: counts, reasons, first lines, messages, warnings
  std::string error;    // strict: the error thrown
  std::size_t rows = 0;
};

/// Reads `text` as accelerometer.csv with a SampleReader over `reader` (to the end, or to the
/// first error when strict).
Read read_all(detail::CsvReader reader, bool strict) {
  Read out;
  walkcompass::io::InputSummary summary;
  try {
    detail::SampleReader r(std::move(reader), SensorKind::accelerometer, summary, strict);
    SensorSample s;
    while (r.next(s)) out.samples.push_back(s);
    out.rows = r.csv().rows();
  } catch (const InputError& e) {
    out.error = e.what();
  }
  std::ostringstream os;
  walkcompass::io::print_summary(os, summary, "> ");
  out.summary = os.str();
  return out;
}

void expect_same(const Read& a, const Read& b, const std::string& text) {
  EXPECT_EQ(a.error, b.error) << text;
  EXPECT_EQ(a.summary, b.summary) << text;
  EXPECT_EQ(a.rows, b.rows) << text;
  ASSERT_EQ(a.samples.size(), b.samples.size()) << text;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.samples[i].t),
              std::bit_cast<std::uint64_t>(b.samples[i].t))
        << "sample " << i << "\n" << text;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.samples[i].v[k]),
                std::bit_cast<std::uint64_t>(b.samples[i].v[k]))
          << "sample " << i << " axis " << k << "\n" << text;
  }
}

/// The same text through from_string (buffer: next_numbers' scan) and from_stream (std::getline,
/// the line-by-line path the scan must agree with), lenient and strict.
void expect_same_both_ways(const std::string& text) {
  for (const bool strict : {false, true}) {
    std::istringstream in(text);
    const Read slow = read_all(detail::CsvReader::from_stream("accelerometer.csv", in), strict);
    const Read fast = read_all(detail::CsvReader::from_string("accelerometer.csv", text), strict);
    expect_same(fast, slow, text);
  }
}

}  // namespace

TEST(CsvNextNumbers, SameSamplesAndErrorsAsLineByLine) {
  const std::vector<std::string> bodies = {
      "0,1,2,3\n0.01,4,5,6\n",
      "0,1,2,3\r\n0.01,4,5,6\r\n",                  // CRLF
      "0,1,2,3\n0.01,4,5,6",                        // no final line end
      "0,1,2,3\n0.01,4,5,6\r",                      // ... after a CR
      "0,1,2,3\n0.01, 4 ,\t5,6\t\n",                // blanks around numbers (trimmed)
      "0,+1,-2,+-3\n0.01,+4.5,1e-05,-1.5E+2\n",     // signs, exponents
      "0,1,2,3\n0.01,4,5\n0.02,4,5,6,7\n0.03,1,2,3\n",  // too few, too many fields
      "0,1,2,3\n\n0.02,1,2,3\n",                    // blank line inside the data
      "0,1,2,3\n \t\n0.02,1,2,3\n\n\n",             // blank line of blanks; trailing blanks
      "0,1,2,3\n0.01,,5,6\n0.02,4,5,\n",            // empty fields
      "0,1,2,3\n0.01,nan,5,6\n0.02,4,inf,6\n0.03,1,2,-inf\n",  // non-finite
      "0,1,2,3\n0.01,1e999,5,6\n0.02,4,1e-999,6\n",             // out of range
      "0,1,2,3\n0.01,0.5x,5,6\n0.02,4,abc,6\n0.03,1,2,3.3.3\n",  // malformed
      "0,1,2,3\n0.01,1.,.5,6\n0.02,5.,-.5,6\n",      // point without digits on a side
      "0,1,2,3\n0.01,12345678901234567890,0.00000000000000000000001,6\n",  // long mantissas
      "0,1,2,3\n0.01,1,2,3\r\r\n0.02,1\r,2,3\n",     // stray CRs
      "1,1,2,3\n0.5,1,2,3\n1,1,2,3\n0.9,1,2,3\n2,1,2,3\n",  // backwards, duplicated
      "0,1,2,3\n5,1,2,3\n1,1,2,3\n6,1,2,3\n",        // clock jump back (warning)
      "0,1,2,3\n0.01,bad,bad,bad\n",                 // several bad fields
      "bad,1,2,3\n0.01,1,2,3\n",                     // bad time
      "0,1,2,3\n0.01,1,2,3\n+\n-\n.\n",              // one-field rows
      "0;1;2;3\n0.01,1,2,3\n",                       // other separator
      "0,1,2,3\n0.01,1,2,3\n0.02,1,2,3 4\n0.03,\"1\",2,3\n",
      std::string("0,1,2,3\n0.01,1,2\0,3\n0.02,1,2,3\n", 32),  // a NUL byte
  };
  for (const auto& body : bodies) expect_same_both_ways("t,x,y,z\n" + body);
  expect_same_both_ways("\xEF\xBB\xBFt,x,y,z\r\n0,1,2,3\r\n");  // BOM
  expect_same_both_ways("\n\nt,x,y,z\n0,1,2,3\n");               // blank lines before the header
  expect_same_both_ways("t,x,y,z\n");                             // header only
}

TEST(CsvNextNumbers, RandomRowsSameAsLineByLine) {
  // Rows made of good and bad pieces at random: whatever the scan does with them must be what
  // the line-by-line path does (same samples, same summary, same strict error).
  const std::vector<std::string> fields = {
      "0.5", "-1.25", "+2", "0", "-0.0", "9.839732189", "-0.0001158406963", "1e-05", "2.5E3",
      "12345678901234567890", " 1.5", "1.5 ", "\t3", "", "nan", "inf", "1,5", "abc", "1.5x",
      "+-1", "--1", ".5", "5.", "0x1", "1e999", "+", "-"};
  const std::vector<std::string> ends = {"\n", "\n", "\n", "\n", "\r\n", "\r\r\n", "\r"};
  std::mt19937_64 rng(42);
  for (int doc = 0; doc < 400; ++doc) {
    std::string text = "t,x,y,z\n";
    double t = 0.0;
    const int rows = 1 + static_cast<int>(rng() % 40);
    for (int r = 0; r < rows; ++r) {
      if (rng() % 25 == 0) {
        text += "\n";  // blank line
        continue;
      }
      // The time mostly grows; now and then it repeats or goes back.
      const int step = static_cast<int>(rng() % 20);
      t += step == 0 ? 0.0 : step == 1 ? -0.5 : step == 2 ? -3.0 : 0.01;
      char buf[32];
      const auto res = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed, 6);
      std::string row = rng() % 15 == 0 ? fields[rng() % fields.size()] : std::string(buf, res.ptr);
      const int n = rng() % 20 == 0 ? 2 + static_cast<int>(rng() % 4) : 4;
      for (int k = 1; k < n; ++k)
        row += "," + (rng() % 4 == 0 ? fields[rng() % fields.size()] : std::to_string(k) + ".5");
      text += row;
      if (r + 1 < rows || rng() % 2 == 0) text += ends[rng() % ends.size()];
    }
    expect_same_both_ways(text);
    if (HasFailure()) break;
  }
}

TEST(CsvNextNumbers, FileReadInBlocksSameAsLineByLine) {
  // Longer than one read block (256 KiB), so rows straddle the refills; a few bad rows, one
  // of them very long.
  std::string text = "t,x,y,z\n";
  char buf[128];
  for (int i = 0; i < 40000; ++i) {
    const double t = 0.004955 + 0.01 * i;
    const auto r = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed, 6);
    text.append(buf, r.ptr);
    text += i % 997 == 0   ? ",1e-05,x,3\n"
            : i % 1999 == 0 ? ",1," + std::string(300000, '7') + ",3\n"
                           : ",0.0356869758,9.839732189,-0.05331040766\n";
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("walkcompass_csv_test_" + std::to_string(std::random_device{}()) + ".csv");
  {
    std::ofstream f(path, std::ios::binary);
    f << text;
  }
  for (const bool strict : {false, true}) {
    std::istringstream in(text);
    const Read slow = read_all(detail::CsvReader::from_stream("accelerometer.csv", in), strict);
    const Read fast = read_all(detail::CsvReader::from_file(path.string()), strict);
    // The file mode names the file by its path.
    Read slow_named = slow;
    const std::string p = path.string();
    for (std::string* s : {&slow_named.summary, &slow_named.error}) {
      for (std::size_t at; (at = s->find("accelerometer.csv")) != std::string::npos;)
        s->replace(at, 17, p);
    }
    expect_same(fast, slow_named, "(40000-row file)");
    if (!strict) {
      EXPECT_GT(fast.samples.size(), 39000U);
    }
  }
  std::filesystem::remove(path);
}

// Pathological lines (docs/bad-input.md, "Pathological input"): a row of a million commas is one
// bad row with its true field count, and its fields are not kept (memory bounded by the line).
TEST(CsvBoundedCost, AHugeRowOfCommasIsOneCountedRow) {
  const std::string text = "t,x,y,z\n0,1,2,3\n" + std::string(1000000, ',') + "\n0.01,1,2,3\n";
  const Read r = read_all(detail::CsvReader::from_string("accelerometer.csv", text), false);
  EXPECT_EQ(r.samples.size(), 2U);
  EXPECT_NE(r.summary.find("1 x wrong field count, line 3: expected 4 fields (t,x,y,z), found 1000001"),
            std::string::npos)
      << r.summary;
}

TEST(CsvBoundedCost, AHeaderOfTooManyColumnsIsRefused) {
  const std::string text = std::string(20000, ',') + "\n";
  const Read r = read_all(detail::CsvReader::from_string("accelerometer.csv", text), false);
  EXPECT_NE(r.error.find("header: 20001 columns (more than 10000): not a CSV recording"),
            std::string::npos)
      << r.error;
}

// Quoted text: capped, control bytes and broken UTF-8 escaped, well-formed UTF-8 kept.
TEST(CsvBoundedCost, QuotedTextIsCappedAndEscaped) {
  EXPECT_EQ(detail::printable("abc", 10), "abc");
  EXPECT_EQ(detail::printable("a\x1b[2Jb\tc\x7f", 20), "a\\x1b[2Jb\\tc\\x7f");
  EXPECT_EQ(detail::printable("Latitude (\xc2\xb0)", 20), "Latitude (\xc2\xb0)");
  EXPECT_EQ(detail::printable("\xff\xc2", 20), "\\xff\\xc2");
  EXPECT_EQ(detail::printable("a\xc2\x9b" "b", 20), "a\\xc2\\x9bb");            // C1 control
  EXPECT_EQ(detail::printable("a\xe2\x80\xae" "b", 20), "a\\xe2\\x80\\xaeb");  // bidi override
  EXPECT_EQ(detail::printable(std::string(100, 'x'), 5), "xxxxx... (100 bytes)");
  const std::string text = "t,x,y,z\n0,1,2,3\n0.01,\x01\x02" + std::string(5000, 'q') + ",2,3\n";
  const Read r = read_all(detail::CsvReader::from_string("accelerometer.csv", text), false);
  EXPECT_NE(r.summary.find("malformed number '\\x01\\x02qqq"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("... (5002 bytes)' in column 'x'"), std::string::npos) << r.summary;
  EXPECT_LT(r.summary.size(), 1000U);
}
