// walkcompass info PATH: what a recording is (format, sensors, rates, gaps, clock, units, what
// the reader converted, truth) and anything in it that looks wrong.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/sensor_health.hpp"
#include "walkcompass/settings.hpp"

namespace walkcompass::cli {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kGapS = 0.1;  // an interval longer than this is a gap

std::string num(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

struct Stats {
  std::size_t n = 0;
  double t0 = 0, t1 = 0;
  double median_dt = 0, std_dt = 0, p5_dt = 0, p95_dt = 0;
  std::size_t gaps = 0;
  double largest_gap = 0;
  std::size_t equal_times = 0;
};

Stats interval_stats(const std::vector<SensorSample>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  s.t0 = v.front().t;
  s.t1 = v.back().t;
  std::vector<double> dt;
  dt.reserve(v.size());
  double sum = 0, sum2 = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double d = v[i].t - v[i - 1].t;
    dt.push_back(d);
    sum += d;
    sum2 += d * d;
    if (d == 0.0) ++s.equal_times;
    if (d > kGapS) {
      ++s.gaps;
      s.largest_gap = std::max(s.largest_gap, d);
    }
  }
  if (dt.empty()) return s;
  const double mean = sum / static_cast<double>(dt.size());
  s.std_dt = std::sqrt(std::max(0.0, sum2 / static_cast<double>(dt.size()) - mean * mean));
  s.median_dt = quantile(dt, 0.5);
  s.p5_dt = quantile(dt, 0.05);
  s.p95_dt = quantile(dt, 0.95);
  return s;
}

/// Windows of ~1 s where the accelerometer norm hardly moves (and the gyroscope, when present,
/// hardly turns): the phone is at rest there.
struct Rest {
  std::size_t windows = 0;
  double acc_norm = 0;   // median accelerometer norm at rest
  Vec3 gyro_mean = Vec3::Zero();
  bool gyro = false;
};

Rest find_rest(const Trace& tr) {
  Rest r;
  std::vector<double> norms;
  Vec3 gsum = Vec3::Zero();
  std::size_t gn = 0;
  const auto& a = tr.accelerometer;
  std::size_t i = 0;
  std::size_t gi = 0;
  while (i < a.size()) {
    const double t_end = a[i].t + 1.0;
    std::size_t j = i;
    double s = 0, s2 = 0;
    while (j < a.size() && a[j].t < t_end) {
      const double n = a[j].v.norm();
      s += n;
      s2 += n * n;
      ++j;
    }
    const auto cnt = static_cast<double>(j - i);
    if (j - i >= 10) {
      const double mean = s / cnt;
      const double sd = std::sqrt(std::max(0.0, s2 / cnt - mean * mean));
      bool still = sd < 0.05 * std::max(mean, 1e-3) && sd < 0.3;
      Vec3 gw = Vec3::Zero();
      std::size_t gw_n = 0;
      if (!tr.gyroscope.empty()) {
        while (gi < tr.gyroscope.size() && tr.gyroscope[gi].t < a[i].t) ++gi;
        std::size_t k = gi;
        double gmax = 0;
        while (k < tr.gyroscope.size() && tr.gyroscope[k].t < t_end) {
          gw += tr.gyroscope[k].v;
          gmax = std::max(gmax, tr.gyroscope[k].v.norm());
          ++gw_n;
          ++k;
        }
        if (gw_n > 0 && gmax > 0.3) still = false;
      }
      if (still) {
        ++r.windows;
        norms.push_back(mean);
        if (gw_n > 0) {
          gsum += gw / static_cast<double>(gw_n);
          ++gn;
        }
      }
    }
    i = std::max(j, i + 1);
  }
  if (!norms.empty()) r.acc_norm = quantile(norms, 0.5);
  if (gn > 0) {
    r.gyro_mean = gsum / static_cast<double>(gn);
    r.gyro = true;
  }
  return r;
}

/// Plateaus at the extremes of an axis: samples equal to the axis's largest |value|, in runs.
struct Clip {
  int axis = -1;
  double value = 0;
  std::size_t samples = 0, longest = 0, runs = 0;
};

std::vector<Clip> find_clipping(const std::vector<SensorSample>& v) {
  std::vector<Clip> out;
  if (v.size() < 100) return out;
  for (int ax = 0; ax < 3; ++ax) {
    double hi = -INFINITY, lo = INFINITY;
    for (const auto& s : v) {
      hi = std::max(hi, s.v[ax]);
      lo = std::min(lo, s.v[ax]);
    }
    for (const double lim : {hi, lo}) {
      if (lim == 0.0) continue;
      Clip c{ax, lim, 0, 0, 0};
      std::size_t run = 0;
      for (const auto& s : v) {
        if (s.v[ax] == lim) {
          ++c.samples;
          if (run == 0) ++c.runs;
          c.longest = std::max(c.longest, ++run);
        } else {
          run = 0;
        }
      }
      // A real signal touches its maximum once; a clipped one sits there again and again.
      if (c.samples >= 3 && c.longest >= 2 && c.runs >= 2) out.push_back(c);
    }
  }
  return out;
}

void print_sensor(std::ostream& o, const char* name, const std::vector<SensorSample>& v,
                  const char* unit) {
  if (v.empty()) {
    o << "  " << std::left << std::setw(14) << name << "absent\n";
    return;
  }
  const Stats s = interval_stats(v);
  std::vector<double> norms;
  norms.reserve(v.size());
  for (const auto& x : v) norms.push_back(x.v.norm());
  o << "  " << std::left << std::setw(14) << name << s.n << " samples, t " << num(s.t0, 3)
    << " .. " << num(s.t1, 3) << " s";
  if (s.median_dt > 0) {
    o << ", " << num(1.0 / s.median_dt, 1) << " Hz (median interval " << num(s.median_dt * 1e3, 2)
      << " ms; jitter std " << num(s.std_dt * 1e3, 2) << " ms, p5..p95 " << num(s.p5_dt * 1e3, 2)
      << ".." << num(s.p95_dt * 1e3, 2) << " ms)";
  }
  o << "\n  " << std::setw(14) << "" << "gaps > " << kGapS << " s: " << s.gaps;
  if (s.gaps > 0) o << " (largest " << num(s.largest_gap, 3) << " s)";
  o << "; equal timestamps: " << s.equal_times << "; norm median " << num(quantile(norms, 0.5), 3)
    << " " << unit << " (p5..p95 " << num(quantile(norms, 0.05), 2) << ".."
    << num(quantile(norms, 0.95), 2) << ")\n";
}

// The streaming core's stream health over the whole recording (its samples merged in time order).
StreamHealth stream_health(const Trace& tr) {
  const EstimatorSettings settings;
  // The site's field and dip from the magnetic model, as `run` has them (none without a site).
  const GlobalDirectionSettings site = settings_for_site(tr.meta, settings.global);
  StreamHealth health(settings.health, settings.gap_reset, site.reference_field_ut,
                      site.reference_dip_deg);
  for_each_merged(tr, [&](const SensorSample& s) { health.update(s.kind, s.t, s.v); });
  return health;
}

std::vector<std::string> suspicious(const Trace& tr) {
  std::vector<std::string> out;
  const char* axes = "xyz";
  // Accelerometer norm: ~9.81 m/s^2 at rest (and as a median over a walk).
  std::vector<double> an;
  for (const auto& s : tr.accelerometer) an.push_back(s.v.norm());
  const double med = quantile(an, 0.5);
  const Rest rest = find_rest(tr);
  const double ref = rest.windows > 0 ? rest.acc_norm : med;
  const std::string where = rest.windows > 0 ? "at rest (" + std::to_string(rest.windows) + " s still)"
                                             : "median over the whole recording (never at rest)";
  if (std::abs(ref - kGravity) > (rest.windows > 0 ? 0.5 : 1.5)) {
    std::string why;
    if (std::abs(ref - 1.0) < 0.2) why = ": looks like g, not m/s^2 (units wrong)";
    else if (ref < 2.0) why = ": looks like gravity was removed (linear acceleration)";
    else if (std::abs(ref - 1000.0) < 200.0) why = ": looks like milli-g, not m/s^2 (units wrong)";
    else why = ": units or calibration wrong?";
    out.push_back("accelerometer norm " + num(ref, 2) + " m/s^2 " + where + ", expected 9.81" + why);
  }
  for (const Clip& c : find_clipping(tr.accelerometer)) {
    out.push_back(std::string("accelerometer ") + axes[c.axis] + " clips at " + num(c.value, 3) +
                  " m/s^2 (" + num(std::abs(c.value) / kGravity, 2) + " g): " +
                  std::to_string(c.samples) + " samples at the limit, longest run " +
                  std::to_string(c.longest));
  }
  for (const Clip& c : find_clipping(tr.gyroscope)) {
    out.push_back(std::string("gyroscope ") + axes[c.axis] + " clips at " + num(c.value, 3) +
                  " rad/s: " + std::to_string(c.samples) + " samples at the limit, longest run " +
                  std::to_string(c.longest));
  }
  if (rest.gyro && rest.windows >= 3 && rest.gyro_mean.norm() > 0.05) {
    out.push_back("gyroscope reads " + num(rest.gyro_mean.norm(), 3) +
                  " rad/s at rest (bias [" + num(rest.gyro_mean.x(), 3) + ", " +
                  num(rest.gyro_mean.y(), 3) + ", " + num(rest.gyro_mean.z(), 3) +
                  "]): not bias-corrected?");
  }
  if (!tr.magnetometer.empty()) {
    std::vector<double> mn;
    for (const auto& s : tr.magnetometer) mn.push_back(s.v.norm());
    const double m = quantile(mn, 0.5);
    if (m < 15.0 || m > 100.0)
      out.push_back("magnetometer median norm " + num(m, 1) +
                    " uT (the Earth's field is 25..65 uT): units wrong, uncalibrated or disturbed");
  }
  // Clock.
  const auto starts = [&](const std::vector<SensorSample>& v) { return v.empty() ? 0.0 : v.front().t; };
  double lo = starts(tr.accelerometer), hi = lo;
  for (const auto* v : {&tr.gyroscope, &tr.magnetometer}) {
    if (v->empty()) continue;
    lo = std::min(lo, v->front().t);
    hi = std::max(hi, v->front().t);
  }
  if (hi - lo > 1.0) out.push_back("sensors start " + num(hi - lo, 2) + " s apart");
  if (std::abs(lo) > 10.0) out.push_back("the clock starts at " + num(lo, 2) + " s, not near 0");
  for (const auto* v : {&tr.accelerometer, &tr.gyroscope, &tr.magnetometer}) {
    const Stats s = interval_stats(*v);
    if (s.median_dt > 0 && s.std_dt > 0.5 * s.median_dt && s.n > 10) {
      out.push_back(std::string(to_string(v->front().kind)) + " intervals jitter by " +
                    num(s.std_dt * 1e3, 1) + " ms (std) around " + num(s.median_dt * 1e3, 1) +
                    " ms: irregular sampling");
    }
  }
  // The streaming core's sensor health, the same as `run`'s and the C API's (units decided from
  // the data, stopped and starved streams, late samples; docs/bad-input.md, "Sensor health").
  const StreamHealth health = stream_health(tr);
  for (int i = 0; i < kSensorStatusBits; ++i) {
    const std::uint32_t bit = 1u << i;
    if (!(health.status() & bit)) continue;
    std::string w = sensor_status_message(bit);
    if (std::isfinite(health.first_time(bit))) w += " (from t = " + num(health.first_time(bit), 3) + " s)";
    out.push_back(w);
  }
  if (health.status() & kSensorGyroInDegrees)
    out.push_back("gyroscope tilt ratio " + num(health.tilt_ratio(), 1) +
                  " (the tilt of gravity it predicts / the accelerometer's; ~1 in rad/s, ~57 in deg/s)");
  return out;
}

/// The JSON of one sensor: the numbers print_sensor writes (intervals in ms, norms in `unit`).
nlohmann::ordered_json sensor_json(const std::vector<SensorSample>& v, const char* unit) {
  nlohmann::ordered_json j;
  j["present"] = !v.empty();
  j["samples"] = v.size();
  if (v.empty()) return j;
  const Stats s = interval_stats(v);
  std::vector<double> norms;
  norms.reserve(v.size());
  for (const auto& x : v) norms.push_back(x.v.norm());
  j["t_start_s"] = s.t0;
  j["t_end_s"] = s.t1;
  using Json = nlohmann::ordered_json;
  j["rate_hz"] = s.median_dt > 0 ? Json(1.0 / s.median_dt) : Json(nullptr);
  j["median_interval_ms"] = s.median_dt * 1e3;
  j["jitter_std_ms"] = s.std_dt * 1e3;
  j["interval_p5_ms"] = s.p5_dt * 1e3;
  j["interval_p95_ms"] = s.p95_dt * 1e3;
  j["gap_threshold_s"] = kGapS;
  j["gaps"] = s.gaps;
  j["largest_gap_s"] = s.largest_gap;
  j["equal_timestamps"] = s.equal_times;
  j["norm_unit"] = unit;
  j["norm_median"] = quantile(norms, 0.5);
  j["norm_p5"] = quantile(norms, 0.05);
  j["norm_p95"] = quantile(norms, 0.95);
  return j;
}

/// `walkcompass info --json`: what the text output says, as one JSON object.
void write_json(std::ostream& out, const std::string& path, const io::ReadOptions& opt,
                const io::ReadReport& report, const Trace& tr) {
  using Json = nlohmann::ordered_json;
  auto text_or_null = [](const std::string& v) { return v.empty() ? Json(nullptr) : Json(v); };
  Json j;
  j["path"] = path;
  j["format"] = std::string(io::to_string(report.format));
  j["format_from"] = opt.columns ? "columns" : opt.format ? "requested" : "detected";
  j["columns"] = opt.columns ? Json(opt.columns->text) : Json(nullptr);
  j["device"] = text_or_null(tr.meta.device);
  j["os"] = text_or_null(tr.meta.os);
  j["date_year"] = tr.meta.date_year ? Json(*tr.meta.date_year) : Json(nullptr);
  j["location"] = tr.meta.location ? Json{{"lat_deg", tr.meta.location->lat_deg},
                                          {"lon_deg", tr.meta.location->lon_deg}}
                                   : Json(nullptr);
  double t0 = tr.accelerometer.front().t, t1 = tr.accelerometer.back().t;
  for (const auto* v : {&tr.gyroscope, &tr.magnetometer}) {
    if (v->empty()) continue;
    t0 = std::min(t0, v->front().t);
    t1 = std::max(t1, v->back().t);
  }
  j["duration_s"] = t1 - t0;
  j["t_start_s"] = t0;
  j["t_end_s"] = t1;
  j["clock"] = report.clock;
  j["sensors"] = {{"accelerometer", sensor_json(tr.accelerometer, "m/s^2")},
                  {"gyroscope", sensor_json(tr.gyroscope, "rad/s")},
                  {"magnetometer", sensor_json(tr.magnetometer, "uT")}};
  j["units"] = report.units;
  j["converted"] = report.notes;
  j["not_used"] = report.ignored;
  Json truth;
  truth["present"] = tr.has_truth;
  if (tr.has_truth) {
    const auto valid = static_cast<std::size_t>(
        std::count_if(tr.truth.begin(), tr.truth.end(), [](const TruthRow& r) { return r.valid; }));
    truth["rows"] = tr.truth.size();
    truth["valid_rows"] = valid;
    truth["valid_percent"] = tr.truth.empty() ? 0.0
                                              : 100.0 * static_cast<double>(valid) /
                                                    static_cast<double>(tr.truth.size());
    truth["kind"] = text_or_null(tr.meta.truth_kind);
    truth["local"] = std::any_of(tr.truth.begin(), tr.truth.end(),
                                 [](const TruthRow& r) { return r.local.has_value(); });
  }
  j["truth"] = truth;
  j["steps"] = {{"present", tr.has_steps}, {"count", tr.has_steps ? tr.steps.size() : 0}};
  j["files"] = report.files;
  j["suspicious"] = suspicious(tr);
  out << j.dump(2) << '\n';
  out.flush();
}

struct InfoArgs {
  std::string path;
  std::string format = "auto";
  bool strict = false;
  std::string columns;
  bool json = false;
};

// The recording described as text on `o`.
void print_text(std::ostream& o, const std::string& path, const io::ReadOptions& opt,
                const io::ReadReport& report, const Trace& tr) {
  o << "path:        " << path << '\n';
  o << "format:      " << io::to_string(report.format)
    << (opt.columns ? " (--columns " + opt.columns->text + ")"
                    : opt.format ? std::string(" (as requested)") : std::string(" (detected)"))
  << '\n';
  if (!tr.meta.device.empty() || !tr.meta.os.empty())
    o << "device:      " << (tr.meta.device.empty() ? "unknown" : tr.meta.device)
      << (tr.meta.os.empty() ? "" : " (" + tr.meta.os + ")") << '\n';
  if (tr.meta.date_year) o << "date:        " << num(*tr.meta.date_year, 4) << " (decimal year)\n";
  if (tr.meta.location)
    o << "location:    " << num(tr.meta.location->lat_deg, 5) << ", "
      << num(tr.meta.location->lon_deg, 5) << '\n';
  double t0 = tr.accelerometer.front().t, t1 = tr.accelerometer.back().t;
  for (const auto* v : {&tr.gyroscope, &tr.magnetometer}) {
    if (v->empty()) continue;
    t0 = std::min(t0, v->front().t);
    t1 = std::max(t1, v->back().t);
  }
  o << "duration:    " << num(t1 - t0, 3) << " s (t " << num(t0, 3) << " .. " << num(t1, 3)
    << " s)\n";
  o << "clock:       " << report.clock << '\n';
  o << "sensors:\n";
  print_sensor(o, "accelerometer", tr.accelerometer, "m/s^2");
  print_sensor(o, "gyroscope", tr.gyroscope, "rad/s");
  print_sensor(o, "magnetometer", tr.magnetometer, "uT");
  o << "units:\n";
  for (const auto& u : report.units) o << "  " << u << '\n';
  if (!tr.gyroscope.empty() && !tr.accelerometer.empty()) {
    const StreamHealth h = stream_health(tr);
    o << "  gyroscope units from the data: tilt ratio " << num(h.tilt_ratio(), 2)
      << " (the tilt of gravity it predicts / the accelerometer's: ~1 in rad/s, ~57 in deg/s)\n";
  }
  o << "converted:\n";
  if (report.notes.empty()) o << "  nothing\n";
  for (const auto& n : report.notes) o << "  " << n << '\n';
  if (!report.ignored.empty()) {
    o << "not used:\n";
    for (const auto& n : report.ignored) o << "  " << n << '\n';
  }
  o << "truth:       ";
  if (tr.has_truth) {
    const auto valid = static_cast<std::size_t>(
        std::count_if(tr.truth.begin(), tr.truth.end(), [](const TruthRow& r) { return r.valid; }));
    const bool local = std::any_of(tr.truth.begin(), tr.truth.end(),
                                   [](const TruthRow& r) { return r.local.has_value(); });
    o << "yes, " << tr.truth.size() << " rows, " << valid << " valid ("
      << num(tr.truth.empty() ? 0.0 : 100.0 * static_cast<double>(valid) / static_cast<double>(tr.truth.size()), 1)
      << "%)" << (tr.meta.truth_kind.empty() ? "" : ", from " + tr.meta.truth_kind)
      << (local ? ", with local direction" : "") << '\n';
  } else {
    o << "no\n";
  }
  o << "steps:       " << (tr.has_steps ? std::to_string(tr.steps.size()) + " reference foot contacts" : "no")
    << '\n';
  o << "files:\n";
  for (const auto& f : report.files) o << "  " << f << '\n';
  const auto warn = suspicious(tr);
  o << "suspicious:";
  if (warn.empty()) o << " nothing found";
  o << '\n';
  for (const auto& w : warn) o << "  " << w << '\n';
  o.flush();
}

void run_info(const InfoArgs& a) {
  io::ReadOptions opt;
  opt.columns = column_map(a.columns);
  io::ReadReport report;
  io::InputSummary summary;
  opt.report = &report;
  opt.strict = a.strict;
  opt.summary = &summary;
  if (a.format != "auto") {
    const auto f = io::recording_format_from_string(a.format);
    if (!f) throw CLI::ValidationError("--format", "unknown format '" + a.format + "'");
    opt.format = *f;
  }
  const Trace tr = io::read_recording(a.path, opt);
  if (a.json) {
    write_json(std::cout, a.path, opt, report, tr);
    print_input_summary("walkcompass: ", a.path, summary);
    return;
  }
  print_text(std::cout, a.path, opt, report, tr);
  print_input_summary("walkcompass: ", a.path, summary);
}

}  // namespace

void register_info(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "info",
      "Describe a recording: its format (detected from the path: walkcompass trace, phyphox,\n"
      "Sensor Logger, Microsoft ILC, IPIN, Inria benchmark), sensors, sample counts, rates\n"
      "(median) and their jitter, duration, gaps > 0.1 s, clock, units, what the reader\n"
      "converted, whether it has truth, and anything suspicious (accelerometer norm far from\n"
      "9.81 m/s^2 at rest, clipping plateaus, gyroscope bias...). Units: s, m/s^2, rad/s, uT.");
  auto args = std::make_shared<InfoArgs>();
  cmd->add_option("PATH", args->path,
                  "recording: a directory or a file (any CSV file with --columns)")
      ->required();
  std::string names = "auto";
  for (const auto f : io::recording_formats())
    if (f != io::RecordingFormat::csv) names += "|" + std::string(io::to_string(f));
  cmd->add_option("--format", args->format, "read as this format instead of detecting it: " + names)
      ->capture_default_str();
  add_strict_option(*cmd, args->strict);
  add_columns_option(*cmd, args->columns);
  cmd->add_flag("--json", args->json,
                "the same content as one JSON object on stdout (keys: path, format, format_from,\n"
                "columns, device, os, date_year, location {lat_deg, lon_deg}, duration_s,\n"
                "t_start_s, t_end_s, clock, sensors {accelerometer, gyroscope, magnetometer:\n"
                "present, samples, t_start_s, t_end_s, rate_hz, median_interval_ms,\n"
                "jitter_std_ms, interval_p5_ms, interval_p95_ms, gap_threshold_s, gaps,\n"
                "largest_gap_s, equal_timestamps, norm_unit, norm_median, norm_p5, norm_p95},\n"
                "units, converted, not_used, truth {present, rows, valid_rows, valid_percent,\n"
                "kind, local}, steps {present, count}, files, suspicious); unknown values are\n"
                "null. The input summary stays on stderr. docs/report.md");
  cmd->callback([args] { run_info(*args); });
}

}  // namespace walkcompass::cli
