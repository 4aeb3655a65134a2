// walkcompass — phyphox CSV exports: one CSV per sensor in a folder, or "Raw Data.csv"
// (docs/formats.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <string>

#include "common.hpp"

namespace walkcompass::io::readers {

namespace fs = std::filesystem;

namespace {

/// What one phyphox column is: "Acceleration x (m/s^2)" -> quantity "acceleration", axis 'x',
/// unit "m/s^2".
struct Column {
  std::string quantity;
  char axis = 0;  // 'x', 'y', 'z' or 0
  std::string unit;
};

Column parse_column(const std::string& name) {
  Column c;
  std::string base = name;
  const std::size_t open = name.rfind('(');
  const std::size_t close = name.rfind(')');
  if (open != std::string::npos && close != std::string::npos && close > open) {
    c.unit = std::string(trim(std::string_view(name).substr(open + 1, close - open - 1)));
    base = std::string(trim(std::string_view(name).substr(0, open)));
  }
  if (base.size() >= 2 && base[base.size() - 2] == ' ') {
    const char a = base.back();
    if (a == 'x' || a == 'y' || a == 'z' || a == 'X' || a == 'Y' || a == 'Z') {
      c.axis = static_cast<char>(a | 0x20);
      base = std::string(trim(std::string_view(base).substr(0, base.size() - 2)));
    }
  }
  c.quantity = lower(base);
  return c;
}

enum class Quantity { accel_g, linear, gyro, mag, other };

Quantity classify(const std::string& q) {
  if (q == "acceleration" || q == "acceleration with g" || q == "accelerometer") return Quantity::accel_g;
  if (q == "linear acceleration" || q == "acceleration without g") return Quantity::linear;
  if (q == "gyroscope" || q == "rotation rate" || q == "gyroscope rotation rate") return Quantity::gyro;
  if (q == "magnetic field" || q == "magnetometer") return Quantity::mag;
  return Quantity::other;
}

/// Factor to the walkcompass unit, nullopt when the unit is not one we know for that quantity.
std::optional<double> unit_scale(Quantity q, const std::string& unit) {
  switch (q) {
    case Quantity::accel_g:
    case Quantity::linear:
      if (unit == "m/s^2" || unit == "m/s\xC2\xB2" || unit == "m/s2") return 1.0;
      if (unit == "g") return kStandardGravity;
      return std::nullopt;
    case Quantity::gyro:
      if (unit == "rad/s") return 1.0;
      if (unit == "deg/s" || unit == "\xC2\xB0/s") return std::numbers::pi / 180.0;
      return std::nullopt;
    case Quantity::mag:
      if (unit == "\xC2\xB5T" || unit == "\xCE\xBCT" || unit == "uT") return 1.0;
      if (unit == "mT") return 1000.0;
      if (unit == "nT") return 0.001;
      return std::nullopt;
    case Quantity::other:
      break;
  }
  return std::nullopt;
}

const char* kind_name(Quantity q) {
  switch (q) {
    case Quantity::accel_g: return "accelerometer";
    case Quantity::linear: return "linear acceleration";
    case Quantity::gyro: return "gyroscope";
    case Quantity::mag: return "magnetometer";
    case Quantity::other: break;
  }
  return "other";
}

/// The x, y, z series of every known sensor in one phyphox CSV.
struct Series {
  Quantity q;
  std::string unit;
  std::vector<SensorSample> samples;
};

std::vector<Series> read_phyphox_csv(const std::string& path, ReadReport& report,
                                     const RowPolicy& rows) {
  // phyphox exports "CSV (Comma, decimal point)", "CSV (Tabulator, ...)" and "CSV (Semicolon,
  // ...)", the last two with a decimal point or comma: the separator is the header's.
  const std::string head = first_line(path);
  char delim = ',';
  if (head.find(',') == std::string::npos) {
    if (head.find(';') != std::string::npos) delim = ';';
    else if (head.find('\t') != std::string::npos) delim = '\t';
  }
  if (delim != ',')
    report.notes.push_back(fs::path(path).filename().string() + ": separated by " +
                           (delim == ';' ? "semicolons" : "tabs") +
                           ": numbers read with a decimal point or a decimal comma");
  std::vector<std::string> cols;
  detail::CsvReader r = open_csv(path, cols, delim);
  if (cols.empty() || cols[0] != "Time (s)")
    r.fail("header column 1: expected \"Time (s)\", found '" + (cols.empty() ? "" : cols[0]) + "'");
  struct Group {
    std::size_t ix = 0, iy = 0, iz = 0;
    int have = 0;
    std::string unit;
  };
  std::map<Quantity, Group> groups;
  for (std::size_t i = 1; i < cols.size(); ++i) {
    const Column c = parse_column(cols[i]);
    const Quantity q = classify(c.quantity);
    if (q == Quantity::other || c.axis == 0) continue;
    if (!unit_scale(q, c.unit))
      r.fail("header column " + std::to_string(i + 1) + ": unknown unit '" + c.unit + "' for " +
             kind_name(q));
    Group& g = groups[q];
    g.unit = c.unit;
    if (c.axis == 'x') g.ix = i, g.have |= 1;
    if (c.axis == 'y') g.iy = i, g.have |= 2;
    if (c.axis == 'z') g.iz = i, g.have |= 4;
  }
  std::vector<Series> out;
  std::vector<Quantity> order;
  for (const auto& [q, g] : groups) {
    if (g.have != 7) continue;
    out.push_back({q, g.unit, {}});
    order.push_back(q);
  }
  if (out.empty())
    r.fail("no x, y, z columns of an accelerometer, gyroscope or magnetometer in the header");
  const std::size_t hint = r.remaining_rows_hint();
  for (auto& s : out) s.samples.reserve(hint);
  std::vector<std::string> names;
  for (const Quantity q : order) names.emplace_back(kind_name(q));
  detail::RowLog log(rows.summary, names, path, rows.strict);
  r.set_log(&log);
  SensorSample row[8];
  while (r.next_row()) {
    try {
      const double t = r.number(0);
      for (std::size_t k = 0; k < out.size(); ++k) {
        const Group& g = groups[order[k]];
        const double scale = *unit_scale(order[k], g.unit);
        const SensorKind kind = order[k] == Quantity::gyro  ? SensorKind::gyroscope
                                : order[k] == Quantity::mag ? SensorKind::magnetometer
                                                            : SensorKind::accelerometer;
        row[k] = {kind, t, Vec3(r.number(g.ix), r.number(g.iy), r.number(g.iz)) * scale};
      }
    } catch (const detail::RowError& e) {
      log.reject(e, r.unterminated());
      continue;
    }
    for (std::size_t k = 0; k < out.size(); ++k) out[k].samples.push_back(row[k]);
    log.used();
  }
  report.files.push_back(path);
  return out;
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

/// Puts the series into the trace; notes units. Returns true when there was linear acceleration.
void take(Trace& trace, std::vector<Series>& series, const std::string& file, ReadReport& report,
          bool& linear_only) {
  for (auto& s : series) {
    const std::string what = file_name(file) + ": " + kind_name(s.q) + ", " + s.unit;
    std::vector<SensorSample>* dst = nullptr;
    switch (s.q) {
      case Quantity::accel_g:
        dst = &trace.accelerometer;
        report.units.push_back(what + " with gravity, Android axes");
        linear_only = false;
        break;
      case Quantity::gyro:
        dst = &trace.gyroscope;
        report.units.push_back(what + ", Android axes");
        break;
      case Quantity::mag:
        dst = &trace.magnetometer;
        report.units.push_back(what + ", Android axes");
        break;
      case Quantity::linear:
        report.ignored.push_back(file_name(file) + ": linear acceleration (gravity removed): not used");
        continue;
      case Quantity::other:
        continue;
    }
    if (!dst->empty()) {
      report.ignored.push_back(file_name(file) + ": a second " + kind_name(s.q) + " series: not used");
      continue;
    }
    if (s.unit == "g") report.notes.push_back(std::string(kind_name(s.q)) + ": g -> m/s^2");
    if (s.unit == "deg/s" || s.unit == "\xC2\xB0/s") report.notes.push_back("gyroscope: deg/s -> rad/s");
    if (s.unit == "mT" || s.unit == "nT") report.notes.push_back("magnetometer: " + s.unit + " -> uT");
    *dst = std::move(s.samples);
  }
}

/// phyphox's meta/device.csv and meta/time.csv (newer versions), when present.
void read_phyphox_meta(const std::string& dir, Trace& trace, ReadReport& report) {
  const auto read_pairs = [&](const std::string& path) {
    std::vector<std::vector<std::string>> rows;
    if (!is_file(path)) return rows;
    LineReader r = LineReader::open(path);
    report.files.push_back(path);
    std::string_view line;
    std::vector<std::string_view> f;
    while (r.next(line)) {
      split(line, ',', f);
      std::vector<std::string> row;
      for (const auto x : f) row.emplace_back(unquote(x));
      rows.push_back(std::move(row));
    }
    return rows;
  };
  std::string brand, model;
  for (const auto& row : read_pairs(join(join(dir, "meta"), "device.csv"))) {
    if (row.size() < 2) continue;
    if (row[0] == "deviceModel") model = row[1];
    if (row[0] == "deviceBrand" || (row[0] == "deviceManufacturer" && brand.empty())) brand = row[1];
  }
  if (!model.empty() || !brand.empty()) {
    trace.meta.device = brand.empty() ? model : (model.empty() ? brand : brand + " " + model);
    trace.meta.os = lower(brand) == "apple" ? "ios" : "android";
  }
  for (const auto& row : read_pairs(join(join(dir, "meta"), "time.csv"))) {
    if (row.size() >= 3 && row[0] == "START") {
      double sys = 0.0;
      if (detail::parse_double(row[2], sys) && sys > 1e9) trace.meta.date_year = decimal_year(sys);
      break;
    }
  }
}

void read_location(const std::string& path, Trace& trace, ReadReport& report) {
  std::vector<std::string> cols;
  detail::CsvReader r = open_csv(path, cols);
  std::optional<std::size_t> ilat, ilon, iacc;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::string c = lower(cols[i]);
    if (c.rfind("latitude", 0) == 0) ilat = i;
    if (c.rfind("longitude", 0) == 0) ilon = i;
    if (c.rfind("horizontal accuracy", 0) == 0) iacc = i;
  }
  if (!ilat || !ilon) {
    report.ignored.push_back("Location.csv: no Latitude/Longitude columns: not used");
    return;
  }
  std::vector<double> lat, lon, lat_all, lon_all;
  while (r.next_row()) {
    const double la = r.number(*ilat);
    const double lo = r.number(*ilon);
    lat_all.push_back(la);
    lon_all.push_back(lo);
    if (!iacc || r.number(*iacc) <= 50.0) {
      lat.push_back(la);
      lon.push_back(lo);
    }
  }
  if (lat.empty()) {
    lat = lat_all;
    lon = lon_all;
  }
  report.files.push_back(path);
  if (lat.empty()) return;
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  trace.meta.location = GeoLocation{median(lat), median(lon), 0.0};
  report.notes.push_back("Location.csv: " + std::to_string(lat_all.size()) +
                         " GPS fixes -> meta location (median of fixes with horizontal accuracy "
                         "<= 50 m); no truth is made from them");
}

void finish(Trace& trace, const std::string& dir, const std::string& source, bool linear_only,
            ReadReport& report) {
  if (trace.accelerometer.empty()) {
    throw InputError(source, 0,
                     linear_only
                         ? "only linear acceleration (gravity removed): walkcompass needs the "
                           "accelerometer with gravity (phyphox 'Acceleration with g')"
                         : "no accelerometer (phyphox 'Acceleration with g' columns)");
  }
  sort_noting(trace.accelerometer, "accelerometer", report);
  sort_noting(trace.gyroscope, "gyroscope", report);
  sort_noting(trace.magnetometer, "magnetometer", report);
  read_phyphox_meta(dir, trace, report);
  trace.meta.trace = fs::path(dir).filename().string();
  if (trace.meta.trace.empty()) trace.meta.trace = fs::path(dir).parent_path().filename().string();
  report.clock = "phyphox experiment time (s since the experiment was started; shared by every "
                 "sensor), unchanged";
  report.notes.push_back("axes: phyphox uses the Android device frame and units on both Android "
                         "and iOS: no axis conversion");
}

}  // namespace

Trace read_phyphox(const std::string& path, ReadReport& report, const RowPolicy& rows) {
  Trace trace;
  trace.path = path;
  bool linear_only = false;
  bool any = false;
  for (const char* name : {"Accelerometer.csv", "Gyroscope.csv", "Magnetometer.csv",
                           "Linear Acceleration.csv"}) {
    const std::string file = join(path, name);
    if (!is_file(file)) continue;
    if (std::string(name) == "Linear Acceleration.csv") {
      if (!trace.accelerometer.empty()) {
        report.ignored.push_back("Linear Acceleration.csv: gravity removed: not used");
        continue;
      }
      linear_only = true;
      report.ignored.push_back("Linear Acceleration.csv: gravity removed: not used");
      any = true;
      continue;
    }
    auto series = read_phyphox_csv(file, report, rows);
    take(trace, series, file, report, linear_only);
    any = true;
  }
  if (!any) throw InputError(path, 0, "no phyphox sensor file (Accelerometer.csv, Gyroscope.csv, Magnetometer.csv)");
  const std::string loc = join(path, "Location.csv");
  if (is_file(loc)) read_location(loc, trace, report);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    const std::string n = e.path().filename().string();
    if (!e.is_regular_file() || e.path().extension() != ".csv") continue;
    if (n == "Accelerometer.csv" || n == "Gyroscope.csv" || n == "Magnetometer.csv" ||
        n == "Linear Acceleration.csv" || n == "Location.csv")
      continue;
    report.ignored.push_back(n + ": not used");
  }
  std::sort(report.ignored.begin(), report.ignored.end());
  finish(trace, path, path, linear_only, report);
  return trace;
}

Trace read_phyphox_raw(const std::string& path, ReadReport& report, const RowPolicy& rows) {
  const std::string file = is_dir(path) ? join(path, "Raw Data.csv") : path;
  const std::string dir = is_dir(path) ? path : fs::path(path).parent_path().string();
  Trace trace;
  trace.path = path;
  bool linear_only = true;
  auto series = read_phyphox_csv(file, report, rows);
  take(trace, series, file, report, linear_only);
  finish(trace, dir.empty() ? "." : dir, file, linear_only, report);
  return trace;
}

}  // namespace walkcompass::io::readers
