// Unit tests of the stride-level filter on synthetic strides whose forward direction is known:
// warm-up, the sign vote, the quality checks (turning, incomplete) and the reset; the swinging
// hand's per-walk sign, also on a simulated walk.
#include "walkcompass/local/stride_direction_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/sim/simulator.hpp"
#include "walkcompass/step_event.hpp"

#include "local/synthetic_stride.hpp"

namespace walkcompass {
namespace {

using namespace synthetic;  // the timing and angle helpers of the synthetic windows

// One stride [t - period, t + period) at the ear (matched filter against the ear's profile)
// walking along `forward`, phone level (device frame = levelled frame).
struct Stride {
  std::vector<LevelledSample> samples;
  StepWindow w;
  Stride(const Vec3& forward, std::uint64_t index) {
    const ForwardTemplate& profile = builtin_forward_template(Placement::ear);
    for (int k = -kPerStep; k < kPerStep; ++k) {
      const double t = kStrike + k * kDt;
      const double p = (t - kStrike) / kPeriod;
      samples.push_back({t, 1.5 * profile.at(p) * forward + 2.0 * std::cos(2.0 * kPi * p) * Vec3::UnitZ(),
                         Quat::Identity()});
    }
    w.t = kStrike;
    w.period = kPeriod;
    w.index = index;
    w.orientation_at_t = Quat::Identity();
    w.samples = samples;
  }
};

StrideEstimate feed(StrideDirectionFilter& f, const Vec3& forward, std::uint64_t index,
                    std::optional<double> yaw_rate = 0.0, Placement where = Placement::ear) {
  const Stride s(forward, index);
  return f.update(s.w, where, yaw_rate);
}

TEST(StrideDirectionFilter, WarmsUpThenFollowsTheWalk) {
  StrideDirectionFilter f;
  const Vec3 fwd = horizontal(30.0);
  const auto first = feed(f, fwd, 0);
  EXPECT_TRUE(first.flags & kStepWarmingUp);
  EXPECT_FALSE(first.local);
  const auto second = feed(f, fwd, 1);
  ASSERT_TRUE(second.local);
  EXPECT_EQ(second.flags, 0u);
  EXPECT_LT(angle_deg(*second.local, fwd), 1e-6);
  ASSERT_TRUE(second.sigma_deg);
  EXPECT_DOUBLE_EQ(*second.sigma_deg, LocalDirectionSettings{}.sigma_floor_deg);  // no spread
}

TEST(StrideDirectionFilter, SignVoteRejectsTwoFlipsAndFollowsThree) {
  StrideDirectionFilter f;
  const Vec3 fwd = horizontal(-60.0);
  std::uint64_t i = 0;
  for (; i < 10; ++i) feed(f, fwd, i);
  // Two strides walking backward are voted out (3 of the last 5 still say forward).
  for (int k = 0; k < 2; ++k, ++i) {
    const auto e = feed(f, -fwd, i);
    ASSERT_TRUE(e.local);
    EXPECT_LT(angle_deg(*e.local, fwd), 1e-6);
  }
  // The third makes the majority: walking backward is followed.
  const auto e = feed(f, -fwd, i);
  ASSERT_TRUE(e.local);
  EXPECT_LT(angle_deg(*e.local, -fwd), 1e-6);
}

TEST(StrideDirectionFilter, TurningAndIncompleteStridesKeepThePreviousEstimate) {
  StrideDirectionFilter f;
  const Vec3 fwd = horizontal(10.0);
  std::uint64_t i = 0;
  for (; i < 6; ++i) feed(f, fwd, i);
  const double fast = LocalDirectionSettings{}.max_turn_rate * 1.5;  // rad/s
  const auto turning = feed(f, horizontal(100.0), i++, fast);
  EXPECT_TRUE(turning.flags & kStepTurning);
  ASSERT_TRUE(turning.local);
  EXPECT_LT(angle_deg(*turning.local, fwd), 1e-6);
  const auto incomplete = feed(f, horizontal(100.0), i++, std::nullopt);
  EXPECT_TRUE(incomplete.flags & kStepIncomplete);
  ASSERT_TRUE(incomplete.local);
  EXPECT_LT(angle_deg(*incomplete.local, fwd), 1e-6);
}

TEST(StrideDirectionFilter, ResetForgetsTheWalk) {
  StrideDirectionFilter f;
  for (std::uint64_t i = 0; i < 6; ++i) feed(f, horizontal(0.0), i);
  f.reset();
  const auto e = feed(f, horizontal(90.0), 0);
  EXPECT_TRUE(e.flags & kStepWarmingUp);
  const auto next = feed(f, horizontal(90.0), 1);
  ASSERT_TRUE(next.local);
  EXPECT_LT(angle_deg(*next.local, horizontal(90.0)), 1e-6);
}

// A vigorous straight-armed swing (a walker of the simulated population's range): the arm
// pendulum's own centripetal acceleration, step-periodic, co-varies with the vertical the wrong
// way and outweighs the stride-frequency part. The whole covariance signs nearly every step
// backward; its stride-frequency part (PlacementRule::step_part_weight 0) with the per-walk
// decision signs them right.
double swing_flip_share(const LocalDirectionSettings& local) {
  sim::SimSettings s;
  s.seed = 99;
  s.placement = Placement::swing;
  s.cadence_steps_per_s = 1.5;
  s.step_length_m = 0.6;
  s.arm_swing_deg = 28.0;
  s.elbow_flexion_deg = 3.0;
  s.phone_roll_deg = 180.0;  // screen toward the thigh
  s.duration_s = 30.0;
  const Trace trace = sim::simulate(s);
  EstimatorSettings es;
  es.placement.forced = Placement::swing;
  es.local = local;
  int n = 0, flips = 0;
  for (const auto& e : run_estimator(trace, es)) {
    if (!e.local) continue;
    const auto truth = eval::truth_at(trace.truth, e.t);
    if (!truth || !truth->valid || !truth->local) continue;
    ++n;
    flips += eval::horizontal_angle_deg(*e.local, *truth->local, e.gravity_dir) > 90.0;
  }
  EXPECT_GT(n, 30);
  return n > 0 ? static_cast<double>(flips) / n : 1.0;
}

TEST(StrideDirectionFilter, VigorousSwingSignedByTheStrideHarmonic) {
  LocalDirectionSettings old_rule;
  old_rule.swing.step_part_weight = 1.0;
  old_rule.swing_sign.memory_steps = 0.0;
  EXPECT_GT(swing_flip_share(old_rule), 0.5);  // the rule this replaces: mostly backward
  // The stride-frequency part (step_part_weight 0; off by default: docs/research/
  // local-direction.md, "Swing sign") deciding from the first step on. On this walk's first
  // ~17 steps each window's stride part signs the two legs opposite ways; read from the two
  // legs' sum it does not (0 % flips; each window alone: 7 %).
  LocalDirectionSettings stride_part;
  stride_part.swing.step_part_weight = 0.0;
  stride_part.swing_sign.min_majority_steps = 0.0;
  EXPECT_LT(swing_flip_share(stride_part), 0.03);
  // With the default majority of 5 steps the whole covariance decides the first steps (15 %;
  // each window alone: the majority forms after 28 of 42 steps, 63 %).
  LocalDirectionSettings majority;
  majority.swing.step_part_weight = 0.0;
  EXPECT_LT(swing_flip_share(majority), 0.25);
}

}  // namespace
}  // namespace walkcompass
