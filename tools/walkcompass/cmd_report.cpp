// walkcompass report PATH... -o report.html: one self-contained HTML page (inline SVG, no
// scripts, no network) with, per walk, the heading over time, the local direction in the phone
// frame and the dead-reckoned track, and over all walks with truth the error CDFs per placement
// (local direction beside its baselines; heading per north source beside the compass and the
// complementary filter). docs/report.md.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "parallel.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/report/svg_plot.hpp"

namespace walkcompass::cli {
namespace {

namespace fs = std::filesystem;
using report::Plot;
using report::Series;
using report::xml_escape;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::size_t kMaxPlotPoints = 3000;  // per truth series: keeps a long walk's page small
constexpr std::size_t kCdfPoints = 400;       // per CDF curve
constexpr std::size_t kOpenTableRows = 40;    // a longer table of walks starts folded

// Colours (matplotlib's "tab10"): distinguishable, and the same role keeps its colour.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr const char* kTruthColor = "#000000";
constexpr const char* kEstimateColor = "#1f77b4";
constexpr const char* kCompassColor = "#ff7f0e";

struct ReportOptions {
  std::vector<std::string> paths;
  std::string output;
  double step_length_m = 0.7;
  std::size_t max_walks = 40;
  std::vector<std::string> cdf_north;  ///< north sources of the heading CDFs (besides --north)
  unsigned jobs = 0;
  bool strict = false;
  EstimatorOptions est;
};

struct WalkInput {
  std::string path;
  std::string label;  ///< the path relative to the corpus given, or as given
};

struct WalkOutcome {
  bool ok = false;
  std::string error;
  std::string format;
  std::string placement_label;  ///< meta.json's, "unknown" when empty
  double duration_s = 0.0;
  std::size_t steps = 0, with_local = 0, with_heading = 0;
  std::map<std::string, std::size_t> placements;  ///< estimator placement -> steps
  std::optional<eval::TraceResult> result;        ///< when the walk has truth or steps
  std::map<std::string, std::vector<double>> heading_errors;  ///< deg, per extra north source
  std::string section;  ///< the walk's HTML (empty beyond --max-walks)
};

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

// Every other sample of `v` so that at most `max` remain (the last one kept).
template <class T>
std::vector<T> thin(const std::vector<T>& v, std::size_t max) {
  if (v.size() <= max) return v;
  const std::size_t k = (v.size() + max - 1) / max;
  std::vector<T> out;
  for (std::size_t i = 0; i < v.size(); i += k) out.push_back(v[i]);
  if ((v.size() - 1) % k != 0) out.push_back(v.back());
  return out;
}

// ---- per-walk figures ------------------------------------------------------------------------

/// Appended to the title of a heading figure that has no heading to draw.
std::string no_heading_note(const Trace& tr, const std::vector<StepEvent>& ev) {
  if (std::any_of(ev.begin(), ev.end(), [](const StepEvent& e) { return e.heading_deg.has_value(); }))
    return "";
  return tr.magnetometer.empty() ? ": none (no magnetometer)" : ": none";
}

/// Heading over time: truth (valid rows), the estimate, the raw compass; flagged steps shaded.
std::string heading_figure(const std::string& id, const Trace& tr,
                           const std::vector<StepEvent>& ev, const std::string& north) {
  Plot p;
  p.id = id;
  p.title = "Walking heading over time";
  p.x_label = "time (s)";
  p.y_label = "heading (deg clockwise from north)";
  p.y_min = 0.0;
  p.y_max = 360.0;
  p.y_ticks = {0, 90, 180, 270, 360};
  // Flag 2 (no gyroscope) holds for a whole walk: said above the figures, not shaded.
  p.shaded_label = "flagged step (a flag other than 2 set)";
  std::vector<Series> s;
  if (tr.has_truth) {
    Series t{"truth (valid rows)", kTruthColor, Series::Style::line, false, true, 2.0, {}, {}};
    for (const auto& r : thin(tr.truth, kMaxPlotPoints)) {
      t.x.push_back(r.t);
      t.y.push_back(r.valid ? r.walk_heading_deg : NAN);
    }
    s.push_back(std::move(t));
  }
  Series compass{"raw compass (compass_heading_deg)", kCompassColor, Series::Style::points,
                 false, false, 1.6, {}, {}};
  Series est{"estimate (heading_deg, north: " + north + ")", kEstimateColor, Series::Style::line,
             false, true, 1.5, {}, {}};
  for (const auto& e : ev) {
    if (e.compass_heading_deg) {
      compass.x.push_back(e.t);
      compass.y.push_back(*e.compass_heading_deg);
    }
    est.x.push_back(e.t);
    est.y.push_back(e.heading_deg ? *e.heading_deg : NAN);
    if ((e.flags & ~std::uint32_t{kStepNoGyroscope}) != 0) {
      const double half = 0.5 * (e.step_period > 0.0 ? e.step_period : 0.5);
      if (!p.shaded.empty() && p.shaded.back().x1 >= e.t - half)
        p.shaded.back().x1 = e.t + half;
      else
        p.shaded.push_back({e.t - half, e.t + half});
    }
  }
  p.title += no_heading_note(tr, ev);
  s.push_back(std::move(compass));
  s.push_back(std::move(est));
  return report::svg_plot(p, s);
}

/// The local walking direction's components in the phone frame over time, beside the truth's.
std::string local_figure(const std::string& id, const Trace& tr, const std::vector<StepEvent>& ev) {
  Plot p;
  p.id = id;
  p.title = "Walking direction in the phone frame (unit vector)";
  p.x_label = "time (s)";
  p.y_label = "component (unitless)";
  p.y_min = -1.05;
  p.y_max = 1.05;
  p.y_ticks = {-1.0, -0.5, 0.0, 0.5, 1.0};
  const char* axis = "xyz";
  std::vector<Series> s;
  const bool truth_local = std::any_of(tr.truth.begin(), tr.truth.end(),
                                       [](const TruthRow& r) { return r.local.has_value(); });
  // The truth wide and light underneath, the estimate of the same axis in its dark shade on top.
  constexpr const char* kLight[] = {"#aec7e8", "#98df8a", "#c5b0d5"};
  if (truth_local) {
    for (int k = 0; k < 3; ++k) {
      Series t{std::string("truth ") + axis[k], kLight[k], Series::Style::line, false, false, 3.5,
               {}, {}};
      for (const auto& r : thin(tr.truth, kMaxPlotPoints)) {
        t.x.push_back(r.t);
        t.y.push_back(r.valid && r.local ? (*r.local)[k] : NAN);
      }
      s.push_back(std::move(t));
    }
  }
  for (int k = 0; k < 3; ++k) {
    Series est{std::string("local_") + axis[k], kPalette[2 * k], Series::Style::line, false, false,
               1.3, {}, {}};
    for (const auto& e : ev) {
      est.x.push_back(e.t);
      est.y.push_back(e.local ? (*e.local)[k] : NAN);
    }
    s.push_back(std::move(est));
  }
  return report::svg_plot(p, s);
}

/// Dead reckoning: every heel strike advances `step_m` along its heading (east x, north y); the
/// true track takes the truth's heading at the same heel strikes.
std::string track_figure(const std::string& id, const Trace& tr, const std::vector<StepEvent>& ev,
                         double step_m) {
  Plot p;
  p.id = id;
  p.title = "Dead-reckoned track (" + num(step_m, 2) + " m per heel strike)";
  p.x_label = "east (m)";
  p.y_label = "north (m)";
  p.width = 520.0;
  p.height = 480.0;
  p.equal_aspect = true;
  Series est{"estimate (steps with heading_deg)", kEstimateColor, Series::Style::line, false, false,
             1.8, {0.0}, {0.0}};
  Series truth{"truth (heading from truth.csv at each step)", kTruthColor, Series::Style::line,
               true, false, 1.8, {0.0}, {0.0}};
  for (const auto& e : ev) {
    if (e.heading_deg) {
      est.x.push_back(est.x.back() + step_m * std::sin(*e.heading_deg * kDeg));
      est.y.push_back(est.y.back() + step_m * std::cos(*e.heading_deg * kDeg));
    }
    if (tr.has_truth) {
      // Valid or not: rows are invalid for scoring in fast turns, where the walker still walks.
      if (const auto at = eval::truth_at(tr.truth, e.t)) {
        truth.x.push_back(truth.x.back() + step_m * std::sin(at->walk_heading_deg * kDeg));
        truth.y.push_back(truth.y.back() + step_m * std::cos(at->walk_heading_deg * kDeg));
      }
    }
  }
  p.title += no_heading_note(tr, ev);
  Series start{"start", "#2ca02c", Series::Style::points, false, false, 4.0, {0.0}, {0.0}};
  std::vector<Series> s;
  if (truth.x.size() > 1) s.push_back(std::move(truth));
  s.push_back(std::move(est));
  s.push_back(std::move(start));
  return report::svg_plot(p, s);
}

// The figure is as wide as its plot, so that the caption wraps under it.
std::string figure(const std::string& kind, const std::string& svg, const std::string& caption) {
  std::string width = "760";
  if (const auto p = svg.find(" width=\""); p != std::string::npos)
    width = svg.substr(p + 8, svg.find('"', p + 8) - (p + 8));
  return "<figure class=\"fig\" data-kind=\"" + kind + "\" style=\"width:" + width +
         "px\">\n" + svg + "<figcaption>" + xml_escape(caption) + "</figcaption>\n</figure>\n";
}

double median_of(std::vector<double> v) { return eval::median(std::move(v)); }

std::string walk_section(std::size_t index, const WalkInput& in, const WalkOutcome& w,
                         const Trace& tr, const std::vector<StepEvent>& ev,
                         const ReportOptions& o) {
  const std::string id = "walk" + std::to_string(index);
  std::ostringstream h;
  h << "<section class=\"walk\" id=\"" << id << "\">\n<h2>" << xml_escape(in.label) << "</h2>\n";
  h << "<p class=\"facts\">" << xml_escape(w.format) << " recording, " << num(w.duration_s, 1)
    << " s; placement (meta.json): " << xml_escape(w.placement_label) << "; " << w.steps
    << " heel strikes, " << w.with_local << " with a local direction, " << w.with_heading
    << " with a heading; estimator placement:";
  for (const auto& [p, n] : w.placements) h << ' ' << xml_escape(p) << '=' << n;
  if (w.result && !w.result->scored.empty()) {
    std::vector<double> e;
    for (const auto& s : w.result->scored) e.push_back(s.error_deg);
    h << "; local direction error median " << num(median_of(e), 1) << " deg (n = " << e.size()
      << ")";
  }
  if (w.result && !w.result->heading_scored.empty()) {
    std::vector<double> e, c;
    for (const auto& s : w.result->heading_scored) {
      e.push_back(s.error_deg);
      if (s.compass_error_deg) c.push_back(*s.compass_error_deg);
    }
    h << "; heading error median " << num(median_of(e), 1) << " deg (raw compass "
      << num(median_of(c), 1) << " deg, n = " << e.size() << ")";
  }
  if (!tr.has_truth) h << "; no heading truth";
  if (tr.magnetometer.empty()) h << "; no magnetometer: no heading";
  if (tr.gyroscope.empty()) h << "; no gyroscope: degraded mode (flag 2 on every step)";
  h << ".</p>\n<div class=\"row\">\n";
  h << figure("heading", heading_figure(id + "-heading", tr, ev, o.est.north),
              "Heading of each heel strike (estimate: line; raw compass: dots) against the truth "
              "where valid; shaded: steps with a flag set (`walkcompass run --help` lists them), "
              "but for flag 2 (no gyroscope), which holds for the whole walk.");
  h << figure("track", track_figure(id + "-track", tr, ev, o.step_length_m),
              "Each heel strike advances " + num(o.step_length_m, 2) +
                  " m (--step-length) along its heading; the true track takes the truth's "
                  "heading at the same heel strikes (its rows in turns too).");
  h << "</div>\n";
  h << figure("local", local_figure(id + "-local", tr, ev),
              "local_x, local_y, local_z of each heel strike (dark), truth local_* on valid rows "
              "(wide, light) where the recording has it; phone frame: x right of the screen, "
              "y its top edge, z out of the screen.");
  h << "</section>\n";
  return h.str();
}

// ---- one walk ------------------------------------------------------------------------------

WalkOutcome process(std::size_t index, const WalkInput& in, const ReportOptions& o) {
  WalkOutcome w;
  try {
    io::ReadOptions ro;
    io::ReadReport rr;
    io::InputSummary summary;
    ro.strict = o.strict;
    ro.report = &rr;
    ro.summary = &summary;
    const Trace tr = io::read_recording(in.path, ro);
    w.format = std::string(io::to_string(rr.format));
    w.placement_label = tr.meta.placement_label.empty() ? "unknown" : tr.meta.placement_label;
    const EstimatorSettings settings = make_settings(o.est, tr.meta);
    std::vector<StepEvent> ev = run_estimator(tr, settings);
    if (o.est.smooth)
      attach_headings(ev, smoothed_headings_for(tr, ev, settings.global, settings.attitude));
    double t0 = INFINITY, t1 = -INFINITY;
    for (const auto* v : {&tr.accelerometer, &tr.gyroscope, &tr.magnetometer}) {
      if (v->empty()) continue;
      t0 = std::min(t0, v->front().t);
      t1 = std::max(t1, v->back().t);
    }
    w.duration_s = t1 > t0 ? t1 - t0 : 0.0;
    w.steps = ev.size();
    for (const auto& e : ev) {
      if (e.local) ++w.with_local;
      if (e.heading_deg) ++w.with_heading;
      ++w.placements[std::string(to_string(e.placement))];
    }
    if (tr.has_truth || tr.has_steps) {
      eval::TraceResult r = eval::evaluate_trace(tr, ev);
      if (tr.has_truth) {
        // The complementary baseline at the same events (as `walkcompass eval` scores it).
        EstimatorSettings control = settings;
        control.global.source = NorthSource::complementary;
        eval::merge_baseline(r, eval::evaluate_trace(tr, run_estimator(tr, control)));
        for (const auto& name : o.cdf_north) {
          if (name == o.est.north) continue;
          EstimatorOptions eo = o.est;
          eo.north = name;
          const EstimatorSettings other = make_settings(eo, tr.meta);
          std::vector<StepEvent> oev = run_estimator(tr, other);
          if (o.est.smooth)
            attach_headings(oev, smoothed_headings_for(tr, oev, other.global, other.attitude));
          auto& errs = w.heading_errors[name];
          for (const auto& s : eval::evaluate_trace(tr, oev).heading_scored)
            errs.push_back(s.error_deg);
        }
      }
      w.result = std::move(r);
    }
    if (index < o.max_walks) w.section = walk_section(index, in, w, tr, ev, o);
    w.ok = true;
  } catch (const std::exception& e) {
    w.error = e.what();
  }
  return w;
}

// ---- corpus figures ------------------------------------------------------------------------

Series cdf(const std::string& label, const char* color, std::vector<double> errors, bool dashed) {
  std::sort(errors.begin(), errors.end());
  Series s{label + " (n = " + std::to_string(errors.size()) + ")", color, Series::Style::line,
           dashed, false, 1.8, {0.0}, {0.0}};
  const std::size_t n = errors.size();
  const std::size_t stride = std::max<std::size_t>(1, n / kCdfPoints);
  for (std::size_t i = 0; i < n; i += stride) {
    s.x.push_back(errors[i]);
    s.y.push_back(static_cast<double>(i + 1) / static_cast<double>(n));
  }
  if (n > 0) {
    s.x.push_back(errors.back());
    s.y.push_back(1.0);
  }
  return s;
}

std::string walks_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " walk" : " walks");
}

Plot cdf_plot(const std::string& id, const std::string& title, double x_max) {
  Plot p;
  p.id = id;
  p.title = title;
  p.x_label = "absolute error (deg)";
  p.y_label = "fraction of heel strikes";
  p.width = 560.0;
  p.height = 380.0;
  p.x_min = 0.0;
  p.x_max = x_max;
  p.x_ticks = report::nice_ticks(0.0, x_max, 6);
  p.y_min = 0.0;
  p.y_max = 1.0;
  p.y_ticks = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  return p;
}

std::string corpus_section(const std::vector<WalkOutcome>& walks, const ReportOptions& o) {
  struct Pool {
    std::vector<double> local, pca, device_y;  // deg
    std::vector<double> heading, compass, complementary;
    std::map<std::string, std::vector<double>> other;
    std::size_t traces = 0;
  };
  std::map<std::string, Pool> by_placement;
  for (const auto& w : walks) {
    if (!w.result) continue;
    const auto& r = *w.result;
    if (r.scored.empty() && r.heading_scored.empty()) continue;
    Pool& p = by_placement[w.placement_label];
    ++p.traces;
    for (const auto& s : r.scored) {
      p.local.push_back(s.error_deg);
      if (s.pca_error_deg) p.pca.push_back(*s.pca_error_deg);
      if (s.device_y_error_deg) p.device_y.push_back(*s.device_y_error_deg);
    }
    for (const auto& s : r.heading_scored) {
      p.heading.push_back(s.error_deg);
      if (s.compass_error_deg) p.compass.push_back(*s.compass_error_deg);
      if (s.baseline_error_deg) p.complementary.push_back(*s.baseline_error_deg);
    }
    for (const auto& [name, e] : w.heading_errors)
      p.other[name].insert(p.other[name].end(), e.begin(), e.end());
  }
  std::ostringstream h;
  h << "<section class=\"corpus\" id=\"corpus\">\n<h2>Error distributions over all walks with "
       "truth</h2>\n";
  if (by_placement.empty()) {
    h << "<p>No walk with heading or local-direction truth: no error distributions.</p>\n"
         "</section>\n";
    return h.str();
  }
  h << "<p>Cumulative distributions of the absolute error at every scored heel strike (the "
       "paper's figures 10 and 18), per placement from meta.json, pooled over walks: the local "
       "direction against truth local_* beside \"PCA, oracle sign\" (principal axis of the "
       "levelled horizontal acceleration over a stride, its sign from the truth) and \"device "
       "y\" (the phone points where one walks; palm); the heading per north source beside the "
       "raw compass and the gyro + compass complementary filter (tau 10 s) at the same heel "
       "strikes. Scored as <code>walkcompass eval</code> scores them.</p>\n";
  std::size_t k = 0;
  for (const auto& [placement, p] : by_placement) {
    const std::string id = "cdf" + std::to_string(k++);
    h << "<div class=\"row\">\n";  // one placement a row
    if (!p.local.empty()) {
      std::vector<Series> s;
      s.push_back(cdf("WalkCompass (" + o.est.method + ")", kEstimateColor, p.local, false));
      if (!p.pca.empty()) s.push_back(cdf("PCA, oracle sign", kPalette[2], p.pca, true));
      if (!p.device_y.empty()) s.push_back(cdf("device y", kPalette[4], p.device_y, true));
      h << figure("local-cdf",
                  report::svg_plot(cdf_plot(id + "-local", "Local direction error: " + placement +
                                                               " (" + walks_text(p.traces) + ")",
                                            180.0),
                                   s),
                  "Local walking direction error, placement " + placement + ".");
    }
    if (!p.heading.empty()) {
      std::vector<Series> s;
      s.push_back(cdf("north: " + o.est.north, kEstimateColor, p.heading, false));
      std::size_t c = 0;
      const char* others[] = {kPalette[2], kPalette[4], kPalette[5], kPalette[6], kPalette[8]};
      for (const auto& [name, e] : p.other)
        s.push_back(cdf("north: " + name, others[c++ % 5], e, false));
      if (!p.compass.empty()) s.push_back(cdf("raw compass", kCompassColor, p.compass, true));
      if (!p.complementary.empty())
        s.push_back(cdf("complementary filter", kPalette[3], p.complementary, true));
      h << figure("heading-cdf",
                  report::svg_plot(cdf_plot(id + "-heading", "Heading error: " + placement + " (" +
                                                                 walks_text(p.traces) + ")",
                                            90.0),
                                   s),
                  "Walking heading error, placement " + placement +
                      "; errors beyond 90 deg are off the axis (the curves reach 1 there).");
    }
    h << "</div>\n";
  }
  h << "</section>\n";
  return h.str();
}

// ---- the page ------------------------------------------------------------------------------

std::vector<WalkInput> collect(const std::vector<std::string>& paths) {
  std::vector<WalkInput> out;
  std::set<std::string> seen;
  for (const auto& path : paths) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, 0, "no such file or directory");
    const io::RecordingFormat f = io::detect_format(path);
    if (f != io::RecordingFormat::unknown) {
      if (seen.insert(path).second) out.push_back({path, path});
      continue;
    }
    if (!fs::is_directory(path, ec))
      throw InputError(path, 0, "not a recording walkcompass can read (docs/formats.md)");
    const auto traces = io::find_traces(path);
    if (traces.empty())
      throw InputError(path, 0, "no recording under it (no walkcompass trace directory)");
    const fs::path root = fs::path(path).lexically_normal();
    for (const auto& t : traces) {
      if (!seen.insert(t).second) continue;
      const fs::path rel = fs::path(t).lexically_relative(root);
      const std::string name = (root.filename().empty() ? root.parent_path().filename()
                                                        : root.filename()).string();
      out.push_back({t, name + "/" + rel.generic_string()});
    }
  }
  return out;
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;margin:16px 24px;color:#222;max-width:1400px}
h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-top:1px solid #ccc;padding-top:12px}
summary{font-size:14px;cursor:pointer;margin-bottom:6px}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}
td:first-child,th:first-child{text-align:left}
.row{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
figure{margin:8px 0;max-width:100%}figcaption{font-size:12px;color:#555}
svg.plot{max-width:100%;height:auto;border:1px solid #eee}
.facts{font-size:13px}.failed{color:#b00}
)";

void write_page(std::ostream& out, const std::vector<WalkInput>& inputs,
                const std::vector<WalkOutcome>& walks, const ReportOptions& o) {
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>walkcompass report</title>\n<style>\n" << kStyle << "</style>\n</head>\n<body>\n";
  out << "<h1>walkcompass report</h1>\n<p>" << inputs.size() << " recording(s) from";
  for (const auto& p : o.paths) out << " <code>" << xml_escape(p) << "</code>";
  out << ". Local direction method: " << xml_escape(o.est.method) << "; north source: "
      << xml_escape(o.est.north)
      << (o.est.smooth ? " (smoothed forward and backward, offline)" : "")
      << "; step length for the tracks: " << num(o.step_length_m, 2)
      << " m. Headings in degrees clockwise from true north (magnetic north where the recording "
         "gives no site and date). Errors in degrees.</p>\n";
  // The distributions first, then the table of walks (folded when long: no scripts needed).
  out << corpus_section(walks, o);
  out << "<h2 id=\"walks\">Walks</h2>\n<details" << (walks.size() <= kOpenTableRows ? " open" : "")
      << "><summary>" << walks.size() << " recording(s): format, duration, placement, median "
      << "errors</summary>\n";
  out << "<table class=\"walks\">\n<tr><th>recording</th><th>format</th><th>duration (s)</th>"
         "<th>placement</th><th>heel strikes</th><th>local error median (deg)</th>"
         "<th>heading error median (deg)</th><th>raw compass median (deg)</th></tr>\n";
  std::size_t failed = 0;
  for (std::size_t i = 0; i < walks.size(); ++i) {
    const auto& w = walks[i];
    const std::string name = w.section.empty()
                                 ? xml_escape(inputs[i].label)
                                 : "<a href=\"#walk" + std::to_string(i) + "\">" +
                                       xml_escape(inputs[i].label) + "</a>";
    if (!w.ok) {
      ++failed;
      out << "<tr class=\"failed\"><td>" << name << "</td><td colspan=\"7\">failed: "
          << xml_escape(w.error) << "</td></tr>\n";
      continue;
    }
    double local = NAN, heading = NAN, compass = NAN;
    if (w.result) {
      std::vector<double> a, b, c;
      for (const auto& s : w.result->scored) a.push_back(s.error_deg);
      for (const auto& s : w.result->heading_scored) {
        b.push_back(s.error_deg);
        if (s.compass_error_deg) c.push_back(*s.compass_error_deg);
      }
      local = median_of(a);
      heading = median_of(b);
      compass = median_of(c);
    }
    out << "<tr><td>" << name << "</td><td>" << xml_escape(w.format) << "</td><td>"
        << num(w.duration_s, 1) << "</td><td>" << xml_escape(w.placement_label) << "</td><td>"
        << w.steps << "</td><td>" << num(local, 1) << "</td><td>" << num(heading, 1)
        << "</td><td>" << num(compass, 1) << "</td></tr>\n";
  }
  out << "</table>\n</details>\n";
  if (failed > 0)
    out << "<p class=\"failed\">" << failed << " recording(s) failed (listed in the table).</p>\n";
  std::size_t shown = 0;
  for (const auto& w : walks)
    if (!w.section.empty()) {
      out << w.section;
      ++shown;
    }
  const std::size_t ok = walks.size() - failed;
  if (shown < ok)
    out << "<p>" << ok - shown << " more walk(s) not drawn one by one (--max-walks "
        << o.max_walks << "); they are in the table and the distributions.</p>\n";
  out << "</body>\n</html>\n";
}

void run_report(const ReportOptions& o) {
  const auto inputs = collect(o.paths);
  std::vector<WalkOutcome> walks(inputs.size());
  parallel_for(inputs.size(), job_count(o.jobs, inputs.size()),
               [&](std::size_t i) { walks[i] = process(i, inputs[i], o); });
  std::ofstream f(o.output);
  if (!f) throw InputError(o.output, 0, "cannot open for writing");
  write_page(f, inputs, walks, o);
  f.close();
  if (!f) throw InputError(o.output, 0, "write failed");
  std::size_t failed = 0;
  for (std::size_t i = 0; i < walks.size(); ++i)
    if (!walks[i].ok) {
      ++failed;
      std::cerr << "walkcompass report: " << inputs[i].path << ": " << walks[i].error << '\n';
    }
  std::cerr << "walkcompass report: wrote " << o.output << " (" << inputs.size()
            << " recordings, " << failed << " failed)\n";
  if (failed > 0) throw CLI::RuntimeError(1);
}

}  // namespace

void register_report(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML page (inline SVG figures, no scripts, no network) for the\n"
      "recordings given. Per walk: the walking heading over time (estimate, raw compass, truth\n"
      "where present; flagged steps shaded), the walking direction in the phone frame over time\n"
      "(beside truth local_* where present), and the dead-reckoned track (each heel strike\n"
      "advances --step-length m along its heading) beside the true track. Over every walk with\n"
      "truth, per placement: the cumulative error distributions of the local direction (beside\n"
      "PCA with the truth's sign and the device y axis) and of the heading (per north source\n"
      "in --cdf-north, beside the raw compass and the complementary filter), scored as `eval`\n"
      "scores them. Units: s, degrees, metres. docs/report.md.");
  cmd->add_option("PATH", o->paths,
                  "recordings (any format `run` reads) or directories holding walkcompass trace\n"
                  "directories (a corpus)")
      ->required();
  cmd->add_option("-o,--output", o->output, "the HTML file to write")->required();
  cmd->add_option("--step-length", o->step_length_m, "m, distance per heel strike on the tracks")
      ->check(CLI::Range(0.1, 3.0))
      ->capture_default_str();
  cmd->add_option("--max-walks", o->max_walks,
                  "walks drawn one by one (the first in path order); all are in the table and\n"
                  "the distributions")
      ->capture_default_str();
  cmd->add_option("--cdf-north", o->cdf_north,
                  "more north sources in the heading distributions (one estimator run each per\n"
                  "walk with truth), beside --north; may be repeated")
      ->check(CLI::IsMember({"robust", "tracking", "complementary", "fusion", "imt", "compass"}))
      ->delimiter(',');
  cmd->add_option("-j,--jobs", o->jobs, "recordings processed at once (0 = one per hardware thread)")
      ->capture_default_str();
  add_estimator_options(*cmd, o->est);
  add_strict_option(*cmd, o->strict);
  cmd->footer("Exit codes: 0 written, 1 some recordings failed (the page lists them), 2 bad input.");
  cmd->callback([o] { run_report(*o); });
}

}  // namespace walkcompass::cli
