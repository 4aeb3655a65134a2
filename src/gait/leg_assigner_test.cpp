#include "walkcompass/gait/leg_assigner.hpp"

#include <gtest/gtest.h>

namespace walkcompass {
namespace {

TEST(LegAssigner, TheParityWithTheLargerImpactsIsPrimary) {
  LegAssigner legs;
  EXPECT_EQ(legs.leg(0), Leg::primary);  // nothing seen: even parity
  for (std::uint64_t i = 0; i < 6; ++i) legs.update(i, i % 2 == 1 ? 3.0 : 1.0);
  EXPECT_EQ(legs.leg(7), Leg::primary);
  EXPECT_EQ(legs.leg(8), Leg::secondary);
  legs.reset();
  EXPECT_EQ(legs.leg(0), Leg::primary);
}

TEST(LegAssigner, FollowsAChangeOfTheLargerImpacts) {
  LegAssigner legs;
  for (std::uint64_t i = 0; i < 10; ++i) legs.update(i, i % 2 == 0 ? 3.0 : 1.0);
  EXPECT_EQ(legs.leg(0), Leg::primary);
  for (std::uint64_t i = 10; i < 40; ++i) legs.update(i, i % 2 == 0 ? 1.0 : 3.0);
  EXPECT_EQ(legs.leg(1), Leg::primary);
}

}  // namespace
}  // namespace walkcompass
