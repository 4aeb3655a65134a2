// walkcompass — the azimuth readings the complementary and tracking north sources step on: one
// per magnetometer sample, or one per block of samples (the azimuth of their mean levelled
// field: one atan2 per block instead of per sample, docs/research/speed.md).
#pragma once

#include <optional>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// One reading: the azimuth (rad, atan2(x, y) in the levelled frame) and the time since the
/// previous reading (s, clamped to [0, 1]); `first`: the trace's first sample (dt 0), which
/// starts a filter at its azimuth.
struct AzimuthReading {
  double azimuth_rad;
  double dt_s;
  bool first;
};

class AzimuthBlocks {
 public:
  /// `block_s` (s): blocks end on a fixed time grid of this period (so that which samples
  /// share a block does not depend on where the trace starts; 0 = each sample a block);
  /// nullopt: each sample's own azimuth, no sum.
  explicit AzimuthBlocks(std::optional<double> block_s) : block_s_(block_s) {}
  /// One levelled sample (µT) at t (s); a reading when it starts the trace or closes a block.
  [[nodiscard]] std::optional<AzimuthReading> add(double t, const Vec3& level_ut);
  [[nodiscard]] bool started() const noexcept { return started_; }
  void reset() { started_ = false; sum_.setZero(); }

 private:
  // End of the block after time t (s); with blocks of 0, t itself.
  [[nodiscard]] double next_block_end(double t) const;

  std::optional<double> block_s_;
  bool started_ = false;
  Vec3 sum_ = Vec3::Zero();  // µT, levelled field summed since the last reading
  double last_t_ = 0.0;      // s, time of the last reading
  double block_end_ = 0.0;   // s, the next reading at the first sample from then on
};

}  // namespace walkcompass
