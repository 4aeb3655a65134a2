// Unit tests of the complementary attitude filter on synthetic, exactly known motions.
#include "walkcompass/attitude/attitude_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace walkcompass {
namespace {

constexpr double kG = 9.80665;  // the filter's own 1 g: no reading is down-weighted
constexpr double kDeg = std::numbers::pi / 180.0;

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Portable Gaussian noise (std::normal_distribution differs between standard libraries).
class Noise {
 public:
  explicit Noise(std::uint32_t seed) : rng_(seed) {}
  double uniform() { return (static_cast<double>(rng_()) + 0.5) / 4294967296.0; }
  double gauss() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  Vec3 gauss3(double sigma) { return sigma * Vec3(gauss(), gauss(), gauss()); }

 private:
  std::mt19937 rng_;
};

// Specific force of a phone at rest whose device -> world rotation is `r`.
Vec3 static_reading(const Quat& r) { return kG * (r.conjugate() * Vec3::UnitZ()); }

TEST(AttitudeFilter, FirstReadingLevelsTheFrame) {
  AttitudeFilter f;
  EXPECT_FALSE(f.initialised());
  const Quat r(Eigen::AngleAxisd(40.0 * kDeg, Vec3(1.0, -2.0, 0.5).normalized()));
  f.update_accelerometer(0.0, static_reading(r));
  EXPECT_TRUE(f.initialised());
  EXPECT_LT(angle_between(f.up_in_device(), r.conjugate() * Vec3::UnitZ()), 1e-9);
  // The orientation maps the measured up onto the levelled z axis.
  EXPECT_LT(angle_between(f.orientation() * (r.conjugate() * Vec3::UnitZ()), Vec3::UnitZ()), 1e-9);
  f.reset();
  EXPECT_FALSE(f.initialised());
  EXPECT_LT(angle_between(f.up_in_device(), Vec3::UnitZ()), 1e-12);
}

TEST(AttitudeFilter, StaticTiltedPhoneConvergesFromAWrongStart) {
  // The first reading says "flat", every later one a 35 deg tilt (the phone was put down).
  const Quat r(Eigen::AngleAxisd(35.0 * kDeg, Vec3(1.0, 2.0, 0.0).normalized()));
  const Vec3 true_up = r.conjugate() * Vec3::UnitZ();
  AttitudeFilter f;
  Noise noise(7);
  f.update_accelerometer(0.0, kG * Vec3::UnitZ());
  EXPECT_NEAR(angle_between(f.up_in_device(), true_up), 35.0 * kDeg, 1e-9);
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.01 * k;
    f.update_gyroscope(t, Vec3::Zero() + noise.gauss3(0.002));
    f.update_accelerometer(t, static_reading(r) + noise.gauss3(0.05));
  }
  EXPECT_LT(angle_between(f.up_in_device(), true_up), 0.5 * kDeg);
}

TEST(AttitudeFilter, RotationAboutTheVerticalIntegratesToTheYawChange) {
  // A tilted phone turned about the world vertical at 0.5 rad/s for 2 s: 1 rad of yaw.
  const Quat r0(Eigen::AngleAxisd(25.0 * kDeg, Vec3(0.3, 1.0, 0.0).normalized()));
  const double omega = 0.5;
  AttitudeFilter f;
  f.update_gyroscope(0.0, r0.conjugate() * Vec3(0.0, 0.0, omega));
  f.update_accelerometer(0.0, static_reading(r0));
  const Quat q0 = f.orientation();
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.01 * k;
    const Quat r = Quat(Eigen::AngleAxisd(omega * t, Vec3::UnitZ())) * r0;
    f.update_gyroscope(t, r.conjugate() * Vec3(0.0, 0.0, omega));  // body-frame rate
    f.update_accelerometer(t, static_reading(r));
  }
  // The levelled frame turned by exactly 1 rad about its z axis.
  const Eigen::AngleAxisd turn(f.orientation() * q0.conjugate());
  EXPECT_NEAR(turn.angle(), 1.0, 1e-3);
  EXPECT_GT(std::abs(turn.axis().z()), 1.0 - 1e-6);
  EXPECT_GT(turn.axis().z() * turn.angle(), 0.0);  // counter-clockwise seen from above
  EXPECT_LT(angle_between(f.up_in_device(), r0.conjugate() * Vec3::UnitZ()), 0.05 * kDeg);
}

TEST(AttitudeFilter, StaysUnitUnderGyroscopeOnlyUpdates) {
  // The gyroscope step renormalises only every few samples (the accelerometer step does it
  // otherwise): a long run of gyroscope samples alone must not let |q| drift.
  AttitudeFilter f;
  f.update_accelerometer(0.0, static_reading(Quat::Identity()));
  for (int k = 0; k <= 100000; ++k)
    f.update_gyroscope(0.005 * k, Vec3(1.3, -0.7, 2.1) * std::sin(0.001 * k));
  EXPECT_NEAR(f.orientation().norm(), 1.0, 1e-14);
  EXPECT_NEAR(f.up_in_device().norm(), 1.0, 1e-14);
}

TEST(AttitudeFilter, LearnsAConstantGyroscopeBiasOnAStaticPhone) {
  const Vec3 bias(0.05, 0.05, 0.0);
  AttitudeFilter f;
  Noise noise(11);
  for (int k = 0; k <= 6000; ++k) {  // 60 s at 100 Hz, phone flat on a table
    const double t = 0.01 * k;
    f.update_gyroscope(t, bias + noise.gauss3(0.003));
    f.update_accelerometer(t, Vec3(0.0, 0.0, kG) + noise.gauss3(0.05));
  }
  EXPECT_NEAR(f.gyro_bias().x(), bias.x(), 0.2 * bias.x());
  EXPECT_NEAR(f.gyro_bias().y(), bias.y(), 0.2 * bias.y());
  EXPECT_NEAR(f.gyro_bias().z(), 0.0, 0.01);  // along up: not observable, not invented
  EXPECT_LT(angle_between(f.up_in_device(), Vec3::UnitZ()), 1.0 * kDeg);
}

// The bias gate (AttitudeSettings::bias_rate_scale): a turn about the vertical does not slow
// the bias learning, a fast tilting rotation does.
TEST(AttitudeFilter, BiasGateIgnoresATurnAboutTheVertical) {
  // A flat phone turning at 2 rad/s about the vertical, a bias of 0.05 rad/s on its x axis (its
  // rate about a horizontal axis): gated with a 1 rad/s scale, the filter learns what the
  // ungated one learns.
  auto learnt = [](double scale) {
    AttitudeSettings s;
    s.bias_rate_scale = scale;
    AttitudeFilter f(s);
    for (int k = 0; k <= 6000; ++k) {
      const double t = 0.01 * k;
      f.update_gyroscope(t, Vec3(0.05, 0.0, 2.0));
      f.update_accelerometer(t, Vec3(0.0, 0.0, kG));
    }
    return f.gyro_bias();
  };
  const Vec3 ungated = learnt(0.0), gated = learnt(1.0);
  EXPECT_GT(ungated.norm(), 0.005);
  EXPECT_LT((gated - ungated).norm(), 0.05 * ungated.norm());
}

TEST(AttitudeFilter, BiasGateSlowsTheLearningWhileThePhoneTiltsFast) {
  // The phone rolls about its x axis (horizontal) at 2 rad/s for 20 s with a bias of 0.05
  // rad/s on x; the accelerometer is exact. Gated with a 1 rad/s scale the learning runs at
  // 1 / (1 + 2^2) of its rate: the learnt bias is well below the ungated filter's.
  auto learnt = [](double scale) {
    AttitudeSettings s;
    s.bias_rate_scale = scale;
    AttitudeFilter f(s);
    const double omega = 2.0;
    for (int k = 0; k <= 2000; ++k) {
      const double t = 0.01 * k;
      const Quat r(Eigen::AngleAxisd(omega * t, Vec3::UnitX()));
      f.update_gyroscope(t, Vec3(omega + 0.05, 0.0, 0.0));
      f.update_accelerometer(t, static_reading(r));
    }
    return f.gyro_bias().x();
  };
  const double ungated = learnt(0.0), gated = learnt(1.0);
  EXPECT_GT(ungated, 0.5 * 0.05);
  EXPECT_LT(gated, 0.5 * ungated);
  EXPECT_GT(gated, 0.0);
}

TEST(AttitudeFilter, LearntBiasIsClampedToMaxBias) {
  AttitudeSettings s;
  s.max_bias = 0.02;
  AttitudeFilter f(s);
  for (int k = 0; k <= 6000; ++k) {
    const double t = 0.01 * k;
    f.update_gyroscope(t, Vec3(0.05, -0.05, 0.0));
    f.update_accelerometer(t, Vec3(0.0, 0.0, kG));
  }
  EXPECT_NEAR(f.gyro_bias().x(), 0.02, 1e-12);
  EXPECT_NEAR(f.gyro_bias().y(), -0.02, 1e-12);
}

TEST(AttitudeFilter, UpSurvivesAHalfTurnRollWithNoisyAccelerometer) {
  // Phone tilted 20 deg, then rolled 180 deg about its own x axis at 1 rad/s, then held.
  const Quat r0(Eigen::AngleAxisd(20.0 * kDeg, Vec3::UnitY()));
  const double omega = 1.0;
  const double t_end = std::numbers::pi / omega;
  AttitudeFilter f;
  Noise noise(3);
  double max_error = 0.0;
  Quat r = r0;
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    const double roll = std::clamp(t - 1.0, 0.0, t_end) * omega;  // rolling during [1, 1 + pi]
    const bool rolling = t > 1.0 && t < 1.0 + t_end;
    r = r0 * Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
    f.update_gyroscope(t, Vec3(rolling ? omega : 0.0, 0.0, 0.0));
    f.update_accelerometer(t, static_reading(r) + noise.gauss3(0.3));
    if (t > 0.5) max_error = std::max(max_error, angle_between(f.up_in_device(), r.conjugate() * Vec3::UnitZ()));
  }
  EXPECT_LT(max_error, 2.0 * kDeg);
  const Vec3 final_up = r.conjugate() * Vec3::UnitZ();
  EXPECT_LT(angle_between(f.up_in_device(), final_up), 1.0 * kDeg);
  // The device's up really flipped: the old up is now far away.
  EXPECT_GT(angle_between(f.up_in_device(), r0.conjugate() * Vec3::UnitZ()), 120.0 * kDeg);
}

TEST(AttitudeFilter, GyroscopeGapLongerThanMaxDtIsNotIntegrated) {
  // Flat phone turning at 1 rad/s; the gyroscope is silent between t = 1.0 and t = 1.5.
  AttitudeFilter f;  // max_dt = 0.2 s
  const Vec3 rate(0.0, 0.0, 1.0);
  auto feed = [&](double t) {
    f.update_gyroscope(t, rate);
    f.update_accelerometer(t, Vec3(0.0, 0.0, kG));
  };
  for (int k = 0; k <= 100; ++k) feed(0.01 * k);
  for (int k = 150; k <= 200; ++k) feed(0.01 * k);
  const Vec3 x = f.orientation() * Vec3::UnitX();
  // 1.0 s before the gap + 0.5 s after it; the 0.5 s gap itself is dropped.
  EXPECT_NEAR(std::atan2(x.y(), x.x()), 1.5, 1e-9);
}

// Two seconds at rest, level, gyroscope and accelerometer at 100 Hz (the last samples at t = 2 s).
void settle_level(AttitudeFilter& f) {
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k;
    f.update_gyroscope(t, Vec3::Zero());
    f.update_accelerometer(t, Vec3(0.0, 0.0, kG));
  }
}

TEST(AttitudeFilter, AccelerometerGapCorrectsByAtMostMaxDt) {
  // After a 10 s accelerometer gap a single 10 deg-off reading moves up by gain * max_dt * sin.
  AttitudeFilter f;  // gain 0.5, max_dt 0.2
  settle_level(f);
  ASSERT_LT(angle_between(f.up_in_device(), Vec3::UnitZ()), 1e-12);
  const Quat tilt(Eigen::AngleAxisd(10.0 * kDeg, Vec3::UnitX()));
  f.update_accelerometer(12.0, static_reading(tilt));
  // The correction rides on the next integrated gyroscope step (the first one after the gap only
  // restarts the gyroscope's timing).
  f.update_gyroscope(12.0, Vec3::Zero());
  f.update_gyroscope(12.01, Vec3::Zero());
  const double moved = angle_between(f.up_in_device(), Vec3::UnitZ());
  // (plus the bias the integral term learnt from the same reading, acting over that 0.01 s step:
  // 0.02 x 0.2 x sin 10 deg x 0.01 = 7e-6 rad)
  EXPECT_NEAR(moved, 0.5 * 0.2 * std::sin(10.0 * kDeg), 1e-5);
  // ... towards the measured up.
  EXPECT_LT(angle_between(f.up_in_device(), tilt.conjugate() * Vec3::UnitZ()), 10.0 * kDeg - 0.5 * moved);
}

TEST(AttitudeFilter, ImpactReadingsAreDownWeighted) {
  // Same 10 deg-off reading, but with a norm of 1 g + accel_rejection: weight 1/2.
  AttitudeFilter f;
  settle_level(f);
  const Quat tilt(Eigen::AngleAxisd(10.0 * kDeg, Vec3::UnitX()));
  f.update_accelerometer(2.01, (kG + 3.0) * (tilt.conjugate() * Vec3::UnitZ()));
  EXPECT_LT(angle_between(f.up_in_device(), Vec3::UnitZ()), 1e-12);  // deferred ...
  f.update_gyroscope(2.01, Vec3::Zero());                              // ... to the gyroscope step
  // (plus the bias the integral term learnt, over the 0.01 s step: < 1e-6 rad)
  EXPECT_NEAR(angle_between(f.up_in_device(), Vec3::UnitZ()), 0.5 * 0.5 * 0.01 * std::sin(10.0 * kDeg), 1e-6);
}

TEST(AttitudeFilter, CorrectionWaitsForTheGyroscopeAtMostOneAccelerometerSample) {
  // A gyroscope that stops (its samples lost) must not leave the accelerometer's corrections
  // pending: the next accelerometer sample applies the waiting one with its own.
  AttitudeFilter f;
  settle_level(f);
  const Quat tilt(Eigen::AngleAxisd(10.0 * kDeg, Vec3::UnitX()));
  f.update_accelerometer(2.01, static_reading(tilt));
  EXPECT_LT(angle_between(f.up_in_device(), Vec3::UnitZ()), 1e-12);
  f.update_accelerometer(2.02, static_reading(tilt));
  const double moved = angle_between(f.up_in_device(), Vec3::UnitZ());
  EXPECT_NEAR(moved, 2.0 * 0.5 * 0.01 * std::sin(10.0 * kDeg), 1e-5);
}

TEST(AttitudeFilter, WithoutGyroscopeFollowsASlowTilt) {
  // Degraded mode: pitch ramps at 0.1 rad/s for 5 s. A first-order tracker with gain k lags a
  // ramp of rate w by asin(w / k) = asin(0.1 / 3) = 1.91 deg.
  AttitudeFilter f;
  const double omega = 0.1;
  Vec3 true_up = Vec3::UnitZ();
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    const Quat r(Eigen::AngleAxisd(omega * t, Vec3::UnitX()));
    true_up = r.conjugate() * Vec3::UnitZ();
    f.update_accelerometer(t, static_reading(r));
  }
  EXPECT_NEAR(angle_between(f.up_in_device(), true_up), std::asin(omega / 3.0), 0.1 * kDeg);
  EXPECT_TRUE(f.gyro_bias().isZero());  // no gyroscope: nothing to learn
  // It really moved: 0.5 rad away from the start.
  EXPECT_NEAR(angle_between(f.up_in_device(), Vec3::UnitZ()), 0.5 - std::asin(omega / 3.0), 0.2 * kDeg);
}

}  // namespace
}  // namespace walkcompass
