// The estimator on simulated walks with exact truth: convergence after a U-turn and the sign when
// walking backward (the accuracy targets of docs/research/local-direction.md), every placement, phone at a random orientation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/sim/simulator.hpp"

namespace walkcompass {
namespace {

struct Scored {
  double t;
  double error_deg;
};

std::vector<Scored> score(const Trace& trace, Placement placement) {
  EstimatorSettings s;
  s.placement.forced = placement;
  std::vector<Scored> out;
  for (const auto& e : run_estimator(trace, s)) {
    if (!e.local) continue;
    auto truth = eval::truth_at(trace.truth, e.t);
    if (!truth || !truth->valid || !truth->local) continue;
    out.push_back({e.t, eval::horizontal_angle_deg(*e.local, *truth->local, e.gravity_dir)});
  }
  return out;
}

// End of the first invalid stretch of truth after `after` (the turn itself is invalid).
double end_of_turn(const Trace& trace, double after) {
  bool in_turn = false;
  for (const auto& r : trace.truth) {
    if (r.t < after) continue;
    if (!r.valid) in_turn = true;
    if (in_turn && r.valid) return r.t;
  }
  return -1.0;
}

class EstimatorSim : public ::testing::TestWithParam<Placement> {};

// Any mount, except held in front: a phone held in the palm is looked at (its screen toward the
// face, texting posture), and the palm prior takes its own axis (LocalDirectionSettings::
// palm_axis_prior), so a uniformly random mount there is not a phone held in front.
void mount(sim::SimSettings& s) {
  if (s.placement == Placement::palm)
    s.phone_pitch_deg = 30.0;
  else
    s.random_orientation = true;
}

TEST_P(EstimatorSim, ConvergesWithinThreeStepsAfterUTurn) {
  // Seed 13: at the ear the strides into and out of the turn came out reversed and outvoted the
  // others until the 5th step (before kStepStepsDisagree).
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    sim::SimSettings s;
    s.seed = seed;
    s.placement = GetParam();
    mount(s);
    s.path = sim::parse_path("stand:1,walk:15,uturn,walk:15", 0.0);
    const Trace trace = sim::simulate(s);
    const double turn_end = end_of_turn(trace, 10.0);
    ASSERT_GT(turn_end, 16.0);
    const auto scored = score(trace, GetParam());
    // The paper needs 4 to 5 steps after a U-turn; the target is an error below 10 deg from the
    // 3rd step after the turn on. Checked as: the median error over steps 3 to 8 after the turn
    // below 10 deg, and no step among them more than 30 deg off (single steps scatter about the
    // steady level: ~5 deg in palm and pocket, ~3 in swing, ~8-12 at the ear).
    const int first = 3;
    int steps_after = 0;
    std::vector<double> window;
    for (const auto& sc : scored) {
      if (sc.t < turn_end) continue;
      ++steps_after;
      if (steps_after >= first && steps_after < first + 6) {
        window.push_back(sc.error_deg);
        EXPECT_LT(sc.error_deg, 30.0) << "seed " << seed << ", step " << steps_after
                                      << " after the turn, t " << sc.t;
      }
    }
    EXPECT_LT(eval::median(window), 10.0) << "seed " << seed;
    EXPECT_GT(steps_after, 15);
  }
}

TEST_P(EstimatorSim, SignRightWalkingBackward) {
  if (GetParam() == Placement::swing)
    GTEST_SKIP() << "known limit (docs/research/local-direction.md): in the swinging hand the sign comes from the "
                    "arm, which tells where the body faces, not where it travels";
  sim::SimSettings s;
  s.seed = 21;
  s.placement = GetParam();
  mount(s);
  const bool palm = GetParam() == Placement::palm;
  s.path = sim::parse_path(palm ? "stand:1,walk:10,back:40" : "stand:1,walk:10,back:25", 0.0);
  const Trace trace = sim::simulate(s);
  const auto scored = score(trace, GetParam());
  // In the palm the output goes against the phone's top edge only when the walk's summed
  // evidence does by palm_reverse_steps steps: after 10 s forward, ~15 s of walking backward
  // (a run of sign errors is shorter).
  const double start = palm ? 28.0 : 13.0;
  int back = 0, right = 0;
  for (const auto& sc : scored) {
    if (sc.t < start) continue;  // after the change of direction
    ++back;
    right += sc.error_deg < 90.0;
  }
  ASSERT_GT(back, palm ? 25 : 30);
  EXPECT_GE(static_cast<double>(right) / back, 0.95) << right << " of " << back;
}

TEST_P(EstimatorSim, StraightWalkIsAccurate) {
  sim::SimSettings s;
  s.seed = 31;
  s.placement = GetParam();
  mount(s);
  s.duration_s = 40.0;
  const Trace trace = sim::simulate(s);
  auto scored = score(trace, GetParam());
  ASSERT_GT(scored.size(), 40u);
  std::vector<double> e;
  for (const auto& sc : scored) e.push_back(sc.error_deg);
  EXPECT_LT(eval::median(e), 10.0);
}

// Honest sigma (docs/research/north.md): every estimate carries a 1-sigma from the spread of the steps it
// combines, at least the floor; noisier sensors give a larger one; the heading's sigma contains it;
// and the stated sigma covers a sensible share of the actual errors (a 1-sigma, not a bound).
TEST(EstimatorWeakStrides, TheStridesOfAStopGiveNoDirectionOfTheirOwn) {
  // Walk, stand 3 s, walk on (palm): the strides that slow into the stop carry a fraction of
  // the walk's forward signal (LocalDirectionSettings::min_relative_strength) and are flagged
  // kStepWeak; the walk's accuracy is what it was without the rule, and with the rule off no
  // stride is flagged.
  sim::SimSettings sim_settings;
  sim_settings.seed = 5;
  sim_settings.placement = Placement::palm;
  sim_settings.phone_pitch_deg = 30.0;
  sim_settings.path = sim::parse_path("stand:1,walk:20,stand:3,walk:20,stand:1", 0.0);
  const Trace trace = sim::simulate(sim_settings);
  const auto run = [&](double min_relative_strength, int& weak) {
    EstimatorSettings s;
    s.placement.forced = Placement::palm;
    s.local.min_relative_strength = min_relative_strength;
    std::vector<double> err;
    weak = 0;
    for (const auto& e : run_estimator(trace, s)) {
      if (e.flags & kStepWeak) {
        ++weak;
        EXPECT_NEAR(e.t, 22.5, 2.5) << "a weak stride away from the stop";
      }
      if (!e.local) continue;
      const auto truth = eval::truth_at(trace.truth, e.t);
      if (truth && truth->valid && truth->local)
        err.push_back(eval::horizontal_angle_deg(*e.local, *truth->local, e.gravity_dir));
    }
    EXPECT_GT(err.size(), 50u);
    return eval::median(err);
  };
  int weak_default = 0, weak_off = 0;
  const double with = run(LocalDirectionSettings{}.min_relative_strength, weak_default);
  const double without = run(0.0, weak_off);
  EXPECT_GE(weak_default, 1);
  EXPECT_EQ(weak_off, 0);
  EXPECT_NEAR(with, without, 0.5);
  EXPECT_LT(with, 3.0);
}

TEST(EstimatorSigma, LocalSigmaFollowsTheSpreadOfTheSteps) {
  auto run = [](double accel_noise, double& median_sigma, double& covered) {
    sim::SimSettings s;
    s.seed = 5;
    s.placement = Placement::pocket;
    s.accel_noise_mps2 = accel_noise;
    s.path = sim::parse_path("stand:1,walk:40", 0.0);
    const Trace trace = sim::simulate(s);
    EstimatorSettings es;
    es.placement.forced = Placement::pocket;
    std::vector<double> sigmas;
    std::size_t n = 0, within = 0;
    for (const auto& e : run_estimator(trace, es)) {
      ASSERT_EQ(e.local.has_value(), e.local_sigma_deg.has_value());
      if (!e.local) continue;
      ASSERT_TRUE(std::isfinite(*e.local_sigma_deg));
      EXPECT_GE(*e.local_sigma_deg, es.local.sigma_floor_deg);
      if (e.heading_sigma_deg) {
        EXPECT_GE(*e.heading_sigma_deg, *e.local_sigma_deg);
      }
      sigmas.push_back(*e.local_sigma_deg);
      auto truth = eval::truth_at(trace.truth, e.t);
      if (!truth || !truth->valid || !truth->local) continue;
      ++n;
      if (eval::horizontal_angle_deg(*e.local, *truth->local, e.gravity_dir) <= *e.local_sigma_deg)
        ++within;
    }
    ASSERT_GT(sigmas.size(), 30u);
    ASSERT_GT(n, 30u);
    std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<std::ptrdiff_t>(sigmas.size() / 2),
                     sigmas.end());
    median_sigma = sigmas[sigmas.size() / 2];
    covered = static_cast<double>(within) / static_cast<double>(n);
  };
  double clean_sigma = 0, clean_cov = 0, noisy_sigma = 0, noisy_cov = 0;
  run(0.03, clean_sigma, clean_cov);
  run(1.5, noisy_sigma, noisy_cov);
  EXPECT_GT(noisy_sigma, 1.5 * clean_sigma) << clean_sigma << " vs " << noisy_sigma;
  RecordProperty("clean_median_sigma_deg", std::to_string(clean_sigma));
  RecordProperty("noisy_median_sigma_deg", std::to_string(noisy_sigma));
  // With noise the spread dominates and the sigma covers most errors. Clean, the simulated pocket
  // has a constant bias of ~5.5 deg that no spread can reveal (its steps agree): the sigma sits
  // at the floor there and covers few errors, as docs/research/north.md says; not asserted.
  EXPECT_GT(noisy_cov, 0.6) << noisy_sigma;
  EXPECT_LT(noisy_cov, 0.98) << noisy_sigma;  // a 1-sigma, not a bound
  static_cast<void>(clean_cov);
}

INSTANTIATE_TEST_SUITE_P(Placements, EstimatorSim,
                         ::testing::Values(Placement::palm, Placement::pocket, Placement::swing,
                                           Placement::ear),
                         [](const ::testing::TestParamInfo<Placement>& p) {
                           return std::string(to_string(p.param));
                         });

}  // namespace
}  // namespace walkcompass
