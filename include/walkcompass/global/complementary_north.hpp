// walkcompass — the complementary north source (baseline): a first-order complementary filter
// of the gyroscope's levelled frame and the compass, time constant `complementary_tau`. Also the
// robust source's north for steps in the palm (GlobalDirectionSettings::palm_complementary).
#pragma once

#include <optional>

#include "walkcompass/global/azimuth_blocks.hpp"
#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/north_source.hpp"

namespace walkcompass {

/// One step of the first-order complementary filter at `alpha` (rad) toward the reading `raw`
/// (rad) after dt (s), time constant tau (s).
[[nodiscard]] double complementary_step(double alpha, double raw, double dt, double tau) noexcept;

class ComplementaryNorth final : public NorthFilter {
 public:
  /// `block_s`: nullopt, one step per sample (the baseline); else one per block of that many
  /// seconds (AzimuthBlocks; the palm's north takes north_block).
  ComplementaryNorth(const GlobalDirectionSettings& settings, std::optional<double> block_s);
  void update(double t, const Vec3& level_ut) override;
  [[nodiscard]] std::optional<NorthEstimate> north(double t) const override;
  void reset() override;

 private:
  double tau_s_;      // s
  double sigma_rad_;  // rad
  AzimuthBlocks blocks_;
  double alpha_ = 0.0;  // rad, north in the levelled frame
};

}  // namespace walkcompass
