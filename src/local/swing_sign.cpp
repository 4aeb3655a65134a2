#include "walkcompass/local/swing_sign.hpp"

#include <algorithm>
#include <cmath>

namespace walkcompass {

SwingSign::SwingSign(const SwingSignSettings& s)
    : keep_(1.0 - 1.0 / std::max(s.memory_steps, 1.0)), min_majority_(s.min_majority_steps) {}

void SwingSign::add(const Vec3& local, bool whole_agrees) {
  sum_ = keep_ * sum_ + local;
  whole_ = keep_ * whole_ + (whole_agrees ? local : Vec3(-local));
}

Vec3 SwingSign::orient(const Vec3& axis) const {
  // The steps' own sign once it has a clear majority, else the whole covariance's.
  const double own = sum_.dot(axis);
  const double by = std::abs(own) >= min_majority_ ? own : whole_.dot(axis);
  return by < 0.0 ? Vec3(-axis) : axis;
}

}  // namespace walkcompass
