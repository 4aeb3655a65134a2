// walkcompass — Sensor Logger exports (Android and iOS; docs/formats.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "common.hpp"
#include "walkcompass/geomag/wmm2025.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::io::readers {

namespace fs = std::filesystem;

namespace {

/// One axis file: `time,seconds_elapsed,z,y,x` (columns found by name, any order); time in ns
/// since the Unix epoch, kept as integers.
struct Axis {
  std::vector<std::int64_t> ns;
  std::vector<Vec3> v;
};

Axis read_axis_file(const std::string& path, ReadReport& report, const RowPolicy& rows,
                    const char* stream) {
  std::vector<std::string> cols;
  detail::CsvReader r = open_csv(path, cols);
  std::optional<std::size_t> it, ix, iy, iz;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i] == "time") it = i;
    if (cols[i] == "x") ix = i;
    if (cols[i] == "y") iy = i;
    if (cols[i] == "z") iz = i;
  }
  if (!it || !ix || !iy || !iz)
    r.fail("header: expected the columns time, x, y, z (Sensor Logger 'time,seconds_elapsed,z,y,x')");
  LineReader num = LineReader::from_string(path, "");
  Axis a;
  const std::size_t hint = r.remaining_rows_hint();
  a.ns.reserve(hint);
  a.v.reserve(hint);
  detail::RowLog log(rows.summary, stream, path, rows.strict);
  r.set_log(&log);
  while (r.next_row()) {
    const std::string_view t = r.field(*it);
    std::int64_t ns = 0;
    Vec3 v;
    try {
      double d = 0.0;
      if (detail::parse_double(t, d) && t.find_first_of(".eE") != std::string_view::npos) {
        // written as a float: keep what it says (outside int64 the cast would be undefined)
        if (!(d > -9.2e18 && d < 9.2e18))
          r.fail_row("number out of range", "column 'time' out of range: '" + std::string(t) + "'");
        ns = static_cast<std::int64_t>(d);
      } else {
        try {
          ns = num.integer(t, "column 'time'");
        } catch (const detail::RowError& e) {
          r.fail_row(e.reason(), e.message());
        }
      }
      v = Vec3(r.number(*ix), r.number(*iy), r.number(*iz));
    } catch (const detail::RowError& e) {
      log.reject(e, r.unterminated());
      continue;
    }
    a.ns.push_back(ns);
    a.v.push_back(v);
    log.used();
  }
  report.files.push_back(path);
  return a;
}

std::vector<SensorSample> to_samples(const Axis& a, SensorKind kind, std::int64_t t0, double sign) {
  std::vector<SensorSample> out;
  out.reserve(a.ns.size());
  for (std::size_t i = 0; i < a.ns.size(); ++i)
    out.push_back({kind, int_diff(a.ns[i], t0) * 1e-9, a.v[i] * sign});
  return out;
}

/// Metadata.csv: a header and one row; fields may be double-quoted.
std::map<std::string, std::string> read_metadata(const std::string& path) {
  std::map<std::string, std::string> out;
  LineReader r = LineReader::open(path);
  std::string_view line;
  std::vector<std::string> rows[2];
  int n = 0;
  while (n < 2 && r.next(line)) {
    if (trim(line).empty()) continue;
    std::string field;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        rows[n].emplace_back(trim(field));
        field.clear();
      } else {
        field += c;
      }
    }
    rows[n].emplace_back(trim(field));
    ++n;
  }
  for (std::size_t i = 0; i < rows[0].size() && i < rows[1].size(); ++i)
    out[lower(rows[0][i])] = rows[1][i];
  return out;
}

/// Location.csv (time, ..., altitude, longitude, latitude, horizontalAccuracy...; columns found by
/// name): the site for the magnetic model, so that headings are from true north as with
/// phyphox's Location.csv. The median of the fixes with a horizontal accuracy of 50 m or better
/// (all fixes when none is); rows that are not numbers or not on the Earth are skipped.
void read_location(const std::string& path, Trace& trace, ReadReport& report) {
  std::vector<std::string> cols;
  detail::CsvReader r = open_csv(path, cols);
  std::optional<std::size_t> ilat, ilon, ialt, iacc;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::string c = lower(cols[i]);
    if (c == "latitude") ilat = i;
    if (c == "longitude") ilon = i;
    if (c == "altitude") ialt = i;
    if (c == "horizontalaccuracy") iacc = i;
  }
  if (!ilat || !ilon) {
    report.ignored.push_back("Location.csv: no latitude/longitude columns: not used");
    return;
  }
  std::vector<double> lat, lon, alt, lat_all, lon_all, alt_all;
  std::size_t skipped = 0;
  for (;;) {
    try {
      if (!r.next_row()) break;  // a row of the wrong length throws RowError: skipped
      const double la = r.number(*ilat);
      const double lo = r.number(*ilon);
      if (!(la >= -90.0 && la <= 90.0 && lo >= -180.0 && lo <= 360.0)) {
        ++skipped;
        continue;
      }
      double al = 0.0;
      if (ialt && !r.field_empty(*ialt)) al = r.number(*ialt);
      if (!(al >= kSiteAltMinM && al <= kSiteAltMaxM)) al = 0.0;
      lat_all.push_back(la);
      lon_all.push_back(lo);
      alt_all.push_back(al);
      if (!iacc || r.field_empty(*iacc) || r.number(*iacc) <= 50.0) {
        lat.push_back(la);
        lon.push_back(lo);
        alt.push_back(al);
      }
    } catch (const detail::RowError&) {
      ++skipped;
    }
  }
  report.files.push_back(path);
  if (lat.empty()) {
    lat = lat_all;
    lon = lon_all;
    alt = alt_all;
  }
  if (lat.empty()) {
    report.ignored.push_back("Location.csv: no usable fix (" + std::to_string(skipped) +
                             " rows not numbers or not on the Earth): not used");
    return;
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  trace.meta.location = GeoLocation{median(lat), median(lon), median(alt)};
  report.notes.push_back(
      "Location.csv: " + std::to_string(lat_all.size()) +
      " GPS fixes -> meta location (median of fixes with horizontal accuracy <= 50 m, altitude "
      "in m as recorded)" +
      (skipped > 0 ? "; " + std::to_string(skipped) + " rows not numbers or not on the Earth: skipped"
                   : std::string()) +
      "; no truth is made from them");
}

/// The platform of an export that does not state it and has no TotalAcceleration.csv (Android
/// only), decided from the data: Gravity.csv points up on Android and down on iOS, and the
/// magnetic field dips below the horizon as the World Magnetic Model says at the site
/// (Location.csv). Their angle tells which, where the dip is clear (beyond 20 degrees, model and
/// data). Otherwise InputError naming what to give.
std::string platform_from_data(const std::string& dir, const Axis& grav, const std::optional<Axis>& mag,
                               const TraceMeta& meta, ReadReport& report) {
  const std::string give =
      ": give the platform in " + join(dir, "meta.json") +
      " ({\"os\": \"android\"} or {\"os\": \"ios\"}), or keep the app's Metadata.csv with the "
      "export (Android and iOS exports differ in the sign of acceleration: a wrong guess turns "
      "every direction by 180 degrees)";
  if (!mag || mag->ns.empty() || grav.ns.empty())
    throw InputError(dir, 0, "platform not stated (no Metadata.csv) and no Magnetometer.csv to "
                             "decide it from" + give);
  if (!meta.location)
    throw InputError(dir, 0, "platform not stated (no Metadata.csv) and no Location.csv to "
                             "decide it from the magnetic dip" + give);
  const double year = meta.date_year.value_or(2025.0);
  const double dip_model =
      geomag::wmm2025()
          .field(meta.location->lat_deg, meta.location->lon_deg, meta.location->alt_m * 1e-3, year)
          .inclination_deg;
  // Per magnetometer sample, the gravity sample nearest in time (both in file order, sorted by
  // time here): the angle of the field below the plane normal to gravity, Android's sign.
  std::vector<std::size_t> gi(grav.ns.size());
  for (std::size_t i = 0; i < gi.size(); ++i) gi[i] = i;
  std::sort(gi.begin(), gi.end(), [&](std::size_t a, std::size_t b) { return grav.ns[a] < grav.ns[b]; });
  std::vector<double> dips;
  dips.reserve(mag->ns.size());
  for (std::size_t i = 0; i < mag->ns.size(); ++i) {
    const auto it = std::lower_bound(gi.begin(), gi.end(), mag->ns[i],
                                     [&](std::size_t g, std::int64_t t) { return grav.ns[g] < t; });
    const std::size_t g = it == gi.end() ? gi.back() : *it;
    const double ng = grav.v[g].norm(), nm = mag->v[i].norm();
    if (!(ng > 1.0 && nm > 1.0)) continue;
    const double s = -grav.v[g].dot(mag->v[i]) / (ng * nm);  // sin(dip) if gravity points up
    dips.push_back(std::asin(std::clamp(s, -1.0, 1.0)) * 180.0 / 3.14159265358979323846);
  }
  if (dips.empty()) throw InputError(dir, 0, "platform not stated (no Metadata.csv) and no usable "
                                             "magnetometer sample to decide it from" + give);
  std::nth_element(dips.begin(), dips.begin() + static_cast<std::ptrdiff_t>(dips.size() / 2), dips.end());
  const double dip = dips[dips.size() / 2];
  char text[200];
  std::snprintf(text, sizeof text, "median dip %.1f deg with Android's gravity sign, the model's "
                "%.1f deg at the site", dip, dip_model);
  if (std::abs(dip_model) < 20.0 || std::abs(dip) < 20.0)
    throw InputError(dir, 0, std::string("platform not stated (no Metadata.csv) and the magnetic "
                                         "dip is too shallow to decide it (") + text + ")" + give);
  const std::string platform = (dip > 0) == (dip_model > 0) ? "android" : "ios";
  report.notes.push_back("platform: not stated (no Metadata.csv platform): " + platform +
                         ", decided from the data (" + text + ")");
  return platform;
}

// The platform as stated: Metadata.csv's, else a walkcompass meta.json's "os" in the folder,
// else Android when TotalAcceleration.csv (Android-only) is there; empty when none says it.
std::string stated_platform(const std::string& dir, std::string platform,
                            const std::string& total_path, ReadReport& report) {
  if (platform != "android" && platform != "ios") {
    // Not stated by the app: a walkcompass meta.json in the folder may say it ("os").
    if (const std::string side = join(dir, "meta.json"); is_file(side)) {
      const std::string os = lower(read_meta_file(side).os);
      if (os == "android" || os == "ios") {
        platform = os;
        report.notes.push_back("platform: " + os + ", from " + side + " (no Metadata.csv platform)");
      }
    }
  }
  if (platform != "android" && platform != "ios" && is_file(total_path)) {
    platform = "android";
    report.notes.push_back("platform: not stated (no Metadata.csv platform): Android "
                           "(TotalAcceleration.csv is an Android-only file)");
  }
  return platform;
}

// Metadata.csv's "Standardise Units & Frames" setting (any spelling), false when absent.
bool units_standardised(const std::map<std::string, std::string>& meta) {
  bool standardised = false;
  for (const auto& [key, value] : meta) {
    if (key.find("standardis") != std::string::npos || key.find("standardiz") != std::string::npos) {
      const std::string v = lower(value);
      standardised = v == "true" || v == "1" || v == "yes" || v == "on";
    }
  }
  return standardised;
}

// The export's motion files, as read (TotalAcceleration.csv preferred to Accelerometer.csv +
// Gravity.csv).
struct MotionFiles {
  std::optional<Axis> total, acc, grav, gyro, mag;
};

MotionFiles read_motion_files(const std::string& dir, const std::string& total_path,
                              const std::string& acc_path, const std::string& grav_path,
                              ReadReport& report, const RowPolicy& rows) {
  MotionFiles m;
  if (is_file(total_path)) m.total = read_axis_file(total_path, report, rows, "accelerometer");
  if (is_file(acc_path) && !m.total) m.acc = read_axis_file(acc_path, report, rows, "accelerometer");
  if (is_file(grav_path) && !m.total) m.grav = read_axis_file(grav_path, report, rows, "gravity");
  if (is_file(join(dir, "Gyroscope.csv")))
    m.gyro = read_axis_file(join(dir, "Gyroscope.csv"), report, rows, "gyroscope");
  if (is_file(join(dir, "Magnetometer.csv")))
    m.mag = read_axis_file(join(dir, "Magnetometer.csv"), report, rows, "magnetometer");
  if (!m.total && !(m.acc && m.grav)) {
    throw InputError(dir, 0,
                     m.acc ? "Accelerometer.csv is without gravity and there is neither "
                             "TotalAcceleration.csv nor Gravity.csv to restore it"
                           : "no TotalAcceleration.csv or Accelerometer.csv + Gravity.csv");
  }
  return m;
}

// ns since the Unix epoch of the first motion sample (0 when there is none).
std::int64_t first_motion_ns(const MotionFiles& m) {
  std::int64_t t0 = 0;
  bool have_t0 = false;
  for (const auto* a : {&m.total, &m.acc, &m.grav, &m.gyro, &m.mag}) {
    if (!*a || (*a)->ns.empty()) continue;
    const std::int64_t first = *std::min_element((*a)->ns.begin(), (*a)->ns.end());
    t0 = have_t0 ? std::min(t0, first) : first;
    have_t0 = true;
  }
  return t0;
}

// The accelerometer with gravity: TotalAcceleration.csv, or Accelerometer.csv + Gravity.csv
// (interpolated at the accelerometer's times), times `acc_sign`.
void add_accelerometer(const MotionFiles& m, std::int64_t t0, double acc_sign,
                       const std::string& acc_path, const std::string& grav_path, Trace& trace,
                       ReadReport& report) {
  if (m.total) {
    trace.accelerometer = to_samples(*m.total, SensorKind::accelerometer, t0, acc_sign);
    report.units.push_back("TotalAcceleration.csv: m/s^2 with gravity, columns z,y,x");
    if (is_file(acc_path)) report.ignored.push_back("Accelerometer.csv: without gravity: not used");
    if (is_file(grav_path)) report.ignored.push_back("Gravity.csv: not needed (TotalAcceleration.csv)");
    return;
  }
  auto a = to_samples(*m.acc, SensorKind::accelerometer, t0, acc_sign);
  auto g = to_samples(*m.grav, SensorKind::accelerometer, t0, acc_sign);
  sort_noting(g, "gravity", report);
  sort_noting(a, "accelerometer", report);
  std::size_t hint = 0;
  std::size_t exact = 0;
  if (g.empty()) throw InputError(grav_path, 0, "no data rows: gravity is needed to restore the accelerometer");
  for (auto& s : a) {
    s.v += interpolate(g, s.t, hint);
    if (g[std::min(hint, g.size() - 1)].t == s.t) ++exact;
  }
  trace.accelerometer = std::move(a);
  report.units.push_back("Accelerometer.csv: m/s^2 WITHOUT gravity, columns z,y,x");
  report.units.push_back("Gravity.csv: m/s^2, columns z,y,x");
  report.notes.push_back("accelerometer: gravity added back: Accelerometer.csv + Gravity.csv (" +
                         std::to_string(exact) + " of " + std::to_string(trace.accelerometer.size()) +
                         " at equal times, the others linearly interpolated)");
}

// The folder's other CSV files, listed as not used (sorted).
void list_unused_files(const std::string& dir, const Trace& trace, ReadReport& report) {
  std::error_code ec;
  std::vector<std::string> others;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (!e.is_regular_file() || e.path().extension() != ".csv") continue;
    if (n == "TotalAcceleration.csv" || n == "Accelerometer.csv" || n == "Gravity.csv" ||
        n == "Gyroscope.csv" || n == "Magnetometer.csv" || n == "Metadata.csv" ||
        (n == "Location.csv" && trace.meta.location))
      continue;
    others.push_back(n + ": not used");
  }
  std::sort(others.begin(), others.end());
  report.ignored.insert(report.ignored.end(), others.begin(), others.end());
}

}  // namespace

Trace read_sensor_logger(const std::string& dir, ReadReport& report, const RowPolicy& rows) {
  Trace trace;
  trace.path = dir;
  const std::string meta_path = join(dir, "Metadata.csv");
  std::map<std::string, std::string> meta;
  if (is_file(meta_path)) {
    meta = read_metadata(meta_path);
    report.files.push_back(meta_path);
  }
  const auto get = [&](const char* key) -> std::string {
    const auto it = meta.find(key);
    return it == meta.end() ? std::string() : it->second;
  };
  const std::string total_path = join(dir, "TotalAcceleration.csv");
  const std::string acc_path = join(dir, "Accelerometer.csv");
  const std::string grav_path = join(dir, "Gravity.csv");
  std::string platform = stated_platform(dir, lower(get("platform")), total_path, report);
  const bool standardised = units_standardised(meta);
  trace.meta.device = get("device name");
  trace.meta.trace = fs::path(dir).filename().string();
  if (trace.meta.trace.empty()) trace.meta.trace = fs::path(dir).parent_path().filename().string();

  const MotionFiles m = read_motion_files(dir, total_path, acc_path, grav_path, report, rows);
  // Clock: t = 0 at the first motion sample.
  const std::int64_t t0 = first_motion_ns(m);
  if (t0 > 0) trace.meta.date_year = decimal_year(static_cast<double>(t0) * 1e-9);
  if (const std::string loc = join(dir, "Location.csv"); is_file(loc)) read_location(loc, trace, report);
  if (platform != "android" && platform != "ios")
    platform = platform_from_data(dir, *m.grav, m.mag, trace.meta, report);
  const bool ios = platform == "ios";
  trace.meta.os = platform;
  // iOS without "Standardise Units & Frames": acceleration and gravity have the opposite sign.
  const double acc_sign = ios && !standardised ? -1.0 : 1.0;
  add_accelerometer(m, t0, acc_sign, acc_path, grav_path, trace, report);
  if (ios && !standardised) {
    report.notes.push_back("accelerometer: iOS sign convention converted (all three axes negated; "
                           "'Standardise Units & Frames' was off or not stated)");
  } else if (ios) {
    report.notes.push_back("iOS export with 'Standardise Units & Frames' on: already Android "
                           "convention, nothing converted");
  }
  if (m.gyro) {
    trace.gyroscope = to_samples(*m.gyro, SensorKind::gyroscope, t0, 1.0);
    report.units.push_back("Gyroscope.csv: rad/s, Android axes, columns z,y,x");
  }
  if (m.mag) {
    trace.magnetometer = to_samples(*m.mag, SensorKind::magnetometer, t0, 1.0);
    report.units.push_back("Magnetometer.csv: uT, Android axes, columns z,y,x");
  }
  report.notes.push_back("axes: columns z,y,x reordered to x,y,z");
  if (trace.accelerometer.empty()) throw InputError(dir, 0, "no accelerometer samples");
  sort_noting(trace.accelerometer, "accelerometer", report);
  sort_noting(trace.gyroscope, "gyroscope", report);
  sort_noting(trace.magnetometer, "magnetometer", report);
  report.clock = "time (ns since the Unix epoch) minus the first motion sample's (" +
                 std::to_string(t0) + " ns), in s";
  list_unused_files(dir, trace, report);
  return trace;
}

}  // namespace walkcompass::io::readers
