// Unit tests of the stride-level filter on synthetic strides whose forward direction is known:
// warm-up, the sign vote, the quality checks (turning, incomplete) and the reset.
#include "walkcompass/local/stride_direction_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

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
                    std::optional<double> yaw_rate = 0.0) {
  const Stride s(forward, index);
  return f.update(s.w, Placement::ear, yaw_rate);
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

}  // namespace
}  // namespace walkcompass
