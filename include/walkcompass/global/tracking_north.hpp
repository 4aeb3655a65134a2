// walkcompass — the tracking north source (beyond the paper; docs/research/north.md, "Drift tracking"):
// north in the levelled frame drifts at the gyroscope's residual bias about gravity
// (unobservable to the attitude filter's accelerometer correction; iOS gyroscopes are not
// bias-corrected). A first-order complementary filter lags such a ramp by bias x tau; this one,
// a type-2 loop (critically damped, natural frequency 1 / tracking_time), learns the drift and
// follows it without lag. One step per block of north_block seconds (AzimuthBlocks).
#pragma once

#include "walkcompass/global/azimuth_blocks.hpp"
#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/north_source.hpp"

namespace walkcompass {

class TrackingNorth final : public NorthFilter {
 public:
  explicit TrackingNorth(const GlobalDirectionSettings& settings);
  void update(double t, const Vec3& level_ut) override;
  [[nodiscard]] std::optional<NorthEstimate> north(double t) const override;
  void reset() override;
  [[nodiscard]] bool started() const noexcept { return blocks_.started(); }
  [[nodiscard]] double drift() const noexcept { return drift_; }  ///< rad/s

 private:
  void track(double raw, double dt);

  double time_s_;        // s, 1 / natural frequency
  double max_drift_;     // rad/s
  double sigma_rad_;     // rad
  AzimuthBlocks blocks_;
  double alpha_ = 0.0;  // rad, north in the levelled frame
  double drift_ = 0.0;  // rad/s, its drift
};

}  // namespace walkcompass
