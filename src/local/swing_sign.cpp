#include "walkcompass/local/swing_sign.hpp"

#include <algorithm>

namespace walkcompass {

SwingSign::SwingSign(const SwingSignSettings& s)
    : keep_(1.0 - 1.0 / std::max(s.memory_steps, 1.0)) {}

void SwingSign::add(const Vec3& local) { sum_ = keep_ * sum_ + local; }

Vec3 SwingSign::orient(const Vec3& axis) const {
  return sum_.dot(axis) < 0.0 ? Vec3(-axis) : axis;
}

}  // namespace walkcompass
