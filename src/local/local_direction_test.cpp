// Unit tests of the per-step walking-direction rules on synthetic stride windows whose forward
// direction is known exactly.
#include "walkcompass/local/local_direction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "local/synthetic_stride.hpp"

namespace walkcompass {
namespace {

using namespace synthetic;  // the timing and angle helpers of the synthetic windows

// Levelled acceleration as a function of the step phase (t - t_strike) / period.
using Profile = std::function<Vec3(double)>;

// Samples at t_strike + k * dt for k in [k_begin, k_end), optionally jittered.
struct Window {
  std::vector<LevelledSample> samples;
  StepWindow w;
  Window(const Profile& accel, int k_begin, int k_end, double jitter = 0.0,
         std::uint32_t seed = 1) {
    std::mt19937 rng(seed);
    for (int k = k_begin; k < k_end; ++k) {
      double t = kStrike + k * kDt;
      if (jitter > 0.0 && k > k_begin && k + 1 < k_end)
        t += jitter * (2.0 * (static_cast<double>(rng()) / 4294967295.0) - 1.0);
      LevelledSample s;
      s.t = t;
      s.accel = accel((t - kStrike) / kPeriod);
      s.orientation = Quat::Identity();
      samples.push_back(s);
    }
    w.t = kStrike;
    w.period = kPeriod;
    w.orientation_at_t = Quat::Identity();
    w.samples = samples;
  }
  // The stride [t - period, t + period) the estimator hands over.
  explicit Window(const Profile& accel) : Window(accel, -kPerStep, kPerStep) {}
};

// ---- hwa_step_direction -----------------------------------------------------------------------

struct HwaWalk {
  Vec3 forward = horizontal(37.0);
  double amplitude = 1.5;  // m/s^2 of the forward profile
  double sway = 0.0;       // m/s^2, lateral sway at the stride frequency (alternates per step)
  double bounce = 2.0;     // m/s^2, vertical
  const ForwardTemplate* profile = &builtin_forward_template(Placement::palm);
  Vec3 operator()(double p) const {
    const Vec3 lateral = Vec3::UnitZ().cross(forward);
    return amplitude * profile->at(p) * forward + sway * std::sin(kPi * p) * lateral +
           bounce * std::cos(2.0 * kPi * p) * Vec3::UnitZ();
  }
};

TEST(HwaStepDirection, RecoversTheForwardDirectionAndItsAmplitude) {
  const HwaWalk walk;
  const Window win(walk);
  const auto d = hwa_step_direction(win.w, *walk.profile);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  EXPECT_NEAR(d->world.z(), 0.0, 1e-12);
  EXPECT_NEAR(d->world.norm(), 1.0, 1e-12);
  EXPECT_NEAR(d->strength, walk.amplitude, 1e-9);  // least-squares amplitude of the profile
}

TEST(HwaStepDirection, ReversedWalkGivesTheOppositeDirection) {
  HwaWalk walk;
  walk.forward = -walk.forward;
  const auto d = hwa_step_direction(Window(walk).w, *walk.profile);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  EXPECT_GT(angle_deg(d->world, horizontal(37.0)), 179.0);
}

TEST(HwaStepDirection, StrideFrequencySwayDoesNotBiasIt) {
  // Lateral sway three times the forward profile, alternating between the two steps: over one
  // full stride it is orthogonal to the step-periodic profile.
  HwaWalk walk;
  walk.sway = 3.0 * walk.amplitude;
  const auto d = hwa_step_direction(Window(walk).w, *walk.profile);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  // Sanity: over a single step the same sway does bias the matched filter.
  const Window half(walk, 0, kPerStep);
  const auto h = hwa_step_direction(half.w, *walk.profile);
  ASSERT_TRUE(h);
  EXPECT_GT(angle_deg(h->world, walk.forward), 5.0);
}

TEST(HwaStepDirection, JitteredSamplingStaysWithinOneDegree) {
  HwaWalk walk;
  walk.sway = 2.0 * walk.amplitude;
  walk.profile = &builtin_forward_template(Placement::swing);
  const Window win(walk, -kPerStep, kPerStep, 0.3 * kDt, 5);
  const auto d = hwa_step_direction(win.w, *walk.profile);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1.0);
}

TEST(HwaStepDirection, StepAgreementTellsAChangeOfSpeedWithinTheStride) {
  // A weak forward profile, as at the ear (the head is steadied): at a steady walk both steps of
  // the stride point the same way.
  HwaWalk walk;
  walk.amplitude = 0.15;
  walk.profile = &builtin_forward_template(Placement::ear);
  const auto steady = hwa_step_direction(Window(walk).w, *walk.profile);
  ASSERT_TRUE(steady);
  EXPECT_GT(steady->step_agreement, 0.999);
  // Speeding up by `dv` over 0.4 s (raised cosine) at the start of the first step, as out of a
  // U-turn (the simulator: 0.6 -> 1.0 of 1.26 m/s): a forward pulse which the matched filter
  // reads as "backward", the ear profile being most negative just after the strike.
  const auto speeding_up = [&](double dv) {
    return [&walk, dv](double p) {
      const double t = (p + 1.0) * kPeriod, width = 0.4;  // s since the first step's strike
      const double a =
          t < width ? 0.5 * dv * kPi / width * std::sin(kPi * t / width) : 0.0;  // m/s^2
      return Vec3(walk(p) + a * walk.forward);
    };
  };
  // 0.25 m/s reverses the first step alone; the stride's result still points forward.
  const auto one = hwa_step_direction(Window(speeding_up(0.25)).w, *walk.profile);
  ASSERT_TRUE(one);
  EXPECT_LT(angle_deg(one->world, walk.forward), 1.0);
  EXPECT_LT(one->step_agreement, -0.999);
  // 0.5 m/s reverses the stride: only the disagreement of its steps tells.
  const auto both = hwa_step_direction(Window(speeding_up(0.5)).w, *walk.profile);
  ASSERT_TRUE(both);
  EXPECT_GT(angle_deg(both->world, walk.forward), 179.0);
  EXPECT_LT(both->step_agreement, -0.999);
}

TEST(HwaStepDirection, NoResultWithoutPeriodOrSamples) {
  const HwaWalk walk;
  Window win(walk);
  win.w.period = 0.0;
  EXPECT_FALSE(hwa_step_direction(win.w, *walk.profile));
  const Window few(walk, 0, 5);
  EXPECT_FALSE(hwa_step_direction(few.w, *walk.profile));
}

// ---- covariance_step_direction ----------------------------------------------------------------

// Vertical v(p) (step-periodic, two harmonics); forward acceleration v(p + lag) along F, so that
// a_h(t) = F * a_up(t + lag * period): the horizontal motion that co-varies with the vertical a
// little later. Lateral sway at the stride frequency on top.
struct CovWalk {
  Vec3 forward = horizontal(-120.0);
  double lag = 0.1;
  double sway = 1.0;
  double sign = 1.0;  // -1: the horizontal co-varies with minus the vertical
  static double v(double p) { return 2.0 * std::cos(2.0 * kPi * p) + 0.5 * std::sin(4.0 * kPi * p); }
  Vec3 operator()(double p) const {
    const Vec3 lateral = Vec3::UnitZ().cross(forward);
    return sign * v(p + lag) * forward + sway * std::sin(kPi * p) * lateral + v(p) * Vec3::UnitZ();
  }
};

// Mean of v^2 over a step: 2^2 / 2 + 0.5^2 / 2.
constexpr double kMeanV2 = 2.125;

TEST(CovarianceStepDirection, RecoversForwardWithSign) {
  CovWalk walk;
  walk.lag = 0.125;  // 8 samples: the lagged vertical is read without interpolation loss
  // Samples past the stride's end so that every a_h(t) has its lagged vertical partner (and the
  // sample after it, which the interpolation reads).
  const Window win(walk, -kPerStep, kPerStep + 9);
  const auto d = covariance_step_direction(win.w, walk.lag);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  EXPECT_NEAR(d->strength, kMeanV2, 1e-9);
}

TEST(CovarianceStepDirection, AntiCorrelatedHorizontalGivesMinusForward) {
  CovWalk walk;
  walk.sign = -1.0;
  const auto d = covariance_step_direction(Window(walk, -kPerStep, kPerStep + 8).w, walk.lag);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, -walk.forward), 1e-6);
}

TEST(CovarianceStepDirection, NegativeLagReadsTheVerticalEarlier) {
  CovWalk walk;
  walk.lag = -0.1;
  walk.forward = horizontal(10.0);
  const Window win(walk, -kPerStep - 8, kPerStep);
  const auto d = covariance_step_direction(win.w, walk.lag);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  // With the lag's sign wrong the pairing is v(p - 0.1) with v(p + 0.1) instead: still forward
  // for this v, but weaker than the matched one.
  const Window both(walk, -kPerStep - 8, kPerStep + 8);
  const auto m = covariance_step_direction(both.w, -0.1);
  const auto w = covariance_step_direction(both.w, +0.1);
  ASSERT_TRUE(m && w);
  EXPECT_GT(m->strength, w->strength);
}

TEST(CovarianceStepDirection, ToleratesJitter) {
  const CovWalk walk;
  const Window win(walk, -kPerStep, kPerStep + 8, 0.3 * kDt, 3);
  const auto d = covariance_step_direction(win.w, walk.lag);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1.0);
}

TEST(CovarianceStepDirection, TiltSensitivitySaysHowFarATiltOfTheVerticalTurnsIt) {
  // A weak forward signal (a tenth of CovWalk's) under the full vertical bounce, as a phone
  // bouncing in a hand gives: then a tilt e (rad) of the levelled frame's vertical, which lets
  // e x the vertical into the horizontal plane across the walk, turns the direction by
  // atan(e x tilt_sensitivity).
  const Vec3 forward = horizontal(30.0), lateral = Vec3::UnitZ().cross(forward);
  constexpr double kLag = 0.125, kGain = 0.1, kTilt = 3.0 * kDeg;
  const auto profile = [&](double tilt) {
    return [=](double p) {
      return kGain * CovWalk::v(p + kLag) * forward + CovWalk::v(p) * Vec3::UnitZ() +
             tilt * CovWalk::v(p) * lateral;
    };
  };
  const auto level = covariance_step_direction(Window(profile(0.0), -kPerStep, kPerStep + 9).w, kLag);
  const auto tilted = covariance_step_direction(Window(profile(kTilt), -kPerStep, kPerStep + 9).w, kLag);
  ASSERT_TRUE(level && tilted);
  // The vertical's autocovariance at the lag: 2^2 / 2 cos(2 pi / 8) + 0.5^2 / 2 cos(4 pi / 8).
  const double autocov = 2.0 * std::cos(kPi / 4.0);
  EXPECT_NEAR(level->tilt_sensitivity, autocov / (kGain * kMeanV2), 1e-6);
  EXPECT_GT(level->tilt_sensitivity, 6.0);  // 3 deg of tilt: ~18 deg of direction
  EXPECT_LT(angle_deg(level->world, forward), 1e-6);
  EXPECT_NEAR(angle_deg(tilted->world, forward), std::atan(kTilt * level->tilt_sensitivity) / kDeg, 1e-3);
  // At full strength the same tilt turns it ten times less.
  const auto strong = covariance_step_direction(Window(CovWalk{forward, kLag, 0.0}, -kPerStep, kPerStep + 9).w, kLag);
  ASSERT_TRUE(strong);
  EXPECT_NEAR(strong->tilt_sensitivity, level->tilt_sensitivity * kGain, 1e-6);
}

// ---- axis_sign_step_direction / principal_axis ------------------------------------------------

// Swing: a dominant stride-frequency arm swing along F, and a small step-periodic forward
// component that co-varies with the vertical (its sign = the walking direction's).
struct SwingWalk {
  Vec3 forward = horizontal(75.0);
  double swing = 4.0;
  double lag = -0.1;
  double sign = 1.0;
  Vec3 operator()(double p) const {
    return (swing * std::sin(kPi * p) + sign * 0.5 * CovWalk::v(p + lag)) * forward +
           CovWalk::v(p) * Vec3::UnitZ();
  }
};

TEST(AxisSignStepDirection, AxisFromTheSwingSignFromTheVerticalCovariance) {
  const SwingWalk walk;
  const Window win(walk, -kPerStep - 8, kPerStep);
  const auto d = axis_sign_step_direction(win.w, walk.lag);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  EXPECT_NEAR(d->world.norm(), 1.0, 1e-9);
  EXPECT_GT(d->strength, 0.0);
}

TEST(AxisSignStepDirection, SignFollowsTheCovarianceNotTheAxisSolver) {
  SwingWalk walk;
  walk.sign = -1.0;  // same axis, the co-varying component now points backwards
  const auto d = axis_sign_step_direction(Window(walk, -kPerStep - 8, kPerStep).w, walk.lag);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, -walk.forward), 1e-6);
}

// A vigorous swing: the arm pendulum's own centripetal acceleration puts a large step-periodic
// part into the forward signal that co-varies with the vertical the WRONG way, while at the
// stride frequency the hand is higher when it is in front (the right way, but smaller).
struct VigorousSwing {
  Vec3 forward = horizontal(-40.0);
  double lag = -0.1;
  Vec3 operator()(double p) const {
    return (4.0 * std::sin(kPi * p) - 1.5 * CovWalk::v(p + lag)) * forward +
           (CovWalk::v(p) + 0.3 * std::sin(kPi * (p + lag))) * Vec3::UnitZ();
  }
};

TEST(AxisSignStepDirection, StrideHarmonicSignIgnoresTheStepFrequencyPart) {
  const VigorousSwing walk;
  const Window win(walk, -kPerStep - 8, kPerStep);
  const auto whole = axis_sign_step_direction(win.w, walk.lag, 1.0);
  const auto stride = axis_sign_step_direction(win.w, walk.lag, 0.0);
  ASSERT_TRUE(whole && stride);
  EXPECT_LT(angle_deg(whole->world, -walk.forward), 1e-6);  // the whole covariance: reversed
  EXPECT_LT(angle_deg(stride->world, walk.forward), 1e-6);  // its stride-frequency part: right
  // The strength is the whole covariance's at every weight (the weight chooses the sign).
  EXPECT_NEAR(stride->strength, whole->strength, 1e-12);
  EXPECT_TRUE(whole->whole_agrees);
  EXPECT_FALSE(stride->whole_agrees);
  // Along forward: the stride part 4 x 0.3 / 2 x cos(2 pi lag) (the vertical is read lag later,
  // its own stride part lags by lag more), the whole covariance -strength. A weight in between
  // signs by the stride part plus that share of the rest.
  const double c_stride = 0.6 * std::cos(kPi * 2.0 * walk.lag), c_whole = -whole->strength;
  for (const double weight : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9}) {
    const double c = c_stride + weight * (c_whole - c_stride);
    if (std::abs(c) < 0.05) continue;  // too near the crossing for the 0.02 of c_stride
    const auto mixed = axis_sign_step_direction(win.w, walk.lag, weight);
    ASSERT_TRUE(mixed);
    EXPECT_LT(angle_deg(mixed->world, c >= 0.0 ? walk.forward : Vec3(-walk.forward)), 1e-6) << weight;
    EXPECT_EQ(mixed->whole_agrees, c < 0.0) << weight;
  }
}

TEST(PrincipalAxis, PureOscillationAlongAKnownAxis) {
  const Vec3 axis = horizontal(-33.0);
  const Vec3 lateral = Vec3::UnitZ().cross(axis);
  // A large constant offset across the axis: the mean is removed before the covariance.
  const Window win([&](double p) { return 1.2 * std::sin(2.0 * kPi * p) * axis + 5.0 * lateral +
                                          3.0 * std::cos(2.0 * kPi * p) * Vec3::UnitZ(); });
  const auto a = principal_axis(win.w);
  ASSERT_TRUE(a);
  EXPECT_NEAR(std::abs(a->dot(axis)), 1.0, 1e-9);
  EXPECT_NEAR(a->z(), 0.0, 1e-12);
  // The larger of two uncorrelated oscillations wins.
  const Window two([&](double p) { return 1.0 * std::sin(2.0 * kPi * p) * axis +
                                          2.0 * std::cos(2.0 * kPi * p) * lateral; });
  const auto b = principal_axis(two.w);
  ASSERT_TRUE(b);
  EXPECT_NEAR(std::abs(b->dot(lateral)), 1.0, 1e-9);
}

TEST(PrincipalAxis, EmptyWindowHasNoAxis) {
  StepWindow w;
  w.period = kPeriod;
  EXPECT_FALSE(principal_axis(w));
}

// ---- paper_step_direction ---------------------------------------------------------------------

// Forward acceleration -A cos(2 pi (p + 0.2)) along F: positive early in the step, crossing to
// negative at p = -0.45, the deepest deceleration at p = -0.2 (0.1 s before the heel strike).
struct PaperWalk {
  Vec3 forward = horizontal(150.0);
  double amplitude = 2.0;
  double offset = 0.0;
  Vec3 operator()(double p) const {
    return (offset - amplitude * std::cos(2.0 * kPi * (p + 0.2))) * forward +
           1.5 * std::cos(2.0 * kPi * p) * Vec3::UnitZ();
  }
};

TEST(PaperStepDirection, ReversedDecelerationBeforeTheStrike) {
  const PaperWalk walk;
  const LocalDirectionSettings s;
  const auto d = paper_step_direction(Window(walk).w, s, walk.forward);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
  // The window around the (low-passed) minimum averages a deceleration close to the peak one.
  EXPECT_GT(d->strength, 0.7 * walk.amplitude);
  EXPECT_LE(d->strength, walk.amplitude + 1e-9);
}

TEST(PaperStepDirection, WorksWithoutAPreviousEstimateUpToTheAxisSign) {
  const PaperWalk walk;
  const auto d = paper_step_direction(Window(walk).w, LocalDirectionSettings{}, std::nullopt);
  ASSERT_TRUE(d);
  EXPECT_GT(std::abs(d->world.dot(walk.forward)), 1.0 - 1e-9);
}

TEST(PaperStepDirection, ReversedWalkWithReversedPreviousGivesMinusForward) {
  PaperWalk walk;
  walk.forward = -walk.forward;
  const auto d = paper_step_direction(Window(walk).w, LocalDirectionSettings{}, walk.forward);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_deg(d->world, walk.forward), 1e-6);
}

TEST(PaperStepDirection, NoSignChangeBeforeTheStrikeGivesNothing) {
  PaperWalk walk;
  walk.offset = 3.0;  // forward acceleration always positive
  EXPECT_FALSE(paper_step_direction(Window(walk).w, LocalDirectionSettings{}, walk.forward));
}

// ---- a pending levelling (StepWindow::levelling) -----------------------------------------------

// The estimator hands the stride re-levelling to the rules instead of rotating the window: every
// rule must give what it gives on the rotated copy (a' = R a + o), whether it applies the rotation
// per sample or, being linear, to its sums.
TEST(StepWindowLevelling, EveryRuleSeesTheRotatedAccelerations) {
  CovWalk walk;
  walk.sway = 1.5;
  const Window raw(walk, -kPerStep - 20, kPerStep + 20, 0.3 * kDt, 9);
  // A tilt of a few degrees about a horizontal axis, as the re-levelling finds.
  const Quat r(Eigen::AngleAxisd(4.0 * kDeg, Vec3(0.6, -0.8, 0.0)));
  AccelLevelling levelling;
  levelling.rotation = r.toRotationMatrix();
  levelling.offset = levelling.rotation.col(2) * 9.80665 - Vec3(0.0, 0.0, 9.80665);
  std::vector<LevelledSample> rotated = raw.samples;
  for (auto& s : rotated) s.accel = levelling.rotation * s.accel + levelling.offset;
  StepWindow pending = raw.w;
  pending.levelling = &levelling;
  StepWindow copy = raw.w;
  copy.samples = rotated;
  ASSERT_GT(angle_deg(rotated[30].accel, raw.samples[30].accel), 1.0);  // it does rotate

  const auto same = [](const std::optional<StepDirection>& a, const std::optional<StepDirection>& b,
                       const char* rule) {
    ASSERT_TRUE(a && b) << rule;
    EXPECT_LT(angle_deg(a->world, b->world), 1e-9) << rule;
    EXPECT_NEAR(a->strength, b->strength, 1e-9 * std::max(1.0, b->strength)) << rule;
    EXPECT_NEAR(a->step_agreement, b->step_agreement, 1e-9) << rule;
  };
  const LocalDirectionSettings settings;
  for (Placement p : {Placement::palm, Placement::pocket, Placement::swing, Placement::ear,
                      Placement::unknown})
    same(hwa_rule_step_direction(pending, p, settings), hwa_rule_step_direction(copy, p, settings),
         to_string(p).data());
  same(hwa_step_direction(pending, builtin_forward_template(Placement::ear)),
       hwa_step_direction(copy, builtin_forward_template(Placement::ear)), "template");
  same(covariance_step_direction(pending, 0.15), covariance_step_direction(copy, 0.15), "covariance");
  same(axis_sign_step_direction(pending, -0.1), axis_sign_step_direction(copy, -0.1), "axis sign");
  const auto pa = principal_axis(pending), pc = principal_axis(copy);
  ASSERT_TRUE(pa && pc);
  EXPECT_GT(std::abs(pa->dot(*pc)), 1.0 - 1e-12);
  PaperWalk paper;
  const Window praw(paper, -kPerStep - 20, kPerStep + 20);
  std::vector<LevelledSample> protated = praw.samples;
  for (auto& s : protated) s.accel = levelling.rotation * s.accel + levelling.offset;
  StepWindow ppending = praw.w, pcopy = praw.w;
  ppending.levelling = &levelling;
  pcopy.samples = protated;
  same(paper_step_direction(ppending, settings, paper.forward),
       paper_step_direction(pcopy, settings, paper.forward), "paper");
}

}  // namespace
}  // namespace walkcompass
