#include "util/fast_math.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace walkcompass {
namespace {

TEST(FastMath, OneMinusExpNegMatchesExpm1) {
  for (double x = 0.0; x < 2.0; x += 0.0007) {
    const double exact = -std::expm1(-x);
    EXPECT_NEAR(detail::one_minus_exp_neg(x), exact, 5e-14) << x;  // the truncation bound
  }
  EXPECT_DOUBLE_EQ(detail::one_minus_exp_neg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(detail::one_minus_exp_neg(50.0), 1.0);
}

}  // namespace
}  // namespace walkcompass
