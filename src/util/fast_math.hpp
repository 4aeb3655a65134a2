// walkcompass — small per-sample math helpers (internal). The streaming core calls these once per
// sample per filter; libm's exp costs ~15 ns there (docs/performance.md).
#pragma once

#include <cmath>

namespace walkcompass::detail {

/// 1 - exp(-x), the gain of a one-pole low-pass over a step x = dt / tau (or 2 pi fc dt). For the
/// x of one sample (0 <= x < 0.3: e.g. a 4 Hz low-pass at 100 Hz is 0.25) its Taylor series to
/// x^10, whose truncation (x^11/11! < 5e-14) is far below what the filters resolve; else expm1.
inline double one_minus_exp_neg(double x) {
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

}  // namespace walkcompass::detail
