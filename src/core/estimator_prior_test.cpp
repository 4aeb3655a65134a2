// Stride re-levelling and the palm screen-axis prior (LocalDirectionSettings), on simulated
// walks with exact truth.
#include <gtest/gtest.h>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/sim/simulator.hpp"

namespace walkcompass {
namespace {

// Median horizontal error (deg) of the local direction against truth, and the median angle of the
// estimate from the phone's levelled +y axis.
struct Result {
  double error_deg = 0.0;
  double from_y_deg = 0.0;
};

Result run(const Trace& trace, const EstimatorSettings& s) {
  std::vector<double> err, from_y;
  for (const auto& e : run_estimator(trace, s)) {
    if (!e.local) continue;
    auto truth = eval::truth_at(trace.truth, e.t);
    if (!truth || !truth->valid || !truth->local) continue;
    err.push_back(eval::horizontal_angle_deg(*e.local, *truth->local, e.gravity_dir));
    from_y.push_back(eval::horizontal_angle_deg(*e.local, Vec3::UnitY(), e.gravity_dir));
  }
  EXPECT_GT(err.size(), 30u);
  return {eval::median(err), eval::median(from_y)};
}

Trace palm_walk(double yaw_deg, double duration_s = 40.0) {
  sim::SimSettings s;
  s.seed = 5;
  s.placement = Placement::palm;
  s.phone_pitch_deg = 30.0;
  s.phone_yaw_deg = yaw_deg;
  s.duration_s = duration_s;
  return sim::simulate(s);
}

EstimatorSettings palm_settings(double prior) {
  EstimatorSettings s;
  s.placement.forced = Placement::palm;
  s.local.palm_axis_prior = prior;
  return s;
}

TEST(PalmAxisPrior, OnByDefaultWithTheEvidenceTest) {
  const LocalDirectionSettings s;
  EXPECT_EQ(s.palm_axis_prior, 1.0);
  EXPECT_LT(s.palm_axis_hold_deg, s.palm_axis_gate_deg);  // the walk's own evidence is consulted
}

// Without the evidence test: the plain pull.
EstimatorSettings unconditional(double prior) {
  EstimatorSettings s = palm_settings(prior);
  s.local.palm_axis_hold_deg = s.local.palm_axis_gate_deg;
  return s;
}

TEST(PalmAxisPrior, SnapsAPhoneHeldNearlySquare) {
  // Held 4 deg off square: the estimates sit within palm_axis_hold_deg of +y, so once
  // palm_axis_hold_steps estimates are in (~25 s), the estimate is the axis: most of a 90 s walk.
  const Trace trace = palm_walk(4.0, 90.0);
  const Result free = run(trace, palm_settings(0.0));
  const Result snapped = run(trace, palm_settings(1.0));
  EXPECT_LT(free.error_deg, 8.0);
  EXPECT_LT(snapped.from_y_deg, 1.0);
  EXPECT_GT(free.from_y_deg, snapped.from_y_deg + 1.5);
  EXPECT_NEAR(snapped.error_deg, 4.0, 3.0);
}

TEST(PalmAxisPrior, LeavesAPhoneHeldOffSquareToItsEstimate) {
  // Held 15 deg off square: the walk's estimates say so (their median is ~15 deg from +y, beyond
  // palm_axis_hold_deg), so the default keeps the estimate, which follows the walk ...
  const Trace trace = palm_walk(15.0);
  const Result free = run(trace, palm_settings(0.0));
  const Result by_default = run(trace, palm_settings(1.0));
  EXPECT_LT(free.error_deg, 8.0);
  EXPECT_GT(free.from_y_deg, 8.0);
  EXPECT_NEAR(by_default.error_deg, free.error_deg, 1.0);
  EXPECT_GT(by_default.from_y_deg, 8.0);
  // ... where the unconditional pull takes the phone's +y axis (and so is 15 deg off the walk).
  const Result snapped = run(trace, unconditional(1.0));
  EXPECT_LT(snapped.from_y_deg, 1.0);
  EXPECT_NEAR(snapped.error_deg, 15.0, 4.0);
  // Half the pull: in between.
  const Result half = run(trace, unconditional(0.5));
  EXPECT_LT(half.from_y_deg, free.from_y_deg - 3.0);
  EXPECT_GT(half.from_y_deg, snapped.from_y_deg + 3.0);
}

// A phone that bounces with the body (held rigidly: all of the trunk's 3 cm bounce, a weak
// forward surge), as the ms-ilc surveyors' phones do: there the direction rule is ~2 times as
// sensitive to an error of the vertical as the direction itself (StepDirection::tilt_sensitivity),
// and an accelerometer bias of 1 m/s^2 across the phone (6 deg of tilt) turns it ~20 deg.
Trace bouncing_palm_walk(double yaw_deg, double accel_bias_x, double forward_mps = 0.05) {
  sim::SimSettings s;
  s.seed = 5;
  s.placement = Placement::palm;
  s.phone_pitch_deg = 30.0;
  s.phone_yaw_deg = yaw_deg;
  s.duration_s = 60.0;
  s.palm_transmission = 1.0;
  s.bounce_amplitude_m = 0.03;
  s.forward_velocity_amplitude_mps = forward_mps;
  s.accel_bias_mps2 = Vec3(accel_bias_x, 0.0, 0.0);
  return sim::simulate(s);
}

TEST(PalmAxisPrior, PullsABouncingPhoneWhoseEstimateTheVerticalsErrorTurned) {
  const Trace trace = bouncing_palm_walk(0.0, -1.0);
  EstimatorSettings evidence_only = palm_settings(1.0);
  evidence_only.local.palm_axis_tilt_deg = 0.0;
  const Result free = run(trace, palm_settings(0.0));
  const Result without = run(trace, evidence_only);
  const Result by_default = run(trace, palm_settings(1.0));
  // Held square, estimated 15-20 deg off: the evidence test alone takes that for a phone held off
  // square ...
  EXPECT_GT(free.error_deg, 12.0);
  EXPECT_NEAR(without.error_deg, free.error_deg, 1.0);
  // ... while the default sees that the estimates cannot resolve it (palm_axis_tilt_deg x their
  // sensitivity is beyond their offset) and takes the screen axis.
  EXPECT_LT(by_default.from_y_deg, 1.0);
  EXPECT_LT(by_default.error_deg, 6.0);
}

// With a weaker forward surge (2 cm/s) the rule's sensitivity to the vertical's error is so large
// that palm_axis_tilt_deg x it spans the 40 deg gate.
Trace very_bouncing_palm_walk(double yaw_deg, double accel_bias_x) {
  return bouncing_palm_walk(yaw_deg, accel_bias_x, 0.02);
}

TEST(PalmAxisPrior, BeyondTheGateTooWhereTheBlurSpansIt) {
  // Held square, a bias of 2.5 m/s^2 across the phone: the estimate alone sits ~60 deg off +y,
  // beyond the 40 deg gate and nearer +-x than +-y. An offset that large is still what a square
  // phone's estimates look like here, so the default takes the portrait axis (ms-ilc: a fifth of
  // the events sat 20-60 deg off +y). With the gate alone it would stay (and a pair chosen by
  // the estimates would be landscape, 90 deg off).
  const Trace trace = very_bouncing_palm_walk(0.0, -2.5);
  const Result free = run(trace, palm_settings(0.0));
  const Result by_default = run(trace, palm_settings(1.0));
  EXPECT_GT(free.from_y_deg, 50.0);
  EXPECT_LT(by_default.from_y_deg, 1.0);
  EXPECT_LT(by_default.error_deg, 10.0);
}

TEST(PalmAxisPrior, AVeryBouncingPhoneHeldLandscapeIsTakenForPortrait) {
  // The price: the same walk with an exact vertical, the phone held landscape (+x forward). Its
  // estimates are right, but they cannot tell the pairs apart, and the default takes portrait.
  const Trace trace = very_bouncing_palm_walk(90.0, 0.0);
  EstimatorSettings evidence_only = palm_settings(1.0);
  evidence_only.local.palm_axis_tilt_deg = 0.0;
  const Result free = run(trace, palm_settings(0.0));
  EXPECT_LT(free.error_deg, 10.0);
  EXPECT_LT(run(trace, evidence_only).error_deg, 10.0);
  EXPECT_NEAR(run(trace, palm_settings(1.0)).error_deg, 90.0, 10.0);
}

TEST(PalmAxisPrior, ABouncingPhoneHeldOffSquareIsPulledToo) {
  // The price (docs/research/local-direction.md, "ms-ilc palm"): the same bouncing walk with an exact vertical
  // and the phone held 15 deg off square. The estimate is right, but its offset is within what
  // an unseen error of the vertical could make, so the default takes the screen axis.
  const Trace trace = bouncing_palm_walk(15.0, 0.0);
  EstimatorSettings evidence_only = palm_settings(1.0);
  evidence_only.local.palm_axis_tilt_deg = 0.0;
  EXPECT_LT(run(trace, evidence_only).error_deg, 3.0);
  EXPECT_NEAR(run(trace, palm_settings(1.0)).error_deg, 15.0, 3.0);
}

TEST(PalmAxisPrior, LeavesAPhoneHeldFarOffSquareAlone) {
  // Held 45 deg off square, 45 deg from both +y and +x: every screen axis is beyond the 40 deg
  // gate, so there is no pull.
  const Trace trace = palm_walk(45.0);
  const Result free = run(trace, palm_settings(0.0));
  const Result prior = run(trace, unconditional(1.0));
  EXPECT_NEAR(prior.error_deg, free.error_deg, 1.0);
  EXPECT_LT(prior.error_deg, 10.0);
}

TEST(PalmTurnLead, TurnsTheEstimateTowardTheTurnByAtanOfLeadTimesRate) {
  // Walking a slow clockwise circle (720 deg in 60 s: 0.209 rad/s), the output with the lead is
  // the output without it turned clockwise (toward the turn) by atan(0.5 s x 0.209 rad/s) = 6.0
  // deg; on the straight stretch before the turn the two agree.
  sim::SimSettings sim_settings;
  sim_settings.seed = 4;
  sim_settings.placement = Placement::palm;
  sim_settings.phone_pitch_deg = 30.0;
  sim_settings.path = sim::parse_path("stand:1,walk:20,turn:720:60", 0.0);
  const Trace trace = sim::simulate(sim_settings);
  EstimatorSettings lead = palm_settings(0.0), none = palm_settings(0.0);
  lead.local.palm_turn_lead = 0.5;
  none.local.palm_turn_lead = 0.0;
  const auto with = run_estimator(trace, lead);
  const auto without = run_estimator(trace, none);
  ASSERT_EQ(with.size(), without.size());
  std::vector<double> straight, turning;
  for (std::size_t i = 0; i < with.size(); ++i) {
    if (!with[i].local || !without[i].local) continue;
    // Clockwise seen from above = counter-clockwise about gravity_dir (which points up).
    const Vec3& up = with[i].gravity_dir;
    const double cw = -std::atan2(without[i].local->cross(*with[i].local).dot(up),
                                  without[i].local->dot(*with[i].local)) *
                      180.0 / 3.14159265358979;
    if (with[i].t > 5.0 && with[i].t < 20.0) straight.push_back(cw);
    if (with[i].t > 25.0 && with[i].t < 80.0) turning.push_back(cw);
  }
  ASSERT_GT(straight.size(), 10u);
  ASSERT_GT(turning.size(), 50u);
  EXPECT_NEAR(eval::median(straight), 0.0, 0.5);
  EXPECT_NEAR(eval::median(turning), std::atan(0.5 * 720.0 / 60.0 * 3.14159265358979 / 180.0) *
                                         180.0 / 3.14159265358979, 1.0);
}

// Largest horizontal mean acceleration (m/s^2) over the stride of any step window the local rule
// saw: zero when the window is level.
double worst_stride_mean(const Trace& trace, const EstimatorSettings& s) {
  Estimator est(s);
  double worst = 0.0;
  std::size_t windows = 0;
  est.set_step_observer([&](const StepWindow& w, const StepEvent&) {
    if (w.period <= 0.0) return;
    Vec3 mean = Vec3::Zero();
    double n = 0.0;
    for (const auto& x : w.samples)
      if (x.t >= w.t - w.period && x.t < w.t + w.period) {
        mean += x.accel;
        n += 1.0;
      }
    if (n < 8.0) return;
    ++windows;
    worst = std::max(worst, (mean / n).head<2>().norm());
  });
  StepEvent e;
  for_each_merged(trace, [&](const SensorSample& x) {
    est.push(x);
    while (est.poll(e)) {
    }
  });
  est.finish();
  EXPECT_GT(windows, 30u);
  return worst;
}

TEST(StrideRelevel, StrideWindowsAreLevelled) {
  // An uncorrected gyroscope bias tilts the attitude filter (until its integral term learns it):
  // the stride windows then carry a horizontal mean, which the re-levelling takes out.
  sim::SimSettings sim_settings;
  sim_settings.seed = 9;
  sim_settings.placement = Placement::palm;
  sim_settings.phone_pitch_deg = 30.0;
  sim_settings.duration_s = 30.0;
  sim_settings.gyro_bias_radps = Vec3(0.1, -0.05, 0.0);
  const Trace trace = sim::simulate(sim_settings);
  EstimatorSettings with = palm_settings(0.0), without = palm_settings(0.0);
  without.local.relevel_stride = false;
  EXPECT_GT(worst_stride_mean(trace, without), 0.05);
  EXPECT_LT(worst_stride_mean(trace, with), 1e-6);
  // And the result stays as good on this walk.
  EXPECT_LT(run(trace, with).error_deg, 5.0);
}

}  // namespace
}  // namespace walkcompass
