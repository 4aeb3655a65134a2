// walkcompass — small per-sample math helpers (internal). The streaming core calls these once per
// sample per filter; libm's exp costs ~15 ns there (docs/research/speed.md).
#pragma once

#include <cmath>
#include <numbers>

namespace walkcompass::detail {

/// a (rad) wrapped to [-pi, pi). Nearly always already in range (a residual, an innovation),
/// where fmod would return a + pi unchanged: the call is skipped there.
inline double wrap_pi(double a) {
  constexpr double kPi = std::numbers::pi;
  if (const double x = a + kPi; x >= 0.0 && x < 2.0 * kPi) return x - kPi;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// 1 - exp(-x), the gain of a one-pole low-pass over a step x = dt / tau (or 2 pi fc dt). For the
/// x of one sample (0 <= x < 0.3: e.g. a 4 Hz low-pass at 100 Hz is 0.25) its Taylor series to
/// x^10, whose truncation (x^11/11! < 5e-14) is far below what the filters resolve; else expm1.
inline double one_minus_exp_neg(double x) {
  if (x >= 0.0 && x < 0.005) {
    // The 4 s feature averages of the placement classifier at 100 Hz (x = 0.0025): the series to
    // x^5 truncates below x^6 / 720 < 3e-17, at a third of the instructions of the one below.
    return x * (1.0 - x * (1.0 / 2 - x * (1.0 / 6 - x * (1.0 / 24 - x * (1.0 / 120)))));
  }
  if (x >= 0.0 && x < 0.3) {
    // x P(x), P evaluated in Estrin's scheme (pairs of terms, then powers of x^2): the same
    // polynomial up to rounding as Horner's rule, with a dependency chain of ~6 operations
    // instead of 20 (the step detector's low-pass waits on it at every sample).
    const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    const double p01 = 1.0 - x * (1.0 / 2), p23 = 1.0 / 6 - x * (1.0 / 24);
    const double p45 = 1.0 / 120 - x * (1.0 / 720), p67 = 1.0 / 5040 - x * (1.0 / 40320);
    const double p89 = 1.0 / 362880 - x * (1.0 / 3628800);
    return x * ((p01 + x2 * p23) + x4 * (p45 + x2 * p67) + x8 * p89);
  }
  return -std::expm1(-x);
}

/// atan2(y, x) within a few ulp of std::atan2 (tested), at about a third of glibc's cost: the
/// complementary north filter takes one per magnetometer sample (~7% of the pipeline's time
/// with libm). The ratio min/max of |x|, |y| (in [0, 1]) is reduced around the nearest k/8 by
/// atan a = atan c + atan((a - c) / (1 + a c)), |(a - c) / (1 + a c)| <= 1/16, whose series to
/// the 11th power truncates below 2e-17; then the octant. Zeros and non-finite inputs go to
/// std::atan2.
inline double atan2_fast(double y, double x) {
  static constexpr double kAtanK8[9] = {0.0,
                                        0.12435499454676144,
                                        0.24497866312686414,
                                        0.35877067027057225,
                                        0.4636476090008061,
                                        0.5585993153435624,
                                        0.6435011087932844,
                                        0.7188299996216245,
                                        0.7853981633974483};  // atan(k / 8)
  constexpr double kPi = 3.141592653589793, kHalfPi = 1.5707963267948966;
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay, den = swap ? ay : ax;
  if (!(den > 0.0) || !(den < 1e300) || !(num < 1e300)) return std::atan2(y, x);
  const double a = num / den;  // [0, 1]
  const int k = static_cast<int>(a * 8.0 + 0.5);
  const double c = k * 0.125;
  const double u = (a - c) / (1.0 + a * c);
  const double u2 = u * u;
  const double series =
      u * (1.0 - u2 * (1.0 / 3 - u2 * (1.0 / 5 - u2 * (1.0 / 7 - u2 * (1.0 / 9 - u2 * (1.0 / 11))))));
  double r = kAtanK8[k] + series;
  if (swap) r = kHalfPi - r;
  if (x < 0.0) r = kPi - r;
  return std::signbit(y) ? -r : r;
}

}  // namespace walkcompass::detail
