#include "util/fast_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdint>
#include <string>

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

TEST(FastMath, OneMinusExpNegIsRelativelyExactForTinySteps) {
  // The short series (x < 0.005) and the long one meet there; both within a few ulp of expm1
  // relative to the result (a 4 s average at 100 Hz takes x = 0.0025).
  for (double x = 1e-7; x < 0.02; x *= 1.01) {
    const double exact = -std::expm1(-x);
    EXPECT_NEAR(detail::one_minus_exp_neg(x) / exact, 1.0, 1e-14) << x;
  }
}

TEST(FastMath, Atan2FastMatchesStdAtan2) {
  // Every octant, near the axes and the diagonals, tiny and huge magnitudes.
  std::uint64_t state = 12345;
  const auto uniform = [&state] {  // portable LCG in [-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  };
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double scale = std::pow(10.0, 12.0 * uniform());
    double y = scale * uniform(), x = scale * uniform();
    if (i % 7 == 0) y = x * (1.0 + 1e-9 * uniform());  // near the diagonal
    if (i % 11 == 0) y = 1e-12 * x * uniform();        // near the x axis
    const double exact = std::atan2(y, x), fast = detail::atan2_fast(y, x);
    const double ulp = std::nextafter(std::abs(exact), 10.0) - std::abs(exact);
    worst = std::max(worst, std::abs(fast - exact) / ulp);
    ASSERT_LE(std::abs(fast - exact), 4.0 * ulp) << y << " " << x;
  }
  RecordProperty("worst_ulp", std::to_string(worst));
  for (double y : {0.0, -0.0, 1.0, -1.0})
    for (double x : {0.0, -0.0, 1.0, -1.0}) EXPECT_EQ(detail::atan2_fast(y, x), std::atan2(y, x));
  EXPECT_EQ(detail::atan2_fast(1.0, INFINITY), std::atan2(1.0, INFINITY));
  EXPECT_TRUE(std::isnan(detail::atan2_fast(NAN, 1.0)));
}

TEST(WrapPi, IntoMinusPiToPiWhateverTheTurn) {
  constexpr double kPi = std::numbers::pi;
  for (double a : {0.0, 1.0, -1.0, 3.0, -3.0, kPi - 1e-12, -kPi, 4.0, -4.0, 10.0, -10.0, 1e6, -1e6}) {
    const double w = detail::wrap_pi(a);
    EXPECT_GE(w, -kPi) << a;
    EXPECT_LT(w, kPi) << a;
    EXPECT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-9) << a;  // the same angle
  }
  EXPECT_NEAR(detail::wrap_pi(0.5), 0.5, 1e-15);  // in range: unchanged but for rounding
  EXPECT_TRUE(std::isnan(detail::wrap_pi(NAN)));
}

}  // namespace
}  // namespace walkcompass
