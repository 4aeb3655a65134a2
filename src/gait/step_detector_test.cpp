// Unit tests of the heel-strike detector on synthetic anchor signals with known impact times.
#include "walkcompass/gait/step_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace walkcompass {
namespace {

constexpr double kPi = std::numbers::pi;

class Noise {
 public:
  explicit Noise(std::uint32_t seed) : rng_(seed) {}
  double uniform() { return (static_cast<double>(rng_()) + 0.5) / 4294967296.0; }  // (0, 1)
  double gauss() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937 rng_;
};

struct Walk {
  double f = 1.8;          // steps/s
  double t_first = 0.5;    // s, first impact
  double t_last = 30.0;    // s, no impact after this
  double bounce = 2.0;     // m/s^2, amplitude of the vertical bounce (peaks at the impacts)
  double impact = 1.5;     // m/s^2, impact pulse height (primary leg)
  double secondary = 1.0;  // impact and bounce scale of every other step
  double noise = 0.0;      // m/s^2, white noise
  double jitter = 0.002;   // s, sampling jitter (uniform +-)

  std::vector<double> impacts() const {
    std::vector<double> t;
    for (double x = t_first; x <= t_last + 1e-9; x += 1.0 / f) t.push_back(x);
    return t;
  }
  // The anchor signal at time t: bounce + a 15 ms Gaussian pulse at every impact.
  double value(double t, const std::vector<double>& imp) const {
    double v = 0.0;
    for (std::size_t k = 0; k < imp.size(); ++k) {
      const double scale = (k % 2 == 1) ? secondary : 1.0;
      const double u = t - imp[k];
      if (std::abs(u) < 0.5 / f) v += scale * bounce * 0.5 * (1.0 + std::cos(2.0 * kPi * f * u));
      v += scale * impact * std::exp(-0.5 * (u / 0.015) * (u / 0.015));
    }
    return v;
  }
};

struct Detected {
  std::vector<HeelStrike> strikes;
  double period = 0.0;
};

Detected run(const Walk& w, const StepDetectorSettings& s = {}, std::uint32_t seed = 1,
        double t_end = 31.0) {
  StepDetector d(s);
  Noise noise(seed);
  const auto imp = w.impacts();
  Detected r;
  for (double t = 0.0; t < t_end;) {
    const double v = w.value(t, imp) + w.noise * noise.gauss();
    if (auto h = d.update(t, v)) r.strikes.push_back(*h);
    t += 0.01 + w.jitter * (2.0 * noise.uniform() - 1.0);
  }
  r.period = d.step_period();
  return r;
}

// Every true impact has exactly one strike within `tol`, and there is no other strike.
void expect_matches(const std::vector<double>& truth, const std::vector<HeelStrike>& got,
                    double tol) {
  ASSERT_EQ(got.size(), truth.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    worst = std::max(worst, std::abs(got[k].t - truth[k]));
    EXPECT_NEAR(got[k].t, truth[k], tol) << "impact " << k;
  }
  ::testing::Test::RecordProperty("worst_error_ms", static_cast<int>(std::lround(worst * 1000.0)));
}

TEST(StepDetector, FindsEveryImpactOnTimeOverThirtySeconds) {
  const Walk w;
  const Detected r = run(w);
  expect_matches(w.impacts(), r.strikes, 0.040);
  for (const auto& h : r.strikes) EXPECT_GT(h.prominence, 0.6);
}

TEST(StepDetector, PureBounceIsLocatedAtItsMaximum) {
  // Without impact pulses the low-passed signal is a delayed sinusoid: after the group-delay
  // correction the strike is at the bounce maximum (to the sampling and the bias below).
  Walk w;
  w.impact = 0.0;
  const Detected r = run(w, {}, 2);
  expect_matches(w.impacts(), r.strikes, 0.020);
}

// BUG (src/gait/step_detector.cpp, StepDetector::group_delay(), line 18): the delay subtracted
// is the continuous-time phase delay 2*atan(f/fc)/(2*pi*f) of two one-pole low-passes, but the
// filter in update() (y += alpha * (x - y), alpha = 1 - exp(-2*pi*fc*dt)) is the discrete one
// that already uses the current sample, whose phase delay is about dt/2 per stage shorter. The
// correction therefore over-compensates by ~one sample interval: every strike is reported ~10 ms
// early at 100 Hz and ~19 ms early at 50 Hz (mean over 54 strikes of a pure 1.8 Hz bounce:
// -10.1 ms and -17.9 ms). Enable once group_delay() accounts for the sampling interval.
TEST(StepDetector, PureBounceTimingHasNoSystematicBias) {
  Walk w;
  w.impact = 0.0;
  const Detected r = run(w, {}, 2);
  const auto truth = w.impacts();
  ASSERT_EQ(r.strikes.size(), truth.size());
  double mean = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) mean += r.strikes[k].t - truth[k];
  mean /= static_cast<double>(truth.size());
  EXPECT_NEAR(mean, 0.0, 0.003);  // jittered sampling: the quantisation averages out
}

TEST(StepDetector, FindsEveryImpactAtASlowCadenceWithNoise) {
  Walk w;
  w.f = 1.2;
  w.impact = 0.5;  // at a slow cadence the filtered pulse peaks well before the bounce's
  w.noise = 0.05;
  const Detected r = run(w, {}, 5);
  expect_matches(w.impacts(), r.strikes, 0.040);
}

TEST(StepDetector, StepPeriodIsTheInverseCadence) {
  Walk w;
  w.f = 1.6;
  const Detected r = run(w);
  EXPECT_NEAR(r.period, 1.0 / w.f, 0.015);
  w.f = 2.1;
  EXPECT_NEAR(run(w).period, 1.0 / w.f, 0.015);
}

TEST(StepDetector, AlternatingBigAndSmallImpactsAreBothDetected) {
  // Pocket: the leg carrying the phone hits much harder than the other one.
  Walk w;
  w.secondary = 0.45;
  const Detected r = run(w, {}, 9);
  expect_matches(w.impacts(), r.strikes, 0.040);
  // The prominences alternate: even strikes (primary) are the bigger ones.
  ASSERT_GE(r.strikes.size(), 4u);
  for (std::size_t k = 2; k + 1 < r.strikes.size(); k += 2)
    EXPECT_GT(r.strikes[k].prominence, 1.5 * r.strikes[k + 1].prominence) << k;
}

// Isolated pulse pairs `gap` s apart on a flat signal, one pair every 1.2 s from t = 1.
struct PairSignal {
  double lead = 8.0, trail = 6.0;  // m/s^2
  double gap = 0.25;               // s, inside min_interval (0.28 s)
  double value(double t) const {
    double v = 0.0;
    for (int k = 0; k < 8; ++k) {
      const double t0 = 1.0 + 1.2 * k;
      const double u0 = t - t0, u1 = t - t0 - gap;
      v += lead * std::exp(-0.5 * (u0 / 0.02) * (u0 / 0.02));
      v += trail * std::exp(-0.5 * (u1 / 0.02) * (u1 / 0.02));
    }
    return v;
  }
};

std::vector<HeelStrike> run_pairs(const PairSignal& p, const StepDetectorSettings& s) {
  StepDetector d(s);
  std::vector<HeelStrike> out;
  for (int k = 0; k <= 1100; ++k) {
    const double t = 0.01 * k;
    if (auto h = d.update(t, p.value(t))) out.push_back(*h);
  }
  return out;
}

// An isolated pulse is low-passed with less delay than the cadence's sinusoid the correction
// assumes, so its strike comes ~50 ms early; 80 ms still tells two pulses 250 ms apart apart.
constexpr double kPairTol = 0.080;

TEST(StepDetector, MinIntervalKeepsOnlyTheLargerOfADoublePeak) {
  const PairSignal p;
  // Without the minimum interval the two peaks of each pair are two strikes ...
  StepDetectorSettings loose;
  loose.min_interval = 0.1;
  ASSERT_EQ(run_pairs(p, loose).size(), 16u);
  // ... with the default 0.28 s only the larger (first) one is kept, at its own time.
  const auto strikes = run_pairs(p, StepDetectorSettings{});
  ASSERT_EQ(strikes.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k)
    EXPECT_NEAR(strikes[k].t, 1.0 + 1.2 * static_cast<double>(k), kPairTol) << k;
}

// BUG (src/gait/step_detector.cpp, StepDetector::update(), the release test
// `if (pending_ && t - pending_->t > s_.min_interval + group_delay())`, line 66): a pending
// strike is released min_interval + group_delay after its *compensated* time, i.e. only
// min_interval after the filtered peak. A second, larger peak less than min_interval later is
// only confirmed after its own filtered maximum (~0.05 s after the pulse) plus the time the
// signal needs to fall 0.5 * threshold below it, so by then the first (smaller) peak has already
// been output, and the larger one is then dropped by `h.t - last_strike_t_ >= min_interval`.
// "The larger one wins" thus only holds when the larger peak comes first. Here (8 pairs, the
// larger pulse 0.25 s after the smaller) the smaller pulse is output for pairs 1..7.
// Enable once the release waits for any candidate peak inside min_interval to be confirmed.
TEST(StepDetector, MinIntervalKeepsTheLargerPeakWhenItComesSecond) {
  PairSignal p;
  std::swap(p.lead, p.trail);
  const auto strikes = run_pairs(p, StepDetectorSettings{});
  ASSERT_EQ(strikes.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k)
    EXPECT_NEAR(strikes[k].t, 1.0 + p.gap + 1.2 * static_cast<double>(k), kPairTol) << k;
}

TEST(StepDetector, NoiseAloneGivesNoStrike) {
  StepDetector d;
  Noise noise(21);
  int n = 0;
  for (int k = 0; k < 3000; ++k)
    if (d.update(0.01 * k, 9.81 + 0.05 * noise.gauss())) ++n;
  EXPECT_EQ(n, 0);
  EXPECT_EQ(d.step_period(), 0.0);
}

TEST(StepDetector, ResetForgetsTheCadence) {
  const Walk w;
  StepDetector d;
  const auto imp = w.impacts();
  for (int k = 0; k < 1000; ++k) d.update(0.01 * k, w.value(0.01 * k, imp));
  ASSERT_GT(d.step_period(), 0.0);
  d.reset();
  EXPECT_EQ(d.step_period(), 0.0);
}

// Strikes after `t0` (s) of the walk `w` with `extra(t)` added to the anchor signal.
template <class Extra>
std::size_t strikes_after(const Walk& w, double t0, Extra extra,
                          const StepDetectorSettings& s = {}) {
  StepDetector d(s);
  const auto imp = w.impacts();
  std::size_t n = 0;
  for (int k = 0; k < 3100; ++k) {
    const double t = 0.01 * k;
    if (auto h = d.update(t, w.value(t, imp) + extra(t)); h && h->t > t0) ++n;
  }
  return n;
}

TEST(StepDetector, OneHugeSampleDoesNotSilenceTheRestOfTheWalk) {
  // One sample of 1e5 m/s^2 at 10 s: the running peak height jumps with it, then decays once no
  // step reached the threshold for max_interval (reference_decay), and the steps come back.
  const Walk w;
  const auto spike = [](double t) { return std::abs(t - 10.0) < 0.005 ? 1e5 : 0.0; };
  const std::size_t after = strikes_after(w, 25.0, spike);
  EXPECT_EQ(after, strikes_after(w, 25.0, [](double) { return 0.0; }));  // the last 5 s: all
  EXPECT_GE(after, 8U);
  // Without the decay (a time constant far longer than the walk) the spike silences the rest.
  StepDetectorSettings no_decay;
  no_decay.reference_decay = 1e6;
  EXPECT_EQ(strikes_after(w, 25.0, spike, no_decay), 0U);
}

TEST(StepDetector, SaturatedBurstDoesNotSilenceTheRestOfTheWalk) {
  // 0.1 s at 16 g (157 m/s^2 along gravity) at 10 s.
  const Walk w;
  const auto burst = [](double t) { return t >= 10.0 && t < 10.1 ? 157.0 : 0.0; };
  EXPECT_EQ(strikes_after(w, 25.0, burst), strikes_after(w, 25.0, [](double) { return 0.0; }));
}

TEST(StepDetector, ReferenceDoesNotDecayWhileStepsComeOnTime) {
  // Continuous walking never waits max_interval: the decay changes nothing.
  const Walk w;
  StepDetectorSettings fast;
  fast.reference_decay = 1e-3;
  const Detected a = run(w), b = run(w, fast);
  ASSERT_EQ(a.strikes.size(), b.strikes.size());
  for (std::size_t k = 0; k < a.strikes.size(); ++k) EXPECT_EQ(a.strikes[k].t, b.strikes[k].t);
}

}  // namespace
}  // namespace walkcompass
