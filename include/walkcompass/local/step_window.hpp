// walkcompass — the samples around one heel strike, rotated into one reference frame
// (paper section 4.2, "Dead Reckoning"), as the local direction estimator sees them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// One accelerometer sample in the levelled reference frame of the attitude filter.
struct LevelledSample {
  double t = 0.0;              ///< s
  Vec3 accel = Vec3::Zero();   ///< m/s^2, levelled frame (z up), gravity removed
  Quat orientation;            ///< device -> levelled frame at t
};

/// A rotation about the levelled frame's origin still to be applied to a window's accelerations:
/// a' = rotation * a + offset (the stride re-levelling, LocalDirectionSettings::relevel_stride).
struct AccelLevelling {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< levelled -> re-levelled frame
  Vec3 offset = Vec3::Zero();                              ///< m/s^2, added after the rotation
};

/// Everything known about one heel strike when its window is complete.
struct StepWindow {
  double t = 0.0;            ///< s, heel-strike time
  double period = 0.0;       ///< s, step period (time between heel strikes)
  std::uint64_t index = 0;   ///< heel strikes since the last reset (parity = leg alternation)
  double prominence = 0.0;   ///< m/s^2
  Quat orientation_at_t;     ///< device -> levelled frame at the heel strike
  std::span<const LevelledSample> samples;  ///< [t - 1.5 period, t + 1.5 period) (or less)
  /// Applied to every sample's acceleration by accel() when set: the estimator hands the stride
  /// re-levelling to the direction rules instead of rotating a copy of the window (the copy was
  /// a tenth of the pipeline's instructions; docs/research/speed.md). Null: `samples` are final.
  const AccelLevelling* levelling = nullptr;

  /// Sample i's acceleration as the direction rules use it (m/s^2, levelled frame, gravity
  /// removed), the pending levelling applied.
  [[nodiscard]] Vec3 accel(std::size_t i) const noexcept { return levelled(samples[i].accel); }

  /// Any acceleration of this window's levelled frame (e.g. one interpolated between samples)
  /// with the pending levelling applied.
  [[nodiscard]] Vec3 levelled(const Vec3& accel) const noexcept {
    if (levelling == nullptr) return accel;
    Vec3 a;
    a.noalias() = levelling->rotation * accel;
    a += levelling->offset;
    return a;
  }
};

}  // namespace walkcompass
