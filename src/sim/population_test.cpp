// Tests of the simulated walker population (population.hpp): reproducible, in its ranges, every
// placement present, and every walker's trace scored per placement by the evaluation.
#include "walkcompass/sim/population.hpp"

#include <gtest/gtest.h>

#include <array>
#include <set>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"

namespace walkcompass::sim {
namespace {

SimSettings short_walk() {
  SimSettings base;
  base.path = parse_path("stand:1,walk:12,stand:1", 0.0);
  return base;
}

TEST(Population, ReproducibleAndInItsRanges) {
  const auto a = draw_population(short_walk(), 12, 7);
  const auto b = draw_population(short_walk(), 12, 7);
  const auto c = draw_population(short_walk(), 12, 8);
  ASSERT_EQ(a.size(), 12U);
  std::set<std::string> names;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const SimSettings& s = a[i].settings;
    EXPECT_EQ(s.seed, b[i].settings.seed);
    EXPECT_EQ(s.cadence_steps_per_s, b[i].settings.cadence_steps_per_s);
    EXPECT_EQ(a[i].description, b[i].description);
    EXPECT_GE(s.cadence_steps_per_s, 1.5);
    EXPECT_LE(s.cadence_steps_per_s, 2.1);
    EXPECT_GE(s.step_length_m, 0.55);
    EXPECT_LE(s.step_length_m, 0.85);
    EXPECT_GE(s.bounce_amplitude_m, 0.008);
    EXPECT_LE(s.bounce_amplitude_m, 0.03);
    constexpr std::array<Placement, 4> kCycle = {Placement::palm, Placement::pocket,
                                                 Placement::swing, Placement::ear};
    EXPECT_EQ(s.placement, kCycle[i % 4]);
    if (s.placement == Placement::pocket) {
      EXPECT_GE(s.pocket_depth_m, 0.12);
      EXPECT_LE(s.pocket_depth_m, 0.28);
    }
    if (s.placement == Placement::swing) {
      EXPECT_GE(s.arm_swing_deg, 6.0);
      EXPECT_LE(s.arm_swing_deg, 30.0);
      EXPECT_LE(std::abs(s.arm_swing_phase_deg), 45.0);
    }
    names.insert(a[i].name);
  }
  EXPECT_EQ(names.size(), a.size());
  EXPECT_EQ(a[0].name, "pop-0001-palm");
  EXPECT_NE(a[0].settings.seed, c[0].settings.seed);
}

// A small population, simulated and scored per placement with the placement given: every
// walker yields steps and scored local directions, and the evaluation's groups are per placement.
TEST(Population, SimulatedAndScoredPerPlacement) {
  std::vector<eval::TraceResult> results;
  for (const auto& m : draw_population(short_walk(), 4, 3)) {
    Trace t = simulate(m.settings);
    t.meta.dataset = "sim-population";
    t.meta.trace = m.name;
    EXPECT_FALSE(t.steps.empty()) << m.name;
    EstimatorSettings es;
    es.placement.forced = t.meta.placement;
    results.push_back(eval::evaluate_trace(t, run_estimator(t, es)));
    EXPECT_GT(results.back().scored.size(), 5U) << m.name << ": " << m.description;
  }
  const auto groups = eval::aggregate(results);
  ASSERT_EQ(groups.size(), 4U);
  for (const auto& g : groups) {
    EXPECT_EQ(g.dataset, "sim-population");
    EXPECT_EQ(g.traces, 1U) << g.placement_label;
    EXPECT_GT(g.methods.at(eval::kMethodWalkCompass).n, 5U) << g.placement_label;
  }
}

}  // namespace
}  // namespace walkcompass::sim
