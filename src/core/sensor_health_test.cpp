// Unit tests of the accelerometer health check (saturation runs, implausible magnitudes).
#include "walkcompass/sensor_health.hpp"

#include <gtest/gtest.h>

namespace walkcompass {
namespace {

constexpr double kG = 9.80665;

TEST(SensorHealth, FullScaleValuesAreTheCommonRanges) {
  EXPECT_TRUE(at_full_scale(19.5531, 0.05));    // a 2 g part's last code
  EXPECT_TRUE(at_full_scale(-16.0 * kG, 0.05));
  EXPECT_FALSE(at_full_scale(-28.17, 0.05));    // 2.9 g: between ranges
  EXPECT_FALSE(at_full_scale(9.81, 0.05));      // 1 g at rest
}

TEST(SensorHealth, ARunOfEqualFullScaleReadingsIsSaturation) {
  AccelerometerHealth h;
  EXPECT_EQ(h.update(Vec3(1.0, 19.5531, 2.0)), AccelVerdict::ok);
  EXPECT_EQ(h.update(Vec3(1.1, 19.5531, 2.0)), AccelVerdict::ok);
  EXPECT_EQ(h.update(Vec3(1.2, 19.5531, 2.1)), AccelVerdict::saturated);
  EXPECT_EQ(h.update(Vec3(1.3, 18.0, 2.1)), AccelVerdict::ok);
  EXPECT_EQ(h.saturated(), 1U);
}

TEST(SensorHealth, EqualReadingsAtRestAreNotSaturation) {
  AccelerometerHealth h;
  for (int k = 0; k < 100; ++k) EXPECT_EQ(h.update(Vec3(0.0, 0.0, 9.81)), AccelVerdict::ok);
  // Equal readings between ranges (a repeated sample) are not clipping either.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(h.update(Vec3(0.0, -28.17, 9.81)), AccelVerdict::ok);
  EXPECT_EQ(h.saturated(), 0U);
}

TEST(SensorHealth, BeyondABodysAccelerationIsImplausible) {
  AccelerometerHealth h;
  EXPECT_EQ(h.update(Vec3(0.0, 0.0, 1e5)), AccelVerdict::implausible);
  EXPECT_EQ(h.update(Vec3(0.0, 0.0, 16.0 * kG)), AccelVerdict::implausible);
  EXPECT_EQ(h.update(Vec3(0.0, 50.0, 9.81)), AccelVerdict::ok);  // a hard heel strike: 5 g
  EXPECT_EQ(h.implausible(), 2U);
  h.reset();
  EXPECT_EQ(h.implausible(), 0U);
}

}  // namespace
}  // namespace walkcompass
