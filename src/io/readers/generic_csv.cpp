// walkcompass — any CSV file, read with a column map given by the user (docs/formats.md, "Any CSV
// file": `--columns t=timestamp_ms:ms,ax=acc_x:g,...`).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "generic_csv.hpp"

namespace walkcompass::io {

namespace {

[[noreturn]] void bad_map(const std::string& message) { throw InputError("--columns", 0, message); }

std::string key_list() {
  std::string s;
  for (const char* k : ColumnMap::kKeys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

int key_index(std::string_view key) {
  for (std::size_t i = 0; i < ColumnMap::kKeys.size(); ++i)
    if (key == ColumnMap::kKeys[i]) return static_cast<int>(i);
  return -1;
}

/// The unit a key's ":UNIT" suffix may name, normalised; empty when `u` is not one.
std::string normal_unit(int key, std::string_view u) {
  const std::string l = readers::lower(u);
  if (key == 0) {
    for (const char* x : {"s", "ms", "us", "ns"})
      if (l == x) return x;
    if (l == "\xC2\xB5s") return "us";
    return {};
  }
  if (key <= 3) {
    if (l == "m/s^2" || l == "m/s2" || l == "m/s\xC2\xB2") return "m/s^2";
    if (l == "g") return "g";
    return {};
  }
  if (key <= 6) {
    if (l == "rad/s") return "rad/s";
    if (l == "deg/s" || l == "dps" || l == "\xC2\xB0/s") return "deg/s";
    return {};
  }
  if (l == "ut" || l == "\xC2\xB5t") return "uT";
  if (l == "nt") return "nT";
  if (l == "mt") return "mT";
  if (l == "g" || l == "gauss") return "G";
  return {};
}

const char* units_of(int key) {
  return key == 0 ? "s, ms, us, ns" : key <= 3 ? "m/s^2, g" : key <= 6 ? "rad/s, deg/s" : "uT, nT, mT, G";
}

}  // namespace

ColumnMap parse_column_map(std::string_view spec) {
  ColumnMap m;
  m.text = std::string(spec);
  std::vector<std::string_view> items;
  readers::split(spec, ',', items);
  std::string* units[3] = {&m.acc_unit, &m.gyro_unit, &m.mag_unit};
  bool unit_given[3] = {false, false, false};
  for (const auto item : items) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      bad_map("'" + std::string(item) + "' is not KEY=COLUMN (keys: " + key_list() + ")");
    const std::string key = readers::lower(readers::trim(item.substr(0, eq)));
    const int k = key_index(key);
    if (k < 0) bad_map("unknown key '" + key + "' (keys: " + key_list() + ")");
    if (m.columns[static_cast<std::size_t>(k)])
      bad_map("key '" + key + "' given twice");
    std::string_view col = readers::trim(item.substr(eq + 1));
    std::string unit;
    if (const std::size_t colon = col.rfind(':'); colon != std::string_view::npos) {
      unit = normal_unit(k, readers::trim(col.substr(colon + 1)));
      if (unit.empty())
        bad_map("'" + std::string(item) + "': unknown unit '" +
                std::string(readers::trim(col.substr(colon + 1))) + "' for " + key + " (" +
                units_of(k) + ")");
      col = readers::trim(col.substr(0, colon));
    }
    ColumnMap::Column c;
    if (!col.empty() && col.front() == '-') {
      c.negate = true;
      col = readers::trim(col.substr(1));
    }
    col = readers::unquote(col);
    if (col.empty()) bad_map("'" + std::string(item) + "': no column named for " + key);
    std::size_t number = 0;
    const auto [ptr, ec] = std::from_chars(col.data(), col.data() + col.size(), number);
    if (ec == std::errc{} && ptr == col.data() + col.size()) {
      if (number == 0) bad_map("'" + std::string(item) + "': columns are numbered from 1");
      c.number = number;
    } else {
      c.name = std::string(col);
    }
    m.columns[static_cast<std::size_t>(k)] = c;
    if (unit.empty()) continue;
    if (k == 0) {
      m.time_unit = unit;
      continue;
    }
    const int s = (k - 1) / 3;
    if (unit_given[s] && *units[s] != unit)
      bad_map("'" + std::string(item) + "': " + unit + " but another axis of the same sensor says " +
              *units[s] + " (one unit for the three axes)");
    *units[s] = unit;
    unit_given[s] = true;
  }
  if (!m.columns[0]) bad_map("no time column: add t=COLUMN[:s|ms|us|ns]");
  if (!m.columns[1] || !m.columns[2] || !m.columns[3])
    bad_map("ax, ay and az are required (the accelerometer, gravity included)");
  for (int s = 1; s < 3; ++s) {
    const int n = static_cast<int>(m.columns[static_cast<std::size_t>(3 * s + 1)].has_value()) +
                  static_cast<int>(m.columns[static_cast<std::size_t>(3 * s + 2)].has_value()) +
                  static_cast<int>(m.columns[static_cast<std::size_t>(3 * s + 3)].has_value());
    if (n != 0 && n != 3)
      bad_map(std::string(s == 1 ? "gx, gy, gz" : "mx, my, mz") + ": give all three axes or none");
  }
  return m;
}

namespace readers {

namespace {

/// The first line's separator: ';' or tab when it has one (numbers may then have a decimal
/// comma), else ','.
char separator_of(std::string_view head) {
  if (head.find(';') != std::string_view::npos) return ';';
  if (head.find('\t') != std::string_view::npos) return '\t';
  return ',';
}

const char* const kStreams[3] = {"accelerometer", "gyroscope", "magnetometer"};

}  // namespace

Trace read_generic_csv(const std::string& file, const ColumnMap& map, ReadReport& report,
                       const RowPolicy& rows) {
  LineReader r = LineReader::open(file);
  report.files.push_back(file);
  std::string_view line;
  if (!r.next(line)) throw InputError(file, 0, "empty file");
  if (trim(line).empty()) throw InputError(file, 1, "the first line is empty: expected a header or data");
  const char delim = separator_of(line);
  std::vector<std::string_view> f;
  split(line, delim, f);
  const std::size_t width = f.size();

  // The header: when a column is named, or when the first line is not numbers.
  bool by_name = false;
  for (const auto& c : map.columns)
    if (c && c->number == 0) by_name = true;
  bool header = by_name;
  if (!by_name) {
    for (const auto x : f) {
      double d = 0.0;
      if (!x.empty() && !detail::parse_double(unquote(x), d)) header = true;
    }
  }
  std::vector<std::string> names;
  if (header)
    for (const auto x : f) names.emplace_back(unquote(x));
  // Field index of every mapped key.
  std::array<std::size_t, 10> at{};
  std::vector<char> mapped(width, 0);
  for (std::size_t k = 0; k < map.columns.size(); ++k) {
    const auto& c = map.columns[k];
    if (!c) continue;
    const std::string key = ColumnMap::kKeys[k];
    if (c->number > 0) {
      if (c->number > width)
        throw InputError(file, 1, key + "=" + std::to_string(c->number) + ": the file has " +
                                      std::to_string(width) + " columns");
      at[k] = c->number - 1;
    } else {
      std::size_t i = 0;
      const std::string want = lower(c->name);
      while (i < names.size() && lower(names[i]) != want) ++i;
      if (i == names.size()) {
        std::string have;
        for (const auto& n : names) have += (have.empty() ? "'" : ", '") + n + "'";
        throw InputError(file, 1, key + "=" + c->name + ": no column '" + c->name +
                                      "' in the header (its columns: " + have + ")");
      }
      at[k] = i;
    }
    mapped[at[k]] = 1;
  }
  const bool have[3] = {true, map.columns[4].has_value(), map.columns[7].has_value()};

  // What the columns say, for the report.
  const auto column_text = [&](std::size_t k) {
    const auto& c = *map.columns[k];
    const std::string n = c.number > 0 ? "column " + std::to_string(c.number)
                                       : "'" + c.name + "'";
    return std::string(ColumnMap::kKeys[k]) + " = " + (c.negate ? "-" : "") + n;
  };
  // Divided (not multiplied by 1e-3...): 5 ms gives exactly the double of "0.005" s.
  const double time_div = map.time_unit == "ms" ? 1e3
                          : map.time_unit == "us" ? 1e6
                          : map.time_unit == "ns" ? 1e9
                                                  : 1.0;
  const double scale[3] = {map.acc_unit == "g" ? kStandardGravity : 1.0,
                           map.gyro_unit == "deg/s" ? std::numbers::pi / 180.0 : 1.0,
                           map.mag_unit == "nT"   ? 1e-3
                           : map.mag_unit == "mT" ? 1e3
                           : map.mag_unit == "G"  ? 100.0
                                                  : 1.0};
  const char* target[3] = {"m/s^2", "rad/s", "uT"};
  const std::string* unit[3] = {&map.acc_unit, &map.gyro_unit, &map.mag_unit};
  for (int s = 0; s < 3; ++s) {
    if (!have[s]) continue;
    std::string u = std::string(kStreams[s]) + ": " + column_text(1 + 3 * s) + ", " +
                    column_text(2 + 3 * s) + ", " + column_text(3 + 3 * s) + " in " + *unit[s];
    if (scale[s] != 1.0) {
      u += " -> " + std::string(target[s]) + " (x " + fmt(scale[s]) + ")";
      report.notes.push_back(std::string(kStreams[s]) + ": " + *unit[s] + " -> " + target[s]);
    }
    report.units.push_back(u + "; axes as mapped, taken as the Android device frame");
  }
  for (std::size_t k = 1; k < map.columns.size(); ++k)
    if (map.columns[k] && map.columns[k]->negate)
      report.notes.push_back(column_text(k) + ": sign flipped");
  std::string unused;
  for (std::size_t i = 0; i < width; ++i)
    if (!mapped[i])
      unused += (unused.empty() ? "" : ", ") +
                (header ? "'" + names[i] + "'" : "column " + std::to_string(i + 1));
  if (!unused.empty()) report.ignored.push_back("columns not in --columns: " + unused);
  if (delim != ',')
    report.notes.push_back(std::string("fields separated by ") + (delim == ';' ? "semicolons" : "tabs") +
                           ": numbers read with a decimal point or a decimal comma");

  // The rows. A row holds a sample of every sensor whose three fields are not all empty (a file
  // may interleave sensors, leaving the others' cells empty).
  std::vector<std::string> streams;
  for (int s = 0; s < 3; ++s)
    if (have[s]) streams.emplace_back(kStreams[s]);
  detail::RowLog row_log(rows.summary, streams, file, rows.strict);
  std::array<std::optional<detail::RowLog>, 3> logs;
  for (int s = 0; s < 3; ++s)
    if (have[s]) logs[static_cast<std::size_t>(s)].emplace(rows.summary, kStreams[s], file, rows.strict);
  Trace trace;
  trace.path = file;
  std::vector<SensorSample>* out[3] = {&trace.accelerometer, &trace.gyroscope, &trace.magnetometer};
  double last_t[3] = {0.0, 0.0, 0.0};
  bool any[3] = {false, false, false};
  bool t0_set = false, t0_integer = false;
  std::int64_t t0_int = 0;
  double t0 = 0.0;
  std::vector<std::size_t> blank_lines;
  std::string buf;
  // A number of the current row; a decimal comma is a decimal point when fields are not
  // comma-separated.
  const auto number = [&](std::size_t k) {
    std::string_view x = unquote(f[at[k]]);
    if (delim != ',' && x.find(',') != std::string_view::npos) {
      buf.assign(x);
      for (char& c : buf)
        if (c == ',') c = '.';
      x = buf;
    }
    const auto& c = *map.columns[k];
    const std::string what = c.number > 0 ? "column " + std::to_string(c.number) + " (" + ColumnMap::kKeys[k] + ")"
                                          : "column '" + c.name + "' (" + ColumnMap::kKeys[k] + ")";
    return r.number(x, what);
  };
  std::size_t data_rows = 0;
  bool first = true;
  while (first || r.next(line)) {
    const bool is_first_line = first;
    first = false;
    if (is_first_line && header) continue;
    if (trim(line).empty()) {
      blank_lines.push_back(r.line());
      continue;
    }
    for (const std::size_t b : blank_lines)
      row_log.reject(detail::RowError(file, b, "blank line", "empty line in the middle of the data"));
    blank_lines.clear();
    ++data_rows;
    if (!is_first_line) split(line, delim, f);
    double t = 0.0;
    try {
      if (f.size() != width)
        r.fail("wrong field count", "expected " + std::to_string(width) + " fields, found " +
                                        std::to_string(f.size()) +
                                        (delim == ',' && f.size() > width
                                             ? " (decimal commas? numbers need a decimal point)"
                                             : ""));
      // Integer times (unix ms, ns...) are kept exact relative to the first row's.
      const std::string_view tf = unquote(f[at[0]]);
      std::int64_t ti = 0;
      const auto [ptr, ec] = std::from_chars(tf.data(), tf.data() + tf.size(), ti);
      const bool integer = ec == std::errc{} && ptr == tf.data() + tf.size() && !tf.empty();
      const double traw = integer ? static_cast<double>(ti) : number(0);
      if (!t0_set) {
        t0_set = true;
        t0_integer = integer;
        t0_int = ti;
        t0 = traw;
      }
      t = (integer && t0_integer ? int_diff(ti, t0_int) : traw - t0) / time_div;
      // two finite times can be too far apart to subtract (1e308 after -1e308)
      if (!std::isfinite(t))
        r.fail("number out of range", "time " + std::string(tf) + " is out of range relative to the first row's (" +
                                          fmt(t0, 12) + ")");
    } catch (const detail::RowError& e) {
      row_log.reject(e, r.unterminated());
      continue;
    }
    for (int s = 0; s < 3; ++s) {
      if (!have[s]) continue;
      const std::size_t k = static_cast<std::size_t>(1 + 3 * s);
      const int empty = static_cast<int>(unquote(f[at[k]]).empty()) +
                        static_cast<int>(unquote(f[at[k + 1]]).empty()) +
                        static_cast<int>(unquote(f[at[k + 2]]).empty());
      if (empty == 3) continue;  // no sample of this sensor in this row
      try {
        Vec3 v(number(k), number(k + 1), number(k + 2));
        for (int a = 0; a < 3; ++a)
          if (map.columns[k + static_cast<std::size_t>(a)]->negate) v[a] = -v[a];
        v *= scale[s];
        // a finite number can overflow in the unit conversion (1e308 g)
        if (!v.allFinite())
          r.fail("number out of range", std::string(kStreams[s]) + ": a value is out of range once converted to " +
                                            target[s]);
        if (any[s] && t <= last_t[s]) {
          const std::string times = "t = " + fmt(t, 10) + " after t = " + fmt(last_t[s], 10);
          if (t == last_t[s])
            r.fail("duplicated timestamp", "duplicated timestamp: " + times + " (the first is kept)");
          r.fail("time goes backwards", "time goes backwards: " + times);
        }
        out[s]->push_back({static_cast<SensorKind>(s), t, v});
        last_t[s] = t;
        any[s] = true;
        logs[static_cast<std::size_t>(s)]->used();
      } catch (const detail::RowError& e) {
        logs[static_cast<std::size_t>(s)]->reject(e, r.unterminated());
      }
    }
  }
  if (data_rows == 0) throw InputError(file, 0, "no data rows (header only)");
  if (trace.accelerometer.empty())
    throw InputError(file, 0, "no accelerometer sample: every row's " + column_text(1) + ", " +
                                  column_text(2) + ", " + column_text(3) + " was empty or rejected");
  // The clock starts at the first sensor sample.
  const double first_t = first_sensor_time(trace);
  shift_time(trace, first_t, file);
  const auto& tc = *map.columns[0];
  report.clock = (tc.number > 0 ? "column " + std::to_string(tc.number) : "column '" + tc.name + "'") +
                 " in " + map.time_unit + ", minus the first row's" +
                 (t0_integer ? " (" + std::to_string(t0_int) + " " + map.time_unit + ")"
                             : " (" + fmt(t0, 12) + " " + map.time_unit + ")") +
                 ", in s";
  if (std::abs(first_t) > 0.0)
    report.clock += "; shifted by " + fmt(first_t) + " s so that the first sensor sample is at 0";
  trace.meta.trace = std::filesystem::path(file).stem().string();
  return trace;
}

}  // namespace readers
}  // namespace walkcompass::io
