// walkcompass — Microsoft Indoor Location Competition 2.0 logs (docs/formats.md).
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <filesystem>

#include "common.hpp"

namespace walkcompass::io::readers {

namespace {

// The log's lines as read, before the clock is set.
struct MsIlcLog {
  struct Raw {
    std::int64_t ms;
    SensorKind kind;
    Vec3 v;
  };
  std::vector<Raw> raw;
  struct RawWaypoint {
    std::int64_t ms;
    double x, y;
  };
  std::vector<RawWaypoint> waypoints;
  std::map<std::string, std::size_t> other;        // line TYPE -> lines not used
  std::map<std::string, std::string> header;       // "#" lines' key: value fields
  std::int64_t start_ms = 0;                       // unix ms of the first sensor sample
  bool have_start = false;
};

// The row logs of one file: one per sensor, the waypoints and the other lines.
struct MsIlcRowLogs {
  detail::RowLog sensors[3];
  detail::RowLog waypoints;
  detail::RowLog other;
  MsIlcRowLogs(const RowPolicy& rows, const std::string& file)
      : sensors{{rows.summary, "accelerometer", file, rows.strict},
                {rows.summary, "gyroscope", file, rows.strict},
                {rows.summary, "magnetometer", file, rows.strict}},
        waypoints(rows.summary, "waypoints", file, rows.strict),
        other(rows.summary, "other", file, rows.strict) {}
};

// A "#" line: tab-separated "key: value" fields into the header.
void parse_header_line(std::string_view line, std::vector<std::string_view>& f, MsIlcLog& log) {
  split(line.substr(1), '\t', f);
  for (const auto field : f) {
    const std::size_t colon = field.find(':');
    if (colon == std::string_view::npos) continue;
    log.header[std::string(trim(field.substr(0, colon)))] = std::string(trim(field.substr(colon + 1)));
  }
}

// One data line, split into `f`: a sensor sample, a waypoint or another TYPE (counted). Throws
// detail::RowError for a malformed line; `row_log` is the log it belongs to.
void parse_data_line(LineReader& r, const std::vector<std::string_view>& f, MsIlcRowLogs& logs,
                     detail::RowLog*& row_log, MsIlcLog& log) {
  if (f.size() < 2)
    r.fail("wrong field count", "expected 'unix_ms<TAB>TYPE<TAB>values...', found one field");
  const std::string_view type = f[1];
  SensorKind kind{};
  if (type == "TYPE_ACCELEROMETER") {
    kind = SensorKind::accelerometer;
  } else if (type == "TYPE_GYROSCOPE") {
    kind = SensorKind::gyroscope;
  } else if (type == "TYPE_MAGNETIC_FIELD") {
    kind = SensorKind::magnetometer;
  } else if (type == "TYPE_WAYPOINT") {
    row_log = &logs.waypoints;
    if (f.size() < 4)
      r.fail("wrong field count",
             "TYPE_WAYPOINT needs 2 values (x y), found " + std::to_string(f.size() - 2));
    log.waypoints.push_back({r.integer(f[0], "column 1 (unix_ms)"), r.number(f[2], "column 3 (x)"),
                             r.number(f[3], "column 4 (y)")});
    row_log->used();
    return;
  } else {
    ++log.other[std::string(type)];
    return;
  }
  row_log = &logs.sensors[static_cast<int>(kind)];
  if (f.size() < 5)
    r.fail("wrong field count", std::string(type) +
                                    " needs 3 values (x y z [accuracy]), found " +
                                    std::to_string(f.size() - 2));
  const std::int64_t ms = r.integer(f[0], "column 1 (unix_ms)");
  log.raw.push_back({ms, kind,
                     Vec3(r.number(f[2], "column 3 (x)"), r.number(f[3], "column 4 (y)"),
                          r.number(f[4], "column 5 (z)"))});
  row_log->used();
  if (!log.have_start || ms < log.start_ms) log.start_ms = ms;
  log.have_start = true;
}

MsIlcLog parse_ms_ilc(LineReader& r, const std::string& file, const RowPolicy& rows) {
  MsIlcLog log;
  MsIlcRowLogs logs(rows, file);
  std::vector<std::string_view> f;
  std::string_view line;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    if (line.front() == '#') {
      parse_header_line(line, f, log);
      continue;
    }
    split(line, '\t', f);
    detail::RowLog* row_log = &logs.other;
    try {
      parse_data_line(r, f, logs, row_log, log);
    } catch (const detail::RowError& e) {
      row_log->reject(e, r.unterminated());
    }
  }
  if (!log.have_start) {
    throw InputError(file, 0, "no TYPE_ACCELEROMETER, TYPE_GYROSCOPE or TYPE_MAGNETIC_FIELD lines");
  }
  return log;
}

// The samples on the clock of the first sensor sample (s), sorted, and their units and clock.
void add_sensors(const MsIlcLog& log, const std::string& file, Trace& trace, ReadReport& report) {
  for (const auto& s : log.raw) {
    // in double: exact for any real unix ms, and no int64 overflow for absurd ones
    const double t = (static_cast<double>(s.ms) - static_cast<double>(log.start_ms)) / 1000.0;
    auto& dst = s.kind == SensorKind::accelerometer ? trace.accelerometer
                : s.kind == SensorKind::gyroscope   ? trace.gyroscope
                                                    : trace.magnetometer;
    dst.push_back({s.kind, t, s.v});
  }
  if (trace.accelerometer.empty()) throw InputError(file, 0, "no TYPE_ACCELEROMETER lines");
  sort_noting(trace.accelerometer, "accelerometer", report);
  sort_noting(trace.gyroscope, "gyroscope", report);
  sort_noting(trace.magnetometer, "magnetometer", report);
  report.units.push_back("TYPE_ACCELEROMETER: m/s^2 with gravity, Android axes (accuracy column not used)");
  if (!trace.gyroscope.empty()) report.units.push_back("TYPE_GYROSCOPE: rad/s, Android axes");
  if (!trace.magnetometer.empty()) report.units.push_back("TYPE_MAGNETIC_FIELD: uT, Android axes");
  report.clock = "unix ms (SensorEvent time) minus the first sensor sample's (" +
                 std::to_string(log.start_ms) + " ms), in s; waypoints on the same clock";
  for (const auto& [type, n] : log.other)
    report.ignored.push_back(type + ": " + std::to_string(n) + " lines not used");
}

// Truth from the waypoints (two or more), on the sensors' clock.
void add_waypoint_truth(const MsIlcLog& log, const std::string& file, Trace& trace,
                        ReadReport& report) {
  if (log.waypoints.size() >= 2) {
    std::vector<Waypoint> points;
    for (const auto& w : log.waypoints)
      points.push_back({(static_cast<double>(w.ms) - static_cast<double>(log.start_ms)) / 1000.0, w.x, w.y, false});
    check_truth_span(file, last_sensor_time(trace));
    trace.truth = truth_from_waypoints(points, last_sensor_time(trace), SegmentRule{});
    trace.has_truth = !trace.truth.empty();
    trace.meta.truth_kind = "waypoints";
    report.notes.push_back(
        "truth: " + std::to_string(log.waypoints.size()) +
        " TYPE_WAYPOINT points (map x = East, y = North, m) -> 10 Hz truth.csv rows: heading of "
        "the segment between consecutive waypoints (map north taken as true north); valid inside "
        "segments >= 5 m walked at >= 0.8 m/s, from 2 s after the first waypoint to 1 s before "
        "the second");
  } else if (log.waypoints.size() == 1) {
    report.ignored.push_back("TYPE_WAYPOINT: a single waypoint makes no segment: no truth");
  }
}

// meta.json's fields from the header: device, date, site and floor.
void add_meta(const std::map<std::string, std::string>& header, const std::string& file,
              Trace& trace) {
  trace.meta.os = "android";
  trace.meta.trace = std::filesystem::path(file).stem().string();
  std::string device;
  if (const auto it = header.find("Brand"); it != header.end()) device = it->second;
  if (const auto it = header.find("Model"); it != header.end())
    device += (device.empty() ? "" : " ") + it->second;
  trace.meta.device = device;
  if (const auto it = header.find("startTime"); it != header.end()) {
    LineReader num = LineReader::from_string(file, "");
    double ms = 0.0;
    try {
      ms = num.number(it->second, "startTime");
      trace.meta.date_year = decimal_year(ms / 1000.0);
    } catch (const InputError&) {
    }
  }
  if (const auto it = header.find("SiteName"); it != header.end()) {
    trace.meta.notes = "site " + it->second;
    if (const auto fl = header.find("FloorName"); fl != header.end()) trace.meta.notes += ", floor " + fl->second;
  }
}

}  // namespace

Trace read_ms_ilc(const std::string& file, ReadReport& report, const RowPolicy& rows) {
  Trace trace;
  trace.path = file;
  LineReader r = LineReader::open(file);
  report.files.push_back(file);
  const MsIlcLog log = parse_ms_ilc(r, file, rows);
  add_sensors(log, file, trace, report);
  add_waypoint_truth(log, file, trace, report);
  add_meta(log.header, file, trace);
  return trace;
}

}  // namespace walkcompass::io::readers
