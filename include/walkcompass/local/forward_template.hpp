// walkcompass — the forward-acceleration profile of one step, measured by the human-walk
// analysis (`walkcompass hwa`, docs/research/human-walk-analysis.md) and used as a matched filter by the local direction
// estimator.
#pragma once

#include <array>
#include <cmath>
#include <span>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// Mean forward acceleration over one step, as a function of the step phase
/// phi = (t - t_heel_strike) / step_period in [0, 1), sampled in kBins equal bins; zero mean.
struct ForwardTemplate {
  static constexpr int kBins = 20;
  std::array<double, kBins> value{};  ///< m/s^2 (only the shape matters)

  /// Where a phase falls between the bins: value[i0] and value[i1] weighted 1 - w and w.
  struct Position {
    int i0 = 0, i1 = 0;
    double w = 0.0;
  };
  /// The interpolation position of any phase (wrapped into [0, 1)). The same for every profile:
  /// a caller matching several profiles at one phase locates it once.
  [[nodiscard]] static Position locate(double phase) noexcept {
    // (Per-sample hot path. Without SSE4.1 std::floor is a ~10-instruction sequence: for the
    // phases of a step window, [-1, 1), and for x below, it is a comparison or a truncation,
    // with the same values.)
    const double fl = (phase >= -1.0 && phase < 1.0) ? (phase < 0.0 ? -1.0 : 0.0) : std::floor(phase);
    const double p = phase - fl;       // [0, 1]
    const double x = p * kBins - 0.5;  // bin centres at (i + 0.5) / kBins; x in [-0.5, kBins - 0.5]
    const int i0 = x < 0.0 ? -1 : static_cast<int>(x);  // floor(x), -1 .. kBins - 1
    const double f = static_cast<double>(i0);
    // The wrap needs no modulo: i0 = -1 is the last bin.
    return {i0 < 0 ? kBins - 1 : i0, i0 + 1 == kBins ? 0 : i0 + 1, x - f};
  }
  [[nodiscard]] double at(const Position& l) const noexcept {
    return (1.0 - l.w) * value[static_cast<std::size_t>(l.i0)] +
           l.w * value[static_cast<std::size_t>(l.i1)];
  }
  /// Linear interpolation at any phase (wrapped into [0, 1): the profile is step-periodic).
  [[nodiscard]] double at(double phase) const noexcept { return at(locate(phase)); }
  /// Removes the mean and scales to unit RMS.
  void normalise() noexcept;
};

/// The built-in profile for a placement (unknown: the average of all placements). For the pocket
/// this is the front-pocket profile; builtin_back_pocket_template() is the other one.
[[nodiscard]] const ForwardTemplate& builtin_forward_template(Placement placement) noexcept;
[[nodiscard]] const ForwardTemplate& builtin_back_pocket_template() noexcept;

}  // namespace walkcompass
