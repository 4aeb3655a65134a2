// Unit tests of trace scoring on synthetic traces built here: a phone lying flat (up = device z)
// carried by someone walking along device y, with events made by hand.
#include "walkcompass/eval/evaluate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

namespace walkcompass::eval {
namespace {

constexpr double kPi = std::numbers::pi;

// Truth at 10 Hz from 0 to `duration` s, all valid, walking along `local` (device frame),
// heading 0 (straight).
Trace straight_trace(double duration, const Vec3& local, const std::string& placement = "palm") {
  Trace tr;
  tr.meta.dataset = "synthetic";
  tr.meta.trace = "walk";
  tr.meta.placement_label = placement;
  tr.meta.placement = placement_from_string(placement);
  tr.meta.os = "android";
  tr.has_truth = true;
  const int n = static_cast<int>(std::lround(duration * 10.0));
  for (int i = 0; i <= n; ++i) {
    TruthRow r;
    r.t = i / 10.0;
    r.walk_heading_deg = 0.0;
    r.valid = true;
    r.local = local.normalized();
    tr.truth.push_back(r);
  }
  return tr;
}

// Accelerometer and gyroscope at 100 Hz: gravity on +z, a forward-backward oscillation of
// 2 m/s^2 along `forward` at 2 Hz (step frequency) and a lateral one of 0.5 m/s^2 at 1 Hz.
void add_walking_imu(Trace& tr, double duration, const Vec3& forward) {
  const Vec3 f = forward.normalized();
  const Vec3 lateral = Vec3::UnitZ().cross(f);
  for (int i = 0; i <= static_cast<int>(duration * 100.0); ++i) {
    const double t = i / 100.0;
    SensorSample a;
    a.kind = SensorKind::accelerometer;
    a.t = t;
    a.v = Vec3(0.0, 0.0, 9.81) + 2.0 * std::sin(2.0 * kPi * 2.0 * t) * f +
          0.5 * std::sin(2.0 * kPi * 1.0 * t) * lateral;
    tr.accelerometer.push_back(a);
    SensorSample g;
    g.kind = SensorKind::gyroscope;
    g.t = t;
    g.v = Vec3::Zero();
    tr.gyroscope.push_back(g);
  }
}

// Events every 0.5 s from t0 to t1, all with the given local estimate (or none).
std::vector<StepEvent> events_every_half_second(double t0, double t1,
                                                const std::optional<Vec3>& local,
                                                Placement placement = Placement::palm) {
  std::vector<StepEvent> ev;
  std::uint64_t k = 0;
  for (double t = t0; t <= t1 + 1e-9; t += 0.5) {
    StepEvent e;
    e.t = t;
    e.step = k++;
    e.local = local;
    e.placement = placement;
    e.gravity_dir = Vec3::UnitZ();
    e.step_period = 0.5;
    ev.push_back(e);
  }
  return ev;
}

TEST(SigmaCoverage, ShareOfErrorsWithinTheStatedSigma) {
  std::vector<eval::ScoredEvent> scored(4);
  scored[0].error_deg = 3.0;
  scored[0].sigma_deg = 5.0;   // within
  scored[1].error_deg = 8.0;
  scored[1].sigma_deg = 5.0;   // beyond
  scored[2].error_deg = 5.0;
  scored[2].sigma_deg = 5.0;   // on the edge: within
  scored[3].error_deg = 1.0;   // states no sigma: not counted
  EXPECT_DOUBLE_EQ(eval::sigma_coverage(scored), 2.0 / 3.0);
  EXPECT_TRUE(std::isnan(eval::sigma_coverage({scored[3]})));
}

TEST(EvaluateTrace, PerfectEstimatorScoresZero) {
  const Trace tr = straight_trace(20.0, Vec3::UnitY());
  const auto ev = events_every_half_second(1.05, 18.05, Vec3::UnitY());
  EvalSettings s;
  s.baselines = false;
  const TraceResult r = evaluate_trace(tr, ev, s);
  ASSERT_EQ(r.methods.count(kMethodWalkCompass), 1u);
  const ErrorStats& st = r.methods.at(kMethodWalkCompass);
  EXPECT_EQ(st.n, ev.size());
  EXPECT_NEAR(st.median, 0.0, 1e-9);
  EXPECT_NEAR(st.p90, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(st.flip_share, 0.0);
  // Straight everywhere except within 1 s of the truth's ends.
  EXPECT_EQ(st.n_straight, ev.size());
  EXPECT_DOUBLE_EQ(st.flip_share_straight, 0.0);
}

TEST(EvaluateTrace, FlippedEstimatorScoresAllFlips) {
  const Trace tr = straight_trace(20.0, Vec3::UnitY());
  const auto ev = events_every_half_second(1.05, 18.05, -Vec3::UnitY());
  EvalSettings s;
  s.baselines = false;
  const TraceResult r = evaluate_trace(tr, ev, s);
  const ErrorStats& st = r.methods.at(kMethodWalkCompass);
  EXPECT_EQ(st.n, ev.size());
  EXPECT_NEAR(st.median, 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(st.flip_share, 1.0);
  EXPECT_DOUBLE_EQ(st.flip_share_straight, 1.0);
}

TEST(EvaluateTrace, ErrorIsMeasuredInTheHorizontalPlaneOfTheEvent) {
  // Estimate 30 degrees to the right and tilted up: the tilt does not count.
  const Trace tr = straight_trace(10.0, Vec3::UnitY());
  const double a = 30.0 * kPi / 180.0;
  const auto ev = events_every_half_second(2.05, 8.05, Vec3(std::sin(a), std::cos(a), 0.7));
  EvalSettings s;
  s.baselines = false;
  const TraceResult r = evaluate_trace(tr, ev, s);
  EXPECT_NEAR(r.methods.at(kMethodWalkCompass).median, 30.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.methods.at(kMethodWalkCompass).flip_share, 0.0);
}

TEST(EvaluateTrace, OnlyValidTruthAndEstimatedEventsAreScored) {
  Trace tr = straight_trace(10.0, Vec3::UnitY());
  for (auto& row : tr.truth) {
    if (row.t > 4.95 && row.t < 7.05) row.valid = false;  // rows 5.0 .. 7.0
  }
  auto ev = events_every_half_second(1.05, 9.05, Vec3::UnitY());  // 17 events
  ev[0].local.reset();  // warming up
  ev[1].local.reset();
  EvalSettings s;
  s.baselines = false;
  const TraceResult r = evaluate_trace(tr, ev, s);
  // Events 5.05, 5.55, 6.05, 6.55 fall between invalid rows and 7.05 between an invalid (7.0)
  // and a valid one (7.1): 5 unscored; 2 have no estimate.
  EXPECT_EQ(r.events, 17u);
  EXPECT_EQ(r.events_with_local, 15u);
  EXPECT_EQ(r.methods.at(kMethodWalkCompass).n, 17u - 2u - 5u);
  EXPECT_EQ(r.scored.size(), 10u);
  for (const auto& e : r.scored) EXPECT_TRUE(e.t < 4.9 || e.t > 7.06) << "t = " << e.t;
}

TEST(EvaluateTrace, StraightSplitOnATurningTruth) {
  // Turning at 30 deg/s between 4 and 6 s: the walking direction rotates in the device frame.
  Trace tr = straight_trace(10.0, Vec3::UnitY());
  for (auto& row : tr.truth) {
    const double h = row.t < 4.0 ? 0.0 : (row.t < 6.0 ? 30.0 * (row.t - 4.0) : 60.0);
    row.walk_heading_deg = h;
    const double hr = h * kPi / 180.0;
    row.local = Vec3(std::sin(hr), std::cos(hr), 0.0);
  }
  // A perfect estimator on straight parts that lags in the turn: error = 20 deg there.
  auto ev = events_every_half_second(1.05, 8.55, Vec3::UnitY());
  for (auto& e : ev) {
    const double h = e.t < 4.0 ? 0.0 : (e.t < 6.0 ? 30.0 * (e.t - 4.0) - 20.0 : 60.0);
    const double hr = std::max(h, 0.0) * kPi / 180.0;
    e.local = Vec3(std::sin(hr), std::cos(hr), 0.0);
  }
  EvalSettings s;
  s.baselines = false;
  const TraceResult r = evaluate_trace(tr, ev, s);
  const ErrorStats& st = r.methods.at(kMethodWalkCompass);
  EXPECT_GT(st.n, st.n_straight);  // the turn is excluded from the straight set
  EXPECT_GT(st.p90, 10.0);
  EXPECT_NEAR(st.p90_straight, 0.0, 1e-6);
  for (const auto& e : r.scored) {
    const bool in_turn_window = e.t > 3.0 - 1e-9 && e.t < 7.0 + 1e-9;
    if (!in_turn_window) {
      EXPECT_TRUE(e.straight) << "t = " << e.t;
    }
    if (e.t > 4.2 && e.t < 5.8) {
      EXPECT_FALSE(e.straight) << "t = " << e.t;
    }
  }
}

TEST(Coverage, WarmupOfEachWalkAndMaximumAge) {
  const Trace tr = straight_trace(20.0, Vec3::UnitY());  // 201 valid rows, 0.0 .. 20.0
  auto ev = events_every_half_second(1.05, 9.55, Vec3::UnitY());       // walk 1
  const auto walk2 = events_every_half_second(15.05, 16.05, Vec3::UnitY());  // walk 2: 3 steps
  ev.insert(ev.end(), walk2.begin(), walk2.end());
  EvalSettings s;
  const Coverage c = compute_coverage(tr.truth, ev, s);
  // Excluded: everything up to walk 1's third step (2.05): rows 0.0..2.0 (21); walk 2's warm-up
  // [15.05, 16.05]: rows 15.1..16.0 (10). Counted: 201 - 31 = 170.
  EXPECT_EQ(c.valid_rows, 170u);
  // Covered: 2.1..11.0 (estimate at most 1.5 s old; last of walk 1 at 9.55) = 90 rows and
  // 16.1..17.5 (last of walk 2 at 16.05) = 15 rows.
  EXPECT_EQ(c.covered_rows, 105u);
  EXPECT_NEAR(c.share(), 105.0 / 170.0, 1e-12);
}

TEST(Coverage, EventsWithoutEstimateDoNotCover) {
  const Trace tr = straight_trace(10.0, Vec3::UnitY());
  const auto ev = events_every_half_second(1.05, 9.55, std::nullopt);
  const Coverage c = compute_coverage(tr.truth, ev, EvalSettings{});
  EXPECT_GT(c.valid_rows, 0u);
  EXPECT_EQ(c.covered_rows, 0u);
  const Coverage none = compute_coverage(tr.truth, {}, EvalSettings{});
  EXPECT_EQ(none.valid_rows, 101u);
  EXPECT_EQ(none.covered_rows, 0u);
  EXPECT_DOUBLE_EQ(none.share(), 0.0);
}

TEST(Coverage, InvalidRowsAreNotCounted) {
  Trace tr = straight_trace(10.0, Vec3::UnitY());
  for (auto& row : tr.truth) row.valid = row.t > 5.05;  // 5.1 .. 10.0 valid: 50 rows
  const auto ev = events_every_half_second(1.05, 9.55, Vec3::UnitY());
  const Coverage c = compute_coverage(tr.truth, ev, EvalSettings{});
  EXPECT_EQ(c.valid_rows, 50u);
  EXPECT_EQ(c.covered_rows, 50u);
}

TEST(Baselines, PcaWithOracleSignFindsTheOscillationAxis) {
  const double a = 25.0 * kPi / 180.0;
  const Vec3 fwd(std::sin(a), std::cos(a), 0.0);
  Trace tr = straight_trace(20.0, fwd, "palm");
  add_walking_imu(tr, 20.0, fwd);
  // The estimator gets the sign wrong; the PCA baseline takes its sign from the truth.
  const auto ev = events_every_half_second(3.05, 17.05, -fwd);
  const TraceResult r = evaluate_trace(tr, ev, EvalSettings{});
  ASSERT_EQ(r.methods.count(kMethodPca), 1u);
  const ErrorStats& pca = r.methods.at(kMethodPca);
  EXPECT_EQ(pca.n, r.methods.at(kMethodWalkCompass).n);  // scored at the same events
  EXPECT_LT(pca.p90, 2.0);
  EXPECT_DOUBLE_EQ(pca.flip_share, 0.0);
  EXPECT_DOUBLE_EQ(r.methods.at(kMethodWalkCompass).flip_share, 1.0);
  // Device y: the walker goes 25 degrees off the phone's y axis.
  ASSERT_EQ(r.methods.count(kMethodDeviceY), 1u);
  EXPECT_NEAR(r.methods.at(kMethodDeviceY).median, 25.0, 1.0);
}

TEST(Baselines, PcaFollowsAWrongAxisWhenTheSignalIsAlongIt) {
  // Oscillation along device x while the truth says y: PCA must score ~90 degrees, proving it
  // looks at the data, not at the truth.
  Trace tr = straight_trace(20.0, Vec3::UnitY(), "pocket");
  add_walking_imu(tr, 20.0, Vec3::UnitX());
  const auto ev = events_every_half_second(3.05, 17.05, Vec3::UnitY());
  const TraceResult r = evaluate_trace(tr, ev, EvalSettings{});
  EXPECT_GT(r.methods.at(kMethodPca).median, 85.0);
  EXPECT_EQ(r.methods.count(kMethodDeviceY), 0u);  // palm only
}

TEST(Baselines, NoGyroscopeNoPca) {
  Trace tr = straight_trace(20.0, Vec3::UnitY(), "palm");
  add_walking_imu(tr, 20.0, Vec3::UnitY());
  tr.gyroscope.clear();
  const auto ev = events_every_half_second(3.05, 17.05, Vec3::UnitY());
  const TraceResult r = evaluate_trace(tr, ev, EvalSettings{});
  EXPECT_EQ(r.methods.at(kMethodPca).n, 0u);
  EXPECT_GT(r.methods.at(kMethodDeviceY).n, 0u);
}

TEST(StepDetection, MatchesEventsToSteps) {
  Trace tr;
  tr.meta.dataset = "steps";
  tr.meta.placement_label = "pocket";
  tr.has_steps = true;
  for (int i = 0; i < 20; ++i) tr.steps.push_back(1.0 + 0.5 * i);  // 1.0 .. 10.5
  std::vector<StepEvent> ev;
  for (int i = 0; i < 20; ++i) {
    if (i == 7) continue;  // missed
    StepEvent e;
    e.t = 1.0 + 0.5 * i + 0.06;
    ev.push_back(e);
  }
  StepEvent extra;
  extra.t = 20.0;  // far from any step
  ev.push_back(extra);
  const TraceResult r = evaluate_trace(tr, ev, EvalSettings{});
  ASSERT_TRUE(r.step_match.has_value());
  EXPECT_EQ(r.step_match->true_positives, 19u);
  EXPECT_EQ(r.step_match->false_negatives, 1u);
  EXPECT_EQ(r.step_match->false_positives, 1u);
  EXPECT_NEAR(median(r.step_match->offsets), 0.06, 1e-9);
  EXPECT_TRUE(r.methods.empty());

  const auto groups = aggregate({r});
  ASSERT_EQ(groups.size(), 1u);
  ASSERT_TRUE(groups[0].step_match.has_value());
  EXPECT_EQ(groups[0].true_steps, 20u);
  EXPECT_EQ(groups[0].detected_steps, 20u);
}

TEST(Aggregate, PoolsPerDatasetAndPlacementAndCountsConfusion) {
  const Trace palm = straight_trace(10.0, Vec3::UnitY(), "palm");
  Trace pocket = straight_trace(10.0, Vec3::UnitY(), "pocket");
  EvalSettings s;
  s.baselines = false;
  auto ev_good = events_every_half_second(2.05, 8.05, Vec3::UnitY(), Placement::palm);
  auto ev_flip = events_every_half_second(2.05, 8.05, -Vec3::UnitY(), Placement::pocket);
  ev_flip[0].placement = Placement::swing;  // one event misclassified
  const auto r1 = evaluate_trace(palm, ev_good, s);
  const auto r2 = evaluate_trace(palm, ev_flip, s);  // palm trace, but classified pocket
  const auto r3 = evaluate_trace(pocket, ev_flip, s);
  const auto groups = aggregate({r1, r2, r3}, s);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].placement_label, "palm");
  EXPECT_EQ(groups[0].traces, 2u);
  const ErrorStats& g0 = groups[0].methods.at(kMethodWalkCompass);
  EXPECT_EQ(g0.n, 2 * ev_good.size());
  EXPECT_DOUBLE_EQ(g0.flip_share, 0.5);
  EXPECT_EQ(groups[1].placement_label, "pocket");
  EXPECT_DOUBLE_EQ(groups[1].methods.at(kMethodWalkCompass).flip_share, 1.0);

  const ConfusionMatrix m = confusion_matrix({r1, r2, r3});
  ASSERT_EQ(m.labels.size(), 2u);
  EXPECT_EQ(m.labels[0], "palm");
  const auto palm_i = static_cast<std::size_t>(Placement::palm);
  const auto pocket_i = static_cast<std::size_t>(Placement::pocket);
  const auto swing_i = static_cast<std::size_t>(Placement::swing);
  EXPECT_EQ(m.per_trace[0][palm_i], 1u);
  EXPECT_EQ(m.per_trace[0][pocket_i], 1u);
  EXPECT_EQ(m.per_trace[1][pocket_i], 1u);
  EXPECT_EQ(m.per_event[0][swing_i], 1u);
  EXPECT_EQ(m.per_event[0][palm_i], ev_good.size());
  EXPECT_EQ(m.per_event[1][pocket_i], ev_flip.size() - 1);

  // The printed table and the JSON carry the numbers.
  std::ostringstream table;
  print_local_table(table, groups, s);
  EXPECT_NE(table.str().find("| synthetic"), std::string::npos);
  EXPECT_NE(table.str().find("50.0"), std::string::npos);  // palm flip share, %
  std::ostringstream conf;
  print_confusion(conf, m);
  EXPECT_NE(conf.str().find("| palm"), std::string::npos);
  EvalReport rep;
  rep.traces = {r1, r2, r3};
  rep.groups = groups;
  rep.confusion = m;
  std::ostringstream js;
  write_json(js, rep);
  EXPECT_NE(js.str().find("\"flip_share\": 0.5"), std::string::npos);
}

TEST(EvaluateTrace, NorthOnlyErrorIsSignedAndEveryHeadingEventIsInTheJson) {
  // Walking along device y, true heading 0; the estimate's north is turned 10 deg
  // counter-clockwise (seen from above) from the true one, so every heading is 10 deg too far
  // clockwise: north only +10 (signed), whatever the local estimate (here 4 deg off).
  const Trace tr = straight_trace(10.0, Vec3::UnitY());
  const double d = 10.0 * kPi / 180.0, l = 4.0 * kPi / 180.0;
  auto ev = events_every_half_second(1.05, 9.55, Vec3(std::sin(l), std::cos(l), 0.0));
  for (auto& e : ev) {
    e.north_device = Vec3(-std::sin(d), std::cos(d), 0.0);
    e.heading_deg = 14.0;  // 10 (north) + 4 (local)
    e.compass_heading_deg = 14.0;
    e.north_source = "robust";
  }
  ev[1].north_source = "complementary";  // a palm step's north (palm_complementary)
  const auto r = evaluate_trace(tr, ev, EvalSettings{});
  EXPECT_EQ(r.north_source, "complementary+robust");  // every source used, sorted
  ASSERT_EQ(r.heading_scored.size(), ev.size());
  for (const auto& h : r.heading_scored) {
    EXPECT_NEAR(h.error_deg, 14.0, 1e-9);
    ASSERT_TRUE(h.north_only_signed_deg);
    EXPECT_NEAR(*h.north_only_signed_deg, 10.0, 1e-9);
    EXPECT_NEAR(*h.north_only_error_deg, 10.0, 1e-9);
    // What the heading owes to the local direction: its own 4 deg.
    ASSERT_TRUE(h.local_error_deg);
    EXPECT_NEAR(*h.local_error_deg, 4.0, 1e-9);
  }
  // Pooled beside the heading (issue 3: the heading no worse than the local error + 3 deg).
  const auto groups = aggregate_heading({r});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].local.n, ev.size());
  EXPECT_NEAR(groups[0].local.median, 4.0, 1e-9);
  std::ostringstream table;
  print_heading_table(table, groups);
  EXPECT_NE(table.str().find("local, deg"), std::string::npos);
  EXPECT_NE(table.str().find("4.0 / 4.0 / 4.0"), std::string::npos);
  EvalReport rep;
  rep.traces = {r};
  std::ostringstream js;
  write_json(js, rep);
  const auto j = nlohmann::json::parse(js.str());
  const auto& hev = j.at("traces").at(0).at("heading_events");
  ASSERT_EQ(hev.size(), ev.size());
  EXPECT_NEAR(hev.at(0).at("north_only_signed_deg").get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(hev.at(0).at("local_error_deg").get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(j.at("heading_groups").at(0).at("local").at("median_deg").get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(hev.at(0).at("t").get<double>(), 1.05, 1e-12);
  // Without events, none.
  std::ostringstream lean;
  write_json(lean, rep, false);
  EXPECT_FALSE(nlohmann::json::parse(lean.str()).at("traces").at(0).contains("heading_events"));
}

TEST(Aggregate, HeadingOnlyTruthGivesCoverageButNoErrors) {
  Trace tr = straight_trace(10.0, Vec3::UnitY(), "hand");
  for (auto& row : tr.truth) row.local.reset();
  const auto ev = events_every_half_second(1.05, 9.55, Vec3::UnitY());
  const auto r = evaluate_trace(tr, ev, EvalSettings{});
  EXPECT_TRUE(r.methods.empty());
  EXPECT_GT(r.coverage.valid_rows, 0u);
  const auto groups = aggregate({r});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].placement_label, "hand");
  std::ostringstream table;
  print_local_table(table, groups);
  EXPECT_NE(table.str().find("hand"), std::string::npos);
}

}  // namespace
}  // namespace walkcompass::eval
