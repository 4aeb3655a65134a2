// walkcompass — one sign decision per walk in the swinging hand (docs/research/local-direction.md,
// "Swing sign"). While the grip does not change the arm swings about an axis fixed in the phone's
// frame, so the walking direction, read in the device frame at the heel strike, keeps its sign
// through every turn: the gyroscope carries the frame, and a walker does not turn 180 deg
// without it seeing so. Each stride's sign evidence is weak; their sum over the walk is not.
//
// Fixed memory: two vectors.
#pragma once

#include "walkcompass/types.hpp"

namespace walkcompass {

/// The per-walk sign decision's settings (LocalDirectionSettings::swing_sign).
struct SwingSignSettings {
  /// steps over which the steps' signed directions are summed (an exponential forgetting with
  /// this time constant, so that a new grip takes over after about 0.7 x that many steps);
  /// 0 = off (the sign vote of the other placements).
  double memory_steps = 40.0;
  /// steps: the per-stride sign of PlacementRule::step_part_weight decides only once its sum
  /// along the axis is a net majority of this many steps (of the memory); until then the whole
  /// covariance's sum does. The stride-frequency part is right for every walker but weak on
  /// some strides, and a walk's first strides decide its sign (docs/research/local-direction.md,
  /// "Swing sign"). 0: that sign alone.
  double min_majority_steps = 5.0;
};

class SwingSign {
 public:
  explicit SwingSign(const SwingSignSettings& s = {});

  /// One step's signed direction (device frame at its heel strike, unit); `whole_agrees`: the
  /// whole covariance signs it the same way (StepDirection::whole_agrees).
  void add(const Vec3& local, bool whole_agrees = true);
  /// `axis` (device frame) signed to agree with the walk's evidence; unchanged while there is none.
  [[nodiscard]] Vec3 orient(const Vec3& axis) const;
  /// The summed evidence (device frame; its norm is about the number of agreeing steps).
  [[nodiscard]] const Vec3& evidence() const noexcept { return sum_; }
  /// A new walk or a new grip: the evidence is forgotten.
  void reset() noexcept { sum_ = whole_ = Vec3::Zero(); }

 private:
  double keep_ = 0.0;  // 1 - 1 / memory_steps, the share of the evidence one step keeps
  double min_majority_ = 0.0;  // steps, SwingSignSettings::min_majority_steps
  Vec3 sum_ = Vec3::Zero();    // the steps' signs
  Vec3 whole_ = Vec3::Zero();  // the same steps signed by the whole covariance
};

}  // namespace walkcompass
