// Unit tests of the stride re-levelling on synthetic strides: a tilt error (a horizontal stride
// mean) is rotated away, a level stride is left as it is, the copy and the pending rotation
// agree, and a window without the stride is left alone.
#include "local/stride_levelling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "local/synthetic_stride.hpp"

namespace walkcompass {
namespace {

using namespace synthetic;  // the timing of the synthetic windows

constexpr double kG = 9.80665;  // m/s^2

// One window [t - 1.5 period, t + 1.5 period) of a vertical bounce seen through a levelled frame
// tilted by `tilt_deg` about x: gravity's leak gives every sample a horizontal component.
std::vector<LevelledSample> tilted_window(double tilt_deg) {
  const Quat tilt(Eigen::AngleAxisd(tilt_deg * kDeg, Vec3::UnitX()));
  std::vector<LevelledSample> v;
  for (int k = -3 * kPerStep / 2; k < 3 * kPerStep / 2; ++k) {
    const double t = kStrike + k * kDt;
    const Vec3 bounce = 2.0 * std::cos(2.0 * kPi * (t - kStrike) / kPeriod) * Vec3::UnitZ();
    const Vec3 up(0.0, 0.0, kG);
    v.push_back({t, tilt * (bounce + up) - up, tilt});
  }
  return v;
}

Vec3 stride_mean(std::span<const LevelledSample> v, const StepWindow& w) {
  Vec3 m = Vec3::Zero();
  int n = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].t >= kStrike - kPeriod && v[i].t < kStrike + kPeriod) {
      m += w.accel(i);
      ++n;
    }
  return m / n;
}

TEST(StrideLevelling, RemovesATiltErrorFromTheStrideMean) {
  const auto v = tilted_window(5.0);
  const Quat tilted = v.front().orientation;  // device -> (tilted) levelled frame
  StrideLevelling levelling(v.size());
  const auto r = levelling.apply(v, tilted, kStrike, kPeriod, false);
  ASSERT_TRUE(r);
  ASSERT_NE(r->levelling, nullptr);
  EXPECT_EQ(r->samples.data(), v.data());  // no copy: the rotation is pending
  const StepWindow before{kStrike, kPeriod, 0, 0.0, Quat::Identity(), v, nullptr};
  const StepWindow after{kStrike, kPeriod, 0, 0.0, r->orientation_at_t, r->samples, r->levelling};
  EXPECT_GT(stride_mean(v, before).head<2>().norm(), 0.5);  // 5 deg of g: ~0.85 m/s^2
  EXPECT_LT(stride_mean(v, after).norm(), 1e-9);
  // The re-levelled heel-strike orientation undoes the tilt (the device's up is up again).
  EXPECT_LT(r->rotation.angularDistance(Quat(Eigen::AngleAxisd(-5.0 * kDeg, Vec3::UnitX()))), 1e-9);
  EXPECT_LT(angle_deg(r->orientation_at_t * Vec3::UnitZ(), Vec3::UnitZ()), 1e-6);
}

TEST(StrideLevelling, LeavesALevelStrideAsItIs) {
  const auto v = tilted_window(0.0);
  StrideLevelling levelling(v.size());
  const auto r = levelling.apply(v, Quat::Identity(), kStrike, kPeriod, false);
  ASSERT_TRUE(r);
  EXPECT_LT(r->rotation.angularDistance(Quat::Identity()), 1e-12);
}

TEST(StrideLevelling, TheCopyMatchesThePendingRotation) {
  const auto v = tilted_window(8.0);
  StrideLevelling pending(v.size()), copied(v.size());
  const auto p = pending.apply(v, Quat::Identity(), kStrike, kPeriod, false);
  const auto c = copied.apply(v, Quat::Identity(), kStrike, kPeriod, true);
  ASSERT_TRUE(p && c);
  EXPECT_EQ(c->levelling, nullptr);
  ASSERT_EQ(c->samples.size(), v.size());
  EXPECT_NE(c->samples.data(), v.data());
  const StepWindow wp{kStrike, kPeriod, 0, 0.0, p->orientation_at_t, p->samples, p->levelling};
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(c->samples[i].t, v[i].t);
    EXPECT_EQ(c->samples[i].accel, wp.accel(i));  // the same arithmetic: bit-identical
    EXPECT_LT(c->samples[i].orientation.angularDistance(p->rotation * v[i].orientation), 1e-12);
  }
}

TEST(StrideLevelling, NothingWhenTheWindowMissesTheStride) {
  const auto v = tilted_window(5.0);
  StrideLevelling levelling(v.size());
  EXPECT_FALSE(levelling.apply({}, Quat::Identity(), kStrike, kPeriod, false));
  // Samples only after the stride's end.
  EXPECT_FALSE(levelling.apply(v, Quat::Identity(), kStrike + 3.0 * kPeriod, kPeriod / 4.0, true));
}

}  // namespace
}  // namespace walkcompass
