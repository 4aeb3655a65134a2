// walkcompass — the robust north source (beyond the paper; docs/research/north.md, "Robust window"):
// the window fit of robust_north.hpp, with the tracking loop (tracking_north.hpp) beside it,
// which offers the fit its drift as a candidate and is north until the fit's first reading.
#pragma once

#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/north_source.hpp"
#include "walkcompass/global/robust_north.hpp"
#include "walkcompass/global/tracking_north.hpp"

namespace walkcompass {

class RobustWindowNorth final : public NorthFilter {
 public:
  explicit RobustWindowNorth(const GlobalDirectionSettings& settings);
  void update(double t, const Vec3& level_ut) override;
  [[nodiscard]] std::optional<NorthEstimate> north(double t) const override;
  void reset() override;

 private:
  TrackingNorth tracking_;
  RobustNorth fit_;
};

}  // namespace walkcompass
