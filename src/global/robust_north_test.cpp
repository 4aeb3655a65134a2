// Tests of the robust window fit of north (robust_north.hpp), on readings with exact truth.
#include "walkcompass/global/robust_north.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "walkcompass/global/global_direction.hpp"

namespace walkcompass {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap_deg(double d) { return std::remainder(d, 360.0); }

// Horizontal field of magnitude 25 µT with north at `north_deg` (levelled frame; z down 40).
Vec3 field(double north_deg) {
  return {25.0 * std::sin(north_deg * kDeg), 25.0 * std::cos(north_deg * kDeg), -40.0};
}

TEST(RobustNorth, NothingBeforeTheFirstReadingThenItsAzimuth) {
  RobustNorth rn;
  EXPECT_FALSE(rn.ready());
  EXPECT_FALSE(rn.azimuth(0.5).has_value());
  // 50 Hz for just under a bucket (1 s on the grid): no reading yet.
  for (int k = 0; k < 49; ++k) EXPECT_FALSE(rn.update(0.02 * k + 0.001, field(30.0), 0.0));
  EXPECT_TRUE(rn.update(1.001, field(30.0), 0.0));
  ASSERT_TRUE(rn.ready());
  EXPECT_NEAR(wrap_deg(*rn.azimuth(1.0) / kDeg - 30.0), 0.0, 1e-6);
  EXPECT_EQ(rn.readings(), 1u);
}

TEST(RobustNorth, SporadicDisturbancesGetNoWeight) {
  // North at 20 deg, readings with 2 deg noise; a third of them (in runs of 3-8 s, as when the
  // walker passes steel) bent by +40..+90 deg. A mean is pulled by ~20 deg; the fit stays put.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::uniform_real_distribution<double> bend(40.0, 90.0);
  RobustNorth rn;
  double worst = 0.0, mean_sum = 0.0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k;
    const bool bent = (k % 15) >= 10;  // 5 of every 15 readings
    const double z = 20.0 + noise(rng) + (bent ? bend(rng) : 0.0);
    rn.add_reading(t, z * kDeg, 0.0);
    mean_sum += z;
    ++n;
    if (k >= 30) worst = std::max(worst, std::abs(wrap_deg(*rn.azimuth(t) / kDeg - 20.0)));
  }
  EXPECT_GT(mean_sum / n - 20.0, 15.0);  // what averaging would give
  EXPECT_LT(worst, 3.0);
  EXPECT_LT(rn.sigma() / kDeg, 6.0);     // the scatter of the clean readings, not the bends
}

TEST(RobustNorth, SearchesAsSoonAsTheFitHasLostThePresent) {
  // A minute of readings with no north at all (a field bent every which way: uniform over the
  // circle, so the scale sits at its 90 deg clamp and the line is a least-squares guess), then a
  // clean field at 160 deg from t = 62 s. The scheduled search is due at 80 s; the line, 100-180
  // deg off, gives the new readings no weight, so without the rescue it stays off until then,
  // and with it the search runs once lost_readings (12) of them are in, at t = 73 s.
  for (const int lost : {0, 12}) {
    RobustNorthSettings s;
    s.lost_readings = lost;
    RobustNorth rn(s);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> anywhere(-180.0, 180.0);
    std::normal_distribution<double> noise(0.0, 2.0);
    double worst = 0.0;
    for (int k = 0; k < 80; ++k) {
      rn.add_reading(k, (k < 62 ? anywhere(rng) : 160.0 + noise(rng)) * kDeg, 0.0);
      if (k >= 73) worst = std::max(worst, std::abs(wrap_deg(*rn.azimuth(k) / kDeg - 160.0)));
    }
    if (lost == 0) {
      EXPECT_GT(worst, 90.0);
    } else {
      EXPECT_LT(worst, 10.0);
    }
  }
  EXPECT_EQ(RobustNorthSettings{}.lost_readings, 12);
}

TEST(RobustNorth, FollowsTheFramesDriftWithoutLag) {
  // North drifts at 0.3 deg/s (the gyroscope's residual yaw bias): the fitted line's end is on
  // the ramp, with no lag, from a drift hint of 0 (the search's candidates and the line fit find
  // the slope).
  RobustNorth rn;
  for (int k = 0; k < 180; ++k) rn.add_reading(k, (10.0 + 0.3 * k) * kDeg, 0.0);
  EXPECT_NEAR(rn.drift(), 0.3 * kDeg, 0.02 * kDeg);
  EXPECT_NEAR(wrap_deg(*rn.azimuth(179.0) / kDeg - (10.0 + 0.3 * 179.0)), 0.0, 0.2);
  // Extrapolated between readings along the drift.
  EXPECT_NEAR(wrap_deg(*rn.azimuth(181.0) / kDeg - (10.0 + 0.3 * 181.0)), 0.0, 0.2);
}

TEST(RobustNorth, AnOscillatingDisturbanceWidensTheScaleTowardTheMean) {
  // Disturbance everywhere, oscillating +-40 deg with the walker's 18 s laps: the readings have
  // no clean mode (a sine dwells at its extremes), their mean is right. The scale from the
  // residuals' MAD widens, and the fit follows the mean, not one of the extremes.
  RobustNorth rn;
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double z = 50.0 + 40.0 * std::sin(2.0 * std::numbers::pi * k / 18.0);
    rn.add_reading(k, z * kDeg, 0.0);
    if (k >= 120) worst = std::max(worst, std::abs(wrap_deg(*rn.azimuth(k) / kDeg - 50.0)));
  }
  EXPECT_GT(rn.scale() / kDeg, 45.0);
  EXPECT_LT(worst, 12.0);
  // ... while a narrow fixed scale (no MAD rule) locks on an extreme.
  RobustNorthSettings narrow;
  narrow.min_scale_deg = narrow.max_scale_deg = 15.0;
  RobustNorth locked(narrow);
  double worst_locked = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double z = 50.0 + 40.0 * std::sin(2.0 * std::numbers::pi * k / 18.0);
    locked.add_reading(k, z * kDeg, 0.0);
    if (k >= 120) worst_locked = std::max(worst_locked, std::abs(wrap_deg(*locked.azimuth(k) / kDeg - 50.0)));
  }
  EXPECT_GT(worst_locked, worst + 5.0);
}

TEST(RobustNorth, TheSearchLeavesAWrongModeWhenNorthMoves) {
  // The frame jumps by 100 deg at t = 60 s (e.g. a yaw reset upstream): after the readings at
  // the new azimuth are the majority of the window (half of 60 s) and a search has run (every
  // 10 s), the fit is on the new north.
  RobustNorth rn;
  for (int k = 0; k < 60; ++k) rn.add_reading(k, 30.0 * kDeg, 0.0);
  for (int k = 60; k < 110; ++k) rn.add_reading(k, 130.0 * kDeg, 0.0);
  EXPECT_NEAR(wrap_deg(*rn.azimuth(109.0) / kDeg - 130.0), 0.0, 1.0);
}

TEST(RobustNorth, ReadingsOfAnUnsteadyFieldCountLess) {
  // North at 0 deg; 4 of every 10 readings bent by +15 deg (within the biweight's scale, so
  // that the loss keeps them and they pull the line) and taken from a field that changed within
  // its second (spread 20 µT: the walker passing through a disturbance's gradient), the clean
  // ones from a steady field (1 µT). Mean error of the fit over four minutes, deg.
  auto mean_error = [](double spread_scale_ut) {
    RobustNorthSettings s;
    s.spread_scale_ut = spread_scale_ut;
    RobustNorth rn(s);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 2.0);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 300; ++k) {
      const bool bent = (k % 10) < 4;
      rn.add_reading(k, (noise(rng) + (bent ? 15.0 : 0.0)) * kDeg, 0.0, bent ? 20.0 : 1.0);
      if (k >= 60) {
        sum += wrap_deg(*rn.azimuth(k) / kDeg);
        ++n;
      }
    }
    return sum / n;
  };
  EXPECT_GT(mean_error(0.0), 4.0);  // every reading alike: pulled by ~6 deg
  EXPECT_LT(std::abs(mean_error(RobustNorthSettings{}.spread_scale_ut)), 1.5);
  RobustNorth rn;
  EXPECT_DOUBLE_EQ(rn.spread_weight(0.0), 1.0);
  EXPECT_DOUBLE_EQ(rn.spread_weight(rn.settings().spread_scale_ut), 0.5);
  EXPECT_DOUBLE_EQ(rn.spread_weight(std::numeric_limits<double>::quiet_NaN()), 1.0);
}

TEST(RobustNorth, TheSpreadIsTheFieldsChangeWithinTheBucket) {
  // The same through update() at 50 Hz: in a bent second the samples swing by +-30 µT in x
  // about their mean (spread 21 µT), in a clean second they are constant.
  auto mean_error = [](double spread_scale_ut) {
    RobustNorthSettings s;
    s.spread_scale_ut = spread_scale_ut;
    RobustNorth rn(s);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 300 * 50; ++k) {
      const double t = 0.02 * k + 0.001;
      const bool bent = static_cast<int>(t) % 10 < 4;
      Vec3 f = field(bent ? 15.0 : 0.0);
      if (bent) f.x() += 30.0 * std::sin(2.0 * std::numbers::pi * t);
      if (rn.update(t, f, 0.0) && t >= 60.0) {
        sum += wrap_deg(*rn.azimuth(t) / kDeg);
        ++n;
      }
    }
    return sum / n;
  };
  EXPECT_GT(mean_error(0.0), 4.0);
  EXPECT_LT(std::abs(mean_error(RobustNorthSettings{}.spread_scale_ut)), 1.5);
}

TEST(RobustNorth, BoundedMemoryAndAWindowOfReadings) {
  RobustNorth rn;
  for (int k = 0; k < 10000; ++k) rn.add_reading(k, 0.1 * std::sin(0.01 * k), 0.0);
  EXPECT_LE(rn.readings(), 61u);  // 60 s of 1 s readings
  EXPECT_GE(rn.readings(), 60u);
  rn.reset();
  EXPECT_FALSE(rn.ready());
  EXPECT_EQ(rn.readings(), 0u);
}

TEST(RobustNorth, BucketsOnAFixedGridWhateverTheStart) {
  // Two streams of the same field, one starting 0.37 s later: the readings close at the same
  // grid times (1 s), so the fits agree once both have the same readings.
  RobustNorth a, b;
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.02 * k;
    const Vec3 f = field(40.0 + 10.0 * std::sin(0.3 * t));
    a.update(t, f, 0.0);
    if (t >= 0.37) b.update(t, f, 0.0);
  }
  ASSERT_TRUE(a.ready() && b.ready());
  EXPECT_NEAR(wrap_deg((*a.azimuth(60.0) - *b.azimuth(60.0)) / kDeg), 0.0, 0.05);
}

TEST(RobustNorth, NonFiniteSamplesMakeNoReading) {
  RobustNorth rn;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 100; ++k) rn.update(0.02 * k, Vec3(nan, 1.0, 0.0), 0.0);
  EXPECT_FALSE(rn.ready());
  for (int k = 100; k < 200; ++k) rn.update(0.02 * k, field(-60.0), 0.0);
  ASSERT_TRUE(rn.ready());
  EXPECT_NEAR(wrap_deg(*rn.azimuth(4.0) / kDeg + 60.0), 0.0, 1e-6);
  // Readings handed in directly: a non-finite one is not kept, a non-finite drift hint is not
  // used.
  const std::size_t n = rn.readings();
  rn.add_reading(5.0, nan, 0.0);
  EXPECT_EQ(rn.readings(), n);
  rn.add_reading(5.0, -60.0 * kDeg, nan);
  EXPECT_EQ(rn.readings(), n + 1);
  EXPECT_TRUE(std::isfinite(*rn.azimuth(6.0)));
}

TEST(RobustNorth, AsTheNorthSourceOfGlobalDirection) {
  // In GlobalDirection the robust source reports the fit's north and the readings' scatter as
  // its sigma (at least the floor), and until its first reading the tracking loop's north.
  GlobalDirection gd(GlobalDirectionSettings{.source = NorthSource::robust});
  for (int k = 0; k < 20; ++k) gd.update_magnetometer(0.02 * k, field(70.0), Quat::Identity());
  ASSERT_TRUE(gd.north_azimuth(0.4).has_value());  // the tracking loop's, before 1 s
  EXPECT_NEAR(wrap_deg(*gd.north_azimuth(0.4) / kDeg - 70.0), 0.0, 1e-6);
  for (int k = 20; k < 3000; ++k) gd.update_magnetometer(0.02 * k, field(70.0), Quat::Identity());
  const auto h = gd.heading(60.0, Vec3::UnitY(), Quat::Identity(), 0.0);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(wrap_deg(h->heading_deg + 70.0), 0.0, 1e-6);  // walking along +y: heading -north
  EXPECT_NEAR(h->sigma_deg, gd.settings().robust.sigma_floor_deg, 1e-9);  // clean field: the floor
  EXPECT_EQ(h->source, NorthSource::robust);
  EXPECT_EQ(to_string(NorthSource::robust), "robust");
  EXPECT_EQ(north_source_from_string("robust"), NorthSource::robust);
}

}  // namespace
}  // namespace walkcompass
