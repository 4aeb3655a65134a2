// Unit tests of the per-walk sign decision of the swinging hand.
#include "walkcompass/local/swing_sign.hpp"

#include <gtest/gtest.h>

namespace walkcompass {
namespace {

const Vec3 kForward = Vec3(0.6, -0.8, 0.0);

TEST(SwingSign, NoEvidenceKeepsTheAxis) {
  const SwingSign s(SwingSignSettings{.memory_steps = 30.0});
  EXPECT_TRUE(s.orient(kForward).isApprox(kForward));
  EXPECT_TRUE(s.orient(-kForward).isApprox(-kForward));
}

TEST(SwingSign, MajorityOfTheWalkWinsOverARunOfWrongSteps) {
  SwingSign s(SwingSignSettings{.memory_steps = 30.0});
  for (int i = 0; i < 40; ++i) s.add(i % 3 == 2 ? Vec3(-kForward) : kForward);  // a third wrong
  for (int i = 0; i < 6; ++i) s.add(-kForward);  // then six wrong in a row
  EXPECT_TRUE(s.orient(-kForward).isApprox(kForward));
  EXPECT_TRUE(s.orient(kForward).isApprox(kForward));
}

TEST(SwingSign, ANewGripTakesOverAfterAboutTheMemory) {
  SwingSign s(SwingSignSettings{.memory_steps = 10.0});
  for (int i = 0; i < 100; ++i) s.add(kForward);
  // The evidence of a long walk saturates near memory_steps.
  EXPECT_NEAR(s.evidence().norm(), 10.0, 1e-3);
  int steps = 0;
  while (s.orient(kForward).dot(kForward) > 0.0 && steps < 100) {
    s.add(-kForward);
    ++steps;
  }
  EXPECT_GE(steps, 6);  // ln 2 x 10 steps to cancel the old grip's evidence
  EXPECT_LE(steps, 8);
}

TEST(SwingSign, TheWholeCovarianceDecidesUntilTheStepsHaveAClearMajority) {
  SwingSign s(SwingSignSettings{.memory_steps = 40.0, .min_majority_steps = 5.0});
  // The steps' sign says forward, the whole covariance backward: 3 steps are no majority yet.
  for (int i = 0; i < 3; ++i) s.add(kForward, false);
  EXPECT_TRUE(s.orient(kForward).isApprox(-kForward));
  for (int i = 0; i < 3; ++i) s.add(kForward, false);  // 6 steps (5.6 after the forgetting)
  EXPECT_TRUE(s.orient(-kForward).isApprox(kForward));
  // Without the threshold the steps' sign decides from the first step.
  SwingSign own(SwingSignSettings{.memory_steps = 40.0, .min_majority_steps = 0.0});
  own.add(kForward, false);
  EXPECT_TRUE(own.orient(-kForward).isApprox(kForward));
  // Where both agree (step_part_weight 1) the threshold changes nothing.
  SwingSign both(SwingSignSettings{.memory_steps = 40.0, .min_majority_steps = 5.0});
  both.add(kForward);
  EXPECT_TRUE(both.orient(-kForward).isApprox(kForward));
  both.reset();
  EXPECT_TRUE(both.orient(-kForward).isApprox(-kForward));
}

TEST(SwingSign, ResetForgets) {
  SwingSign s(SwingSignSettings{.memory_steps = 30.0});
  for (int i = 0; i < 10; ++i) s.add(kForward);
  s.reset();
  EXPECT_EQ(s.evidence().norm(), 0.0);
  EXPECT_TRUE(s.orient(-kForward).isApprox(-kForward));
}

}  // namespace
}  // namespace walkcompass
