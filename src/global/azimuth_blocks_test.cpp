// Tests of the azimuth readings per sample or per block.
#include "walkcompass/global/azimuth_blocks.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace walkcompass {
namespace {

TEST(AzimuthBlocks, PerSampleEveryReadingItsOwnAzimuth) {
  AzimuthBlocks b(std::nullopt);
  const auto first = b.add(1.0, Vec3(1.0, 1.0, -3.0));
  ASSERT_TRUE(first && first->first);
  EXPECT_NEAR(first->azimuth_rad, std::atan2(1.0, 1.0), 1e-15);
  EXPECT_EQ(first->dt_s, 0.0);
  const auto second = b.add(1.02, Vec3(0.0, 1.0, -3.0));
  ASSERT_TRUE(second && !second->first);
  EXPECT_NEAR(second->azimuth_rad, 0.0, 1e-15);
  EXPECT_NEAR(second->dt_s, 0.02, 1e-12);
  const auto gap = b.add(5.0, Vec3(0.0, 1.0, -3.0));
  ASSERT_TRUE(gap.has_value());
  EXPECT_EQ(gap->dt_s, 1.0);  // clamped
}

TEST(AzimuthBlocks, BlocksEndOnAFixedGridWithTheMeanFieldsAzimuth) {
  // 0.1 s blocks from a start at 0.037 s: readings at the first samples at or after 0.1, 0.2,
  // ..., each the azimuth of the samples summed since the last reading (the first excluded).
  AzimuthBlocks b(0.1);
  ASSERT_TRUE(b.add(0.037, Vec3(0.0, 1.0, 0.0)));
  EXPECT_FALSE(b.add(0.057, Vec3(1.0, 0.0, 0.0)));
  EXPECT_FALSE(b.add(0.077, Vec3(1.0, 0.0, 0.0)));
  EXPECT_FALSE(b.add(0.097, Vec3(0.0, 1.0, 0.0)));
  const auto r = b.add(0.117, Vec3(0.0, 1.0, 0.0));
  ASSERT_TRUE(r && !r->first);
  EXPECT_NEAR(r->azimuth_rad, std::atan2(2.0, 2.0), 1e-15);
  EXPECT_NEAR(r->dt_s, 0.08, 1e-12);
  EXPECT_FALSE(b.add(0.137, Vec3(0.0, 1.0, 0.0)));  // the next block ends at 0.2
  b.reset();
  EXPECT_FALSE(b.started());
  const auto again = b.add(0.157, Vec3(1.0, 0.0, 0.0));
  ASSERT_TRUE(again && again->first);
}

}  // namespace
}  // namespace walkcompass
