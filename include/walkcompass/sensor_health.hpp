// walkcompass — sensor health in the streaming core: readings a walking body cannot produce
// (docs/bad-input.md, "Sensor health"). Per sample, no allocation, no I/O.
#pragma once

#include <cstddef>
#include <cstdint>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// Values and their reasons: docs/research/constants-local.md, "Sensor health".
struct HealthSettings {
  /// m/s^2, an accelerometer sample whose magnitude is beyond this is not a walking body's (8 g:
  /// heel strikes at a phone reach 3-5 g): it is replaced by the last plausible sample.
  double max_body_accel = 78.4532;
  /// samples, a run of at least this many equal readings of one axis at a full-scale value
  /// (2, 4, 8 or 16 g) is the sensor clipping at its range
  int saturation_run = 3;
  /// 1, a clipped reading lies this fraction of full scale below it (calibration, last bit)
  double saturation_margin = 0.05;
  /// deg, a step whose heading sigma (or local sigma without a heading) is above this carries
  /// kStepLowConfidence: a direction a user should not trust
  double low_confidence_sigma_deg = 45.0;
};

/// What the accelerometer health check says about one sample.
enum class AccelVerdict : std::uint8_t {
  ok,
  saturated,    ///< the sensor clips at its range (kept: a clipped walk still has its steps)
  implausible,  ///< beyond a body's acceleration (replaced by the last plausible sample)
};

/// Accelerometer health over a stream: saturation runs and implausible magnitudes, counted.
class AccelerometerHealth {
 public:
  explicit AccelerometerHealth(const HealthSettings& settings = {}) : s_(settings) {}

  /// One sample (m/s^2, gravity included).
  AccelVerdict update(const Vec3& a);
  void reset() { *this = AccelerometerHealth(s_); }

  [[nodiscard]] std::size_t saturated() const noexcept { return saturated_; }
  [[nodiscard]] std::size_t implausible() const noexcept { return implausible_; }

 private:
  HealthSettings s_;
  double last_[3] = {0.0, 0.0, 0.0};
  int run_[3] = {0, 0, 0};  // equal full-scale readings in a row, per axis
  std::size_t saturated_ = 0;
  std::size_t implausible_ = 0;
};

/// True when `v` (m/s^2) is within `margin` (fraction) below a common full-scale range
/// (2, 4, 8 or 16 g) or at most 2% above it.
[[nodiscard]] bool at_full_scale(double v, double margin) noexcept;

}  // namespace walkcompass
