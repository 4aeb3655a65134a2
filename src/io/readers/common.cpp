// walkcompass — private helpers shared by the recording readers.
#include "common.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <optional>
#include <system_error>

#include "../csv.hpp"

namespace walkcompass::io::readers {

namespace fs = std::filesystem;

LineReader LineReader::open(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, "cannot open file");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return from_string(path, std::move(text));
}

LineReader LineReader::from_string(std::string name, std::string text) {
  LineReader r;
  r.name_ = std::move(name);
  r.text_ = std::move(text);
  return r;
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t nl = text_.find('\n', pos_);
  const std::size_t end = nl == std::string::npos ? text_.size() : nl;
  line = std::string_view(text_).substr(pos_, end - pos_);
  pos_ = nl == std::string::npos ? text_.size() : nl + 1;
  unterminated_ = nl == std::string::npos;
  ++line_no_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line_no_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
  return true;
}

void LineReader::fail(const std::string& reason, const std::string& message) const {
  throw detail::RowError(name_, line_no_, reason, message);
}

double LineReader::number(std::string_view field, std::string_view what) const {
  double v = 0.0;
  if (detail::parse_double(field, v)) return v;
  std::string reason, message;
  detail::classify_bad_number(field, what, reason, message);
  fail(reason, message);
}

std::int64_t LineReader::integer(std::string_view field, std::string_view what) const {
  field = trim(field);
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec == std::errc{} && ptr == field.data() + field.size() && !field.empty()) return v;
  double d = 0.0;
  if (detail::parse_double(field, d)) {
    fail("malformed integer", "malformed integer '" + std::string(field.substr(0, 40)) + "' in " +
                                  std::string(what));
  }
  std::string reason, message;
  detail::classify_bad_number(field, what, reason, message);
  fail(reason, message);
}

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string_view unquote(std::string_view s) noexcept {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

void split(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    if (out.size() == detail::CsvReader::kMaxColumns) {  // memory bounded: the rest unsplit
      out.push_back(trim(line.substr(start)));
      return;
    }
    const std::size_t d = line.find(delim, start);
    if (d == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return;
    }
    out.push_back(trim(line.substr(start, d - start)));
    start = d + 1;
  }
}

void split_blanks(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    out.push_back(line.substr(start, i - start));
  }
}

detail::CsvReader open_csv(const std::string& path, std::vector<std::string>& columns,
                           char delim) {
  if (!is_file(path)) throw InputError(path, 0, "cannot open file");
  std::string head = first_line(path);
  if (const auto n = static_cast<std::size_t>(std::count(head.begin(), head.end(), delim)) + 1;
      n > detail::CsvReader::kMaxColumns)
    throw InputError(path, 1, "header: " + std::to_string(n) + " columns (more than " +
                                  std::to_string(detail::CsvReader::kMaxColumns) +
                                  "): not a CSV recording");
  std::vector<std::string_view> f;
  split(head, delim, f);
  std::vector<std::string> raw;
  columns.clear();
  for (const auto x : f) {
    raw.emplace_back(x);
    columns.emplace_back(unquote(x));
  }
  std::vector<std::string_view> views(raw.begin(), raw.end());
  detail::CsvReader r = detail::CsvReader::from_file(path);
  r.set_separator(delim, delim != ',');
  if (trim(head).empty()) throw InputError(path, 0, "empty file: expected a header line");
  r.read_header(views, {views.size()});
  return r;
}

std::string first_line(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {};
  std::string line;
  std::getline(f, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  return line;
}

bool is_file(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool is_dir(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

std::string join(const std::string& dir, std::string_view name) {
  return (fs::path(dir) / fs::path(std::string(name))).string();
}

std::string fmt(double v, int significant) {
  std::string s;
  detail::append_general(s, v, significant);
  return s;
}

std::size_t sort_by_time(std::vector<SensorSample>& v) {
  std::size_t out_of_order = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i].t < v[i - 1].t) ++out_of_order;
  }
  if (out_of_order > 0) {
    std::stable_sort(v.begin(), v.end(),
                     [](const SensorSample& a, const SensorSample& b) { return a.t < b.t; });
  }
  return out_of_order;
}

void sort_noting(std::vector<SensorSample>& v, std::string_view sensor, ReadReport& report) {
  const std::size_t n = sort_by_time(v);
  if (n > 0) {
    report.notes.push_back(std::string(sensor) + ": " + std::to_string(n) +
                           " samples were out of time order in the source and were sorted");
  }
}

void shift_time(Trace& trace, double t0, const std::string& file) {
  for (auto* v : {&trace.accelerometer, &trace.gyroscope, &trace.magnetometer}) {
    for (auto& s : *v) {
      const double t = s.t - t0;
      if (!std::isfinite(t))
        throw InputError(file, 0, "sensor times " + fmt(s.t) + " s and " + fmt(t0) +
                                      " s are too far apart to subtract: a timestamp is wrong");
      s.t = t;
    }
  }
  for (auto& r : trace.truth) r.t -= t0;
  for (auto& s : trace.steps) s -= t0;
}

double int_diff(std::int64_t a, std::int64_t b) noexcept {
  const auto ua = static_cast<std::uint64_t>(a), ub = static_cast<std::uint64_t>(b);
  return a >= b ? static_cast<double>(ua - ub) : -static_cast<double>(ub - ua);
}

double first_sensor_time(const Trace& trace) {
  bool any = false;
  double t0 = 0.0;
  for (const auto* v : {&trace.accelerometer, &trace.gyroscope, &trace.magnetometer}) {
    if (v->empty()) continue;
    t0 = any ? std::min(t0, v->front().t) : v->front().t;
    any = true;
  }
  return t0;
}

double last_sensor_time(const Trace& trace) {
  bool any = false;
  double t1 = 0.0;
  for (const auto* v : {&trace.accelerometer, &trace.gyroscope, &trace.magnetometer}) {
    if (v->empty()) continue;
    t1 = any ? std::max(t1, v->back().t) : v->back().t;
    any = true;
  }
  return t1;
}

Vec3 interpolate(const std::vector<SensorSample>& v, double t, std::size_t& hint) {
  if (t <= v.front().t) return v.front().v;
  if (t >= v.back().t) return v.back().v;
  if (hint >= v.size() || v[hint].t > t) hint = 0;
  while (hint + 1 < v.size() && v[hint + 1].t <= t) ++hint;
  const SensorSample& a = v[hint];
  const SensorSample& b = v[hint + 1];
  const double span = b.t - a.t;
  if (span <= 0.0) return a.v;
  const double w = (t - a.t) / span;
  return (1.0 - w) * a.v + w * b.v;
}

std::optional<double> decimal_year(double unix_s) {
  // years 1900 to 9999: beyond, the time is wrong (and far beyond, its cast to time_t undefined)
  if (!(unix_s >= kMinDateUnixS && unix_s < kMaxDateUnixS)) return std::nullopt;
  const auto secs = static_cast<std::time_t>(std::floor(unix_s));
  std::tm tm{};
  if (gmtime_r(&secs, &tm) == nullptr) return std::nullopt;
  const int year = tm.tm_year + 1900;
  const auto days_in = [](int y) { return (y % 4 == 0 && (y % 100 != 0 || y % 400 == 0)) ? 366 : 365; };
  const double day = tm.tm_yday + (tm.tm_hour * 3600.0 + tm.tm_min * 60.0 + tm.tm_sec) / 86400.0;
  return year + day / days_in(year);
}

void latlon_to_en(double lat, double lon, double lat0, double lon0, double& east, double& north) {
  constexpr double kEarthRadius = 6371008.8;  // m, mean radius
  constexpr double kDeg = std::numbers::pi / 180.0;
  north = (lat - lat0) * kDeg * kEarthRadius;
  east = (lon - lon0) * kDeg * kEarthRadius * std::cos(lat0 * kDeg);
}

void check_truth_span(const std::string& file, double t_end) {
  if (!(t_end <= kMaxTruthSpan))
    throw InputError(file, 0, "the sensor times span " + fmt(t_end) +
                                  " s, more than a day: a timestamp is wrong (no truth grid made)");
}

std::vector<TruthRow> truth_from_waypoints(std::vector<Waypoint> points, double t_end,
                                           const SegmentRule& rule) {
  std::stable_sort(points.begin(), points.end(),
                   [](const Waypoint& a, const Waypoint& b) { return a.t < b.t; });
  std::vector<TruthRow> rows;
  if (points.size() < 2 || t_end < 0.0) return rows;
  struct Segment {
    double t0, t1, heading;
    bool valid_segment;
  };
  std::vector<Segment> segs;
  double last_heading = 0.0;
  bool have_heading = false;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Waypoint& a = points[i - 1];
    const Waypoint& b = points[i];
    const double de = b.east_m - a.east_m;
    const double dn = b.north_m - a.north_m;
    const double len = std::hypot(de, dn);
    const double dur = b.t - a.t;
    Segment s{a.t, b.t, last_heading, false};
    if (len > 1e-6) {
      double h = std::atan2(de, dn) * 180.0 / std::numbers::pi;
      if (h < 0.0) h += 360.0;
      if (h >= 360.0) h -= 360.0;
      s.heading = h;
      if (!have_heading) {  // fill the earlier zero-length segments with the first heading
        for (auto& e : segs) e.heading = h;
      }
      last_heading = h;
      have_heading = true;
      s.valid_segment = !b.breaks && len >= rule.min_length_m && dur > 0.0 &&
                        len / dur >= rule.min_speed_mps;
    }
    segs.push_back(s);
  }
  const auto n = static_cast<std::size_t>(std::floor(t_end * 10.0 + 1e-6));
  rows.reserve(n + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / 10.0;
    while (k + 1 < segs.size() && t > segs[k].t1) ++k;
    const Segment& s = segs[k];
    TruthRow r;
    r.t = t;
    r.walk_heading_deg = s.heading;
    r.valid = s.valid_segment && t >= s.t0 + rule.after_start_s - 1e-9 &&
              t <= s.t1 - rule.before_end_s + 1e-9;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace walkcompass::io::readers
