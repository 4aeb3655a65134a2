// walkcompass — the stride re-levelling of a step's window: over one stride the body returns to
// the same state, so the stride's mean acceleration is zero, and a mean left in the levelled frame
// is the attitude filter's tilt error (docs/research/local-direction.md, "Stride re-levelling";
// LocalDirectionSettings::relevel_stride).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "walkcompass/local/step_window.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass {

/// Rotates one step's window so that its stride mean acceleration points along gravity. Bounded
/// memory: the copy of a window is kept in a buffer reserved at construction.
class StrideLevelling {
 public:
  /// `capacity`: the most samples a window can hold (the estimator's history), reserved once so
  /// that apply() never allocates.
  explicit StrideLevelling(std::size_t capacity);

  /// One window, re-levelled.
  struct Result {
    Quat rotation;                            ///< levelled -> re-levelled frame
    std::span<const LevelledSample> samples;  ///< the window (the input, or its rotated copy)
    Quat orientation_at_t;                    ///< device -> re-levelled frame at the heel strike
    /// The rotation still to be applied to `samples`' accelerations (StepWindow::levelling), or
    /// null when `samples` is the rotated copy. Points into this object: valid until apply().
    const AccelLevelling* levelling = nullptr;
  };

  /// The re-levelling of `window` (time-sorted) from its stride [t - period, t + period) (s).
  /// With `copy` the samples (accelerations and orientations) are rotated into a copy, for an
  /// observer that looks at them; without it only the rotation is returned, which the direction
  /// rules apply to the samples they read (copying ~170 samples per step was ~10% of the
  /// pipeline's instructions; docs/research/speed.md). Empty when the stride holds no sample.
  [[nodiscard]] std::optional<Result> apply(std::span<const LevelledSample> window,
                                            const Quat& orientation_at_t, double t, double period,
                                            bool copy);

 private:
  std::vector<LevelledSample> scratch_;  // the rotated copy (capacity fixed at construction)
  AccelLevelling levelling_;             // the last window's rotation
};

}  // namespace walkcompass
