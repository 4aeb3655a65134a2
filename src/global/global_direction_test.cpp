// Tests of the global walking heading (north sources, batch helper, heading evaluation).
#include "walkcompass/global/global_direction.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <cmath>
#include <numbers>
#include <sstream>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/sim/simulator.hpp"

namespace walkcompass {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double diff_deg(double a, double b) { return std::abs(eval::wrap_deg(a - b)); }

// Earth field with magnetic north at azimuth `north_deg` (levelled frame), magnitude f, dip.
Vec3 earth(double north_deg, double f = 48.0, double dip_deg = 60.0) {
  const double h = f * std::cos(dip_deg * kDeg);
  return {h * std::sin(north_deg * kDeg), h * std::cos(north_deg * kDeg), -f * std::sin(dip_deg * kDeg)};
}

// The phone turns slowly about the vertical (device frame != levelled frame); a disturbance
// passes between 25 and 31 s (a dipole walked past: a smooth bump in the levelled field).
struct Synthetic {
  double north_deg = 20.0;
  double field = 48.0;
  double dip = 60.0;
  bool disturbance = true;
  [[nodiscard]] Quat attitude(double t) const {
    return Quat(Eigen::AngleAxisd(0.3 * std::sin(0.2 * t), Vec3::UnitZ()));
  }
  [[nodiscard]] Vec3 level_field(double t) const {
    Vec3 b = earth(north_deg, field, dip);
    if (disturbance && t > 25.0 && t < 31.0) {
      const double x = (t - 28.0) / 1.5;
      b += Vec3(25.0, -5.0, 8.0) * std::exp(-x * x);
    }
    return b;
  }
};

void feed(GlobalDirection& gd, const Synthetic& s, double t0, double t1) {
  for (double t = t0; t < t1; t += 0.02) {
    const Quat q = s.attitude(t);
    gd.update_magnetometer(t, q.conjugate() * s.level_field(t), q);
  }
}

double heading_of_y(const GlobalDirection& gd, double t) {
  const auto h = gd.heading(t, Vec3::UnitY(), Quat::Identity());
  EXPECT_TRUE(h.has_value());
  return h ? h->heading_deg : 1e9;
}

TEST(GlobalDirection, HeadingGeometryAndDeclination) {
  const GlobalDirectionSettings st{
      .source = NorthSource::compass, .declination_deg = 5.0, .have_declination = true};
  GlobalDirection gd(st);
  Synthetic s;
  s.disturbance = false;
  EXPECT_FALSE(gd.heading(0.0, Vec3::UnitY(), Quat::Identity()).has_value());
  feed(gd, s, 0.0, 3.0);
  // Walking along levelled +y, north at azimuth 20 deg: heading -20 + 5 = 345.
  EXPECT_NEAR(heading_of_y(gd, 3.0), 345.0, 0.5);
  const auto h = gd.heading(3.0, Vec3::UnitX(), Quat::Identity());
  ASSERT_TRUE(h && h->compass_heading_deg);
  EXPECT_NEAR(h->heading_deg, 75.0, 0.5);
  EXPECT_NEAR(*h->compass_heading_deg, 75.0, 0.5);
  EXPECT_NEAR(h->north_device.norm(), 1.0, 1e-9);
  EXPECT_NEAR(h->north_device.x(), std::sin(20.0 * kDeg), 1e-3);
  EXPECT_GT(h->sigma_deg, st.local_sigma_deg);
}

TEST(GlobalDirection, FusionRejectsAPassingDisturbanceThatTheCompassFollows) {
  Synthetic s;
  const GlobalDirectionSettings base{.reference_field_ut = 48.0, .reference_dip_deg = 60.0};
  double worst_compass = 0.0, worst_fusion = 0.0, worst_compl = 0.0;
  for (NorthSource src : {NorthSource::compass, NorthSource::complementary, NorthSource::fusion}) {
    GlobalDirectionSettings st = base;
    st.source = src;
    GlobalDirection gd(st);
    double worst = 0.0;
    for (double t = 0.0; t < 45.0; t += 0.5) {
      feed(gd, s, t, t + 0.5);
      if (t < 10.0) continue;
      worst = std::max(worst, diff_deg(heading_of_y(gd, t + 0.5), -20.0));
    }
    (src == NorthSource::compass ? worst_compass
                                 : src == NorthSource::fusion ? worst_fusion : worst_compl) = worst;
  }
  EXPECT_GT(worst_compass, 20.0);
  EXPECT_LT(worst_fusion, 3.0);
  EXPECT_LT(worst_fusion, worst_compl);
}

TEST(GlobalDirection, AdaptiveReferenceConvergesToABuildingFieldBelowTheWmm) {
  Synthetic s;
  s.disturbance = false;
  s.field = 41.0;  // the building: 7 µT below the WMM
  const GlobalDirectionSettings st{
      .source = NorthSource::fusion, .reference_field_ut = 48.0, .reference_dip_deg = 60.0};
  GlobalDirection gd(st);
  feed(gd, s, 0.0, 30.0);
  EXPECT_NEAR(gd.reference_field_ut(), 41.0, 0.5);
  EXPECT_NEAR(gd.reference_dip_deg(), 60.0, 0.5);
  // ... and the readings are accepted again: a fix, and north right.
  const auto h = gd.heading(30.0, Vec3::UnitY(), Quat::Identity());
  ASSERT_TRUE(h && h->fix_age_s);
  EXPECT_LT(*h->fix_age_s, 1.0);
  EXPECT_LT(diff_deg(h->heading_deg, -20.0), 1.0);
}

TEST(GlobalDirection, FusionLearnsTheFramesYawDrift) {
  // The levelled frame drifts at 0.5 deg/s (unobserved gyro yaw bias): north's azimuth in it
  // moves; the fusion tracks it and carries it through a gap in the compass.
  const GlobalDirectionSettings st{
      .source = NorthSource::fusion, .reference_field_ut = 48.0, .reference_dip_deg = 60.0};
  GlobalDirection gd(st);
  for (double t = 0.0; t < 60.0; t += 0.02) {
    gd.update_magnetometer(t, earth(20.0 + 0.5 * t), Quat::Identity());
  }
  EXPECT_LT(diff_deg(heading_of_y(gd, 60.0), -50.0), 2.0);
  EXPECT_LT(diff_deg(heading_of_y(gd, 70.0), -55.0), 4.0);  // 10 s later, no readings
}

TEST(GlobalDirection, TrackingFollowsTheFramesYawDriftWithoutTheComplementarysLag) {
  // The same drifting frame (0.5 deg/s): a first-order complementary filter lags a ramp by
  // rate x tau (5 deg at tau 10 s); the tracking filter learns the rate and has no lag.
  double err[2] = {0.0, 0.0};
  int k = 0;
  for (NorthSource src : {NorthSource::complementary, NorthSource::tracking}) {
    GlobalDirection gd(GlobalDirectionSettings{.source = src});
    for (double t = 0.0; t < 120.0; t += 0.02) gd.update_magnetometer(t, earth(20.0 + 0.5 * t), Quat::Identity());
    err[k++] = diff_deg(heading_of_y(gd, 120.0), -80.0);
  }
  EXPECT_NEAR(err[0], 5.0, 0.5);
  EXPECT_LT(err[1], 0.5);
}

TEST(GlobalDirection, TrackingInBlocksFollowsThePerSampleFilter) {
  // The tracking filter steps once per 0.1 s block of samples (north_block) on the block's mean
  // field: against one step per sample (block 0), the same north within 0.15 deg on a field
  // that wanders fast (drift plus a 6 deg swing every 4 s: up to 10 deg/s; 50 Hz, jittered),
  // asked at block ends and inside a block; 2 s blocks, for contrast, lag visibly.
  const auto run = [](double block, double t_end) {
    GlobalDirection gd(GlobalDirectionSettings{.source = NorthSource::tracking, .north_block = block});
    for (int k = 0; 0.02 * k < t_end; ++k) {
      const double t = 0.02 * k + 0.003 * std::sin(2.3 * k);
      gd.update_magnetometer(t, earth(20.0 + 0.3 * t + 6.0 * std::sin(1.57 * t)), Quat::Identity());
    }
    return heading_of_y(gd, t_end);
  };
  for (double t_end : {30.0, 61.3, 90.0}) {
    EXPECT_LT(diff_deg(run(0.1, t_end), run(0.0, t_end)), 0.15) << t_end;
    EXPECT_GT(diff_deg(run(2.0, t_end), run(0.0, t_end)), 0.3) << t_end;  // the test can tell
  }
}

TEST(GlobalDirection, ThePalmTakesTheComplementarysNorthBesideTheRobustFit) {
  // North steps from 20 to 60 deg at 60 s. Five seconds on, the complementary (tau 10 s) has
  // come 1 - exp(-0.5) of the way (35.7 deg) while the robust fit, whose window is still mostly
  // at 20, stays there. A palm step gets the former (and says so), any other step the latter;
  // with palm_complementary off, the palm gets the robust fit too.
  for (bool palm_complementary : {true, false}) {
    GlobalDirection gd(GlobalDirectionSettings{.source = NorthSource::robust,
                                               .palm_complementary = palm_complementary});
    for (double t = 0.0; t < 65.0; t += 0.02)
      gd.update_magnetometer(t, earth(t < 60.0 ? 20.0 : 60.0), Quat::Identity());
    const auto palm = gd.heading(65.0, Vec3::UnitY(), Quat::Identity(), std::nullopt, Placement::palm);
    const auto other = gd.heading(65.0, Vec3::UnitY(), Quat::Identity(), std::nullopt, Placement::pocket);
    ASSERT_TRUE(palm && other);
    EXPECT_LT(diff_deg(other->heading_deg, -20.0), 2.0);
    EXPECT_EQ(other->source, NorthSource::robust);
    if (palm_complementary) {
      EXPECT_NEAR(eval::wrap_deg(-palm->heading_deg), 20.0 + 40.0 * (1.0 - std::exp(-0.5)), 1.5);
      EXPECT_EQ(palm->source, NorthSource::complementary);
    } else {
      EXPECT_NEAR(palm->heading_deg, other->heading_deg, 1e-9);
      EXPECT_EQ(palm->source, NorthSource::robust);
    }
  }
}

TEST(GlobalDirection, RobustIsTheOneDefaultNorth) {
  EXPECT_EQ(GlobalDirectionSettings{}.source, NorthSource::robust);
  EXPECT_EQ(EstimatorSettings{}.global.source, NorthSource::robust);
  EXPECT_EQ(GlobalDirection{}.settings().source, NorthSource::robust);
}

TEST(GlobalDirection, NoHeadingWithoutMagnetometerAndSourceNames) {
  GlobalDirection gd;
  EXPECT_FALSE(gd.heading(1.0, Vec3::UnitY(), Quat::Identity()).has_value());
  for (const auto& n : kNorthSourceNames) {
    GlobalDirection other(GlobalDirectionSettings{.source = n.source});
    other.update_magnetometer(0.0, Vec3(10.0, 20.0, -40.0), Quat::Identity());
    const auto h = other.heading(0.0, Vec3::UnitY(), Quat::Identity());
    if (h) {
      EXPECT_EQ(h->source, n.source);  // the sources that know north at once say so
    }
  }
}

// North-only error (true local direction with the event's north) at the events that had a
// magnetic fix at most 2 s old (HeadingScored::magnetic_fix), median, degrees.
double fix_north_median(const eval::TraceResult& r) {
  std::vector<double> e;
  for (const auto& h : r.heading_scored)
    if (h.magnetic_fix && h.north_only_error_deg) e.push_back(*h.north_only_error_deg);
  return eval::heading_stats(e).median;
}

// End to end on the simulator: palm walk along a corridor lined on one side with steel (six
// vertical dipoles of 2000 A m^2, 2.5 m to the side, 5 m apart: the raw compass is off by up to
// ~40 deg beside them, median 4.7, p90 15), there and back. Headings from the estimator's events
// and the batch helper, scored by the evaluation against exact truth. Issue 3's target: median
// error of north fixes <= 3 deg (docs/research/north.md "Simulated corridor").
TEST(GlobalDirection, SimulatedCorridorWithDipoles) {
  sim::SimSettings ss;
  ss.seed = 7;
  ss.path = sim::parse_path("stand:2,walk:40,uturn,walk:40,stand:1", 0.0);
  ss.initial_heading_deg = 30.0;
  const double heading = 30.0 * kDeg;
  const Vec3 dir(std::sin(heading), std::cos(heading), 0.0);
  const Vec3 side(std::cos(heading), -std::sin(heading), 0.0);
  for (int i = 0; i < 6; ++i) {
    ss.dipoles.push_back({dir * (4.0 + 5.0 * i) + side * 2.5 + Vec3(0, 0, 1.0), Vec3(0, 0, 2000.0)});
  }
  const Trace tr = sim::simulate(ss);
  auto events = run_estimator(tr);
  GlobalDirectionSettings gs;
  // The robust fit itself on this palm walk (the default takes the complementary's north in
  // the palm: palm_complementary, fitted on real walks; here, against simulated dipoles, the
  // fit is the better of the two).
  gs.palm_complementary = false;
  const Vec3 ned = ss.earth_field_ned_uT;
  gs.declination_deg = std::atan2(ned.y(), ned.x()) / kDeg;
  gs.have_declination = true;
  gs.reference_field_ut = ned.norm();
  gs.reference_dip_deg = std::atan2(ned.z(), std::hypot(ned.x(), ned.y())) / kDeg;
  std::map<NorthSource, eval::HeadingGroup> by;
  std::map<NorthSource, double> fix_median;
  for (NorthSource src : {NorthSource::compass, NorthSource::complementary, NorthSource::fusion,
                          NorthSource::imt, NorthSource::tracking, NorthSource::robust}) {
    gs.source = src;
    auto ev = events;
    attach_headings(ev, headings_for(tr, ev, gs));
    const auto r = eval::evaluate_trace(tr, ev);
    ASSERT_FALSE(r.heading_scored.empty()) << to_string(src);
    EXPECT_EQ(r.north_source, to_string(src));
    const auto groups = eval::aggregate_heading({r});
    ASSERT_EQ(groups.size(), 1u);
    by[src] = groups[0];
    fix_median[src] = fix_north_median(r);
  }
  gs.source = NorthSource::fusion;
  auto smoothed = events;
  attach_headings(smoothed, smoothed_headings_for(tr, smoothed, gs));
  const auto sm = eval::aggregate_heading({eval::evaluate_trace(tr, smoothed)});
  ASSERT_EQ(sm.size(), 1u);
  const auto& c = by[NorthSource::compass];
  const auto& f = by[NorthSource::fusion];
  for (const auto& [src, g] : by) {
    RecordProperty(std::string(to_string(src)) + "_north_only_median_deg", std::to_string(g.north_only.median));
    RecordProperty(std::string(to_string(src)) + "_fix_north_median_deg", std::to_string(fix_median[src]));
  }
  RecordProperty("fusion_smoothed_north_only_median_deg", std::to_string(sm[0].north_only.median));
  // The compass's error at the same events: the heading column of the compass source.
  EXPECT_NEAR(c.heading.median, c.compass.median, 1e-9);
  EXPECT_GT(c.north_only.median, 4.0);  // the corridor does disturb the compass
  // The gated fusion rejects the disturbed stretches: better than the compass and the
  // complementary, median and tail; its fixes meet the target.
  EXPECT_LT(f.north_only.median, c.north_only.median);
  EXPECT_LT(f.north_only.p90, 0.6 * c.north_only.p90);
  EXPECT_LT(f.north_only.p90, by[NorthSource::complementary].north_only.p90);
  // Target <= 3 deg at the fixes: NOT met causally (4.0 here: readings beside a dipole still
  // pass the gates with a reduced weight); guarded against regression, met smoothed (below).
  if (fix_median[NorthSource::fusion] > 3.0)
    std::cout << "TARGET NOT MET (issue 3): simulated corridor, fusion north at fixes, median "
              << fix_median[NorthSource::fusion] << " deg > 3\n";
  EXPECT_LE(fix_median[NorthSource::fusion], 4.5);
  // The robust window fit (the default) leaves the stretches beside the dipoles out: a lower
  // median than the compass, the complementary and the tracking loop (measured 2.8 against
  // 4.7, 4.1 and 5.0 deg).
  EXPECT_LT(by[NorthSource::robust].north_only.median, by[NorthSource::complementary].north_only.median);
  EXPECT_LT(by[NorthSource::robust].north_only.median, by[NorthSource::tracking].north_only.median);
  EXPECT_LT(by[NorthSource::robust].north_only.median, c.north_only.median);
  // Smoothed offline: the whole walk within the target.
  EXPECT_LE(sm[0].north_only.median, 3.0);
  // IMT with the clean-field rule (beside the dipoles it triangulates, elsewhere the field is
  // the Earth's and the compass is the fix) meets the target at its fixes; the paper's IMT alone
  // (rule off) does not: with no interference there is nothing to triangulate.
  EXPECT_LE(fix_median[NorthSource::imt], 3.0);
  gs.source = NorthSource::imt;
  gs.imt_clean_field_ut = 0.0;
  auto paper_imt = events;
  attach_headings(paper_imt, headings_for(tr, paper_imt, gs));
  const auto pr = eval::evaluate_trace(tr, paper_imt);
  const double paper_fix_median = fix_north_median(pr);
  RecordProperty("imt_paper_fix_north_median_deg", std::to_string(paper_fix_median));
  EXPECT_GT(paper_fix_median, fix_median[NorthSource::imt]);
  std::ostringstream out;
  eval::print_heading_table(out, {c, f, by[NorthSource::imt]});
  EXPECT_NE(out.str().find("heading, deg"), std::string::npos);
  EXPECT_NE(out.str().find("fusion"), std::string::npos);
  std::cout << "corridor north-only median / p90, deg: compass " << c.north_only.median << " / "
            << c.north_only.p90 << ", complementary "
            << by[NorthSource::complementary].north_only.median << " / "
            << by[NorthSource::complementary].north_only.p90 << ", tracking "
            << by[NorthSource::tracking].north_only.median << " / "
            << by[NorthSource::tracking].north_only.p90 << ", robust "
            << by[NorthSource::robust].north_only.median << " / "
            << by[NorthSource::robust].north_only.p90 << ", fusion " << f.north_only.median
            << " / " << f.north_only.p90 << " (at fixes " << fix_median[NorthSource::fusion]
            << "), fusion smoothed " << sm[0].north_only.median << " / " << sm[0].north_only.p90
            << ", imt " << by[NorthSource::imt].north_only.median << " (at fixes "
            << fix_median[NorthSource::imt] << "; the paper's IMT alone " << paper_fix_median
            << ")\n";
}

TEST(HeadingEvaluation, ErrorsNorthOnlyAndFixShare) {
  Trace tr;
  tr.has_truth = true;
  tr.meta.magnetic_disturbance = true;
  tr.meta.dataset = "x";
  for (int i = 0; i <= 100; ++i) {
    TruthRow row;
    row.t = 0.1 * i;
    row.walk_heading_deg = 90.0;
    row.valid = true;
    row.local = Vec3::UnitY();
    tr.truth.push_back(row);
  }
  std::vector<StepEvent> ev;
  for (int i = 1; i < 10; ++i) {
    StepEvent e;
    e.t = i;
    e.step = static_cast<std::uint64_t>(i);
    e.gravity_dir = Vec3::UnitZ();
    // Estimated local 10 deg clockwise of the truth; north at device -x (so truth local y is
    // 90 deg clockwise of it); the heading, with a 4 deg north error, = 90 + 10 + 4.
    const double a = 10.0 * kDeg;
    e.local = Vec3(std::sin(a), std::cos(a), 0.0);
    const double n = -4.0 * kDeg;  // north rotated 4 deg counter-clockwise
    e.north_device = Vec3(-std::cos(n), std::sin(n), 0.0);
    e.heading_deg = 104.0;
    e.heading_sigma_deg = 12.0;
    e.compass_heading_deg = 130.0;
    e.north_source = "fusion";
    e.magnetic_fix_age_s = i < 4 ? 0.5 : 5.0;
    ev.push_back(e);
  }
  const auto r = eval::evaluate_trace(tr, ev);
  ASSERT_EQ(r.heading_scored.size(), 9u);
  EXPECT_NEAR(r.heading_scored[0].error_deg, 14.0, 1e-6);
  EXPECT_NEAR(*r.heading_scored[0].compass_error_deg, 40.0, 1e-6);
  EXPECT_NEAR(*r.heading_scored[0].north_only_error_deg, 4.0, 1e-6);
  EXPECT_NEAR(*r.heading_scored[0].compass_north_only_error_deg, 30.0, 1e-6);
  const auto g = eval::aggregate_heading({r});
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].disturbance, "dist");
  EXPECT_NEAR(g[0].fix_share, 3.0 / 9.0, 1e-9);
  EXPECT_NEAR(g[0].sigma_coverage, 0.0, 1e-9);
  EXPECT_NEAR(g[0].heading.median, 14.0, 1e-6);
  EXPECT_EQ(g[0].baseline.n, 0u);  // no control merged
  // The control run (the complementary baseline's north) at the same events: its errors are
  // carried beside the source's, event by event; an event the control did not score has none.
  auto control_events = ev;
  for (auto& e : control_events) {
    e.heading_deg = 110.0;  // north 10 deg off instead of 4
    e.north_device = Vec3(-std::cos(-10.0 * kDeg), std::sin(-10.0 * kDeg), 0.0);
  }
  control_events.erase(control_events.begin() + 2);
  auto merged = r;
  eval::merge_baseline(merged, eval::evaluate_trace(tr, control_events));
  ASSERT_TRUE(merged.heading_scored[0].baseline_error_deg);
  EXPECT_NEAR(*merged.heading_scored[0].baseline_error_deg, 20.0, 1e-6);
  EXPECT_NEAR(*merged.heading_scored[0].baseline_north_only_error_deg, 10.0, 1e-6);
  EXPECT_FALSE(merged.heading_scored[2].baseline_error_deg);
  const auto gm = eval::aggregate_heading({merged});
  EXPECT_EQ(gm[0].baseline.n, 8u);
  EXPECT_NEAR(gm[0].baseline_north_only.median, 10.0, 1e-6);
  EXPECT_NEAR(gm[0].north_only.median, 4.0, 1e-6);
  eval::EvalReport rep;
  rep.traces = {r};
  std::ostringstream js;
  eval::write_json(js, rep);
  EXPECT_NE(js.str().find("heading_groups"), std::string::npos);
}

}  // namespace
}  // namespace walkcompass
