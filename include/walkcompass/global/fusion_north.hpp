// walkcompass — the fusion north source (paper section 4.3): a Kalman filter on (north's
// azimuth, its drift) in the levelled frame (heading_kalman.hpp), updated by the quasi-static
// compass readings of field_window.hpp, each weighted down by its unsteadiness and by how far
// its magnitude and dip are from the reference, and rejected beyond hard limits.
#pragma once

#include <optional>

#include "walkcompass/global/field_window.hpp"
#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/heading_kalman.hpp"
#include "walkcompass/global/north_source.hpp"

namespace walkcompass {

class FusionNorth final : public KalmanNorth {
 public:
  explicit FusionNorth(const GlobalDirectionSettings& settings);
  void update(double t, const Vec3& level_ut) override;
  void reset() override;
  [[nodiscard]] const FieldWindow& field_window() const noexcept { return window_; }

 private:
  void accept(const FieldReading& r);
  // The variance factor of a reading (>= 1), from its RMS and its offsets from the reference;
  // empty: rejected.
  [[nodiscard]] std::optional<double> weight_factor(const FieldReading& r) const;

  GlobalDirectionSettings s_;
  FieldWindow window_;
};

}  // namespace walkcompass
