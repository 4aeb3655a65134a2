// Unit tests of the placement classifier: the nearest-centroid rules, on feature vectors built at
// (and between) the class centroids of src/local/placement_classifier.cpp, and the frame-free
// rules (below).
#include "walkcompass/local/placement_classifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/remount.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/sim/population.hpp"

namespace walkcompass {
namespace {

// The nearest-centroid rules (PlacementSettings::frame_free off; the frame-free rules are the
// default and are tested below).
PlacementSettings mounted() {
  PlacementSettings s;
  s.frame_free = false;
  return s;
}

// Feature vector with up_z = z, up_y = y (the rest on x), ln(gyro RMS) = lg and
// ln(accel RMS / peak) = lr. The centroids are of |up_z| and |up_y|.
PlacementFeatures features(double z, double y, double lg, double lr) {
  PlacementFeatures f;
  f.up = Vec3(std::sqrt(1.0 - z * z - y * y), y, z);
  f.gyro_rms = std::exp(lg);
  f.peak = 2.0;
  f.accel_rms = 2.0 * std::exp(lr);
  f.weight = 10.0;
  return f;
}

// The centroids as documented in placement_classifier.cpp.
PlacementFeatures palm() { return features(0.995, 0.055, -0.686, -0.570); }
PlacementFeatures pocket() { return features(0.270, 0.927, 0.227, -0.336); }
// Top edge down, as a phone swinging in a hanging hand (swing_max_up_y).
PlacementFeatures swing() { return features(0.183, -0.639, 0.525, -0.713); }
PlacementFeatures ear() { return features(0.348, 0.750, -0.417, -0.679); }

// Halfway in feature space, the phone top edge down (where every class may be).
PlacementFeatures midpoint(double z0, double y0, double g0, double r0, double z1, double y1,
                           double g1, double r1) {
  return features(0.5 * (z0 + z1), -0.5 * (y0 + y1), 0.5 * (g0 + g1), 0.5 * (r0 + r1));
}

TEST(PlacementClassifier, EachCentroidIsItsOwnClassWithHighConfidence) {
  const PlacementSettings s = mounted();
  struct Case {
    PlacementFeatures f;
    Placement want;
  };
  for (const Case& c : {Case{palm(), Placement::palm}, Case{pocket(), Placement::pocket},
                        Case{swing(), Placement::swing}, Case{ear(), Placement::ear}}) {
    const auto d = PlacementClassifier::decide(c.f, s);
    EXPECT_EQ(d.placement, c.want) << to_string(c.want);
    EXPECT_GT(d.confidence, 0.9) << to_string(c.want);
    EXPECT_LE(d.confidence, 1.0);
  }
}

TEST(PlacementClassifier, ConfidenceAtACentroidFollowsTheMarginToTheRunnerUp) {
  // At the swing centroid the runner-up is the pocket: distance in spreads
  // sqrt((0.087/0.099)^2 + (0.288/0.141)^2 + (0.298/0.183)^2 + (0.377/0.130)^2) = 4.15;
  // confidence = 1 - 2^(-2 * 4.15).
  const double z[4] = {0.087 / 0.099, 0.288 / 0.141, 0.298 / 0.183, 0.377 / 0.130};
  const double margin = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3]);
  const auto d = PlacementClassifier::decide(swing(), mounted());
  EXPECT_NEAR(d.confidence, 1.0 - std::pow(2.0, -2.0 * margin), 1e-6);
}

TEST(PlacementClassifier, ScreenUpLowRotationIsPalm) {
  PlacementFeatures f;
  f.up = Vec3(0.05, 0.1, 1.0);  // not unit on purpose
  f.gyro_rms = 0.4;
  f.accel_rms = 1.0;
  f.peak = 2.0;
  const auto d = PlacementClassifier::decide(f, mounted());
  EXPECT_EQ(d.placement, Placement::palm);
  EXPECT_GT(d.confidence, 0.9);
  // Screen down is the same feature (|up_z|).
  f.up = -f.up;
  EXPECT_EQ(PlacementClassifier::decide(f, mounted()).placement, Placement::palm);
}

TEST(PlacementClassifier, UprightPhoneWithStrongRotationIsPocket) {
  PlacementFeatures f;
  f.up = Vec3(0.2, -0.95, 0.25);  // upside down in the pocket: |up_y|
  f.gyro_rms = 1.3;
  f.accel_rms = 1.4;
  f.peak = 2.0;
  const auto d = PlacementClassifier::decide(f, mounted());
  EXPECT_EQ(d.placement, Placement::pocket);
  EXPECT_GT(d.confidence, 0.5);
  // The same orientation with little rotation and soft impacts is the ear.
  f.gyro_rms = 0.65;
  f.accel_rms = 1.0;
  EXPECT_EQ(PlacementClassifier::decide(f, mounted()).placement, Placement::ear);
}

TEST(PlacementClassifier, HalfwayBetweenTwoCentroidsHasNoConfidence) {
  // Pocket / swing midpoint: equidistant from both, farther from palm and ear.
  const auto f = midpoint(0.270, 0.927, 0.227, -0.336, 0.183, 0.639, 0.525, -0.713);
  const auto d = PlacementClassifier::decide(f, mounted());
  EXPECT_TRUE(d.placement == Placement::pocket || d.placement == Placement::swing);
  EXPECT_LT(d.confidence, 0.01);
  // A quarter of the way from swing towards pocket: swing, with some confidence.
  const auto q = features(0.75 * 0.183 + 0.25 * 0.270, -(0.75 * 0.639 + 0.25 * 0.927),
                          0.75 * 0.525 + 0.25 * 0.227, 0.75 * -0.713 + 0.25 * -0.336);
  const auto dq = PlacementClassifier::decide(q, mounted());
  EXPECT_EQ(dq.placement, Placement::swing);
  EXPECT_GT(dq.confidence, 0.5);
}

TEST(PlacementClassifier, APhoneWithItsTopEdgeUpIsNotSwinging) {
  // The swing centroid's features with the top edge 40 deg above level instead of below: the
  // swing class is out (a phone swinging in a hanging hand hangs top edge down or level), and
  // the runner-up takes it; with the rule off it is swing again.
  PlacementFeatures up = swing();
  up.up.y() = -up.up.y();
  const auto d = PlacementClassifier::decide(up, mounted());
  EXPECT_NE(d.placement, Placement::swing);
  PlacementSettings off = mounted();
  off.swing_max_up_y = 2.0;
  EXPECT_EQ(PlacementClassifier::decide(up, off).placement, Placement::swing);
  // Level or top edge down: swing.
  EXPECT_EQ(PlacementClassifier::decide(swing(), mounted()).placement, Placement::swing);
}

TEST(PlacementClassifier, WithoutGyroscopeTheRotationFeatureIsIgnored) {
  // Palm orientation and impacts, no gyroscope (gyro_rms = 0): the rotation feature is left
  // out rather than read as ln(0.05), 12 spreads below every centroid.
  PlacementFeatures f = palm();
  f.gyro_rms = 0.0;
  const auto d = PlacementClassifier::decide(f, mounted());
  EXPECT_EQ(d.placement, Placement::palm);
  EXPECT_GT(d.confidence, 0.9);
  // Pocket orientation and impact ratio without gyroscope: pocket. (Were ln(0.05) used, the
  // pocket would be 17.6 spreads away and the ear, at 14.4, would win.)
  PlacementFeatures p = pocket();
  p.gyro_rms = 0.0;
  const auto dp = PlacementClassifier::decide(p, mounted());
  EXPECT_EQ(dp.placement, Placement::pocket);
  EXPECT_GT(dp.confidence, 0.9);
}

TEST(PlacementClassifier, ForcedPlacementWinsAndNeedsNoData) {
  PlacementSettings s = mounted();
  s.forced = Placement::ear;
  const PlacementClassifier c(s);
  const auto d = c.decide();
  EXPECT_EQ(d.placement, Placement::ear);
  EXPECT_EQ(d.confidence, 1.0);
  // Unforced and without data: unknown.
  const PlacementClassifier none;
  EXPECT_EQ(none.decide().placement, Placement::unknown);
  EXPECT_EQ(none.decide().confidence, 0.0);
}

TEST(PlacementClassifier, FeaturesFromAStaticScreenUpPhone) {
  // 5 s flat on the palm at 100 Hz: up = +z, gyro RMS 0.4 rad/s, |a| - g = 0.
  PlacementClassifier c(mounted());
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    c.update_accelerometer(t, Vec3(0.0, 0.0, 9.80665), Vec3::UnitZ());
    c.update_gyroscope(t, Vec3(0.4, 0.0, 0.0));
  }
  c.update_heel_strike(2.0);
  const auto f = c.features();
  EXPECT_NEAR(f.weight, 5.0, 1e-9);
  EXPECT_NEAR(f.up.z(), 1.0, 1e-12);
  EXPECT_NEAR(f.gyro_rms, 0.4, 1e-12);
  EXPECT_NEAR(f.accel_rms, 0.0, 1e-12);
  EXPECT_EQ(f.peak, 2.0);
  EXPECT_EQ(c.decide().placement, Placement::palm);
  c.reset();
  EXPECT_EQ(c.features().weight, 0.0);
  EXPECT_EQ(c.decide().placement, Placement::unknown);
}

TEST(PlacementClassifier, BlockAveragesFollowThePerSampleAverages) {
  // A phone rocking at the stride frequency, rate and tilt varying within every block: the
  // block-wise exponential average (PlacementSettings::block, 0.1 s) stays within 0.2% of the
  // per-sample one (block 0; bound: block / window = 2.5%, measured ~0.01%), and the open block
  // counts at once (features()).
  PlacementSettings per_sample = mounted();
  per_sample.block = 0.0;
  PlacementClassifier blocks, samples(per_sample);
  const auto feed = [&](double t) {
    const double rock = std::sin(2.0 * 3.14159265358979 * 0.9 * t);
    const Vec3 up = Vec3(0.3 * rock, 0.8, 0.5).normalized();
    const Vec3 a = (9.80665 + 2.0 * rock) * up;
    const Vec3 w(1.5 * rock, 0.2, 0.5 * rock * rock);
    for (PlacementClassifier* c : {&blocks, &samples}) {
      c->update_accelerometer(t, a, up);
      c->update_gyroscope(t + 0.004, w);
    }
  };
  for (int k = 0; k <= 1003; ++k) {
    feed(0.01 * k + 0.002 * std::sin(1.7 * k));  // jittered 100 Hz
    if (k % 97 != 0 || k == 0) continue;
    const PlacementFeatures fb = blocks.features(), fs = samples.features();
    EXPECT_NEAR(fb.weight, fs.weight, 1e-9) << k;  // the open block is counted
    EXPECT_NEAR(fb.gyro_rms, fs.gyro_rms, 0.002 * fs.gyro_rms) << k;
    EXPECT_NEAR(fb.accel_rms, fs.accel_rms, 0.002 * fs.accel_rms) << k;
    EXPECT_LT((fb.up - fs.up).norm(), 0.002) << k;
  }
  // Constant input: the same averages either way.
  PlacementClassifier cb(mounted()), cs(per_sample);
  for (int k = 0; k <= 300; ++k)
    for (PlacementClassifier* c : {&cb, &cs}) {
      c->update_accelerometer(0.01 * k, Vec3(0.0, 9.0, 4.0), Vec3(0.0, 0.9, 0.4));
      c->update_gyroscope(0.01 * k, Vec3(0.3, 0.0, 0.0));
    }
  EXPECT_NEAR(cb.features().gyro_rms, cs.features().gyro_rms, 1e-12);
  EXPECT_NEAR(cb.features().accel_rms, cs.features().accel_rms, 1e-12);
  EXPECT_LT((cb.features().up - cs.features().up).norm(), 1e-12);
}

// The frame-free rules (PlacementSettings::frame_free): three stages on features near the
// placements' measured medians (docs/research/placement.md), and the decision's invariance
// under re-mounting on the committed fixture (palm) and sample (pocket).
namespace ff {

PlacementSettings kFrameFree() {
  PlacementSettings s;
  s.frame_free = true;
  return s;
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Features of a phone whose mean up vector (device frame) has z component `up_z`, that swings
// with amplitude `swing_deg` (|mean up| = 1 - (a / 2)^2), rotates at `across` rad/s across
// gravity and `about` rad/s about it, with horizontal / vertical acceleration RMS h, v (m/s^2).
PlacementFeatures features(double up_z, double swing_deg, double across, double about, double h,
                           double v) {
  PlacementFeatures f;
  const double half = 0.5 * swing_deg * kDeg;
  const double len = 1.0 - half * half;
  f.up = len * Vec3(std::sqrt(1.0 - up_z * up_z), 0.0, up_z);
  f.gyro_rms = std::hypot(across, about);
  f.gyro_vertical_rms = about;
  f.accel_horizontal_rms = h;
  f.accel_vertical_rms = v;
  f.weight = 10.0;
  return f;
}

// Near the medians measured on the motion-capture walks (docs/research/placement.md).
PlacementFeatures palm() { return features(0.99, 4.0, 0.25, 0.6, 0.8, 0.7); }
PlacementFeatures ear() { return features(0.35, 5.0, 0.27, 0.7, 0.9, 0.8); }
PlacementFeatures pocket() { return features(0.2, 12.0, 0.85, 1.0, 2.2, 1.7); }
PlacementFeatures swing() { return features(0.1, 27.0, 1.6, 0.9, 4.5, 2.2); }

TEST(PlacementFrameFree, EachPlacementsMediansAreItsOwnClass) {
  const PlacementSettings s = kFrameFree();
  EXPECT_EQ(PlacementClassifier::decide(palm(), s).placement, Placement::palm);
  EXPECT_EQ(PlacementClassifier::decide(ear(), s).placement, Placement::ear);
  EXPECT_EQ(PlacementClassifier::decide(pocket(), s).placement, Placement::pocket);
  EXPECT_EQ(PlacementClassifier::decide(swing(), s).placement, Placement::swing);
  for (const auto& f : {palm(), ear(), pocket(), swing()})
    EXPECT_GE(PlacementClassifier::decide(f, s).confidence, s.min_confidence);
}

TEST(PlacementFrameFree, ConfidenceIsAHalfAtAThresholdAndGrowsAwayFromIt) {
  const PlacementSettings s = kFrameFree();
  PlacementFeatures f = pocket();
  // Rotation across gravity exactly at the limb threshold: a coin toss between two.
  f.gyro_vertical_rms = 0.0;
  f.gyro_rms = s.limb_min_rotation * (1.0 + 1e-12);
  EXPECT_NEAR(PlacementClassifier::decide(f, s).confidence, 0.5, 1e-6);
  f.gyro_rms = 2.0 * s.limb_min_rotation;
  EXPECT_GT(PlacementClassifier::decide(f, s).confidence, 0.75);
}

TEST(PlacementFrameFree, RotationAboutGravityIsNotALimb) {
  // A phone at the ear while the walker turns fast: much rotation, all of it about gravity.
  PlacementFeatures f = ear();
  f.gyro_vertical_rms = 1.5;
  f.gyro_rms = std::hypot(0.27, 1.5);
  EXPECT_EQ(PlacementClassifier::decide(f, kFrameFree()).placement, Placement::ear);
}

TEST(PlacementFrameFree, AScreenUpChordIsALimbsOnlyWithALimbsAcceleration) {
  // Screen up, the up vector 11 deg apart at successive heel strikes (a back pocket's chord,
  // or a palm swaying with the stride). Accelerating across gravity more than along it (an arc
  // about the hip): pocket. Following the trunk's vertical bounce (a hand in front): palm.
  PlacementSettings s = kFrameFree();
  PlacementFeatures f = palm();
  f.step_swing = 0.2;
  f.accel_horizontal_rms = 2.0;
  f.accel_vertical_rms = 3.6;
  EXPECT_EQ(PlacementClassifier::decide(f, s).placement, Placement::palm);
  f.accel_horizontal_rms = 2.6;
  f.accel_vertical_rms = 2.0;
  EXPECT_EQ(PlacementClassifier::decide(f, s).placement, Placement::pocket);
  // The acceleration condition off: the chord alone decides, the bouncing palm is a pocket.
  f.accel_horizontal_rms = 2.0;
  f.accel_vertical_rms = 3.6;
  s.screen_up_limb_min_hv = -20.0;
  EXPECT_EQ(PlacementClassifier::decide(f, s).placement, Placement::pocket);
  // A chord below the threshold stays palm whatever the acceleration.
  s = kFrameFree();
  f.step_swing = 0.05;
  f.accel_horizontal_rms = 2.6;
  f.accel_vertical_rms = 2.0;
  EXPECT_EQ(PlacementClassifier::decide(f, s).placement, Placement::palm);
}

TEST(PlacementFrameFree, AScreenUpPhoneMustAlsoSwingToBeOnALimb) {
  // Held in front and turned with the body (rotation across gravity like a thigh's) but not
  // swinging: palm. The same phone swinging like a thigh: pocket.
  PlacementFeatures f = palm();
  f.gyro_vertical_rms = 0.3;
  f.gyro_rms = std::hypot(0.9, 0.3);
  EXPECT_EQ(PlacementClassifier::decide(f, kFrameFree()).placement, Placement::palm);
  PlacementFeatures g = pocket();
  g.up = g.up.norm() * Vec3(0.1, 0.0, std::sqrt(1.0 - 0.01));
  EXPECT_EQ(PlacementClassifier::decide(g, kFrameFree()).placement, Placement::pocket);
}

TEST(PlacementFrameFree, LimbDecisionsDoNotDependOnTheMount) {
  // Pocket and swing under many orientations of the mean up vector (every feature but up is a
  // length): the same placement.
  for (int i = 0; i < 64; ++i) {
    const Quat q(Eigen::AngleAxisd(0.37 * i, Vec3(std::sin(1.3 * i), std::cos(0.7 * i), 0.5)
                                                  .normalized()));
    for (const auto& [f, want] : {std::pair{pocket(), Placement::pocket},
                                  std::pair{swing(), Placement::swing}}) {
      PlacementFeatures g = f;
      g.up = q * f.up;
      EXPECT_EQ(PlacementClassifier::decide(g, kFrameFree()).placement, want) << i;
    }
  }
}

TEST(PlacementFrameFree, WithoutGyroscopeTheNearestCentroidRulesDecide) {
  // Without a gyroscope the up vector does not follow a limb: the frame-free rules hand over.
  PlacementSettings mounted = kFrameFree();
  mounted.frame_free = false;
  for (PlacementFeatures f : {palm(), ear(), pocket(), swing()}) {
    f.gyro_rms = f.gyro_vertical_rms = 0.0;
    f.peak = 2.0;
    f.accel_rms = 1.0;
    const PlacementDecision a = PlacementClassifier::decide(f, kFrameFree());
    const PlacementDecision b = PlacementClassifier::decide(f, mounted);
    EXPECT_EQ(a.placement, b.placement);
    EXPECT_EQ(a.confidence, b.confidence);
  }
  // With one the frame-free rules decide: the swing's features are not the centroids' swing.
  PlacementFeatures g = swing();
  g.peak = 2.0;
  g.accel_rms = 1.0;
  EXPECT_EQ(PlacementClassifier::decide(g, kFrameFree()).placement, Placement::swing);
}

TEST(PlacementFrameFree, StreamedFeaturesAreLengthsOfTheSamples) {
  // A constant specific force of 11 m/s^2 at 30 deg from up and a rate of 1 rad/s about up:
  // vertical and horizontal RMS and the rotation about gravity come out as their components.
  PlacementClassifier c;
  const Vec3 up = Vec3(1.0, 2.0, 2.0).normalized();
  const Vec3 across = up.cross(Vec3::UnitX()).normalized();
  const Vec3 a = 11.0 * (std::cos(30.0 * kDeg) * up + std::sin(30.0 * kDeg) * across);
  for (int i = 0; i < 1000; ++i) {
    c.update_accelerometer(0.01 * i, a, up);
    c.update_gyroscope(0.01 * i + 0.005, 1.0 * up + 0.5 * across);
  }
  const PlacementFeatures f = c.features();
  EXPECT_NEAR(f.accel_vertical_rms, std::abs(11.0 * std::cos(30.0 * kDeg) - 9.80665), 1e-9);
  EXPECT_NEAR(f.accel_horizontal_rms, 11.0 * std::sin(30.0 * kDeg), 1e-9);
  EXPECT_NEAR(f.gyro_vertical_rms, 1.0, 1e-9);
  EXPECT_NEAR(f.gyro_rms, std::hypot(1.0, 0.5), 1e-9);
  EXPECT_NEAR(f.up.norm(), 1.0, 1e-9);
}

TEST(PlacementFrameFree, ForcedPlacementSkipsTheRules) {
  PlacementSettings s = kFrameFree();
  s.forced = Placement::ear;
  PlacementClassifier c(s);
  EXPECT_EQ(c.decide().placement, Placement::ear);
  EXPECT_EQ(c.decide().confidence, 1.0);
}

// A phone held screen up in front for 8 s, raised to the ear in 0.6 s (90 deg about its x axis:
// the screen then faces the cheek), then held there while the head yaws about gravity. The
// decision `seconds_after` the raise.
Placement after_raise_to_ear(double posture_change_deg, double seconds_after) {
  PlacementSettings s = kFrameFree();
  s.posture_change_deg = posture_change_deg;
  PlacementClassifier c(s);
  const double raise_start = 8.0, raise_time = 0.6, dt = 0.01;
  const double rate = 0.5 * 3.14159265358979323846 / raise_time;  // rad/s about device x
  for (double t = 0.0; t < raise_start + raise_time + seconds_after; t += dt) {
    const double turned = std::clamp((t - raise_start) / raise_time, 0.0, 1.0) * 0.5 *
                          3.14159265358979323846;
    const Vec3 up(0.0, std::sin(turned), std::cos(turned));  // device frame
    const double step = std::sin(2.0 * 3.14159265358979323846 * 1.8 * t);  // 1.8 steps/s
    c.update_accelerometer(t, (9.80665 + 1.5 * step) * up + 0.8 * step * Vec3::UnitX(), up);
    const bool raising = t >= raise_start && t < raise_start + raise_time;
    c.update_gyroscope(t, (raising ? rate : 0.0) * Vec3::UnitX() + 0.5 * step * up);
  }
  const PlacementDecision d = c.decide();
  return d.confidence >= s.min_confidence ? d.placement : Placement::unknown;
}

TEST(PlacementFrameFree, RaisingThePhoneToTheEarIsNotALimb) {
  // The posture change restarts the averages: never a limb after the raise, the ear once half a
  // window of the new posture is in.
  const PlacementSettings s;
  for (double after : {0.5, 1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 10.0}) {
    const Placement p = after_raise_to_ear(s.posture_change_deg, after);
    EXPECT_TRUE(p == Placement::unknown || p == Placement::ear) << after;
    if (after >= 4.0) {
      EXPECT_EQ(p, Placement::ear) << after;
    }
  }
  // Without the restart the raise's rotation reads as a limb's for seconds after it.
  const Placement p = after_raise_to_ear(0.0, 2.5);
  EXPECT_TRUE(p == Placement::pocket || p == Placement::swing);
}

TEST(PlacementFrameFree, ASwingingArmIsNotAPostureChange) {
  // The up vector swinging +-40 deg at the stride frequency (0.9 Hz) for 30 s: the averages are
  // never restarted (their weight is the whole walk) and the arm swings.
  PlacementClassifier c(kFrameFree());
  for (double t = 0.0; t < 30.0; t += 0.01) {
    const double phase = 2.0 * 3.14159265358979323846 * 0.9 * t;
    const double a = 40.0 * kDeg * std::sin(phase);
    const Vec3 up(0.0, -std::cos(a), std::sin(a));
    const double step = std::sin(2.0 * phase);
    c.update_accelerometer(t, (9.80665 + 2.0 * step) * up + 4.0 * std::cos(phase) * Vec3::UnitZ(),
                           up);
    c.update_gyroscope(t, 40.0 * kDeg * 2.0 * 3.14159265358979323846 * 0.9 * std::cos(phase) *
                              Vec3::UnitX());
  }
  EXPECT_GT(c.features().weight, 29.0);
  EXPECT_EQ(c.decide().placement, Placement::swing);
}

// The placement the classifier gives most of a recording's step events.
Placement majority(const Trace& trace) {
  std::map<Placement, int> n;
  EstimatorSettings s;
  s.placement.frame_free = true;
  for (const StepEvent& e : run_estimator(trace, s)) ++n[e.placement];
  Placement best = Placement::unknown;
  for (const auto& [p, k] : n)
    if (best == Placement::unknown || k > n[best]) best = p;
  return best;
}

void expect_same_placement_remounted(const std::string& dir, Placement want) {
  const Trace trace = io::read_trace(dir);
  EXPECT_EQ(majority(trace), want) << dir << " as recorded";
  const auto mounts = eval::draw_mounts(6, 3, eval::mount_kind_of(want));
  for (std::size_t m = 0; m < mounts.size(); ++m)
    EXPECT_EQ(majority(eval::remount(trace, mounts[m])), want) << dir << ", mount " << m;
}

// A simulated population (sim/population.hpp; 4 walkers per placement, seed 1, 20 s walks):
// the frame-free rules right on 90% of the palm's, pocket's and ear's step events after the
// first decision, and of the
// swinging hand's where the arm swings by 20 deg or more (a smaller swing, e.g. 15 deg with the
// elbow bent 60 deg, is called pocket: docs/research/placement.md, "Small arm swings").
TEST(PlacementFrameFreePopulation, RightOnMostStepsPerPlacement) {
  sim::SimSettings base;
  base.path = sim::parse_path("stand:1,walk:20,stand:1", 0.0);
  std::map<Placement, std::pair<int, int>> right;  // placement: (events, right)
  int swing_walkers = 0;
  for (const auto& m : sim::draw_population(base, 16, 1)) {
    if (m.settings.placement == Placement::swing && m.settings.arm_swing_deg < 20.0) continue;
    swing_walkers += m.settings.placement == Placement::swing;
    const Trace t = sim::simulate(m.settings);
    EstimatorSettings s;
    s.placement.frame_free = true;
    for (const StepEvent& e : run_estimator(t, s)) {
      if (e.t < 4.0) continue;  // 1 s standing, then half a window to the first decision
      auto& [n, k] = right[t.meta.placement];
      ++n;
      k += e.placement == t.meta.placement;
    }
  }
  EXPECT_GE(swing_walkers, 1);
  ASSERT_EQ(right.size(), 4U);
  for (const auto& [p, nk] : right)
    EXPECT_GE(double(nk.second) / std::max(nk.first, 1), 0.9)
        << to_string(p) << ": " << nk.second << " of " << nk.first;
}

TEST(PlacementFrameFreeRemount, TheFixturesPalmStaysPalm) {
  expect_same_placement_remounted(std::string(WALKCOMPASS_SOURCE_DIR) +
                                      "/data/fixtures/inria-iphone5-palm",
                                  Placement::palm);
}

TEST(PlacementFrameFreeRemount, TheSamplesPocketStaysPocketUnderAnyRotation) {
  expect_same_placement_remounted(std::string(WALKCOMPASS_SOURCE_DIR) + "/data/sample",
                                  Placement::pocket);
}

}  // namespace ff

}  // namespace
}  // namespace walkcompass
