// walkcompass — the compass north source (see global/compass_north.hpp).
#include "walkcompass/global/compass_north.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace walkcompass {

std::size_t magnetometer_capacity(double seconds) noexcept {
  return static_cast<std::size_t>(std::ceil(std::max(seconds, 0.0) * kMaxMagnetometerRate)) + 8;
}

CompassNorth::CompassNorth(const GlobalDirectionSettings& settings)
    : average_s_(settings.compass_average),
      sigma_rad_(settings.compass_sigma_deg * (std::numbers::pi / 180.0)),
      samples_(magnetometer_capacity(settings.compass_average)) {}

void CompassNorth::update(double t, const Vec3& level) {
  if (samples_.full()) {  // faster than kMaxMagnetometerRate: the window shortens
    sum_ -= samples_.front().level;
    samples_.pop_front();
  }
  samples_.push_back(LevelSample{t, level});
  sum_ += level;
  while (!samples_.empty() && samples_.front().t < t - average_s_) {
    sum_ -= samples_.front().level;
    samples_.pop_front();
  }
}

std::optional<double> CompassNorth::azimuth() const {
  const Vec3 h(sum_.x(), sum_.y(), 0.0);
  if (samples_.empty() || h.norm() < 1e-9) return std::nullopt;
  return std::atan2(h.x(), h.y());
}

std::optional<NorthEstimate> CompassNorth::north(double /*t*/) const {
  const auto a = azimuth();
  if (!a) return std::nullopt;
  return NorthEstimate{*a, sigma_rad_};
}

void CompassNorth::reset() {
  samples_.clear();
  sum_.setZero();
}

}  // namespace walkcompass
