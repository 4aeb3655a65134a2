// walkcompass — offline forward-backward smoothing of north (beyond the paper; docs/research/north.md "Smoothing"): a
// Rauch-Tung-Striebel smoother on the same model as the fusion's Kalman filter (north azimuth
// alpha in the levelled frame and its drift rate b, alpha' = b), run over every north reading a
// source accepted (GlobalDirection::record_measurements). Each heading then uses the readings
// before AND after it: what a recording allows and a phone, live, does not (`run --smooth`).
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "walkcompass/global/global_direction.hpp"

namespace walkcompass {

/// Model of the smoother: the fusion's own tunables, their defaults GlobalDirectionSettings'.
struct NorthSmootherSettings {
  double north_noise = GlobalDirectionSettings{}.north_noise;        ///< rad/sqrt(s)
  double yaw_bias_noise = GlobalDirectionSettings{}.yaw_bias_noise;  ///< rad/s/sqrt(s)
  /// rad/s, 1-sigma of the drift before the first reading
  double initial_bias_sigma = GlobalDirectionSettings{}.initial_bias_sigma;
  double huber_k = GlobalDirectionSettings{}.huber_k;  ///< normalised innovation (Huber)
  [[nodiscard]] static NorthSmootherSettings from(const GlobalDirectionSettings& g);
};

/// Smoothed north over a recording: immutable once built.
class SmoothedNorth {
 public:
  /// `readings` in non-decreasing time (as recorded). Huber weights come from the forward pass.
  SmoothedNorth(const std::vector<NorthMeasurement>& readings, const NorthSmootherSettings& s = {});
  /// Azimuth of north in the levelled frame (rad, wrapped to (-pi, pi]) and its 1-sigma (rad) at
  /// time t (s), carried from the nearest earlier smoothed state by its drift (before the first
  /// reading: back from the first). Empty when there were no readings.
  [[nodiscard]] std::optional<std::pair<double, double>> at(double t) const;
  [[nodiscard]] std::size_t size() const noexcept { return t_.size(); }

 private:
  NorthSmootherSettings s_;
  std::vector<double> t_;
  std::vector<double> alpha_, bias_;       // smoothed state (alpha unwrapped)
  std::vector<double> p_aa_, p_ab_, p_bb_; // smoothed covariance
};

/// Offline north of the robust source (`--smooth` with `--north robust`): at each query time t
/// the robust window fit (robust_north.hpp) over the readings within half a window either side
/// of t (centred on t, where the causal fit ends at t), from one reading per `bucket` seconds of
/// `readings` (non-decreasing time). `times` non-decreasing; each result is north's azimuth (rad,
/// levelled frame) and its 1-sigma (rad), empty before the first reading. docs/research/north.md,
/// "Smoothing".
[[nodiscard]] std::vector<std::optional<std::pair<double, double>>> centred_robust_north(
    const std::vector<NorthMeasurement>& readings, const std::vector<double>& times,
    const RobustNorthSettings& settings = {});

}  // namespace walkcompass
