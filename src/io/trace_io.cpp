// walkcompass — reading and writing the walkcompass trace directory, format v1.
#include "walkcompass/io/trace_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "csv.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/output_file.hpp"
#include "sensor_check.hpp"
#include "walkcompass/geomag/wmm2025.hpp"

namespace walkcompass::io {

namespace fs = std::filesystem;
using detail::CsvReader;

namespace {

std::string join_path(const std::string& dir, const char* name) {
  return (fs::path(dir) / name).string();
}

bool regular_file_exists(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::vector<SensorSample> read_sensor(const std::string& path, SensorKind kind,
                                      InputSummary& summary, bool strict) {
  detail::SampleReader r(CsvReader::from_file(path), kind, summary, strict);
  std::vector<SensorSample> out;
  out.reserve(r.csv().remaining_rows_hint());
  SensorSample s;
  while (r.next(s)) out.push_back(s);
  return out;
}

/// Reads every row of `r` with `parse` (which throws RowError for a bad row); bad rows are
/// counted in `log` (or thrown when it is strict). Equal times are allowed (truth, steps).
template <class Row, class Parse>
std::vector<Row> read_rows(CsvReader& r, detail::RowLog& log, Parse parse) {
  r.set_log(&log);
  std::vector<Row> out;
  out.reserve(r.remaining_rows_hint());
  double last_t = 0.0;
  bool have_last = false;
  while (r.next_row()) {
    Row row{};
    double t = 0.0;
    try {
      parse(row, t);
      detail::check_time_order(r, t, last_t, have_last, /*allow_equal=*/true);
    } catch (const detail::RowError& e) {
      log.reject(e, r.unterminated());
      continue;
    }
    last_t = t;
    have_last = true;
    log.used();
    out.push_back(row);
  }
  return out;
}

// Truth that cannot be true is rejected like any bad row (named by file and line, counted):
// headings outside [0, 360] degrees, a local direction that is not a unit vector (FORMAT.md:
// "unit, horizontal"; |length - 1| above kTruthUnitTolerance).
constexpr double kTruthUnitTolerance = 0.01;

std::string truth_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::vector<TruthRow> read_truth(const std::string& path, InputSummary& summary, bool strict) {
  CsvReader r = CsvReader::from_file(path);
  const std::size_t n = r.read_header(
      {"t", "walk_heading_deg", "valid", "local_x", "local_y", "local_z", "device_heading_deg"},
      {3, 6, 7});
  detail::RowLog log(summary, "truth", path, strict);
  return read_rows<TruthRow>(r, log, [&](TruthRow& row, double& t) {
    row.t = t = r.number(0);
    row.walk_heading_deg = r.number(1);
    if (!(row.walk_heading_deg >= 0.0 && row.walk_heading_deg <= 360.0)) {
      r.fail_row("implausible truth", "walk_heading_deg must be in [0, 360] degrees, found " +
                                          truth_number(row.walk_heading_deg));
    }
    const std::string_view valid = r.field(2);
    if (valid == "1") {
      row.valid = true;
    } else if (valid == "0") {
      row.valid = false;
    } else {
      r.fail_row("bad value", "column 'valid' must be 0 or 1, found '" + std::string(valid) + "'");
    }
    if (n >= 6) {
      // The three local_* fields are either all empty (no local truth at this row) or all set.
      const bool any = !r.field_empty(3) || !r.field_empty(4) || !r.field_empty(5);
      if (any) row.local = Vec3(r.number(3), r.number(4), r.number(5));
      if (row.local && !(std::abs(row.local->norm() - 1.0) <= kTruthUnitTolerance)) {
        r.fail_row("implausible truth",
                   "local_x,local_y,local_z must be a unit vector (length 1 +- " +
                       truth_number(kTruthUnitTolerance) + "), found length " +
                       truth_number(row.local->norm()));
      }
    }
    if (n >= 7 && !r.field_empty(6)) row.device_heading_deg = r.number(6);
    if (row.device_heading_deg && !(*row.device_heading_deg >= 0.0 && *row.device_heading_deg <= 360.0)) {
      r.fail_row("implausible truth", "device_heading_deg must be in [0, 360] degrees, found " +
                                          truth_number(*row.device_heading_deg));
    }
  });
}

std::vector<double> read_steps(const std::string& path, InputSummary& summary, bool strict) {
  CsvReader r = CsvReader::from_file(path);
  r.read_header({"t"}, {1});
  detail::RowLog log(summary, "steps", path, strict);
  return read_rows<double>(r, log, [&](double& row, double& t) { row = t = r.number(0); });
}

// ---- meta.json ------------------------------------------------------------------------------

std::size_t line_of_offset(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<std::size_t>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

TraceMeta parse_meta(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, "cannot open file");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);  // skips a UTF-8 BOM
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t line = e.byte > 0 ? line_of_offset(text, e.byte - 1) : 0;
    throw InputError(path, line, std::string("malformed JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range: a number beyond double
    throw InputError(path, 0, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, 0, "malformed meta.json: expected a JSON object");

  const auto bad = [&path](const std::string& key, const char* want) {
    return InputError(path, 0, "field '" + key + "' must be " + want);
  };
  const auto get_string = [&](const char* key, std::string& dst) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) return;
    if (!it->is_string()) throw bad(key, "a string");
    dst = it->get<std::string>();
  };
  const auto get_number = [&](const nlohmann::json& obj, const std::string& key,
                              std::optional<double>& dst) {
    const auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) return;
    if (!it->is_number()) throw bad(key, "a number");
    dst = it->get<double>();
  };

  TraceMeta m;
  get_string("dataset", m.dataset);
  get_string("trace", m.trace);
  get_string("device", m.device);
  get_string("os", m.os);
  get_string("placement", m.placement_label);
  m.placement = placement_from_string(m.placement_label);
  get_string("placement_detail", m.placement_detail);
  get_string("environment", m.environment);
  get_string("truth", m.truth_kind);
  get_string("licence", m.licence);
  get_string("notes", m.notes);
  if (const auto it = j.find("magnetic_disturbance"); it != j.end() && !it->is_null()) {
    if (!it->is_boolean()) throw bad("magnetic_disturbance", "true, false or null");
    m.magnetic_disturbance = it->get<bool>();
  }
  // The site policy (docs/bad-input.md, "Site"): impossible values are refused naming the field.
  const auto check_range = [&path](const char* key, const std::optional<double>& v, double lo,
                                   double hi, const char* want) {
    if (!v || (*v >= lo && *v <= hi)) return;
    char value[32];
    std::snprintf(value, sizeof value, "%g", *v);
    throw InputError(path, 0, std::string("field '") + key + "' is " + value + ": must be " + want);
  };
  get_number(j, "date", m.date_year);
  check_range("date", m.date_year, kSiteYearMin, kSiteYearMax,
              "a decimal year between 1900 and 2100 (e.g. 2025.5)");
  if (const auto it = j.find("location"); it != j.end() && !it->is_null()) {
    if (!it->is_object()) throw bad("location", "an object {\"lat\", \"lon\", \"alt_m\"}");
    std::optional<double> lat;
    std::optional<double> lon;
    std::optional<double> alt;
    get_number(*it, "lat", lat);
    get_number(*it, "lon", lon);
    get_number(*it, "alt_m", alt);
    if (!lat || !lon) throw bad("location", "an object with numbers \"lat\" and \"lon\"");
    check_range("location.lat", lat, -90.0, 90.0, "degrees north, -90 to 90");
    check_range("location.lon", lon, -180.0, 360.0, "degrees east, -180 to 360");
    check_range("location.alt_m", alt, kSiteAltMinM, kSiteAltMaxM,
                "metres above the WGS-84 ellipsoid, -1000 to 850000 (the magnetic model's range)");
    m.location = GeoLocation{*lat, *lon, alt.value_or(0.0)};
  }
  return m;
}

// ---- writing --------------------------------------------------------------------------------

/// Significant digits of the sensor and truth values written (%.10g: far below any sensor's
/// resolution, and files stay small).
constexpr int kValueDigits = 10;

// Every file of a trace goes to its temporary file first; the set renames them all at the end
// (a failed write leaves the directory as it was).
void write_file(OutputSet& set, const std::string& path, const std::string& content) {
  set.add(path).write(content.data(), static_cast<std::streamsize>(content.size()));
}

void remove_stale(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

void write_sensor(OutputSet& set, const std::string& path, const std::vector<SensorSample>& samples) {
  std::string s;
  s.reserve(samples.size() * 48 + 16);
  s += "t,x,y,z\n";
  for (const auto& x : samples) {
    detail::append_fixed(s, x.t, 6);
    for (int k = 0; k < 3; ++k) {
      s += ',';
      detail::append_general(s, x.v[k], kValueDigits);
    }
    s += '\n';
  }
  write_file(set, path, s);
}

void write_truth(OutputSet& set, const std::string& path, const std::vector<TruthRow>& rows) {
  const bool dev = std::any_of(rows.begin(), rows.end(),
                               [](const TruthRow& r) { return r.device_heading_deg.has_value(); });
  const bool local =
      dev || std::any_of(rows.begin(), rows.end(), [](const TruthRow& r) { return r.local.has_value(); });
  std::string s = "t,walk_heading_deg,valid";
  if (local) s += ",local_x,local_y,local_z";
  if (dev) s += ",device_heading_deg";
  s += '\n';
  for (const auto& r : rows) {
    detail::append_fixed(s, r.t, 6);
    s += ',';
    detail::append_general(s, r.walk_heading_deg, kValueDigits);
    s += r.valid ? ",1" : ",0";
    if (local) {
      for (int k = 0; k < 3; ++k) {
        s += ',';
        if (r.local) detail::append_general(s, (*r.local)[k], kValueDigits);
      }
    }
    if (dev) {
      s += ',';
      if (r.device_heading_deg) detail::append_general(s, *r.device_heading_deg, kValueDigits);
    }
    s += '\n';
  }
  write_file(set, path, s);
}

void write_steps(OutputSet& set, const std::string& path, const std::vector<double>& steps) {
  std::string s = "t\n";
  for (const double t : steps) {
    detail::append_fixed(s, t, 6);
    s += '\n';
  }
  write_file(set, path, s);
}

nlohmann::json meta_to_json(const TraceMeta& m) {
  nlohmann::json j = nlohmann::json::object();
  const auto put = [&j](const char* key, const std::string& v) {
    if (!v.empty()) j[key] = v;
  };
  put("dataset", m.dataset);
  put("trace", m.trace);
  put("licence", m.licence);
  put("device", m.device);
  put("os", m.os);
  if (!m.placement_label.empty()) {
    j["placement"] = m.placement_label;
  } else if (m.placement != Placement::unknown) {
    j["placement"] = std::string(to_string(m.placement));
  }
  put("placement_detail", m.placement_detail);
  if (m.magnetic_disturbance) {
    j["magnetic_disturbance"] = *m.magnetic_disturbance;
  } else {
    j["magnetic_disturbance"] = nullptr;
  }
  put("environment", m.environment);
  if (m.location) {
    j["location"] = {{"lat", m.location->lat_deg},
                     {"lon", m.location->lon_deg},
                     {"alt_m", m.location->alt_m}};
  }
  if (m.date_year) j["date"] = *m.date_year;
  put("truth", m.truth_kind);
  put("notes", m.notes);
  return j;
}

}  // namespace

// ---- public API -----------------------------------------------------------------------------

// "header only" or "every row rejected".
std::string no_accelerometer_rows(const InputSummary& summary) {
  const StreamSummary* s = summary.find("accelerometer");
  if (s == nullptr || s->read == 0)
    return "no data rows (header only): accelerometer.csv needs at least one sample";
  return "no usable data rows: all " + std::to_string(s->read) +
         " rows of accelerometer.csv were rejected (first: line " +
         std::to_string(s->reasons.front().lines.front()) + ": " + s->reasons.front().example + ")";
}

// The trace directory exists and has accelerometer.csv; returns that file's path.
std::string checked_accelerometer_path(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError(dir, 0, "no such trace directory");
  if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "not a directory (expected a trace directory)");
  std::string acc = join_path(dir, "accelerometer.csv");
  if (!regular_file_exists(acc)) {
    throw InputError(acc, 0, "missing file: every trace needs accelerometer.csv");
  }
  return acc;
}

StreamCounts stream_samples(const std::string& dir,
                            const std::function<void(const SensorSample&)>& on_sample,
                            const ReadOptions& options) {
  InputSummary local;
  InputSummary& summary = options.summary != nullptr ? *options.summary : local;
  summary.clear();
  const std::string acc = checked_accelerometer_path(dir);
  // One reader per sensor file, each one sample ahead; the earliest goes next (ties: accel,
  // gyroscope, magnetometer, as merged_samples). Memory: three read blocks, whatever the length.
  struct Source {
    std::optional<detail::SampleReader> reader;
    SensorSample next;
    bool has = false;
  };
  Source src[3];
  const char* names[3] = {"accelerometer.csv", "gyroscope.csv", "magnetometer.csv"};
  const SensorKind kinds[3] = {SensorKind::accelerometer, SensorKind::gyroscope,
                               SensorKind::magnetometer};
  for (int k = 0; k < 3; ++k) {
    const std::string p = join_path(dir, names[k]);
    if (k > 0 && !regular_file_exists(p)) continue;
    src[k].reader.emplace(CsvReader::from_file(p), kinds[k], summary, options.strict);
    src[k].has = src[k].reader->next(src[k].next);
  }
  if (!src[0].has) throw InputError(acc, 0, no_accelerometer_rows(summary));
  std::optional<detail::SensorCheck> checks[3];
  for (int k = 0; k < 3; ++k)
    if (src[k].reader) checks[k].emplace(kinds[k], summary.gap_s);
  StreamCounts counts;
  counts.has_gyroscope = src[1].reader.has_value();
  counts.has_magnetometer = src[2].reader.has_value();
  for (;;) {
    int best = -1;
    for (int k = 0; k < 3; ++k)
      if (src[k].has && (best < 0 || src[k].next.t < src[best].next.t)) best = k;
    if (best < 0) break;
    on_sample(src[best].next);
    checks[best]->add(src[best].next.t, src[best].next.v);
    ++counts.samples[best];
    src[best].has = src[best].reader->next(src[best].next);
  }
  for (auto& c : checks)
    if (c) c->finish(summary);
  return counts;
}

Trace read_trace(const std::string& dir, const ReadOptions& options) {
  InputSummary local;
  InputSummary& summary = options.summary != nullptr ? *options.summary : local;
  summary.clear();
  const bool strict = options.strict;
  const std::string acc = checked_accelerometer_path(dir);
  Trace t;
  t.path = dir;
  t.meta = read_meta(dir);
  t.accelerometer = read_sensor(acc, SensorKind::accelerometer, summary, strict);
  if (t.accelerometer.empty()) {
    throw InputError(acc, 0, no_accelerometer_rows(summary));
  }
  if (const std::string p = join_path(dir, "gyroscope.csv"); regular_file_exists(p)) {
    t.gyroscope = read_sensor(p, SensorKind::gyroscope, summary, strict);
  }
  if (const std::string p = join_path(dir, "magnetometer.csv"); regular_file_exists(p)) {
    t.magnetometer = read_sensor(p, SensorKind::magnetometer, summary, strict);
  }
  if (const std::string p = join_path(dir, "truth.csv"); regular_file_exists(p)) {
    t.truth = read_truth(p, summary, strict);
    t.has_truth = true;
  }
  if (const std::string p = join_path(dir, "steps.csv"); regular_file_exists(p)) {
    t.steps = read_steps(p, summary, strict);
    t.has_steps = true;
  }
  detail::check_trace(t, summary);
  return t;
}

TraceMeta read_meta_file(const std::string& path) { return parse_meta(path); }

TraceMeta read_meta(const std::string& dir) {
  const std::string p = join_path(dir, "meta.json");
  if (!regular_file_exists(p)) return {};
  return parse_meta(p);
}

bool is_trace_dir(const std::string& dir) {
  return regular_file_exists(join_path(dir, "accelerometer.csv"));
}

namespace {
std::string normal_path(const fs::path& p) {
  fs::path n = p.lexically_normal();
  if (!n.has_filename() && n.has_parent_path() && n != n.root_path()) n = n.parent_path();
  return n.string();
}
}  // namespace

std::vector<std::string> find_traces(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root, 0, "no such directory");
  std::vector<std::string> out;
  if (is_trace_dir(root)) out.push_back(normal_path(root));
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  if (ec) throw InputError(root, 0, "cannot list directory: " + ec.message());
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) throw InputError(root, 0, "cannot list directory: " + ec.message());
    std::error_code ec2;
    if (it->is_directory(ec2) && is_trace_dir(it->path().string())) {
      out.push_back(normal_path(it->path()));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void write_trace(const Trace& trace, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create directory: " + ec.message());
  OutputSet set;
  std::vector<std::string> stale;  // an absent file means "no such sensor": removed at the end
  write_sensor(set, join_path(dir, "accelerometer.csv"), trace.accelerometer);
  if (!trace.gyroscope.empty()) {
    write_sensor(set, join_path(dir, "gyroscope.csv"), trace.gyroscope);
  } else {
    stale.push_back(join_path(dir, "gyroscope.csv"));
  }
  if (!trace.magnetometer.empty()) {
    write_sensor(set, join_path(dir, "magnetometer.csv"), trace.magnetometer);
  } else {
    stale.push_back(join_path(dir, "magnetometer.csv"));
  }
  if (trace.has_truth) {
    write_truth(set, join_path(dir, "truth.csv"), trace.truth);
  } else {
    stale.push_back(join_path(dir, "truth.csv"));
  }
  if (trace.has_steps) {
    write_steps(set, join_path(dir, "steps.csv"), trace.steps);
  } else {
    stale.push_back(join_path(dir, "steps.csv"));
  }
  write_file(set, join_path(dir, "meta.json"), meta_to_json(trace.meta).dump(2) + "\n");
  set.commit();
  for (const auto& p : stale) remove_stale(p);
}

void write_step_header(std::ostream& out) {
  out << kStepCsvHeader << ",north_x,north_y,north_z,north_source,step_period,impact,flags,local_sigma_deg\n";
}

void write_step_row(std::ostream& out, const StepEvent& e) {
  std::string s;
  s.reserve(128);
  detail::append_fixed(s, e.t, 4);
  s += ',';
  s += std::to_string(e.step);
  s += ',';
  s.append(to_string(e.leg));
  s += ',';
  s.append(to_string(e.placement));
  for (int k = 0; k < 3; ++k) {
    s += ',';
    if (e.local) detail::append_fixed(s, (*e.local)[k], 5);
  }
  for (const auto& v : {e.heading_deg, e.heading_sigma_deg, e.compass_heading_deg}) {
    s += ',';
    if (v) detail::append_fixed(s, *v, 3);
  }
  for (int k = 0; k < 3; ++k) {
    s += ',';
    if (e.north_device) detail::append_fixed(s, (*e.north_device)[k], 5);
  }
  s += ',';
  s.append(e.north_source);
  s += ',';
  detail::append_fixed(s, e.step_period, 4);
  s += ',';
  detail::append_fixed(s, e.impact, 4);
  s += ',';
  s += std::to_string(e.flags);
  s += ',';
  if (e.local_sigma_deg) detail::append_fixed(s, *e.local_sigma_deg, 2);
  s += '\n';
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::optional<std::string> site_date_warning(double year) {
  const geomag::MagneticModel& model = geomag::wmm2025();
  if (model.valid_at(year)) return std::nullopt;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "date %.3f is outside the validity of %s (%.1f to %.1f): its secular variation is "
                "extrapolated, the declination may be off by a degree or more",
                year, model.name().c_str(), model.valid_from_year(), model.valid_until_year());
  return std::string(buf);
}

}  // namespace walkcompass::io
