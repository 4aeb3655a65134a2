#include "walkcompass/gait/leg_assigner.hpp"

namespace walkcompass {

void LegAssigner::update(std::uint64_t index, double prominence) noexcept {
  // Exponential mean, the newest impact weighted 0.2 (about the last five strikes of the leg).
  double& h = height_[index % 2];
  h = h == 0.0 ? prominence : 0.8 * h + 0.2 * prominence;
}

Leg LegAssigner::leg(std::uint64_t index) const noexcept {
  const std::uint64_t primary = height_[1] > height_[0] ? 1 : 0;
  return index % 2 == primary ? Leg::primary : Leg::secondary;
}

}  // namespace walkcompass
