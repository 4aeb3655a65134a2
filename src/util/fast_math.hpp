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
    return x * (1.0 - x * (1.0 / 2 - x * (1.0 / 6 - x * (1.0 / 24 - x * (1.0 / 120 - x * (1.0 / 720 -
           x * (1.0 / 5040 - x * (1.0 / 40320 - x * (1.0 / 362880 - x * (1.0 / 3628800))))))))));
  }
  return -std::expm1(-x);
}

}  // namespace walkcompass::detail
