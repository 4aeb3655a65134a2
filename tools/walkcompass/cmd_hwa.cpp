// walkcompass hwa CORPUS: Human Walk Analysis from motion capture (paper section 4.1, done with
// truth instead of video). For every heel strike the estimator detects, the levelled acceleration
// around it is projected on the TRUE walking frame (forward, lateral, vertical; truth's local_*)
// and averaged per placement, user and leg as a function of the step phase.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "options.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/io/output_file.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/local/forward_template.hpp"
#include "walkcompass/local/local_direction.hpp"
#include "walkcompass/report/svg_plot.hpp"

namespace walkcompass::cli {
namespace {

constexpr int kProfileBins = 40;  // over phase [-1, 1): one stride centred on the heel strike

struct Profile {
  double fwd[kProfileBins] = {}, lat[kProfileBins] = {}, ver[kProfileBins] = {};
  double fwd2[kProfileBins] = {};
  double n[kProfileBins] = {};
  double period_sum = 0.0;
  std::size_t steps = 0;
};

// Sign-rule analysis: for each lag (in step periods), the share of steps whose covariance of the
// forward and the lagged vertical acceleration over the stride is positive.
constexpr int kLags = 21;  // -0.5 ... +0.5 step periods
struct SignStats {
  double positive[kLags] = {};
  double steps = 0;
  double pca_axis_err_sum = 0;  // |angle between the principal axis and the walking axis|, deg
  std::vector<double> pca_axis_err;
};

struct Key {
  std::string placement, user, leg;
  auto operator<=>(const Key&) const = default;
};

std::string user_of(const TraceMeta& m) {
  const auto p = m.trace.find('_');
  return p == std::string::npos ? m.trace : m.trace.substr(0, p);
}

std::string group_of(const TraceMeta& m, bool by_detail) {
  if (by_detail && !m.placement_detail.empty()) return m.placement_label + "/" + m.placement_detail;
  return m.placement_label;
}

// Step-periodic forward template (phase mod 1, both legs pooled) from a set of profiles.
ForwardTemplate fold(const std::vector<const Profile*>& ps) {
  double sum[ForwardTemplate::kBins] = {}, cnt[ForwardTemplate::kBins] = {};
  for (const Profile* p : ps)
    for (int b = 0; b < kProfileBins; ++b) {
      const double phase = -1.0 + (b + 0.5) * 2.0 / kProfileBins;
      double folded = phase - std::floor(phase);
      const int tb = std::min(ForwardTemplate::kBins - 1,
                              static_cast<int>(folded * ForwardTemplate::kBins));
      sum[tb] += p->fwd[b];
      cnt[tb] += p->n[b];
    }
  ForwardTemplate t;
  for (int i = 0; i < ForwardTemplate::kBins; ++i)
    t.value[static_cast<std::size_t>(i)] = cnt[i] > 0 ? sum[i] / cnt[i] : 0.0;
  t.normalise();
  return t;
}

double correlation(const ForwardTemplate& a, const ForwardTemplate& b) {
  double ab = 0, aa = 0, bb = 0;
  for (int i = 0; i < ForwardTemplate::kBins; ++i) {
    ab += a.value[static_cast<std::size_t>(i)] * b.value[static_cast<std::size_t>(i)];
    aa += a.value[static_cast<std::size_t>(i)] * a.value[static_cast<std::size_t>(i)];
    bb += b.value[static_cast<std::size_t>(i)] * b.value[static_cast<std::size_t>(i)];
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

// Three panels (forward, lateral, vertical), each a plot of report/svg_plot (ticks, axis labels
// with units, a legend, the title above the plot), stacked in one SVG file.
void write_svg(const std::string& path, const std::string& placement,
               const std::map<Key, Profile>& profiles) {
  io::OutputFile svg_file(path);  // renamed over `path` once complete
  std::ostream& svg = svg_file.stream();
  constexpr double kW = 760.0, kH = 300.0;  // px, one panel
  const char* names[3] = {"forward", "lateral", "vertical"};
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kW << "' height='" << 3 * kH
      << "' viewBox='0 0 " << kW << ' ' << 3 * kH << "'>\n";
  for (int panel = 0; panel < 3; ++panel) {
    report::Plot plot;
    plot.id = std::string("hwa-") + names[panel];
    plot.title = "HWA " + placement + ": " + names[panel] +
                 " acceleration around the heel strike (true walking frame)";
    plot.x_label = "step phase (heel strikes: 0 this one, -1 the previous-but-one)";
    plot.y_label = "mean acceleration (m/s^2)";
    plot.width = kW;
    plot.height = kH;
    plot.x_min = -1.0;
    plot.x_max = 1.0;
    plot.x_ticks = {-1.0, -0.5, 0.0, 0.5, 1.0};
    std::vector<report::Series> series;
    int ci = 0;
    for (const auto& [k, p] : profiles) {
      if (k.placement != placement) continue;
      const double* arr = panel == 0 ? p.fwd : panel == 1 ? p.lat : p.ver;
      report::Series s;
      s.label = k.user + ' ' + k.leg;
      s.color = colours[(ci / 2) % 4];
      s.dashed = k.leg == "secondary";
      for (int b = 0; b < kProfileBins; ++b) {
        s.x.push_back(-1.0 + (b + 0.5) * 2.0 / kProfileBins);
        s.y.push_back(p.n[b] > 0 ? arr[b] / p.n[b] : NAN);
      }
      series.push_back(std::move(s));
      ++ci;
    }
    svg << "<g transform='translate(0," << panel * kH << ")'>\n"
        << report::svg_plot(plot, series) << "</g>\n";
  }
  svg << "</svg>\n";
  svg_file.commit();
}

struct HwaArgs {
  std::vector<std::string> corpus;
  std::string outdir = "hwa";
  std::string fit_user;  ///< empty: the first user in alphabetical order
  bool by_detail = false;
  EstimatorOptions est;
  bool strict = false;
};

using GroupUser = std::pair<std::string, std::string>;  // (placement group, user)
// Per-step error of each candidate rule (degrees), before any median filter.
using CandidateErrors = std::map<GroupUser, std::map<std::string, std::vector<double>>>;

// What the step observer gathers over every trace.
struct HwaTotals {
  io::InputSummary input;
  std::map<Key, Profile> profiles;
  std::map<GroupUser, SignStats> signs;
  CandidateErrors cand;
  std::size_t used = 0;  // traces with truth
};

// The sign rule's share per lag: covariance of forward (truth, `f0`: levelled frame, unit) and
// lagged vertical acceleration over the window.
void add_sign_lags(const StepWindow& w, const Vec3& f0, SignStats& st) {
  st.steps += 1;
  const double dt = (w.samples.back().t - w.samples.front().t) /
                    static_cast<double>(w.samples.size() - 1);
  for (int li = 0; li < kLags; ++li) {
    const double lag = -0.5 + 0.05 * li;
    const auto shift = static_cast<std::ptrdiff_t>(std::lround(lag * w.period / dt));
    double c = 0.0;
    for (std::size_t i = 0; i < w.samples.size(); ++i) {
      const auto j = static_cast<std::ptrdiff_t>(i) + shift;
      if (j < 0 || j >= static_cast<std::ptrdiff_t>(w.samples.size())) continue;
      c += w.samples[i].accel.dot(f0) * w.samples[static_cast<std::size_t>(j)].accel.z();
    }
    if (c > 0) st.positive[li] += 1;
  }
}

// Each candidate rule's error (deg) against the true forward `f0`, and the principal axis's.
void add_candidate_errors(const StepWindow& w, const StepEvent& e, const Vec3& f0,
                          std::map<std::string, std::vector<double>>& c, SignStats& st) {
  auto err = [&](const std::optional<StepDirection>& d) {
    if (!d) return 180.0;
    return std::acos(std::clamp(d->world.dot(f0), -1.0, 1.0)) * 180.0 / 3.14159265358979;
  };
  c["template"].push_back(err(hwa_step_direction(w, builtin_forward_template(e.placement))));
  c["RULE"].push_back(err(hwa_rule_step_direction(w, e.placement, EstimatorSettings{}.local)));
  for (double lag : {0.0, 0.05, 0.1, 0.15, 0.2, 0.25}) {
    std::ostringstream name;
    name << "cov@" << lag;
    c[name.str()].push_back(err(covariance_step_direction(w, lag)));
  }
  for (double lag : {-0.1, 0.0, 0.1}) {
    std::ostringstream name;
    name << "axis@" << lag;
    c[name.str()].push_back(err(axis_sign_step_direction(w, lag)));
  }
  if (auto ax = principal_axis(w)) {
    const double cosang = std::min(1.0, std::abs(ax->dot(f0)));
    st.pca_axis_err.push_back(std::acos(cosang) * 180.0 / 3.14159265358979);
  }
}

// The window's samples projected on the true walking frame, binned by step phase.
void add_profile_samples(const StepWindow& w, const Trace& trace, Profile& p) {
  for (const auto& s : w.samples) {
    auto ts = eval::truth_at(trace.truth, s.t);
    if (!ts || !ts->local) continue;
    Vec3 f = s.orientation * *ts->local;
    f.z() = 0.0;
    if (f.norm() < 1e-6) continue;
    f.normalize();
    const Vec3 l = Vec3::UnitZ().cross(f);  // left of the walking direction
    const double phase = (s.t - w.t) / w.period;
    const int b = static_cast<int>(std::floor((phase + 1.0) / 2.0 * kProfileBins));
    if (b < 0 || b >= kProfileBins) continue;
    const double fw = s.accel.dot(f);
    p.fwd[b] += fw;
    p.fwd2[b] += fw * fw;
    p.lat[b] += s.accel.dot(l);
    p.ver[b] += s.accel.z();
    p.n[b] += 1.0;
  }
}

// One trace through the estimator, its steps added to `t` (a trace without truth is skipped).
void analyse_trace(const HwaArgs& args, const std::string& dir, HwaTotals& t) {
  io::InputSummary summary;
  io::ReadOptions ro;
  ro.strict = args.strict;
  ro.summary = &summary;
  const Trace trace = io::read_trace(dir, ro);
  t.input.add_counts(summary);
  if (summary.rejected() > 0) print_input_summary("walkcompass hwa: ", dir, summary);
  if (!trace.has_truth || trace.truth.empty() || !trace.truth.front().local) return;
  EstimatorOptions o = args.est;
  if (o.placement == "auto") o.placement = "meta";  // analysis of KNOWN placements
  Estimator est(make_settings(o, trace.meta));
  const std::string user = user_of(trace.meta);
  est.set_step_observer([&](const StepWindow& w, const StepEvent& e) {
    auto at = eval::truth_at(trace.truth, w.t);
    if (!at || !at->valid || w.period <= 0.0) return;
    const std::string group = group_of(trace.meta, args.by_detail);
    Profile& p = t.profiles[{group, user, std::string(to_string(e.leg))}];
    p.period_sum += w.period;
    ++p.steps;
    Vec3 f0 = w.orientation_at_t * *at->local;
    f0.z() = 0.0;
    if (f0.norm() > 1e-6 && w.samples.size() > 10) {
      f0.normalize();
      SignStats& st = t.signs[{group, user}];
      add_sign_lags(w, f0, st);
      add_candidate_errors(w, e, f0, t.cand[{group, user}], st);
    }
    add_profile_samples(w, trace, p);
  });
  StepEvent e;
  for (const auto& s : merged_samples(trace)) {
    est.push(s);
    while (est.poll(e)) {
    }
  }
  est.finish();
  ++t.used;
}

// OUTDIR/hwa_profiles.csv; returns the placements seen.
std::set<std::string> write_profiles_csv(const std::string& csv_path,
                                         const std::map<Key, Profile>& profiles) {
  io::OutputFile csv_file(csv_path);  // each output renamed over its target once complete
  std::ostream& csv = csv_file.stream();
  csv << "placement,user,leg,steps,mean_period_s,phase,time_s,forward,forward_sd,lateral,"
         "vertical,samples\n";
  std::set<std::string> placements;
  for (const auto& [k, p] : profiles) {
    placements.insert(k.placement);
    const double period = p.period_sum / static_cast<double>(p.steps);
    for (int b = 0; b < kProfileBins; ++b) {
      if (p.n[b] == 0) continue;
      const double phase = -1.0 + (b + 0.5) * 2.0 / kProfileBins;
      const double m = p.fwd[b] / p.n[b];
      csv << k.placement << ',' << k.user << ',' << k.leg << ',' << p.steps << ','
          << period << ',' << phase << ',' << phase * period << ',' << m << ','
          << std::sqrt(std::max(0.0, p.fwd2[b] / p.n[b] - m * m)) << ','
          << p.lat[b] / p.n[b] << ',' << p.ver[b] / p.n[b] << ',' << p.n[b] << '\n';
    }
  }
  csv_file.commit();
  return placements;
}

// Templates fitted on `fit_user`, checked on the others: a Markdown table on stdout; returns
// the templates as the rows of a C++ table.
std::string print_templates(const std::set<std::string>& placements,
                            const std::map<Key, Profile>& profiles, const std::string& fit_user) {
  std::ostringstream table;
  std::cout << "| placement | steps (fit user) | phase of strongest deceleration (fit) | "
               "correlation with other users |\n|---|---|---|---|\n";
  for (const auto& pl : placements) {
    std::vector<const Profile*> fit;
    std::map<std::string, std::vector<const Profile*>> others;
    std::size_t steps = 0;
    for (const auto& [k, p] : profiles) {
      if (k.placement != pl) continue;
      if (k.user == fit_user) {
        fit.push_back(&p);
        steps += p.steps;
      } else {
        others[k.user].push_back(&p);
      }
    }
    if (fit.empty()) continue;
    const ForwardTemplate t = fold(fit);
    int argmin = 0;
    for (int i = 1; i < ForwardTemplate::kBins; ++i)
      if (t.value[static_cast<std::size_t>(i)] < t.value[static_cast<std::size_t>(argmin)])
        argmin = i;
    std::cout << "| " << pl << " | " << steps << " | "
              << (argmin + 0.5) / ForwardTemplate::kBins << " | ";
    for (const auto& [u, ps] : others)
      std::cout << u << ' ' << std::fixed << std::setprecision(2) << correlation(t, fold(ps))
                << ' ';
    std::cout << "|\n";
    table << "    {\"" << pl << "\", {";
    for (int i = 0; i < ForwardTemplate::kBins; ++i)
      table << (i ? ", " : "") << std::setprecision(3) << t.value[static_cast<std::size_t>(i)];
    table << "}},\n";
  }
  return table.str();
}

// The sign rule's best lag per placement and user, and the principal axis's error (stdout).
void print_sign_rule(std::map<GroupUser, SignStats>& signs) {
  std::cout << "\nSign rule: share of steps where the stride covariance of forward and lagged "
               "vertical acceleration is positive (lag in step periods); median angle of the "
               "principal horizontal axis to the walking axis\n| placement | user | steps | "
               "best lag | share at best lag | share at lag 0 | PCA axis median deg |\n"
               "|---|---|---|---|---|---|---|\n";
  for (auto& [k, st] : signs) {
    int best = 0;
    for (int li = 0; li < kLags; ++li)
      if (std::abs(st.positive[li] / st.steps - 0.5) > std::abs(st.positive[best] / st.steps - 0.5))
        best = li;
    std::sort(st.pca_axis_err.begin(), st.pca_axis_err.end());
    std::cout << "| " << k.first << " | " << k.second << " | " << st.steps << " | "
              << std::setprecision(2) << -0.5 + 0.05 * best << " | "
              << st.positive[best] / st.steps << " | " << st.positive[10] / st.steps << " | "
              << (st.pca_axis_err.empty() ? 0.0 : st.pca_axis_err[st.pca_axis_err.size() / 2])
              << " |\n";
  }
}

// Each candidate rule's median error and share of flips per placement and user (stdout).
void print_candidates(CandidateErrors& cand) {
  std::cout << "\nPer-step error of each rule (before the median filter), median deg / share > 90 deg\n";
  for (auto& [k, m] : cand) {
    std::cout << k.first << ' ' << k.second << ':';
    for (auto& [name, v] : m) {
      std::sort(v.begin(), v.end());
      const double flips = static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x > 90.0; })) / static_cast<double>(v.size());
      std::cout << "  " << name << ' ' << std::setprecision(3) << v[v.size() / 2] << '/' << std::setprecision(2) << flips;
    }
    std::cout << '\n';
  }
}

void write_sign_rule_csv(const std::string& path, const std::map<GroupUser, SignStats>& signs) {
  io::OutputFile sc_file(path);
  std::ostream& sc = sc_file.stream();
  sc << "placement,user,steps,lag_step_periods,share_positive\n";
  for (const auto& [k, st] : signs)
    for (int li = 0; li < kLags; ++li)
      sc << k.first << ',' << k.second << ',' << st.steps << ',' << -0.5 + 0.05 * li << ','
         << st.positive[li] / st.steps << '\n';
  sc_file.commit();
}

void run_hwa(const HwaArgs& args) {
  // Refused before anything is read: an output folder that is one of the inputs.
  io::check_output_not_input(args.outdir, args.corpus, "");
  HwaTotals t;
  for (const auto& root : args.corpus)
    for (const auto& dir : io::find_traces(root)) analyse_trace(args, dir, t);
  if (t.used == 0) throw std::runtime_error("no trace with truth local_* found under the corpus");
  std::error_code ec;
  std::filesystem::create_directories(args.outdir, ec);
  if (ec) throw io::OutputError(args.outdir, "cannot create directory: " + ec.message());
  const std::string csv_path = args.outdir + "/hwa_profiles.csv";
  const std::set<std::string> placements = write_profiles_csv(csv_path, t.profiles);
  std::cerr << "walkcompass hwa: " << t.used << " traces; wrote " << csv_path << '\n';
  for (const auto& pl : placements) {
    std::string file = pl;
    std::replace(file.begin(), file.end(), '/', '-');
    write_svg(args.outdir + "/hwa_" + file + ".svg", pl, t.profiles);
  }
  std::string fit_user = args.fit_user;
  for (const auto& [k, p] : t.profiles)
    if (args.fit_user.empty() && (fit_user.empty() || k.user < fit_user)) fit_user = k.user;
  const std::string table = print_templates(placements, t.profiles, fit_user);
  print_sign_rule(t.signs);
  print_candidates(t.cand);
  write_sign_rule_csv(args.outdir + "/hwa_sign_rule.csv", t.signs);
  const std::string inc = args.outdir + "/forward_templates.inc";
  io::OutputFile inc_file(inc);
  inc_file.stream() << "// Generated by `walkcompass hwa` (fit user " << fit_user
                     << "): step-periodic forward profiles, 20 bins over phase [0, 1).\n"
                     << table;
  inc_file.commit();
  std::cerr << "walkcompass hwa: templates in " << inc << '\n';
  io::print_summary(std::cerr, t.input, "walkcompass hwa: input, all traces: ");
}

}  // namespace

void register_hwa(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "hwa",
      "Human Walk Analysis: average, per placement, user and leg, the acceleration in the TRUE\n"
      "walking frame (forward, lateral, vertical; from truth.csv's local_*) around each detected\n"
      "heel strike, as a function of the step phase (phase = (t - t_strike) / step period, over\n"
      "[-1, 1)). Writes OUTDIR/hwa_profiles.csv, one SVG plot per placement, and the forward\n"
      "templates fitted on --fit-user (step-periodic, both legs pooled) as a C++ table, with their\n"
      "correlation against the same template measured on every other user.");
  auto args = std::make_shared<HwaArgs>();
  cmd->add_option("CORPUS", args->corpus, "trace directories or folders containing them")
      ->required();
  cmd->add_option("-o,--output", args->outdir, "output folder")->capture_default_str();
  cmd->add_option("--fit-user", args->fit_user,
                  "user (trace-name prefix) whose traces the templates are fitted on (default: the\n"
                  "first in alphabetical order; the others check them)");
  cmd->add_flag("--by-detail", args->by_detail,
                "group by meta.json's placement_detail too (e.g. pocket/FrontPocket, "
                "pocket/BackPocket)");
  add_estimator_options(*cmd, args->est);
  add_strict_option(*cmd, args->strict);
  cmd->callback([args] { run_hwa(*args); });
}

}  // namespace walkcompass::cli
