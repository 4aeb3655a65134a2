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
const char* const kTarget[3] = {"m/s^2", "rad/s", "uT"};  // the units the samples are read into

// The file's first line read as its layout: separator, width, header and the field of every
// mapped key.
struct Layout {
  char delim = ',';
  std::size_t width = 0;
  bool header = false;
  std::vector<std::string> names;   // the header's column names (empty without a header)
  std::array<std::size_t, 10> at{};  // field index of every mapped key
  std::vector<char> mapped;          // per field: 1 when a key maps to it
  bool have[3] = {true, false, false};  // accelerometer, gyroscope, magnetometer mapped
};

// The header: when a column is named, or when the first line is not numbers.
bool has_header(const ColumnMap& map, const std::vector<std::string_view>& f) {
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
  return header;
}

// The field index of every mapped key (by number, or by name in the header).
void map_columns(const std::string& file, const ColumnMap& map, Layout& l) {
  for (std::size_t k = 0; k < map.columns.size(); ++k) {
    const auto& c = map.columns[k];
    if (!c) continue;
    const std::string key = ColumnMap::kKeys[k];
    if (c->number > 0) {
      if (c->number > l.width)
        throw InputError(file, 1, key + "=" + std::to_string(c->number) + ": the file has " +
                                      std::to_string(l.width) + " columns");
      l.at[k] = c->number - 1;
    } else {
      std::size_t i = 0;
      const std::string want = lower(c->name);
      while (i < l.names.size() && lower(l.names[i]) != want) ++i;
      if (i == l.names.size()) {
        std::string have;
        for (const auto& n : l.names) have += (have.empty() ? "'" : ", '") + n + "'";
        throw InputError(file, 1, key + "=" + c->name + ": no column '" + c->name +
                                      "' in the header (its columns: " + have + ")");
      }
      l.at[k] = i;
    }
    l.mapped[l.at[k]] = 1;
  }
}

// The layout from the first line (split into `f`).
Layout read_layout(const std::string& file, const ColumnMap& map, std::string_view line,
                   std::vector<std::string_view>& f) {
  Layout l;
  l.delim = separator_of(line);
  split(line, l.delim, f);
  l.width = f.size();
  l.header = has_header(map, f);
  if (l.header)
    for (const auto x : f) l.names.emplace_back(unquote(x));
  l.mapped.assign(l.width, 0);
  map_columns(file, map, l);
  l.have[1] = map.columns[4].has_value();
  l.have[2] = map.columns[7].has_value();
  return l;
}

// What a key's column is, for the report: "ax = -column 3" or "ax = 'acc_x'".
std::string column_text(const ColumnMap& map, std::size_t k) {
  const auto& c = *map.columns[k];
  const std::string n = c.number > 0 ? "column " + std::to_string(c.number)
                                     : "'" + c.name + "'";
  return std::string(ColumnMap::kKeys[k]) + " = " + (c.negate ? "-" : "") + n;
}

// The unit conversions: time divided by time_div into s, each sensor multiplied by its scale.
struct Conversion {
  double time_div = 1.0;
  double scale[3] = {1.0, 1.0, 1.0};
};

Conversion conversion_of(const ColumnMap& map) {
  Conversion c;
  // Divided (not multiplied by 1e-3...): 5 ms gives exactly the double of "0.005" s.
  c.time_div = map.time_unit == "ms" ? 1e3
               : map.time_unit == "us" ? 1e6
               : map.time_unit == "ns" ? 1e9
                                       : 1.0;
  c.scale[0] = map.acc_unit == "g" ? kStandardGravity : 1.0;
  c.scale[1] = map.gyro_unit == "deg/s" ? std::numbers::pi / 180.0 : 1.0;
  c.scale[2] = map.mag_unit == "nT"   ? 1e-3
               : map.mag_unit == "mT" ? 1e3
               : map.mag_unit == "G"  ? 100.0
                                      : 1.0;
  return c;
}

// What the columns say, for the report: units, conversions, sign flips, unused columns.
void describe_columns(const ColumnMap& map, const Layout& l, const Conversion& conv,
                      ReadReport& report) {
  const std::string* unit[3] = {&map.acc_unit, &map.gyro_unit, &map.mag_unit};
  for (int s = 0; s < 3; ++s) {
    if (!l.have[s]) continue;
    std::string u = std::string(kStreams[s]) + ": " + column_text(map, 1 + 3 * s) + ", " +
                    column_text(map, 2 + 3 * s) + ", " + column_text(map, 3 + 3 * s) + " in " +
                    *unit[s];
    if (conv.scale[s] != 1.0) {
      u += " -> " + std::string(kTarget[s]) + " (x " + fmt(conv.scale[s]) + ")";
      report.notes.push_back(std::string(kStreams[s]) + ": " + *unit[s] + " -> " + kTarget[s]);
    }
    report.units.push_back(u + "; axes as mapped, taken as the Android device frame");
  }
  for (std::size_t k = 1; k < map.columns.size(); ++k)
    if (map.columns[k] && map.columns[k]->negate)
      report.notes.push_back(column_text(map, k) + ": sign flipped");
  std::string unused;
  for (std::size_t i = 0; i < l.width; ++i)
    if (!l.mapped[i])
      unused += (unused.empty() ? "" : ", ") +
                (l.header ? "'" + l.names[i] + "'" : "column " + std::to_string(i + 1));
  if (!unused.empty()) report.ignored.push_back("columns not in --columns: " + unused);
  if (l.delim != ',')
    report.notes.push_back(std::string("fields separated by ") + (l.delim == ';' ? "semicolons" : "tabs") +
                           ": numbers read with a decimal point or a decimal comma");
}

// The data rows into a trace. A row holds a sample of every sensor whose three fields are not
// all empty (a file may interleave sensors, leaving the others' cells empty).
class RowReader {
 public:
  RowReader(LineReader& r, const std::string& file, const ColumnMap& map, const Layout& l,
            const Conversion& conv, const RowPolicy& rows, Trace& trace)
      : r_(r), file_(file), map_(map), l_(l), conv_(conv),
        row_log_(rows.summary, streams_of(l), file, rows.strict),
        out_{&trace.accelerometer, &trace.gyroscope, &trace.magnetometer} {
    for (int s = 0; s < 3; ++s)
      if (l.have[s]) logs_[static_cast<std::size_t>(s)].emplace(rows.summary, kStreams[s], file, rows.strict);
  }

  // Every row from the current line (the first line, already split into `f`) on; returns the
  // number of data rows.
  std::size_t read(std::string_view line, std::vector<std::string_view>& f) {
    std::size_t data_rows = 0;
    bool first = true;
    while (first || r_.next(line)) {
      const bool is_first_line = first;
      first = false;
      if (is_first_line && l_.header) continue;
      if (trim(line).empty()) {
        blank_lines_.push_back(r_.line());
        continue;
      }
      for (const std::size_t b : blank_lines_)
        row_log_.reject(detail::RowError(file_, b, "blank line", "empty line in the middle of the data"));
      blank_lines_.clear();
      ++data_rows;
      if (!is_first_line) split(line, l_.delim, f);
      double t = 0.0;
      try {
        t = row_time(f);
      } catch (const detail::RowError& e) {
        row_log_.reject(e, r_.unterminated());
        continue;
      }
      for (int s = 0; s < 3; ++s)
        if (l_.have[s]) row_sample(f, s, t);
    }
    return data_rows;
  }

  [[nodiscard]] bool t0_integer() const { return t0_integer_; }
  [[nodiscard]] std::int64_t t0_int() const { return t0_int_; }
  [[nodiscard]] double t0() const { return t0_; }

 private:
  static std::vector<std::string> streams_of(const Layout& l) {
    std::vector<std::string> streams;
    for (int s = 0; s < 3; ++s)
      if (l.have[s]) streams.emplace_back(kStreams[s]);
    return streams;
  }

  // A number of the current row; a decimal comma is a decimal point when fields are not
  // comma-separated.
  double number(const std::vector<std::string_view>& f, std::size_t k) {
    std::string_view x = unquote(f[l_.at[k]]);
    if (l_.delim != ',' && x.find(',') != std::string_view::npos) {
      buf_.assign(x);
      for (char& c : buf_)
        if (c == ',') c = '.';
      x = buf_;
    }
    const auto& c = *map_.columns[k];
    const std::string what = c.number > 0 ? "column " + std::to_string(c.number) + " (" + ColumnMap::kKeys[k] + ")"
                                          : "column '" + c.name + "' (" + ColumnMap::kKeys[k] + ")";
    return r_.number(x, what);
  }

  // s, the row's time relative to the first row's; throws detail::RowError.
  double row_time(const std::vector<std::string_view>& f) {
    const std::size_t width = l_.width;
    if (f.size() != width)
      r_.fail("wrong field count", "expected " + std::to_string(width) + " fields, found " +
                                       std::to_string(f.size()) +
                                       (l_.delim == ',' && f.size() > width
                                            ? " (decimal commas? numbers need a decimal point)"
                                            : ""));
    // Integer times (unix ms, ns...) are kept exact relative to the first row's.
    const std::string_view tf = unquote(f[l_.at[0]]);
    std::int64_t ti = 0;
    const auto [ptr, ec] = std::from_chars(tf.data(), tf.data() + tf.size(), ti);
    const bool integer = ec == std::errc{} && ptr == tf.data() + tf.size() && !tf.empty();
    const double traw = integer ? static_cast<double>(ti) : number(f, 0);
    if (!t0_set_) {
      t0_set_ = true;
      t0_integer_ = integer;
      t0_int_ = ti;
      t0_ = traw;
    }
    const double t = (integer && t0_integer_ ? int_diff(ti, t0_int_) : traw - t0_) / conv_.time_div;
    // two finite times can be too far apart to subtract (1e308 after -1e308)
    if (!std::isfinite(t))
      r_.fail("number out of range", "time " + std::string(tf) + " is out of range relative to the first row's (" +
                                         fmt(t0_, 12) + ")");
    return t;
  }

  // Sensor s's sample of the row at time t (s), if its fields are not all empty.
  void row_sample(const std::vector<std::string_view>& f, int s, double t) {
    const std::size_t k = static_cast<std::size_t>(1 + 3 * s);
    const int empty = static_cast<int>(unquote(f[l_.at[k]]).empty()) +
                      static_cast<int>(unquote(f[l_.at[k + 1]]).empty()) +
                      static_cast<int>(unquote(f[l_.at[k + 2]]).empty());
    if (empty == 3) return;  // no sample of this sensor in this row
    try {
      Vec3 v(number(f, k), number(f, k + 1), number(f, k + 2));
      for (int a = 0; a < 3; ++a)
        if (map_.columns[k + static_cast<std::size_t>(a)]->negate) v[a] = -v[a];
      v *= conv_.scale[s];
      // a finite number can overflow in the unit conversion (1e308 g)
      if (!v.allFinite())
        r_.fail("number out of range", std::string(kStreams[s]) + ": a value is out of range once converted to " +
                                           kTarget[s]);
      if (any_[s] && t <= last_t_[s]) {
        const std::string times = "t = " + fmt(t, 10) + " after t = " + fmt(last_t_[s], 10);
        if (t == last_t_[s])
          r_.fail("duplicated timestamp", "duplicated timestamp: " + times + " (the first is kept)");
        r_.fail("time goes backwards", "time goes backwards: " + times);
      }
      out_[s]->push_back({static_cast<SensorKind>(s), t, v});
      last_t_[s] = t;
      any_[s] = true;
      logs_[static_cast<std::size_t>(s)]->used();
    } catch (const detail::RowError& e) {
      logs_[static_cast<std::size_t>(s)]->reject(e, r_.unterminated());
    }
  }

  LineReader& r_;
  const std::string& file_;
  const ColumnMap& map_;
  const Layout& l_;
  const Conversion& conv_;
  detail::RowLog row_log_;  // a row's time and field count (every mapped sensor's stream)
  std::array<std::optional<detail::RowLog>, 3> logs_;  // each sensor's samples
  std::vector<SensorSample>* out_[3];
  double last_t_[3] = {0.0, 0.0, 0.0};
  bool any_[3] = {false, false, false};
  bool t0_set_ = false, t0_integer_ = false;
  std::int64_t t0_int_ = 0;
  double t0_ = 0.0;
  std::vector<std::size_t> blank_lines_;
  std::string buf_;
};

}  // namespace

Trace read_generic_csv(const std::string& file, const ColumnMap& map, ReadReport& report,
                       const RowPolicy& rows) {
  LineReader r = LineReader::open(file);
  report.files.push_back(file);
  std::string_view line;
  if (!r.next(line)) throw InputError(file, 0, "empty file");
  if (trim(line).empty()) throw InputError(file, 1, "the first line is empty: expected a header or data");
  std::vector<std::string_view> f;
  const Layout layout = read_layout(file, map, line, f);
  const Conversion conv = conversion_of(map);
  describe_columns(map, layout, conv, report);

  Trace trace;
  trace.path = file;
  RowReader rows_in(r, file, map, layout, conv, rows, trace);
  const std::size_t data_rows = rows_in.read(line, f);
  if (data_rows == 0) throw InputError(file, 0, "no data rows (header only)");
  if (trace.accelerometer.empty())
    throw InputError(file, 0, "no accelerometer sample: every row's " + column_text(map, 1) + ", " +
                                  column_text(map, 2) + ", " + column_text(map, 3) + " was empty or rejected");
  // The clock starts at the first sensor sample.
  const double first_t = first_sensor_time(trace);
  shift_time(trace, first_t, file);
  const auto& tc = *map.columns[0];
  report.clock = (tc.number > 0 ? "column " + std::to_string(tc.number) : "column '" + tc.name + "'") +
                 " in " + map.time_unit + ", minus the first row's" +
                 (rows_in.t0_integer() ? " (" + std::to_string(rows_in.t0_int()) + " " + map.time_unit + ")"
                                       : " (" + fmt(rows_in.t0(), 12) + " " + map.time_unit + ")") +
                 ", in s";
  if (std::abs(first_t) > 0.0)
    report.clock += "; shifted by " + fmt(first_t) + " s so that the first sensor sample is at 0";
  trace.meta.trace = std::filesystem::path(file).stem().string();
  return trace;
}

}  // namespace readers
}  // namespace walkcompass::io
