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

// Held in front at `pitch_deg` (deg; 30: the top edge raised toward the face, as texting).
Trace palm_walk(double yaw_deg, double duration_s = 40.0, double pitch_deg = 30.0) {
  sim::SimSettings s;
  s.seed = 5;
  s.placement = Placement::palm;
  s.phone_pitch_deg = pitch_deg;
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

TEST(PalmAxisPrior, OnByDefault) {
  const LocalDirectionSettings s;
  EXPECT_EQ(s.palm_axis_prior, 1.0);
  EXPECT_GT(s.palm_reverse_steps, 1);
}

// Share of the events with a local direction that carry kStepOffPhoneAxis.
double off_axis_share(const Trace& trace, const EstimatorSettings& s) {
  int n = 0, off = 0;
  for (const auto& e : run_estimator(trace, s)) {
    if (!e.local) continue;
    ++n;
    off += (e.flags & kStepOffPhoneAxis) != 0;
  }
  EXPECT_GT(n, 30);
  return n > 0 ? static_cast<double>(off) / n : 0.0;
}

TEST(PalmAxisPrior, PortraitTheOutputIsThePhonesAxis) {
  // Held in portrait 15 deg off square: the output is the phone's levelled +y (so 15 deg off the
  // walk: the phone points where it points), with no kStepOffPhoneAxis; the estimate alone
  // follows the walk here, but on real held-in-front walks it is the worse of the two.
  const Trace trace = palm_walk(15.0);
  const Result free = run(trace, palm_settings(0.0));
  const Result by_default = run(trace, palm_settings(1.0));
  EXPECT_LT(free.error_deg, 8.0);
  EXPECT_GT(free.from_y_deg, 8.0);
  EXPECT_LT(by_default.from_y_deg, 1.0);
  EXPECT_NEAR(by_default.error_deg, 15.0, 4.0);
  EXPECT_EQ(off_axis_share(trace, palm_settings(1.0)), 0.0);
  // Half the pull: in between.
  const Result half = run(trace, palm_settings(0.5));
  EXPECT_LT(half.from_y_deg, free.from_y_deg - 3.0);
  EXPECT_GT(half.from_y_deg, by_default.from_y_deg + 3.0);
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

TEST(PalmAxisPrior, ABouncingPhoneWhoseEstimateTheVerticalsErrorTurnedIsOnItsAxis) {
  // Held square, estimated 15-60 deg off by an accelerometer bias: the output is the axis.
  for (const double bias : {-1.0, -2.5}) {
    const Trace trace = bouncing_palm_walk(0.0, bias, bias < -2.0 ? 0.02 : 0.05);
    const Result free = run(trace, palm_settings(0.0));
    const Result by_default = run(trace, palm_settings(1.0));
    EXPECT_GT(free.error_deg, 12.0) << bias;
    EXPECT_LT(by_default.from_y_deg, 1.0) << bias;
    EXPECT_LT(by_default.error_deg, 10.0) << bias;
  }
}

// Held landscape and looked at: turned a quarter about the screen normal (yaw), the far edge
// raised by `tilt_deg` toward the face (roll about the phone's y, the sign per quarter).
Trace landscape_walk(double yaw_deg, double tilt_deg) {
  sim::SimSettings s;
  s.seed = 5;
  s.placement = Placement::palm;
  s.phone_yaw_deg = yaw_deg;
  s.phone_roll_deg = yaw_deg < 0.0 ? -tilt_deg : tilt_deg;
  s.duration_s = 40.0;
  return sim::simulate(s);
}

TEST(PalmAxisPrior, LandscapeTheOutputDepartsFromYAndSaysSo) {
  // Tilted 30 deg toward the face, the raised edge is the one ahead: the walk's pair is x, the
  // output follows the walk (90 deg from +y) and the events say kStepOffPhoneAxis.
  for (const double yaw : {-90.0, 90.0}) {
    const Trace trace = landscape_walk(yaw, 30.0);
    const Result r = run(trace, palm_settings(1.0));
    EXPECT_LT(r.error_deg, 8.0) << yaw;
    EXPECT_NEAR(r.from_y_deg, 90.0, 8.0) << yaw;
    EXPECT_GT(off_axis_share(trace, palm_settings(1.0)), 0.95) << yaw;
  }
}

TEST(PalmAxisPrior, ALandscapePhoneHeldFlatIsTakenForPortrait) {
  // The price: held flatter than palm_min_tilt_deg the tilt says nothing (an accelerometer's
  // bias tilts it that much), and the estimates are no evidence: portrait, 90 deg off.
  const Trace trace = landscape_walk(-90.0, 5.0);
  EXPECT_LT(run(trace, palm_settings(0.0)).error_deg, 10.0);
  EXPECT_NEAR(run(trace, palm_settings(1.0)).error_deg, 90.0, 10.0);
}

// Share of the events with a local direction (after t0, s) more than 90 deg off the truth.
double flip_share(const Trace& trace, const EstimatorSettings& s, double t0 = 0.0) {
  int n = 0, flips = 0;
  for (const auto& e : run_estimator(trace, s)) {
    if (!e.local || e.t < t0) continue;
    auto truth = eval::truth_at(trace.truth, e.t);
    if (!truth || !truth->valid || !truth->local) continue;
    ++n;
    flips += eval::horizontal_angle_deg(*e.local, *truth->local, e.gravity_dir) > 90.0;
  }
  EXPECT_GT(n, 20);
  return n > 0 ? static_cast<double>(flips) / n : 1.0;
}

TEST(PalmEdgeAhead, APhoneTippedForwardStillLeadsWithItsTopEdge) {
  // Carried flat and tipped forward by 25 deg (the top edge down, the bottom edge raised), as
  // walkers who are not reading the screen do: the top edge is still the one ahead, from the
  // first step (the raised edge names the pair only, not the end ahead).
  const Trace tipped = palm_walk(0.0, 40.0, -25.0);
  EXPECT_EQ(flip_share(tipped, palm_settings(1.0)), 0.0);
  EXPECT_LT(run(tipped, palm_settings(1.0)).from_y_deg, 1.0);
}

TEST(PalmEdgeAhead, APhoneHeldUpsideDownIsFollowedOnTheWalksEvidence) {
  // Turned 180 deg about the screen normal and held nearly flat: nothing in the tilt says so;
  // the estimates, summed over the walk, reverse the output within the first seconds and keep
  // it reversed.
  const Trace trace = palm_walk(180.0, 40.0, 5.0);
  EXPECT_EQ(flip_share(trace, palm_settings(1.0), 12.0), 0.0);
  EXPECT_GT(flip_share(trace, palm_settings(1.0)), 0.0);  // the first steps, before the evidence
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
