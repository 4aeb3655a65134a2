// Unit tests of the sensor health checks: the accelerometer's (saturation runs, implausible
// magnitudes) and the streams' (stopped, starved, late, units decided from the data).
#include "walkcompass/sensor_health.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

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


// StreamHealth: synthetic streams at 100 Hz (accelerometer, gyroscope) and 50 Hz (magnetometer).
constexpr double kStop = 1.0;  // s, EstimatorSettings::gap_reset

StreamHealth make_health(double reference_field_ut = 0.0) {
  return StreamHealth(HealthSettings{}, kStop, reference_field_ut);
}

TEST(StreamHealth, AGyroscopeThatStopsIsFoundOnceTheAccelerometerGoesOnPastTheBound) {
  StreamHealth h = make_health();
  for (int i = 0; i < 500; ++i) {
    const double t = i * 0.01;
    h.update(SensorKind::accelerometer, t, Vec3(0.0, 0.0, 9.81));
    if (t < 2.0) h.update(SensorKind::gyroscope, t, Vec3::Zero());
    if (t < 2.9) {
      EXPECT_TRUE(h.gyro_usable()) << t;
    }
  }
  EXPECT_FALSE(h.gyro_usable());
  EXPECT_EQ(h.status(), std::uint32_t{kSensorGyroStopped});
  EXPECT_NEAR(h.first_time(kSensorGyroStopped), 1.99, 1e-9);  // its last sample
  h.update(SensorKind::gyroscope, 5.0, Vec3::Zero());  // back
  EXPECT_TRUE(h.gyro_usable());
}

TEST(StreamHealth, AGapSharedByAllStreamsIsNotAStop) {
  StreamHealth h = make_health();
  for (int i = 0; i < 600; ++i) {
    const double t = i * 0.01;
    if (t >= 2.0 && t < 4.0) continue;
    h.update(SensorKind::accelerometer, t, Vec3(0.0, 0.0, 9.81));
    if (t >= 4.0 && t < 4.05) continue;  // the gyroscope resumes a little later
    h.update(SensorKind::gyroscope, t, Vec3::Zero());
  }
  EXPECT_EQ(h.status(), std::uint32_t{kSensorOk});
}

TEST(StreamHealth, AGyroscopeBelow20HzIsStarved) {
  for (const double rate : {5.0, 15.0, 25.0, 100.0}) {
    StreamHealth h = make_health();
    const int every = static_cast<int>(100.0 / rate);
    for (int i = 0; i < 400; ++i) {
      h.update(SensorKind::accelerometer, i * 0.01, Vec3(0.0, 0.0, 9.81));
      if (i % every == 0) h.update(SensorKind::gyroscope, i * 0.01, Vec3::Zero());
    }
    EXPECT_EQ(h.gyro_usable(), rate > 20.0) << rate;
    EXPECT_EQ((h.status() & kSensorGyroStarved) != 0, rate < 20.0) << rate;
  }
}

TEST(StreamHealth, ASampleBehindAnotherSensorsNewestIsLate) {
  StreamHealth h = make_health();
  for (int i = 0; i <= 100; ++i) EXPECT_FALSE(h.update(SensorKind::accelerometer, i * 0.01, Vec3(0, 0, 9.81)).late);
  EXPECT_FALSE(h.update(SensorKind::gyroscope, 0.95, Vec3::Zero()).late);  // 0.05 s behind
  EXPECT_TRUE(h.update(SensorKind::magnetometer, 0.5, Vec3(20, 0, -40)).late);  // 0.5 s behind
  EXPECT_EQ(h.late_samples(), 1u);
  EXPECT_TRUE(h.status() & kSensorLateSamples);
}

TEST(StreamHealth, AnAccelerometerInGIsDecidedAfterItsFirstSamples) {
  StreamHealth g = make_health(), ms2 = make_health(), linear = make_health();
  int decided_at = -1;
  for (int i = 0; i < 100; ++i) {
    const double wobble = 0.2 * std::sin(i * 0.3);  // g, a walk's vertical bounce
    const auto v = g.update(SensorKind::accelerometer, i * 0.01, Vec3(0.1, 0.2, 1.0 + wobble));
    if (v.units_decided) decided_at = i;
    EXPECT_DOUBLE_EQ(v.scale, i + 1 >= HealthSettings{}.accel_unit_samples ? kG : 1.0) << i;
    EXPECT_DOUBLE_EQ(ms2.update(SensorKind::accelerometer, i * 0.01,
                                Vec3(1.0, 2.0, kG * (1.0 + wobble))).scale, 1.0);
    linear.update(SensorKind::accelerometer, i * 0.01, Vec3(0.0, 0.0, 2.0 * wobble));
  }
  EXPECT_EQ(decided_at, HealthSettings{}.accel_unit_samples - 1);
  EXPECT_EQ(g.status(), std::uint32_t{kSensorAccelInG});
  EXPECT_EQ(ms2.status(), std::uint32_t{kSensorOk});
  EXPECT_EQ(linear.status(), std::uint32_t{kSensorAccelNoGravity});  // not taken for g
}

// A phone rocking about its x axis (0.05 rad at 1 Hz: below 40 deg/s, so the ratio decides): the tilt the gyroscope predicts for
// gravity against the accelerometer's: ~1 in rad/s, ~57 in deg/s.
double rocking_ratio(double gyro_scale, bool* degrees) {
  StreamHealth h = make_health();
  const double w = 2.0 * 3.14159265358979;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.01, th = 0.05 * std::sin(w * t), rate = 0.05 * w * std::cos(w * t);
    h.update(SensorKind::accelerometer, t, kG * Vec3(0.0, std::sin(th), std::cos(th)));
    h.update(SensorKind::gyroscope, t, gyro_scale * Vec3(rate, 0.0, 0.0));
  }
  *degrees = (h.status() & kSensorGyroInDegrees) != 0;
  return h.tilt_ratio();
}

TEST(StreamHealth, AGyroscopeInDegreesIsDecidedFromTheTiltItPredicts) {
  bool degrees = true;
  const double rad = rocking_ratio(1.0, &degrees);
  EXPECT_FALSE(degrees);
  EXPECT_GT(rad, 0.8);
  EXPECT_LT(rad, 2.0);  // the low-pass of the accelerometer lowers its tilt a little
  const double deg = rocking_ratio(180.0 / 3.14159265358979, &degrees);
  EXPECT_TRUE(degrees);
  EXPECT_GT(deg, 40.0);
}

TEST(StreamHealth, AGyroscopeReadingBeyondAnyRangeInRadiansIsDegrees) {
  StreamHealth h = make_health();
  h.update(SensorKind::accelerometer, 0.0, Vec3(0, 0, kG));
  const auto v = h.update(SensorKind::gyroscope, 0.0, Vec3(0.0, 0.0, 90.0));  // a 90 deg/s turn
  EXPECT_TRUE(v.units_decided);
  EXPECT_NEAR(v.scale, 3.14159265358979 / 180.0, 1e-12);
}

TEST(StreamHealth, AMagnetometerOfZerosOrStuckIsImplausibleInNanoteslaOrGaussRescaled) {
  const auto run = [](double scale, bool stuck, double reference) {
    StreamHealth h = make_health(reference);
    for (int i = 0; i < 250; ++i) {  // 5 s at 50 Hz
      const double noise = stuck ? 0.0 : 0.3 * std::sin(i * 1.7);
      h.update(SensorKind::magnetometer, i * 0.02, scale * Vec3(20.0 + noise, 5.0, -40.0));
    }
    return h.mag_usable();
  };
  EXPECT_TRUE(run(1.0, false, 0.0));
  EXPECT_TRUE(run(1.0, false, 48.0));
  EXPECT_TRUE(run(5.0, false, 0.0));    // 230 uT: a magnet nearby, for the north sources
  EXPECT_FALSE(run(0.0, false, 0.0));   // zeros
  EXPECT_TRUE(run(1000.0, false, 0.0));  // nT: rescaled after its first samples
  EXPECT_TRUE(run(0.01, false, 0.0));   // gauss: the same
  EXPECT_FALSE(run(1e6, false, 0.0));   // neither
  EXPECT_FALSE(run(1.0, true, 0.0));    // the same vector for 5 s
  EXPECT_FALSE(run(1.0, false, 4.0));   // 45 uT where the model says 4 uT
}

TEST(StreamHealth, EveryBitHasASentence) {
  for (int i = 0; i < kSensorStatusBits; ++i) EXPECT_STRNE(sensor_status_message(1u << i), "") << i;
  EXPECT_STREQ(sensor_status_message(1u << kSensorStatusBits), "");
  EXPECT_STREQ(sensor_status_message(3u), "");
}

// The field dips 60 deg down (northern hemisphere): with the model's dip of +60 deg nothing is
// said; against a model of -60 deg (a site in the south) the sign is opposite; without a site,
// or near the magnetic equator, the dip is not judged.
TEST(StreamHealth, ADipOfTheOppositeSignToTheModelsIsSaid) {
  const auto run = [](double field_ut, double model_dip_deg) {
    StreamHealth h(HealthSettings{}, kStop, field_ut, model_dip_deg);
    const double dip = 60.0 * 3.14159265358979 / 180.0;
    for (int i = 0; i < 1200; ++i) {  // 12 s: accelerometer 100 Hz, magnetometer 50 Hz
      const double t = i * 0.01;
      h.update(SensorKind::accelerometer, t, Vec3(0.0, 0.0, kG));
      if (i % 2 == 0)
        h.update(SensorKind::magnetometer, t,
                 48.0 * Vec3(0.0, std::cos(dip), -std::sin(dip)) + Vec3(0.1 * std::sin(i), 0, 0));
    }
    return (h.status() & kSensorDipOpposite) != 0;
  };
  EXPECT_FALSE(run(48.0, 60.0));
  EXPECT_TRUE(run(48.0, -60.0));
  EXPECT_FALSE(run(0.0, -60.0));   // no site
  EXPECT_FALSE(run(48.0, -10.0));  // near the magnetic equator
}

}  // namespace
}  // namespace walkcompass
