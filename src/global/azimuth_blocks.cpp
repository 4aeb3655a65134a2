// walkcompass — azimuth readings per sample or per block (see global/azimuth_blocks.hpp).
#include "walkcompass/global/azimuth_blocks.hpp"

#include <algorithm>
#include <cmath>

#include "util/fast_math.hpp"

namespace walkcompass {

double AzimuthBlocks::next_block_end(double t) const {
  const double b = block_s_.value_or(0.0);
  if (!(b > 0.0)) return t;
  return (std::floor(t / b) + 1.0) * b;
}

std::optional<AzimuthReading> AzimuthBlocks::add(double t, const Vec3& level) {
  // Azimuths by atan2_fast (a few ulp from std::atan2, a third of its cost).
  if (!started_) {
    started_ = true;
    sum_.setZero();
    last_t_ = t;
    block_end_ = next_block_end(t);
    return AzimuthReading{detail::atan2_fast(level.x(), level.y()), 0.0, true};
  }
  if (!block_s_) {
    const double raw = detail::atan2_fast(level.x(), level.y());
    const double dt = std::clamp(t - last_t_, 0.0, 1.0);
    last_t_ = t;
    return AzimuthReading{raw, dt, false};
  }
  // The azimuth of the block's mean field (docs/research/constants-north.md, "north_block").
  sum_ += level;
  if (t < block_end_) return std::nullopt;
  const double raw = detail::atan2_fast(sum_.x(), sum_.y());
  const double dt = std::clamp(t - last_t_, 0.0, 1.0);
  sum_.setZero();
  last_t_ = t;
  block_end_ = next_block_end(t);
  return AzimuthReading{raw, dt, false};
}

}  // namespace walkcompass
