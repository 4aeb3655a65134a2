// walkcompass — the compass north source (baseline): the levelled magnetometer averaged over the
// last `compass_average` seconds. Its azimuth is also the raw-compass heading of every step and
// IMT's initial guess.
#pragma once

#include <cstddef>

#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/north_source.hpp"
#include "walkcompass/ring_buffer.hpp"

namespace walkcompass {

/// Magnetometer samples the fixed buffers of the north sources are sized for (Hz): at a faster
/// rate their windows shorten (no allocation per sample).
inline constexpr double kMaxMagnetometerRate = 250.0;

/// Capacity of a buffer holding `seconds` of samples at kMaxMagnetometerRate.
[[nodiscard]] std::size_t magnetometer_capacity(double seconds) noexcept;

/// One levelled magnetometer sample: time (s) and field (µT).
struct LevelSample {
  double t;
  Vec3 level;
};

class CompassNorth final : public NorthFilter {
 public:
  explicit CompassNorth(const GlobalDirectionSettings& settings);
  void update(double t, const Vec3& level_ut) override;
  /// Azimuth (rad) of the averaged field; empty before a sample or with a vertical field.
  [[nodiscard]] std::optional<double> azimuth() const;
  [[nodiscard]] std::optional<NorthEstimate> north(double t) const override;
  void reset() override;

 private:
  double average_s_;   // s
  double sigma_rad_;   // rad
  RingBuffer<LevelSample> samples_;
  Vec3 sum_ = Vec3::Zero();  // µT, the samples' sum
};

}  // namespace walkcompass
