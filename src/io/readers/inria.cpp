// walkcompass — the Inria attitude benchmark's Android and iOS logger folders (docs/formats.md).
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "common.hpp"

namespace walkcompass::io::readers {

namespace {

/// `key = value` lines of an INI-like file (record.properties, description.txt), by key.
std::map<std::string, std::string> read_properties(const std::string& path) {
  std::map<std::string, std::string> out;
  if (!is_file(path)) return out;
  LineReader r = LineReader::open(path);
  std::string_view line;
  while (r.next(line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) continue;
    out[std::string(trim(line.substr(0, eq)))] = std::string(trim(line.substr(eq + 1)));
  }
  return out;
}

/// One space-separated file: time then at least 3 values, no header. `scale` multiplies the
/// values, `time_offset` is subtracted from the time.
std::vector<SensorSample> read_columns(const std::string& path, SensorKind kind, double scale,
                                       double time_offset, std::size_t min_fields,
                                       const RowPolicy& rows) {
  LineReader r = LineReader::open(path);
  detail::RowLog log(rows.summary, std::string(to_string(kind)), path, rows.strict);
  std::vector<SensorSample> out;
  std::vector<std::string_view> f;
  std::string_view line;
  std::size_t blank = 0;
  while (r.next(line)) {
    split_blanks(line, f);
    if (f.empty()) {
      if (blank == 0) blank = r.line();
      continue;
    }
    if (blank != 0) {
      log.reject(detail::RowError(path, blank, "blank line", "empty line in the middle of the data"));
      blank = 0;
    }
    SensorSample s;
    try {
      if (f.size() < min_fields) {
        r.fail("wrong field count", "expected at least " + std::to_string(min_fields) +
                                        " space-separated fields (time x y z...), found " +
                                        std::to_string(f.size()));
      }
      s.kind = kind;
      s.t = r.number(f[0], "column 1 (time)") - time_offset;
      s.v = Vec3(r.number(f[1], "column 2 (x)"), r.number(f[2], "column 3 (y)"),
                 r.number(f[3], "column 4 (z)")) *
            scale;
      // a finite number can overflow in the conversion (1e308 g) or the time shift
      if (!std::isfinite(s.t) || !s.v.allFinite())
        r.fail("number out of range", "a value is out of range once converted (" + std::string(line) + ")");
    } catch (const detail::RowError& e) {
      log.reject(e, r.unterminated());
      continue;
    }
    log.used();
    out.push_back(s);
  }
  return out;
}

double read_alignment(const std::string& dir, ReadReport& report) {
  const std::string path = join(dir, "timeAlignment.txt");
  if (!is_file(path)) return 0.0;
  LineReader r = LineReader::open(path);
  std::string_view line;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    const double a = r.number(line, "timeAlignment.txt");
    report.files.push_back(path);
    report.ignored.push_back("timeAlignment.txt: " + fmt(a) +
                             " s (phone time -> motion-capture time): not applied (no motion "
                             "capture is read)");
    return a;
  }
  return 0.0;
}

std::string trial_name(const std::string& dir) {
  std::string d = dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  const std::size_t slash = d.find_last_of('/');
  return slash == std::string::npos ? d : d.substr(slash + 1);
}

void require(const std::string& path, const char* what) {
  if (!is_file(path)) throw InputError(path, 0, std::string("missing file: ") + what);
}

}  // namespace

Trace read_inria_android(const std::string& dir, ReadReport& report, const RowPolicy& rows) {
  Trace trace;
  trace.path = dir;
  const std::string acc = join(dir, "accelerometer.txt");
  require(acc, "the Inria Android layout needs accelerometer.txt");
  trace.accelerometer = read_columns(acc, SensorKind::accelerometer, 1.0, 0.0, 4, rows);
  report.files.push_back(acc);
  report.units.push_back("accelerometer.txt: TYPE_ACCELEROMETER, m/s^2 with gravity, Android axes");
  std::string gyro = join(dir, "gyroscope-calibrated.txt");
  if (is_file(gyro)) {
    trace.gyroscope = read_columns(gyro, SensorKind::gyroscope, 1.0, 0.0, 4, rows);
    report.files.push_back(gyro);
    report.units.push_back("gyroscope-calibrated.txt: TYPE_GYROSCOPE, rad/s, Android axes");
    if (is_file(join(dir, "gyroscope.txt")))
      report.ignored.push_back("gyroscope.txt: TYPE_GYROSCOPE_UNCALIBRATED, not used");
  } else if (gyro = join(dir, "gyroscope.txt"); is_file(gyro)) {
    trace.gyroscope = read_columns(gyro, SensorKind::gyroscope, 1.0, 0.0, 4, rows);
    report.files.push_back(gyro);
    report.units.push_back("gyroscope.txt: TYPE_GYROSCOPE_UNCALIBRATED rates (first 3 columns), rad/s");
    report.notes.push_back("gyroscope: uncalibrated rates used (no gyroscope-calibrated.txt); bias "
                           "estimate columns dropped");
  }
  std::string mag = join(dir, "magnetometer-calibrated.txt");
  if (is_file(mag)) {
    trace.magnetometer = read_columns(mag, SensorKind::magnetometer, 1.0, 0.0, 4, rows);
    report.files.push_back(mag);
    report.units.push_back("magnetometer-calibrated.txt: TYPE_MAGNETIC_FIELD, uT, Android axes");
    if (is_file(join(dir, "magnetometer.txt")))
      report.ignored.push_back("magnetometer.txt: TYPE_MAGNETIC_FIELD_UNCALIBRATED, not used");
  } else if (mag = join(dir, "magnetometer.txt"); is_file(mag)) {
    trace.magnetometer = read_columns(mag, SensorKind::magnetometer, 1.0, 0.0, 4, rows);
    report.files.push_back(mag);
    report.units.push_back("magnetometer.txt: TYPE_MAGNETIC_FIELD_UNCALIBRATED (first 3 columns), uT");
    report.notes.push_back("magnetometer: uncalibrated field used (no magnetometer-calibrated.txt)");
  }
  for (const char* other : {"linear-acceleration.txt", "rotation-vector.txt"}) {
    if (is_file(join(dir, other))) report.ignored.push_back(std::string(other) + ": not used");
  }
  sort_noting(trace.accelerometer, "accelerometer", report);
  sort_noting(trace.gyroscope, "gyroscope", report);
  sort_noting(trace.magnetometer, "magnetometer", report);
  read_alignment(dir, report);

  const std::string props_path = join(dir, "record.properties");
  const auto props = read_properties(props_path);
  if (!props.empty()) report.files.push_back(props_path);
  trace.meta.os = "android";
  trace.meta.trace = trial_name(dir);
  if (const auto it = props.find("Model"); it != props.end()) trace.meta.device = it->second;
  if (const auto it = props.find("StartTime"); it != props.end()) {
    double start = 0.0;
    if (std::sscanf(it->second.c_str(), "%lf", &start) == 1 && std::isfinite(start) && start > 0)
      trace.meta.date_year = decimal_year(start);
  }
  report.clock = "phone time in s since the start of the recording, unchanged (Inria Android "
                 "logger); timeAlignment.txt not applied";
  return trace;
}

Trace read_inria_ios(const std::string& dir, ReadReport& report, const RowPolicy& rows) {
  Trace trace;
  trace.path = dir;
  const std::string desc_path = join(dir, "description.txt");
  const auto desc = read_properties(desc_path);
  double boot = 0.0;
  bool have_boot = false;
  if (const auto it = desc.find("BootTime"); it != desc.end()) {
    LineReader r = LineReader::from_string(desc_path, "");
    boot = r.number(it->second, "BootTime");
    have_boot = true;
    report.files.push_back(desc_path);
  }
  const std::string acc = join(dir, "accelerometer.txt");
  require(acc, "the Inria iOS layout needs accelerometer.txt");
  trace.accelerometer = read_columns(acc, SensorKind::accelerometer, -kStandardGravity, boot, 4, rows);
  report.files.push_back(acc);
  report.units.push_back("accelerometer.txt: CoreMotion acceleration in g, iOS sign (face up: z = -1)");
  report.notes.push_back("accelerometer: g -> m/s^2 (x 9.80665)");
  report.notes.push_back("accelerometer: iOS sign convention converted (negated: face up reads +9.81)");
  const std::string gyro = join(dir, "gyroscope.txt");
  if (is_file(gyro)) {
    trace.gyroscope = read_columns(gyro, SensorKind::gyroscope, 1.0, boot, 4, rows);
    report.files.push_back(gyro);
    report.units.push_back("gyroscope.txt: CoreMotion raw rotation rate, rad/s, same axes and sign "
                           "as Android, NOT bias-corrected");
  }
  std::string mag = join(dir, "magnetometer-calibrated.txt");
  if (is_file(mag)) {
    auto raw = read_columns(mag, SensorKind::magnetometer, 1.0, boot, 4, rows);
    std::size_t repeats = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (i > 0 && raw[i].v == raw[i - 1].v) {
        ++repeats;
        continue;
      }
      trace.magnetometer.push_back(raw[i]);
    }
    report.files.push_back(mag);
    report.units.push_back("magnetometer-calibrated.txt: CoreMotion calibrated field, uT, Android "
                           "axes (accuracy column not used)");
    if (repeats > 0)
      report.notes.push_back("magnetometer: " + std::to_string(repeats) + " of " +
                             std::to_string(raw.size()) +
                             " rows only repeated the previous row's value (re-reported at the "
                             "device-motion rate) and were dropped");
    if (is_file(join(dir, "magnetometer.txt")))
      report.ignored.push_back("magnetometer.txt: raw uncalibrated field, not used");
  } else if (mag = join(dir, "magnetometer.txt"); is_file(mag)) {
    trace.magnetometer = read_columns(mag, SensorKind::magnetometer, 1.0, boot, 4, rows);
    report.files.push_back(mag);
    report.units.push_back("magnetometer.txt: raw uncalibrated field, uT");
    report.notes.push_back("magnetometer: uncalibrated field used (no magnetometer-calibrated.txt)");
  }
  if (is_file(join(dir, "attitude.txt"))) report.ignored.push_back("attitude.txt: not used");
  sort_noting(trace.accelerometer, "accelerometer", report);
  sort_noting(trace.gyroscope, "gyroscope", report);
  sort_noting(trace.magnetometer, "magnetometer", report);
  read_alignment(dir, report);
  trace.meta.os = "ios";
  trace.meta.trace = trial_name(dir);
  if (have_boot) {
    report.clock = "phone time since boot minus BootTime (" + fmt(boot, 10) +
                   " s, description.txt): s since the start of the recording; timeAlignment.txt "
                   "not applied";
  } else {
    const double t0 = first_sensor_time(trace);
    shift_time(trace, t0, dir);
    report.clock = "phone time since boot; no BootTime in description.txt: shifted by " +
                   fmt(t0, 10) + " s so that the first sample is at 0";
    report.notes.push_back("clock: description.txt has no BootTime; t = 0 at the first sample");
  }
  return trace;
}

}  // namespace walkcompass::io::readers
