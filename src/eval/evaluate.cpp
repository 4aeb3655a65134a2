// walkcompass — scoring step events against ground truth (see evaluate.hpp).
#include "walkcompass/eval/evaluate.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

namespace walkcompass::eval {
namespace {

// Merges the '+'-joined source names of `more` into the '+'-joined list `list`: each once, sorted.
void add_source(std::string& list, std::string_view more) {
  std::vector<std::string> names;
  const auto split = [&names](std::string_view l) {
    for (std::size_t a = 0; a < l.size();) {
      const std::size_t b = std::min(l.find('+', a), l.size());
      if (b > a) names.emplace_back(l.substr(a, b - a));
      a = b + 1;
    }
  };
  split(list);
  split(more);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  list.clear();
  for (const auto& n : names) list += (list.empty() ? "" : "+") + n;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<Placement, 5> kPlacements = {Placement::unknown, Placement::palm,
                                                  Placement::pocket, Placement::swing,
                                                  Placement::ear};

std::size_t placement_index(Placement p) noexcept {
  const auto i = static_cast<std::size_t>(p);
  return i < kPlacements.size() ? i : 0;
}

double share(std::size_t part, std::size_t whole) {
  return whole == 0 ? kNaN : static_cast<double>(part) / static_cast<double>(whole);
}

// ---- a tiny fixed-width Markdown table -------------------------------------------------------

// Display width of a UTF-8 string (code points; every character used here is one column wide).
std::size_t display_width(const std::string& s) {
  std::size_t w = 0;
  for (unsigned char c : s) {
    if ((c & 0xC0u) != 0x80u) ++w;
  }
  return w;
}

class Table {
 public:
  // `right` per column: true = numbers (right-aligned).
  Table(std::vector<std::string> header, std::vector<bool> right)
      : header_(std::move(header)), right_(std::move(right)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  [[nodiscard]] bool empty() const { return rows_.empty(); }

  void print(std::ostream& out) const {
    std::vector<std::size_t> width(header_.size(), 3);
    for (std::size_t c = 0; c < header_.size(); ++c) width[c] = std::max(width[c], display_width(header_[c]));
    for (const auto& r : rows_) {
      for (std::size_t c = 0; c < r.size() && c < width.size(); ++c) {
        width[c] = std::max(width[c], display_width(r[c]));
      }
    }
    auto line = [&](const std::vector<std::string>& cells) {
      out << '|';
      for (std::size_t c = 0; c < width.size(); ++c) {
        const std::string cell = c < cells.size() ? cells[c] : std::string();
        const std::string pad(width[c] - display_width(cell), ' ');
        out << ' ' << (right_[c] ? pad + cell : cell + pad) << " |";
      }
      out << '\n';
    };
    line(header_);
    out << '|';
    for (std::size_t c = 0; c < width.size(); ++c) {
      out << (right_[c] ? std::string(width[c] + 1, '-') + ":|" : ":" + std::string(width[c] + 1, '-') + "|");
    }
    out << '\n';
    for (const auto& r : rows_) line(r);
  }

 private:
  std::vector<std::string> header_;
  std::vector<bool> right_;
  std::vector<std::vector<std::string>> rows_;
};

std::string fmt(double v, int decimals) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}
std::string pct(double share_value) { return fmt(100.0 * share_value, 1); }
std::string num(std::size_t v) { return std::to_string(v); }

// A group's placement column: the label, then its os and walker when split by them.
std::string group_label(const std::string& placement, const std::string& os, const std::string& walker) {
  std::string s = placement;
  if (!os.empty()) s += " (" + os + ")";
  if (!walker.empty()) s += " [" + walker + "]";
  return s;
}

std::vector<std::string> stats_cells(const ErrorStats& s) {
  return {num(s.n),          fmt(s.median, 1),          fmt(s.p75, 1),
          fmt(s.p90, 1),     pct(s.flip_share),         "",  // coverage filled by the caller
          num(s.n_straight), fmt(s.median_straight, 1), fmt(s.p75_straight, 1),
          fmt(s.p90_straight, 1), pct(s.flip_share_straight), "-"};  // 1-sigma: by the caller
}

std::vector<std::string> stats_header() {
  return {"n", "median", "p75", "p90", ">90° %", "coverage %", "n_s", "median_s", "p75_s", "p90_s",
          ">90°_s %", "in 1σ %"};
}

void print_legend(std::ostream& out, const EvalSettings& s) {
  out << "Local walking direction error, degrees: angle in the horizontal plane between the "
         "estimate and truth local_* at the event time (events with an estimate, valid truth "
         "only; pooled over the events of all traces in a row).\n"
      << ">" << fmt(s.flip_threshold_deg, 0) << "° % = share of estimates off by more than "
      << fmt(s.flip_threshold_deg, 0) << "° (sign flips). coverage % = share of valid truth time "
      << "with an estimate at most " << fmt(s.coverage_max_age, 1) << " s old, after the first "
      << s.coverage_warmup_steps << " steps of each walk. _s = straight walking only (truth "
      << "heading changes < " << fmt(s.straight_max_change_deg, 0) << "° over ±"
      << fmt(s.straight_half_window, 1) << " s). in 1σ % = share of errors at most the event's "
      << "stated local_sigma_deg (68% for an honest 1-sigma). Baselines are scored at the same "
      << "events; "
      << "\"PCA, oracle sign\" takes its sign from the truth (at most 90° off).\n\n";
}

// ---- JSON helpers ------------------------------------------------------------------------------

nlohmann::json jnum(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

nlohmann::json json_of(const ErrorStats& s) {
  return {{"n", s.n},
          {"median_deg", jnum(s.median)},
          {"p75_deg", jnum(s.p75)},
          {"p90_deg", jnum(s.p90)},
          {"flip_share", jnum(s.flip_share)},
          {"n_straight", s.n_straight},
          {"median_straight_deg", jnum(s.median_straight)},
          {"p75_straight_deg", jnum(s.p75_straight)},
          {"p90_straight_deg", jnum(s.p90_straight)},
          {"flip_share_straight", jnum(s.flip_share_straight)}};
}

nlohmann::json json_of(const Coverage& c) {
  return {{"valid_rows", c.valid_rows}, {"covered_rows", c.covered_rows}, {"share", jnum(c.share())}};
}

nlohmann::json json_of(const StepMatch& m) {
  return {{"true_positives", m.true_positives},
          {"false_positives", m.false_positives},
          {"false_negatives", m.false_negatives},
          {"precision", jnum(m.precision())},
          {"recall", jnum(m.recall())},
          {"f1", jnum(m.f1())},
          {"offset_median_s", jnum(median(m.offsets))},
          {"offset_p25_s", jnum(percentile(m.offsets, 25.0))},
          {"offset_p75_s", jnum(percentile(m.offsets, 75.0))}};
}

nlohmann::json json_of_counts(const std::array<std::size_t, 5>& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kPlacements.size(); ++i) j[std::string(to_string(kPlacements[i]))] = counts[i];
  return j;
}

template <class Map>
nlohmann::json json_methods(const Map& methods, const std::vector<std::string>& order) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& name : order) {
    const auto it = methods.find(name);
    if (it != methods.end()) j[name] = json_of(it->second);
  }
  return j;
}

std::vector<std::string> ordered_methods(const std::map<std::string, ErrorStats>& m) {
  std::vector<std::string> order;
  for (const char* name : {kMethodWalkCompass, kMethodPca, kMethodDeviceY}) {
    if (m.count(name) != 0) order.emplace_back(name);
  }
  for (const auto& [name, stats] : m) {
    (void)stats;
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  }
  return order;
}

// Clockwise angle (seen from above, `up` pointing at the viewer) from a to b in the plane
// perpendicular to up, degrees in (-180, 180]; NaN when either is (nearly) along up.
double clockwise_deg(const Vec3& a, const Vec3& b, const Vec3& up_in) {
  const Vec3 up = up_in.normalized();
  const Vec3 ah = a - a.dot(up) * up;
  const Vec3 bh = b - b.dot(up) * up;
  if (ah.norm() < 1e-9 || bh.norm() < 1e-9) return kNaN;
  return std::atan2(-up.dot(ah.cross(bh)), ah.dot(bh)) * 180.0 / 3.14159265358979323846;
}

nlohmann::json json_of(const HeadingStats& s) {
  return {{"n", s.n}, {"median_deg", jnum(s.median)}, {"p75_deg", jnum(s.p75)}, {"p90_deg", jnum(s.p90)}};
}

}  // namespace

HeadingStats heading_stats(const std::vector<double>& errors) {
  HeadingStats s;
  s.n = errors.size();
  s.median = percentile(errors, 50.0);
  s.p75 = percentile(errors, 75.0);
  s.p90 = percentile(errors, 90.0);
  return s;
}

void merge_baseline(TraceResult& r, const TraceResult& baseline) {
  // Both lists are in event order; match by time (the same events, so equal times).
  std::size_t j = 0;
  for (auto& h : r.heading_scored) {
    while (j < baseline.heading_scored.size() && baseline.heading_scored[j].t < h.t) ++j;
    if (j >= baseline.heading_scored.size()) break;
    const auto& b = baseline.heading_scored[j];
    if (b.t != h.t) continue;
    h.baseline_error_deg = b.error_deg;
    h.baseline_north_only_error_deg = b.north_only_error_deg;
  }
}

std::vector<HeadingGroup> aggregate_heading(const std::vector<TraceResult>& traces, bool by_walker) {
  struct Pool {
    HeadingGroup g;
    std::vector<double> h, c, no, cno, b, bno, loc, pc;
    std::size_t fix = 0, in_sigma = 0, with_sigma = 0;
  };
  std::map<std::tuple<std::string, std::string, std::string, std::string>, Pool> pools;
  for (const auto& t : traces) {
    if (t.heading_scored.empty()) continue;
    const std::string dist =
        !t.magnetic_disturbance ? std::string("-") : (*t.magnetic_disturbance ? "dist" : "nodist");
    const std::string walker = by_walker ? t.walker : std::string();
    Pool& p = pools[{t.dataset, t.placement_label, dist, walker}];
    p.g.dataset = t.dataset;
    p.g.placement_label = t.placement_label;
    p.g.disturbance = dist;
    p.g.walker = walker;
    add_source(p.g.north_source, t.north_source);
    ++p.g.traces;
    for (const auto& s : t.heading_scored) {
      p.h.push_back(s.error_deg);
      if (s.compass_error_deg) p.c.push_back(*s.compass_error_deg);
      if (s.north_only_error_deg) p.no.push_back(*s.north_only_error_deg);
      if (s.compass_north_only_error_deg) p.cno.push_back(*s.compass_north_only_error_deg);
      if (s.baseline_error_deg) p.b.push_back(*s.baseline_error_deg);
      if (s.baseline_north_only_error_deg) p.bno.push_back(*s.baseline_north_only_error_deg);
      if (s.local_error_deg) p.loc.push_back(*s.local_error_deg);
      if (s.phone_compass_error_deg) p.pc.push_back(*s.phone_compass_error_deg);
      p.fix += s.magnetic_fix ? 1 : 0;
      if (s.sigma_deg) {
        ++p.with_sigma;
        p.in_sigma += s.error_deg <= *s.sigma_deg ? 1 : 0;
      }
    }
  }
  std::vector<HeadingGroup> out;
  for (auto& [key, p] : pools) {
    (void)key;
    p.g.heading = heading_stats(p.h);
    p.g.compass = heading_stats(p.c);
    p.g.north_only = heading_stats(p.no);
    p.g.compass_north_only = heading_stats(p.cno);
    p.g.baseline = heading_stats(p.b);
    p.g.baseline_north_only = heading_stats(p.bno);
    p.g.local = heading_stats(p.loc);
    p.g.phone_compass = heading_stats(p.pc);
    p.g.fix_share = share(p.fix, p.h.size());
    p.g.sigma_coverage = share(p.in_sigma, p.with_sigma);
    out.push_back(std::move(p.g));
  }
  return out;
}

// ---- statistics --------------------------------------------------------------------------------

ErrorStats error_stats(const std::vector<double>& errors, const std::vector<char>& straight,
                       double flip_threshold_deg) {
  ErrorStats s;
  std::vector<double> st;
  std::size_t flips = 0;
  std::size_t flips_s = 0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const bool is_s = i < straight.size() && straight[i] != 0;
    const bool flip = errors[i] > flip_threshold_deg;
    flips += flip ? 1 : 0;
    if (is_s) {
      st.push_back(errors[i]);
      flips_s += flip ? 1 : 0;
    }
  }
  s.n = errors.size();
  s.median = percentile(errors, 50.0);
  s.p75 = percentile(errors, 75.0);
  s.p90 = percentile(errors, 90.0);
  s.flip_share = share(flips, s.n);
  s.n_straight = st.size();
  s.median_straight = percentile(st, 50.0);
  s.p75_straight = percentile(st, 75.0);
  s.p90_straight = percentile(st, 90.0);
  s.flip_share_straight = share(flips_s, s.n_straight);
  return s;
}

double Coverage::share() const noexcept {
  return valid_rows == 0 ? kNaN
                         : static_cast<double>(covered_rows) / static_cast<double>(valid_rows);
}

Coverage compute_coverage(const std::vector<TruthRow>& truth, const std::vector<StepEvent>& events,
                          const EvalSettings& settings) {
  std::vector<double> all_t;
  std::vector<double> est_t;
  all_t.reserve(events.size());
  for (const auto& e : events) {
    all_t.push_back(e.t);
    if (e.local) est_t.push_back(e.t);
  }
  std::sort(all_t.begin(), all_t.end());
  std::sort(est_t.begin(), est_t.end());

  // Warm-up intervals [from, to] of each walk.
  std::vector<std::pair<double, double>> warmup;
  const auto n_warm = static_cast<std::size_t>(std::max(settings.coverage_warmup_steps, 1));
  std::size_t first = 0;
  while (first < all_t.size()) {
    std::size_t last = first;  // last event of this walk
    while (last + 1 < all_t.size() && all_t[last + 1] - all_t[last] <= settings.walk_gap) ++last;
    const std::size_t nth = std::min(first + n_warm - 1, last);
    const double from = warmup.empty() ? -std::numeric_limits<double>::infinity() : all_t[first];
    warmup.emplace_back(from, all_t[nth]);
    first = last + 1;
  }

  Coverage c;
  std::size_t w = 0;
  for (const auto& row : truth) {
    if (!row.valid) continue;
    while (w < warmup.size() && warmup[w].second < row.t) ++w;
    if (w < warmup.size() && row.t >= warmup[w].first && row.t <= warmup[w].second) continue;
    ++c.valid_rows;
    const auto it = std::upper_bound(est_t.begin(), est_t.end(), row.t);
    if (it != est_t.begin() && row.t - *(it - 1) <= settings.coverage_max_age) ++c.covered_rows;
  }
  return c;
}

// ---- PCA baseline ------------------------------------------------------------------------------

PcaBaseline pca_baseline(const Trace& trace, const std::vector<double>& times,
                         const std::vector<double>& windows,
                         const std::vector<std::optional<Vec3>>& sign_reference,
                         const AttitudeSettings& attitude) {
  PcaBaseline out;
  out.direction.assign(times.size(), std::nullopt);
  out.up.assign(times.size(), std::nullopt);
  const auto& acc = trace.accelerometer;
  const auto& gyr = trace.gyroscope;
  if (times.empty() || acc.empty() || gyr.empty()) return out;

  // Attitude filter over accelerometer and gyroscope in time order (accelerometer first on equal
  // times, as merged_samples does); record the orientation after each accelerometer sample.
  AttitudeFilter filter(attitude);
  std::vector<double> at(acc.size());
  std::vector<Quat> q(acc.size(), Quat::Identity());
  std::vector<char> ok(acc.size(), 0);
  std::vector<Eigen::Vector2d> h(acc.size(), Eigen::Vector2d::Zero());
  std::size_t g = 0;
  for (std::size_t i = 0; i < acc.size(); ++i) {
    while (g < gyr.size() && gyr[g].t < acc[i].t) {
      filter.update_gyroscope(gyr[g].t, gyr[g].v);
      ++g;
    }
    filter.update_accelerometer(acc[i].t, acc[i].v);
    at[i] = acc[i].t;
    if (filter.initialised()) {
      q[i] = filter.orientation();
      const Vec3 lev = q[i] * acc[i].v;
      h[i] = Eigen::Vector2d(lev.x(), lev.y());
      ok[i] = 1;
    }
  }

  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const double w = k < windows.size() ? windows[k] : 1.1;
    if (!(w > 0.0)) continue;
    const auto lo = static_cast<std::size_t>(
        std::lower_bound(at.begin(), at.end(), t - 0.5 * w) - at.begin());
    const auto hi = static_cast<std::size_t>(
        std::upper_bound(at.begin(), at.end(), t + 0.5 * w) - at.begin());
    if (hi <= lo || hi - lo < 10) continue;
    if (at[hi - 1] - at[lo] < 0.8 * w) continue;  // window cut by the trace's ends or a gap
    bool all_ok = true;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t i = lo; i < hi; ++i) {
      if (!ok[i]) {
        all_ok = false;
        break;
      }
      mean += h[i];
    }
    if (!all_ok) continue;
    const double n = static_cast<double>(hi - lo);
    mean /= n;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t i = lo; i < hi; ++i) {
      const Eigen::Vector2d d = h[i] - mean;
      cov += d * d.transpose();
    }
    cov /= n;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    if (eig.info() != Eigen::Success) continue;
    const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // largest eigenvalue
    // Orientation at the sample nearest to t.
    std::size_t c = static_cast<std::size_t>(std::lower_bound(at.begin(), at.end(), t) - at.begin());
    if (c >= at.size()) c = at.size() - 1;
    if (c > 0 && std::abs(at[c - 1] - t) < std::abs(at[c] - t)) --c;
    if (!ok[c]) continue;
    const Quat inv = q[c].conjugate();
    Vec3 dir = inv * Vec3(axis.x(), axis.y(), 0.0);
    const Vec3 up = inv * Vec3::UnitZ();
    if (k < sign_reference.size() && sign_reference[k] && dir.dot(*sign_reference[k]) < 0.0) dir = -dir;
    out.direction[k] = dir.normalized();
    out.up[k] = up.normalized();
  }
  return out;
}

// ---- one trace ---------------------------------------------------------------------------------

namespace {

// What the trace is (names, placement, truth kinds) and how the events classified it.
TraceResult describe_trace(const Trace& trace, const std::vector<StepEvent>& events) {
  TraceResult r;
  r.path = trace.path;
  const std::filesystem::path p(trace.path);
  r.dataset = !trace.meta.dataset.empty() ? trace.meta.dataset
                                          : p.parent_path().filename().string();
  r.trace = !trace.meta.trace.empty() ? trace.meta.trace : p.filename().string();
  r.placement_label = trace.meta.placement_label.empty() ? std::string("unknown")
                                                         : trace.meta.placement_label;
  r.meta_placement = trace.meta.placement;
  r.os = trace.meta.os;
  r.walker = walker_of(r.dataset, r.trace);
  r.has_truth = trace.has_truth;
  r.has_steps = trace.has_steps;
  r.events = events.size();
  for (const auto& row : trace.truth) {
    if (row.local) {
      r.has_local_truth = true;
      break;
    }
  }
  for (const auto& e : events) {
    if (e.local) ++r.events_with_local;
    ++r.placement_counts[placement_index(e.placement)];
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < kPlacements.size(); ++i) {
    if (r.placement_counts[i] > r.placement_counts[best]) best = i;
  }
  r.majority_placement = kPlacements[best];
  return r;
}

// The events whose local direction was scored, with the truth's local direction at each.
struct LocalTruth {
  std::vector<std::optional<Vec3>> truth_local;
  std::vector<const StepEvent*> events;
};

// Local direction error at each event with an estimate and valid truth there (into r.scored).
LocalTruth score_local(const Trace& trace, const std::vector<StepEvent>& events,
                       const EvalSettings& settings, TraceResult& r) {
  LocalTruth lt;
  if (!r.has_local_truth) return lt;
  for (const auto& e : events) {
    if (!e.local) continue;
    const auto ta = truth_at(trace.truth, e.t, settings.truth_max_gap);
    if (!ta || !ta->valid || !ta->local) continue;
    const double err = horizontal_angle_deg(*e.local, *ta->local, e.gravity_dir);
    if (std::isnan(err)) continue;
    ScoredEvent s;
    s.t = e.t;
    s.step = e.step;
    s.leg = e.leg;
    s.placement = e.placement;
    s.flags = e.flags;
    s.straight = is_straight(trace.truth, e.t, settings.straight_half_window,
                             settings.straight_max_change_deg);
    s.error_deg = err;
    s.sigma_deg = e.local_sigma_deg;
    r.scored.push_back(s);
    lt.truth_local.push_back(ta->local);
    lt.events.push_back(&e);
  }
  return lt;
}

// The baselines at the scored events: PCA with the truth's sign, and device y on palm traces.
void score_local_baselines(const Trace& trace, const LocalTruth& lt, const EvalSettings& settings,
                           bool palm, TraceResult& r) {
  std::vector<double> times;
  std::vector<double> windows;
  for (const StepEvent* e : lt.events) {
    times.push_back(e->t);
    const double stride = e->step_period > 0.0 ? 2.0 * e->step_period : settings.default_stride;
    windows.push_back(std::clamp(stride, settings.min_stride, settings.max_stride));
  }
  const PcaBaseline pca = pca_baseline(trace, times, windows, lt.truth_local, settings.attitude);
  for (std::size_t i = 0; i < r.scored.size(); ++i) {
    const Vec3 up = pca.up[i] ? *pca.up[i] : lt.events[i]->gravity_dir;
    if (pca.direction[i]) {
      const double err = horizontal_angle_deg(*pca.direction[i], *lt.truth_local[i], up);
      if (!std::isnan(err)) r.scored[i].pca_error_deg = err;
    }
    if (palm) {
      const double err = horizontal_angle_deg(Vec3::UnitY(), *lt.truth_local[i], up);
      if (!std::isnan(err)) r.scored[i].device_y_error_deg = err;
    }
  }
}

// ErrorStats per method over the trace's scored events (into r.methods).
void local_method_stats(const EvalSettings& settings, bool palm, TraceResult& r) {
  std::vector<double> e_wc, e_pca, e_dy;
  std::vector<char> s_wc, s_pca, s_dy;
  for (const auto& s : r.scored) {
    e_wc.push_back(s.error_deg);
    s_wc.push_back(s.straight ? 1 : 0);
    if (s.pca_error_deg) {
      e_pca.push_back(*s.pca_error_deg);
      s_pca.push_back(s.straight ? 1 : 0);
    }
    if (s.device_y_error_deg) {
      e_dy.push_back(*s.device_y_error_deg);
      s_dy.push_back(s.straight ? 1 : 0);
    }
  }
  r.methods[kMethodWalkCompass] = error_stats(e_wc, s_wc, settings.flip_threshold_deg);
  if (settings.baselines) {
    r.methods[kMethodPca] = error_stats(e_pca, s_pca, settings.flip_threshold_deg);
    if (palm) r.methods[kMethodDeviceY] = error_stats(e_dy, s_dy, settings.flip_threshold_deg);
  }
}

// Global heading error at each event with a heading and valid truth (into r.heading_scored).
void score_heading(const Trace& trace, const std::vector<StepEvent>& events,
                   const EvalSettings& settings, TraceResult& r) {
  for (const auto& e : events) {
    if (!e.heading_deg) continue;
    // Every source the trace's events used, sorted, joined by '+' (the palm's
    // steps may take another north than the rest: GlobalDirectionSettings::palm_complementary).
    if (!e.north_source.empty()) add_source(r.north_source, e.north_source);
    const auto ta = truth_at(trace.truth, e.t, settings.truth_max_gap);
    if (!ta || !ta->valid) continue;
    HeadingScored h;
    h.t = e.t;
    h.error_deg = std::abs(wrap_deg(*e.heading_deg - ta->walk_heading_deg));
    if (e.compass_heading_deg) {
      h.compass_error_deg = std::abs(wrap_deg(*e.compass_heading_deg - ta->walk_heading_deg));
    }
    if (ta->local && e.local) h.local_error_deg = horizontal_angle_deg(*e.local, *ta->local, e.gravity_dir);
    if (e.compass_heading_deg && e.local) {
      // heading(y) = heading(local) + the clockwise angle from local to y.
      const double to_y = clockwise_deg(*e.local, Vec3::UnitY(), e.gravity_dir);
      if (!std::isnan(to_y)) {
        h.phone_compass_error_deg =
            std::abs(wrap_deg(*e.compass_heading_deg + to_y - ta->walk_heading_deg));
      }
    }
    if (ta->local && e.north_device && e.local) {
      const double decl =
          *e.heading_deg - clockwise_deg(*e.north_device, *e.local, e.gravity_dir);
      const double truth_heading = clockwise_deg(*e.north_device, *ta->local, e.gravity_dir) + decl;
      if (!std::isnan(truth_heading)) {
        h.north_only_signed_deg = wrap_deg(truth_heading - ta->walk_heading_deg);
        h.north_only_error_deg = std::abs(*h.north_only_signed_deg);
        if (e.compass_heading_deg) {
          h.compass_north_only_error_deg = std::abs(
              wrap_deg(truth_heading + *e.compass_heading_deg - *e.heading_deg - ta->walk_heading_deg));
        }
      }
    }
    h.sigma_deg = e.heading_sigma_deg;
    h.magnetic_fix = e.magnetic_fix_age_s && *e.magnetic_fix_age_s <= settings.heading_fix_max_age;
    r.heading_scored.push_back(h);
  }
}

// Detected steps (every event) matched to steps.csv.
StepMatch score_steps(const Trace& trace, const std::vector<StepEvent>& events,
                      const EvalSettings& settings) {
  std::vector<double> detected;
  detected.reserve(events.size());
  for (const auto& e : events) detected.push_back(e.t);
  std::sort(detected.begin(), detected.end());
  std::vector<double> truth_steps = trace.steps;
  std::sort(truth_steps.begin(), truth_steps.end());
  return match_steps(detected, truth_steps, settings.step_tolerance);
}

}  // namespace

TraceResult evaluate_trace(const Trace& trace, const std::vector<StepEvent>& events,
                           const EvalSettings& settings) {
  TraceResult r = describe_trace(trace, events);
  const LocalTruth lt = score_local(trace, events, settings, r);
  const bool palm = r.placement_label == "palm";
  if (settings.baselines && !r.scored.empty()) score_local_baselines(trace, lt, settings, palm, r);
  if (r.has_local_truth) local_method_stats(settings, palm, r);
  if (trace.has_truth) r.coverage = compute_coverage(trace.truth, events, settings);
  r.magnetic_disturbance = trace.meta.magnetic_disturbance;
  if (trace.has_truth) score_heading(trace, events, settings, r);
  if (trace.has_steps) r.step_match = score_steps(trace, events, settings);
  return r;
}

bool anything_scored(const TraceResult& r) {
  const bool steps = r.step_match && r.step_match->true_positives + r.step_match->false_negatives > 0;
  return !r.scored.empty() || !r.heading_scored.empty() || r.coverage.valid_rows > 0 || steps;
}

std::string why_nothing_scored(const TraceResult& r) {
  std::ostringstream s;
  if (r.has_truth) {
    s << "no valid truth row to score against";
  } else {
    s << "no truth.csv";
  }
  if (r.has_steps) s << ", no reference step in steps.csv";
  s << "; " << r.events << " step event(s)";
  return s.str();
}

double sigma_coverage(const std::vector<ScoredEvent>& scored) {
  std::size_t with = 0, in = 0;
  for (const auto& s : scored) {
    if (!s.sigma_deg) continue;
    ++with;
    if (s.error_deg <= *s.sigma_deg) ++in;
  }
  return share(in, with);
}

// ---- groups --------------------------------------------------------------------------------

std::vector<GroupResult> aggregate(const std::vector<TraceResult>& traces,
                                   const EvalSettings& settings, const GroupOptions& options) {
  struct Pool {
    GroupResult g;
    std::map<std::string, std::pair<std::vector<double>, std::vector<char>>> errors;
    std::size_t with_sigma = 0, in_sigma = 0;
  };
  std::map<std::tuple<std::string, std::string, std::string, std::string>, Pool> pools;
  for (const auto& t : traces) {
    const std::string os = options.split_by_os ? t.os : std::string();
    const std::string walker = options.by_walker ? t.walker : std::string();
    Pool& p = pools[{t.dataset, t.placement_label, os, walker}];
    p.g.dataset = t.dataset;
    p.g.placement_label = t.placement_label;
    p.g.os = os;
    p.g.walker = walker;
    ++p.g.traces;
    if (t.has_local_truth) ++p.g.traces_with_local_truth;
    p.g.coverage.valid_rows += t.coverage.valid_rows;
    p.g.coverage.covered_rows += t.coverage.covered_rows;
    for (const auto& [name, stats] : t.methods) {
      (void)stats;
      p.errors[name];  // the method exists in this group even when it scored nothing
    }
    for (const auto& s : t.scored) {
      if (s.sigma_deg) {
        ++p.with_sigma;
        if (s.error_deg <= *s.sigma_deg) ++p.in_sigma;
      }
      const char st = s.straight ? 1 : 0;
      auto& wc = p.errors[kMethodWalkCompass];
      wc.first.push_back(s.error_deg);
      wc.second.push_back(st);
      if (s.pca_error_deg) {
        auto& e = p.errors[kMethodPca];
        e.first.push_back(*s.pca_error_deg);
        e.second.push_back(st);
      }
      if (s.device_y_error_deg) {
        auto& e = p.errors[kMethodDeviceY];
        e.first.push_back(*s.device_y_error_deg);
        e.second.push_back(st);
      }
    }
    if (t.step_match) {
      ++p.g.step_traces;
      if (!p.g.step_match) p.g.step_match = StepMatch{};
      accumulate(*p.g.step_match, *t.step_match);
      p.g.true_steps += t.step_match->true_positives + t.step_match->false_negatives;
      p.g.detected_steps += t.step_match->true_positives + t.step_match->false_positives;
    }
  }
  std::vector<GroupResult> out;
  out.reserve(pools.size());
  for (auto& [key, p] : pools) {
    (void)key;
    for (const auto& [name, ev] : p.errors) {
      p.g.methods[name] = error_stats(ev.first, ev.second, settings.flip_threshold_deg);
    }
    p.g.method_order = ordered_methods(p.g.methods);
    p.g.local_sigma_coverage = share(p.in_sigma, p.with_sigma);
    out.push_back(std::move(p.g));
  }
  return out;
}

ConfusionMatrix confusion_matrix(const std::vector<TraceResult>& traces) {
  ConfusionMatrix m;
  std::set<std::string> labels;
  for (const auto& t : traces) labels.insert(t.placement_label);
  m.labels.assign(labels.begin(), labels.end());
  m.per_trace.assign(m.labels.size(), {});
  m.per_event.assign(m.labels.size(), {});
  for (const auto& t : traces) {
    const auto row = static_cast<std::size_t>(
        std::lower_bound(m.labels.begin(), m.labels.end(), t.placement_label) - m.labels.begin());
    ++m.per_trace[row][placement_index(t.majority_placement)];
    for (std::size_t c = 0; c < kPlacements.size(); ++c) m.per_event[row][c] += t.placement_counts[c];
  }
  return m;
}

// ---- printing ------------------------------------------------------------------------------

void print_local_table(std::ostream& out, const std::vector<GroupResult>& groups,
                       const EvalSettings& settings) {
  print_legend(out, settings);
  std::vector<std::string> header = {"dataset", "placement", "method", "traces"};
  const auto sh = stats_header();
  header.insert(header.end(), sh.begin(), sh.end());
  std::vector<bool> right(header.size(), true);
  right[0] = right[1] = right[2] = false;
  Table table(header, right);
  for (const auto& g : groups) {
    if (g.coverage.valid_rows == 0 && g.methods.empty()) continue;  // e.g. step-only groups
    const std::string placement = group_label(g.placement_label, g.os, g.walker);
    std::vector<std::string> methods = g.method_order;
    if (methods.empty()) methods.emplace_back(kMethodWalkCompass);  // heading-only truth: coverage
    for (const auto& name : methods) {
      const auto it = g.methods.find(name);
      const ErrorStats stats =
          it != g.methods.end() ? it->second : error_stats({}, {}, settings.flip_threshold_deg);
      std::vector<std::string> row = {g.dataset, placement, name, num(g.traces)};
      auto cells = stats_cells(stats);
      cells[5] = name == kMethodWalkCompass ? pct(g.coverage.share()) : "-";
      if (name == kMethodWalkCompass) cells.back() = pct(g.local_sigma_coverage);
      row.insert(row.end(), cells.begin(), cells.end());
      table.add(std::move(row));
    }
  }
  table.print(out);
}

void print_trace_table(std::ostream& out, const std::vector<TraceResult>& traces,
                       const EvalSettings& settings) {
  std::vector<std::string> header = {"dataset", "trace", "placement", "method", "events"};
  const auto sh = stats_header();
  header.insert(header.end(), sh.begin(), sh.end());
  std::vector<bool> right(header.size(), true);
  right[0] = right[1] = right[2] = right[3] = false;
  Table table(header, right);
  for (const auto& t : traces) {
    if (!t.has_truth) continue;
    std::vector<std::string> methods = ordered_methods(t.methods);
    if (methods.empty()) methods.emplace_back(kMethodWalkCompass);
    for (const auto& name : methods) {
      const auto it = t.methods.find(name);
      const ErrorStats stats =
          it != t.methods.end() ? it->second : error_stats({}, {}, settings.flip_threshold_deg);
      std::vector<std::string> row = {t.dataset, t.trace, t.placement_label, name, num(t.events)};
      auto cells = stats_cells(stats);
      cells[5] = name == kMethodWalkCompass ? pct(t.coverage.share()) : "-";
      if (name == kMethodWalkCompass) cells.back() = pct(sigma_coverage(t.scored));
      row.insert(row.end(), cells.begin(), cells.end());
      table.add(std::move(row));
    }
  }
  if (!table.empty()) {
    out << "Per trace (degrees; columns as above):\n\n";
    table.print(out);
    out << '\n';
  }
  Table steps({"dataset", "trace", "placement", "true steps", "detected", "matched", "precision %",
               "recall %", "F1 %", "offset median, ms"},
              {false, false, false, true, true, true, true, true, true, true});
  for (const auto& t : traces) {
    if (!t.step_match) continue;
    const StepMatch& m = *t.step_match;
    steps.add({t.dataset, t.trace, t.placement_label, num(m.true_positives + m.false_negatives),
               num(m.true_positives + m.false_positives), num(m.true_positives), pct(m.precision()),
               pct(m.recall()), pct(m.f1()), fmt(1000.0 * median(m.offsets), 0)});
  }
  if (!steps.empty()) {
    out << "Per trace step detection (matched within ±" << fmt(settings.step_tolerance, 2)
        << " s; offset = detected - true):\n\n";
    steps.print(out);
    out << '\n';
  }
}

void print_step_table(std::ostream& out, const std::vector<GroupResult>& groups,
                      const EvalSettings& settings) {
  out << "Step detection against steps.csv: detected heel strikes matched one-to-one to true "
         "steps within ±"
      << fmt(settings.step_tolerance, 2)
      << " s (nearest first). Offset = detected - true, ms (median, 25th..75th percentile).\n\n";
  Table table({"dataset", "placement", "traces", "true steps", "detected", "matched", "precision %",
               "recall %", "F1 %", "offset median, ms", "offset p25..p75, ms"},
              {false, false, true, true, true, true, true, true, true, true, true});
  StepMatch all;
  std::size_t all_traces = 0;
  for (const auto& g : groups) {
    if (!g.step_match) continue;
    const StepMatch& m = *g.step_match;
    accumulate(all, m);
    all_traces += g.step_traces;
    table.add({g.dataset, group_label(g.placement_label, g.os, g.walker),
               num(g.step_traces), num(g.true_steps), num(g.detected_steps), num(m.true_positives),
               pct(m.precision()), pct(m.recall()), pct(m.f1()), fmt(1000.0 * median(m.offsets), 0),
               fmt(1000.0 * percentile(m.offsets, 25.0), 0) + ".." +
                   fmt(1000.0 * percentile(m.offsets, 75.0), 0)});
  }
  if (table.empty()) {
    out << "(no trace with steps.csv)\n";
    return;
  }
  table.add({"all", "all", num(all_traces), num(all.true_positives + all.false_negatives),
             num(all.true_positives + all.false_positives), num(all.true_positives),
             pct(all.precision()), pct(all.recall()), pct(all.f1()),
             fmt(1000.0 * median(all.offsets), 0),
             fmt(1000.0 * percentile(all.offsets, 25.0), 0) + ".." +
                 fmt(1000.0 * percentile(all.offsets, 75.0), 0)});
  table.print(out);
}

void print_heading_table(std::ostream& out, const std::vector<HeadingGroup>& groups) {
  out << "Global walking heading error, degrees: |heading - truth walk_heading_deg| wrapped to "
         "[0, 180] at step events with a heading and valid truth (median / p75 / p90). compass = "
         "the same walking direction with the raw compass as north; complementary = with the gyro "
         "+ compass complementary baseline (tau 10 s) as north, at the same events; phone compass "
         "= the naive answer of a compass app, the device y axis on the horizontal with the "
         "tilt-compensated compass and the declination, at the same events. north only = "
         "the true local "
         "direction (truth local_*) with the event's north (traces with local truth); local = "
         "the local direction's own error at the same events (what the heading owes to it). fix % = "
         "share of those events with a magnetic update at most the fix age old; in 1σ % = share "
         "with error <= the stated 1-sigma.\n\n";
  Table table({"dataset", "placement", "disturbance", "north", "traces", "n", "heading, deg",
               "compass, deg", "complementary, deg", "phone compass, deg", "north only, deg",
               "compass north only, deg", "complementary north only, deg", "local, deg", "fix %",
               "in 1σ %"},
              {false, false, false, false, true, true, true, true, true, true, true, true, true, true,
               true, true});
  auto triple = [](const HeadingStats& s) {
    return s.n == 0 ? std::string("-")
                    : fmt(s.median, 1) + " / " + fmt(s.p75, 1) + " / " + fmt(s.p90, 1);
  };
  for (const auto& g : groups) {
    table.add({g.dataset, group_label(g.placement_label, "", g.walker), g.disturbance,
               g.north_source.empty() ? "-" : g.north_source,
               num(g.traces), num(g.heading.n), triple(g.heading), triple(g.compass),
               triple(g.baseline), triple(g.phone_compass), triple(g.north_only),
               triple(g.compass_north_only),
               triple(g.baseline_north_only), triple(g.local), pct(g.fix_share),
               pct(g.sigma_coverage)});
  }
  if (table.empty()) {
    out << "(no trace with a scored heading)\n";
    return;
  }
  table.print(out);
}

void print_confusion(std::ostream& out, const ConfusionMatrix& m) {
  std::vector<std::string> header = {"meta placement"};
  for (Placement p : kPlacements) header.emplace_back(to_string(p));
  header.emplace_back("total");
  header.emplace_back("agree %");
  std::vector<bool> right(header.size(), true);
  right[0] = false;
  auto table_of = [&](const std::vector<std::array<std::size_t, 5>>& counts) {
    Table t(header, right);
    for (std::size_t r = 0; r < m.labels.size(); ++r) {
      std::vector<std::string> row = {m.labels[r]};
      std::size_t total = 0;
      for (std::size_t c = 0; c < kPlacements.size(); ++c) {
        row.push_back(num(counts[r][c]));
        total += counts[r][c];
      }
      row.push_back(num(total));
      const Placement meta = placement_from_string(m.labels[r]);
      row.push_back(meta == Placement::unknown ? "-"
                                               : pct(share(counts[r][placement_index(meta)], total)));
      t.add(std::move(row));
    }
    return t;
  };
  out << "Placement classifier vs meta.json placement, traces (rows: meta.json; columns: the "
         "placement used on most of the trace's events):\n\n";
  table_of(m.per_trace).print(out);
  out << "\nThe same, counting every step event:\n\n";
  table_of(m.per_event).print(out);
}

// ---- generalisation: walkers, re-mounting ---------------------------------------------------

std::string walker_of(const std::string& dataset, const std::string& trace) {
  const auto field = [&trace](std::size_t k) {  // the k-th '_'-separated field
    std::size_t a = 0;
    for (std::size_t i = 0; i < k; ++i) {
      a = trace.find('_', a);
      if (a == std::string::npos) return std::string();
      ++a;
    }
    return trace.substr(a, trace.find('_', a) - a);
  };
  if (dataset == "inria-attitude") return field(0);
  if (dataset == "oxford-steps") return field(1);
  if (dataset == "nju-pdr") {
    const std::size_t p = trace.find("Walk-");
    if (p == std::string::npos) return {};
    const std::size_t a = p + 5;
    const std::size_t b = trace.find('-', a);
    return "member " + trace.substr(a, b == std::string::npos ? std::string::npos : b - a);
  }
  return {};
}

std::vector<RemountGroup> aggregate_remount(const std::vector<RemountRun>& runs,
                                            const EvalSettings& settings) {
  struct Pool {
    RemountGroup g;
    std::set<std::string> traces;
    // per mount: errors, straight flags, events, events agreeing with meta.json
    std::map<std::size_t, std::pair<std::vector<double>, std::vector<char>>> errors;
    std::map<std::size_t, std::pair<std::size_t, std::size_t>> agree;
    bool known = false;  // meta.json's placement is one the classifier knows
  };
  std::map<std::tuple<std::string, std::string, std::string>, Pool> pools;
  for (const auto& run : runs) {
    const TraceResult& t = run.result;
    Pool& p = pools[{t.dataset, t.placement_label, run.mode}];
    p.g.dataset = t.dataset;
    p.g.placement_label = t.placement_label;
    p.g.mode = run.mode;
    p.traces.insert(t.path);
    p.g.mounts = std::max(p.g.mounts, run.mount);
    auto& e = p.errors[run.mount];
    for (const auto& s : t.scored) {
      e.first.push_back(s.error_deg);
      e.second.push_back(s.straight ? 1 : 0);
    }
    auto& a = p.agree[run.mount];
    a.first += t.events;
    if (t.meta_placement != Placement::unknown) {
      p.known = true;
      a.second += t.placement_counts[placement_index(t.meta_placement)];
    }
  }
  std::vector<RemountGroup> out;
  for (auto& [key, p] : pools) {
    (void)key;
    p.g.traces = p.traces.size();
    std::vector<double> all;
    std::vector<char> all_s;
    p.g.median_min = p.g.median_max = kNaN;
    p.g.agree_recorded = p.g.agree_min = p.g.agree_max = kNaN;
    for (const auto& [mount, ev] : p.errors) {
      const ErrorStats st = error_stats(ev.first, ev.second, settings.flip_threshold_deg);
      const auto& a = p.agree[mount];
      const double agree = p.known ? share(a.second, a.first) : kNaN;
      if (mount == 0) {
        p.g.recorded = st;
        p.g.agree_recorded = agree;
        continue;
      }
      all.insert(all.end(), ev.first.begin(), ev.first.end());
      all_s.insert(all_s.end(), ev.second.begin(), ev.second.end());
      const auto lower = [](double& m, double v) { if (!std::isnan(v) && (std::isnan(m) || v < m)) m = v; };
      const auto upper = [](double& m, double v) { if (!std::isnan(v) && (std::isnan(m) || v > m)) m = v; };
      lower(p.g.median_min, st.median);
      upper(p.g.median_max, st.median);
      lower(p.g.agree_min, agree);
      upper(p.g.agree_max, agree);
    }
    p.g.remounted = error_stats(all, all_s, settings.flip_threshold_deg);
    out.push_back(std::move(p.g));
  }
  return out;
}

void print_remount_table(std::ostream& out, const std::vector<RemountGroup>& groups) {
  out << "Local walking direction error under re-mounting, degrees: every walk scored again with "
         "the phone's frame turned by each of the drawn rotations (every sensor vector and the "
         "truth's local direction; palm: quarter turns about the screen normal plus tilt, others: "
         "any rotation). recorded = as recorded; remounted = pooled over the mounts; per-mount "
         "median min..max = the spread; placement right % = share of step events the estimator "
         "placed as meta.json says (recorded; min..max over mounts).\n\n";
  Table table({"dataset", "placement", "placement from", "traces", "mounts", "recorded median",
               "remounted median / p75 / p90", "remounted >90° %", "per-mount median min..max",
               "placement right %, recorded", "placement right % min..max"},
              {false, false, false, true, true, true, true, true, true, true, true});
  for (const auto& g : groups) {
    if (g.recorded.n == 0 && g.remounted.n == 0) continue;
    table.add({g.dataset, g.placement_label, g.mode, num(g.traces), num(g.mounts),
               fmt(g.recorded.median, 1),
               fmt(g.remounted.median, 1) + " / " + fmt(g.remounted.p75, 1) + " / " +
                   fmt(g.remounted.p90, 1),
               pct(g.remounted.flip_share), fmt(g.median_min, 1) + ".." + fmt(g.median_max, 1),
               pct(g.agree_recorded), pct(g.agree_min) + ".." + pct(g.agree_max)});
  }
  if (table.empty()) {
    out << "(no trace with local truth)\n";
    return;
  }
  table.print(out);
}

// ---- JSON ------------------------------------------------------------------------------------

namespace {

nlohmann::json json_settings(const EvalSettings& s) {
  return {{"flip_threshold_deg", s.flip_threshold_deg},
          {"straight_half_window_s", s.straight_half_window},
          {"straight_max_change_deg", s.straight_max_change_deg},
          {"truth_max_gap_s", s.truth_max_gap},
          {"coverage_max_age_s", s.coverage_max_age},
          {"coverage_warmup_steps", s.coverage_warmup_steps},
          {"walk_gap_s", s.walk_gap},
          {"step_tolerance_s", s.step_tolerance},
          {"default_stride_s", s.default_stride},
          {"baselines", s.baselines}};
}

nlohmann::json json_of(const GroupResult& g) {
  nlohmann::json jg = {{"dataset", g.dataset},
                       {"placement", g.placement_label},
                       {"traces", g.traces},
                       {"traces_with_local_truth", g.traces_with_local_truth},
                       {"methods", json_methods(g.methods, g.method_order)},
                       {"coverage", json_of(g.coverage)},
                       {"local_sigma_coverage", jnum(g.local_sigma_coverage)}};
  if (!g.os.empty()) jg["os"] = g.os;
  if (!g.walker.empty()) jg["walker"] = g.walker;
  if (g.step_match) {
    jg["steps"] = json_of(*g.step_match);
    jg["steps"]["traces"] = g.step_traces;
    jg["steps"]["true_steps"] = g.true_steps;
    jg["steps"]["detected_steps"] = g.detected_steps;
  }
  return jg;
}

nlohmann::json json_scored_events(const TraceResult& t) {
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : t.scored) {
    nlohmann::json je = {{"t", e.t},
                         {"step", e.step},
                         {"leg", std::string(to_string(e.leg))},
                         {"placement", std::string(to_string(e.placement))},
                         {"flags", e.flags},
                         {"straight", e.straight},
                         {"error_deg", jnum(e.error_deg)}};
    je["pca_error_deg"] = e.pca_error_deg ? jnum(*e.pca_error_deg) : nlohmann::json(nullptr);
    je["local_sigma_deg"] = e.sigma_deg ? jnum(*e.sigma_deg) : nlohmann::json(nullptr);
    if (t.placement_label == "palm") {
      je["device_y_error_deg"] =
          e.device_y_error_deg ? jnum(*e.device_y_error_deg) : nlohmann::json(nullptr);
    }
    ev.push_back(std::move(je));
  }
  return ev;
}

nlohmann::json json_heading_events(const TraceResult& t) {
  nlohmann::json hev = nlohmann::json::array();
  const auto opt = [](const std::optional<double>& v) {
    return v ? jnum(*v) : nlohmann::json(nullptr);
  };
  for (const auto& e : t.heading_scored) {
    hev.push_back({{"t", e.t},
                   {"error_deg", jnum(e.error_deg)},
                   {"sigma_deg", opt(e.sigma_deg)},
                   {"compass_error_deg", opt(e.compass_error_deg)},
                   {"complementary_error_deg", opt(e.baseline_error_deg)},
                   {"phone_compass_error_deg", opt(e.phone_compass_error_deg)},
                   {"north_only_error_deg", opt(e.north_only_error_deg)},
                   {"north_only_signed_deg", opt(e.north_only_signed_deg)},
                   {"compass_north_only_error_deg", opt(e.compass_north_only_error_deg)},
                   {"complementary_north_only_error_deg", opt(e.baseline_north_only_error_deg)},
                   {"local_error_deg", opt(e.local_error_deg)},
                   {"magnetic_fix", e.magnetic_fix}});
  }
  return hev;
}

nlohmann::json json_of(const TraceResult& t, bool with_events) {
  nlohmann::json jt = {{"path", t.path},
                       {"dataset", t.dataset},
                       {"trace", t.trace},
                       {"placement", t.placement_label},
                       {"os", t.os},
                       {"walker", t.walker},
                       {"has_truth", t.has_truth},
                       {"has_local_truth", t.has_local_truth},
                       {"has_steps", t.has_steps},
                       {"events", t.events},
                       {"events_with_local", t.events_with_local},
                       {"methods", json_methods(t.methods, ordered_methods(t.methods))},
                       {"coverage", json_of(t.coverage)},
                       {"placement_counts", json_of_counts(t.placement_counts)},
                       {"majority_placement", std::string(to_string(t.majority_placement))}};
  if (t.step_match) jt["steps"] = json_of(*t.step_match);
  if (!t.heading_scored.empty()) {
    std::vector<double> h, c, no, pc;
    for (const auto& e : t.heading_scored) {
      h.push_back(e.error_deg);
      if (e.compass_error_deg) c.push_back(*e.compass_error_deg);
      if (e.north_only_error_deg) no.push_back(*e.north_only_error_deg);
      if (e.phone_compass_error_deg) pc.push_back(*e.phone_compass_error_deg);
    }
    jt["heading"] = {{"north_source", t.north_source},
                     {"heading", json_of(heading_stats(h))},
                     {"compass", json_of(heading_stats(c))},
                     {"phone_compass", json_of(heading_stats(pc))},
                     {"north_only", json_of(heading_stats(no))}};
  }
  if (with_events) {
    jt["scored_events"] = json_scored_events(t);
    jt["heading_events"] = json_heading_events(t);
  }
  return jt;
}

nlohmann::json json_of(const HeadingGroup& g) {
  nlohmann::json j = {{"dataset", g.dataset},
                      {"placement", g.placement_label},
                      {"disturbance", g.disturbance},
                      {"north_source", g.north_source},
                      {"traces", g.traces},
                      {"heading", json_of(g.heading)},
                      {"compass", json_of(g.compass)},
                      {"north_only", json_of(g.north_only)},
                      {"compass_north_only", json_of(g.compass_north_only)},
                      {"complementary", json_of(g.baseline)},
                      {"phone_compass", json_of(g.phone_compass)},
                      {"complementary_north_only", json_of(g.baseline_north_only)},
                      {"local", json_of(g.local)},
                      {"fix_share", jnum(g.fix_share)},
                      {"sigma_coverage", jnum(g.sigma_coverage)}};
  if (!g.walker.empty()) j["walker"] = g.walker;
  return j;
}

nlohmann::json json_of(const RemountGroup& g) {
  return {{"dataset", g.dataset},
          {"placement", g.placement_label},
          {"placement_from", g.mode},
          {"traces", g.traces},
          {"mounts", g.mounts},
          {"recorded", json_of(g.recorded)},
          {"remounted", json_of(g.remounted)},
          {"mount_median_min_deg", jnum(g.median_min)},
          {"mount_median_max_deg", jnum(g.median_max)},
          {"placement_right_recorded", jnum(g.agree_recorded)},
          {"placement_right_min", jnum(g.agree_min)},
          {"placement_right_max", jnum(g.agree_max)}};
}

nlohmann::json json_of(const ConfusionMatrix& m) {
  nlohmann::json cm = {{"columns", nlohmann::json::array()}, {"rows", nlohmann::json::array()}};
  for (Placement p : kPlacements) cm["columns"].push_back(std::string(to_string(p)));
  for (std::size_t r = 0; r < m.labels.size(); ++r) {
    cm["rows"].push_back({{"meta_placement", m.labels[r]},
                          {"traces", json_of_counts(m.per_trace[r])},
                          {"events", json_of_counts(m.per_event[r])}});
  }
  return cm;
}

// (path, text) pairs as [{"path": ..., key: ...}].
nlohmann::json json_paths(const std::vector<std::pair<std::string, std::string>>& list,
                          const char* key) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [path, why] : list) a.push_back({{"path", path}, {key, why}});
  return a;
}

}  // namespace

void write_json(std::ostream& out, const EvalReport& report, bool with_events) {
  nlohmann::json j;
  j["units"] = "errors in degrees, shares in [0, 1], times and offsets in seconds";
  j["method"] = report.method;
  j["placement_forced_from_meta"] = report.placement_forced;
  j["settings"] = json_settings(report.settings);
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& g : report.groups) groups.push_back(json_of(g));
  j["groups"] = std::move(groups);
  nlohmann::json traces = nlohmann::json::array();
  for (const auto& t : report.traces) traces.push_back(json_of(t, with_events));
  j["traces"] = std::move(traces);
  nlohmann::json hg = nlohmann::json::array();
  for (const auto& g : aggregate_heading(report.traces, report.by_walker)) hg.push_back(json_of(g));
  j["heading_groups"] = std::move(hg);
  if (!report.remount.empty()) {
    nlohmann::json rm = nlohmann::json::array();
    for (const auto& g : report.remount) rm.push_back(json_of(g));
    j["remount_groups"] = std::move(rm);
  }
  j["confusion"] = json_of(report.confusion);
  j["failed"] = json_paths(report.failed, "error");
  j["skipped"] = json_paths(report.skipped, "reason");
  out << j.dump(2) << '\n';
}

}  // namespace walkcompass::eval
