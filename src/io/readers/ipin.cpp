// walkcompass — IPIN competition smartphone logfiles (GetSensorData app; docs/formats.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <filesystem>

#include "common.hpp"

namespace walkcompass::io::readers {

namespace {

// The logfile's lines besides the sensor samples (which go straight into the trace).
struct IpinLog {
  struct Posi {
    double t, lat, lon, floor, building;
  };
  std::vector<Posi> posi;
  std::map<std::string, std::size_t> other;  // line type -> lines not used
  std::string manufacturer, model, release;
  // s, offset sensor clock -> app clock: the smallest AppTs - SensorTs (the least-delayed sample).
  double offset = std::numeric_limits<double>::infinity();
};

// The row logs of one file: one per sensor and the landmarks.
struct IpinRowLogs {
  detail::RowLog sensors[3];
  detail::RowLog posi;
  IpinRowLogs(const RowPolicy& rows, const std::string& file)
      : sensors{{rows.summary, "accelerometer", file, rows.strict},
                {rows.summary, "gyroscope", file, rows.strict},
                {rows.summary, "magnetometer", file, rows.strict}},
        posi(rows.summary, "waypoints", file, rows.strict) {}
};

// A "%" line: the phone's manufacturer, model and Android release.
void parse_header_line(std::string_view line, IpinLog& log) {
  const std::size_t colon = line.find(':');
  if (colon != std::string_view::npos) {
    const std::string key(trim(line.substr(1, colon - 1)));
    const std::string value(trim(line.substr(colon + 1)));
    if (key == "Manufacturer") log.manufacturer = value;
    if (key == "Model") log.model = value;
    if (key == "Android version Release") log.release = value;
  }
}

// A POSI line (a landmark), or a rejected row.
void parse_posi(LineReader& r, const std::vector<std::string_view>& f, detail::RowLog& row_log,
                IpinLog& log) {
  try {
    if (f.size() < 7)
      r.fail("wrong field count",
             "POSI needs 'POSI;Timestamp;Counter;Latitude;Longitude;floor;building', found " +
                 std::to_string(f.size()) + " fields");
    log.posi.push_back({r.number(f[1], "field 2 (Timestamp)"), r.number(f[3], "field 4 (Latitude)"),
                        r.number(f[4], "field 5 (Longitude)"), r.number(f[5], "field 6 (floor)"),
                        r.number(f[6], "field 7 (building)")});
    row_log.used();
  } catch (const detail::RowError& e) {
    row_log.reject(e, r.unterminated());
  }
}

// An ACCE, GYRO or MAGN line: the sample on the sensor clock into the trace, or a rejected row.
void parse_sensor(LineReader& r, const std::vector<std::string_view>& f, SensorKind kind,
                  detail::RowLog& row_log, IpinLog& log, Trace& trace) {
  const std::string_view type = f[0];
  try {
    if (f.size() < 6)
      r.fail("wrong field count", std::string(type) + " needs '" + std::string(type) +
                                      ";AppTimestamp;SensorTimestamp;x;y;z[;accuracy]', found " +
                                      std::to_string(f.size()) + " fields");
    const double app = r.number(f[1], "field 2 (AppTimestamp)");
    const double sensor = r.number(f[2], "field 3 (SensorTimestamp)");
    const Vec3 v(r.number(f[3], "field 4 (x)"), r.number(f[4], "field 5 (y)"),
                 r.number(f[5], "field 6 (z)"));
    log.offset = std::min(log.offset, app - sensor);
    auto& dst = kind == SensorKind::accelerometer ? trace.accelerometer
                : kind == SensorKind::gyroscope   ? trace.gyroscope
                                                  : trace.magnetometer;
    dst.push_back({kind, sensor, v});
    row_log.used();
  } catch (const detail::RowError& e) {
    row_log.reject(e, r.unterminated());
  }
}

IpinLog parse_ipin(LineReader& r, const std::string& file, const RowPolicy& rows, Trace& trace) {
  IpinLog log;
  IpinRowLogs logs(rows, file);
  std::vector<std::string_view> f;
  std::string_view line;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    if (line.front() == '%') {
      parse_header_line(line, log);
      continue;
    }
    split(line, ';', f);
    const std::string_view type = f[0];
    if (type == "ACCE") {
      parse_sensor(r, f, SensorKind::accelerometer, logs.sensors[0], log, trace);
    } else if (type == "GYRO") {
      parse_sensor(r, f, SensorKind::gyroscope, logs.sensors[1], log, trace);
    } else if (type == "MAGN") {
      parse_sensor(r, f, SensorKind::magnetometer, logs.sensors[2], log, trace);
    } else if (type == "POSI") {
      parse_posi(r, f, logs.posi, log);
    } else {
      ++log.other[std::string(type)];
    }
  }
  return log;
}

// The samples moved onto the app clock, sorted, and their units and clock.
void finish_sensors(const IpinLog& log, const std::string& file, Trace& trace,
                    ReadReport& report) {
  if (trace.accelerometer.empty()) throw InputError(file, 0, "no ACCE lines: no accelerometer");
  for (auto* v : {&trace.accelerometer, &trace.gyroscope, &trace.magnetometer}) {
    for (auto& s : *v) s.t += log.offset;
  }
  sort_noting(trace.accelerometer, "accelerometer", report);
  sort_noting(trace.gyroscope, "gyroscope", report);
  sort_noting(trace.magnetometer, "magnetometer", report);
  report.units.push_back("ACCE: m/s^2 with gravity, Android axes (accuracy field not used)");
  if (!trace.gyroscope.empty()) report.units.push_back("GYRO: rad/s, Android axes");
  if (!trace.magnetometer.empty()) report.units.push_back("MAGN: uT, Android axes");
  report.clock = "SensorTimestamp (the sensors' own clock, accurate intervals) moved onto the app "
                 "clock AppTimestamp (s since the app started logging, shared with POSI) by " +
                 fmt(log.offset, 10) + " s = the smallest AppTimestamp - SensorTimestamp";
  report.notes.push_back("clock: sensor times = SensorTimestamp + " + fmt(log.offset, 10) +
                         " s (onto the AppTimestamp clock of POSI)");
  for (const auto& [type, n] : log.other)
    report.ignored.push_back(type + ": " + std::to_string(n) + " lines not used");
}

// Truth from the POSI landmarks (two or more; a floor or building change breaks the path).
void add_landmark_truth(const std::vector<IpinLog::Posi>& posi, const std::string& file,
                        Trace& trace, ReadReport& report) {
  if (posi.size() >= 2) {
    std::vector<Waypoint> points;
    for (std::size_t i = 0; i < posi.size(); ++i) {
      Waypoint w;
      w.t = posi[i].t;
      latlon_to_en(posi[i].lat, posi[i].lon, posi[0].lat, posi[0].lon, w.east_m, w.north_m);
      w.breaks = i > 0 && (posi[i].floor != posi[i - 1].floor || posi[i].building != posi[i - 1].building);
      points.push_back(w);
    }
    SegmentRule rule;
    rule.min_length_m = 3.0;
    rule.min_speed_mps = 0.5;
    rule.after_start_s = 1.0;
    rule.before_end_s = 1.0;
    check_truth_span(file, last_sensor_time(trace));
    trace.truth = truth_from_waypoints(points, last_sensor_time(trace), rule);
    trace.has_truth = !trace.truth.empty();
    trace.meta.truth_kind = "landmarks";
    report.notes.push_back(
        "truth: " + std::to_string(posi.size()) +
        " POSI landmarks (WGS-84) -> 10 Hz truth.csv rows: bearing (true north) of the segment "
        "between consecutive landmarks; valid inside segments >= 3 m on one floor walked at "
        ">= 0.5 m/s, from 1 s after the first landmark to 1 s before the second");
  } else if (posi.size() == 1) {
    report.ignored.push_back("POSI: a single landmark makes no segment: no truth");
  }
}

}  // namespace

Trace read_ipin(const std::string& file, ReadReport& report, const RowPolicy& rows) {
  Trace trace;
  trace.path = file;
  LineReader r = LineReader::open(file);
  report.files.push_back(file);
  const IpinLog log = parse_ipin(r, file, rows, trace);
  finish_sensors(log, file, trace, report);
  add_landmark_truth(log.posi, file, trace, report);
  if (!log.posi.empty()) trace.meta.location = GeoLocation{log.posi[0].lat, log.posi[0].lon, 0.0};
  trace.meta.os = "android";
  trace.meta.trace = std::filesystem::path(file).stem().string();
  trace.meta.device = log.manufacturer.empty() ? log.model : log.manufacturer + " " + log.model;
  if (!log.release.empty()) trace.meta.notes = "Android " + log.release;
  return trace;
}

}  // namespace walkcompass::io::readers
