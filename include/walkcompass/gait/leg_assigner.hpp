// walkcompass — which leg a heel strike belongs to (paper section 4.1): the phone rides on one
// limb, whose impacts are the larger, so the primary leg is the parity of the heel-strike index
// whose impacts are larger on average.
#pragma once

#include <cstdint>

#include "walkcompass/types.hpp"

namespace walkcompass {

class LegAssigner {
 public:
  /// One heel strike: its index since the last reset (parity = leg alternation) and its
  /// prominence (m/s^2).
  void update(std::uint64_t index, double prominence) noexcept;
  /// The leg of heel strike `index`, from the impacts seen so far (even parity until the odd
  /// one is larger).
  [[nodiscard]] Leg leg(std::uint64_t index) const noexcept;
  void reset() noexcept { *this = LegAssigner{}; }

 private:
  // m/s^2, exponential mean of each parity's prominences (0: none yet).
  double height_[2] = {0.0, 0.0};
};

}  // namespace walkcompass
