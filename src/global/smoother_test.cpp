// RTS smoothing of north (global/smoother.hpp): uses the future, follows a drift, wraps at +-pi.
#include "walkcompass/global/smoother.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace walkcompass {
namespace {

constexpr double kPi = std::numbers::pi;

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

// Readings every 0.25 s of a north azimuth alpha(t) = a0 + drift * t with white noise (rad).
std::vector<NorthMeasurement> readings(double a0, double drift, double noise, double seconds,
                                       unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<NorthMeasurement> out;
  for (double t = 0.0; t <= seconds; t += 0.25)
    out.push_back({t, std::remainder(a0 + drift * t + n(rng), 2.0 * kPi), noise * noise});
  return out;
}

TEST(SmoothedNorth, NoReadingsNoNorth) {
  const SmoothedNorth s({});
  EXPECT_EQ(s.size(), 0u);
  EXPECT_FALSE(s.at(1.0).has_value());
}

TEST(SmoothedNorth, TheStartUsesTheFutureAndTheSigmaShrinks) {
  const auto r = readings(0.7, 0.0, 0.3, 120.0, 3);
  const SmoothedNorth s(r);
  ASSERT_EQ(s.size(), r.size());
  // At the very first reading a causal filter has one noisy reading (0.3 rad); the smoother has
  // the whole walk.
  const auto a0 = s.at(0.0);
  ASSERT_TRUE(a0);
  EXPECT_LT(std::abs(angle_diff(a0->first, 0.7)), 0.05);
  EXPECT_LT(a0->second, 0.1);
  for (double t : {10.0, 60.0, 119.0}) {
    const auto a = s.at(t);
    ASSERT_TRUE(a);
    // Within 3 stated sigmas, and the sigma well below one reading's 0.3 rad.
    EXPECT_LT(std::abs(angle_diff(a->first, 0.7)), 3.0 * a->second) << t;
    EXPECT_LT(a->second, 0.05) << t;
  }
  // Far from every reading the uncertainty grows again.
  EXPECT_GT(s.at(400.0)->second, s.at(60.0)->second);
}

TEST(SmoothedNorth, FollowsADriftOfTheFrameAndWrapsAtPi) {
  // North starts near +pi and drifts 0.004 rad/s (a gyro yaw bias): it crosses -pi.
  const auto r = readings(kPi - 0.1, 0.004, 0.2, 100.0, 5);
  const SmoothedNorth s(r);
  for (double t : {0.0, 25.0, 50.0, 75.0, 100.0}) {
    const auto a = s.at(t);
    ASSERT_TRUE(a);
    EXPECT_LT(std::abs(angle_diff(a->first, kPi - 0.1 + 0.004 * t)), 0.06) << t;
    EXPECT_LE(a->first, kPi);
    EXPECT_GT(a->first, -kPi);
  }
}

TEST(SmoothedNorth, AnOutlierBurstIsDownWeighted) {
  auto r = readings(0.2, 0.0, 0.1, 60.0, 7);
  // 3 s of a disturbance 1.5 rad off, stated with the same variance (Huber down-weights it).
  for (auto& m : r)
    if (m.t >= 30.0 && m.t < 33.0) m.azimuth_rad = 1.7;
  const SmoothedNorth s(r);
  EXPECT_LT(std::abs(angle_diff(s.at(31.5)->first, 0.2)), 0.35);
  EXPECT_LT(std::abs(angle_diff(s.at(10.0)->first, 0.2)), 0.05);
}

TEST(CentredRobustNorth, UsesTheReadingsAfterEachTimeAgainstADisturbedStart) {
  // North at 0.5 rad; the first 15 s of readings (every 0.25 s) bent by +1 rad (the walk starts
  // beside steel). The causal fit at t = 10 s has seen only bent readings; the centred one sees
  // 15 s of them and 25 s of clean ones, and takes the clean mode.
  auto r = readings(0.5, 0.0, 0.02, 120.0, 9);
  for (auto& m : r)
    if (m.t < 15.0) m.azimuth_rad += 1.0;
  RobustNorth causal;
  for (const auto& m : r)
    if (m.t <= 10.0 && std::abs(std::remainder(m.t, 1.0)) < 1e-9) causal.add_reading(m.t, m.azimuth_rad, 0.0);
  ASSERT_TRUE(causal.ready());
  EXPECT_GT(std::abs(angle_diff(*causal.azimuth(10.0), 0.5)), 0.9);
  const std::vector<double> times = {10.0, 30.0, 60.0, 119.0};
  const auto c = centred_robust_north(r, times);
  ASSERT_EQ(c.size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    ASSERT_TRUE(c[i].has_value()) << times[i];
    EXPECT_LT(std::abs(angle_diff(c[i]->first, 0.5)), 0.02) << times[i];
    EXPECT_GT(c[i]->second, 0.0);
  }
}

TEST(CentredRobustNorth, FollowsADriftAndIsEmptyBeforeAnyReading) {
  const auto r = readings(-2.0, 0.004, 0.02, 200.0, 4);
  const std::vector<double> times = {-5.0, 20.0, 100.0, 199.0};
  std::vector<NorthMeasurement> late(r.begin() + 40, r.end());  // from t = 10 s
  const auto c = centred_robust_north(late, times);
  // Before the first reading (t = 10 s) the fit is carried back along its line.
  for (std::size_t i = 0; i < times.size(); ++i) {
    ASSERT_TRUE(c[i].has_value());
    EXPECT_LT(std::abs(angle_diff(c[i]->first, -2.0 + 0.004 * times[i])), 0.02) << times[i];
  }
  EXPECT_TRUE(centred_robust_north({}, times)[1] == std::nullopt);
}

}  // namespace
}  // namespace walkcompass
