// walkcompass — where the phone is carried: palm, pocket, swinging hand, ear (paper section
// 4.2.1: "the energy density from acceleration, as well as the magnitude of peaks").
//
// Features are exponentially weighted over `PlacementSettings::window` seconds: the phone's
// orientation to gravity, the gyroscope energy, the acceleration energy and the heel-strike peak
// height. The rules and their thresholds were fitted on motion-capture traces
// (docs/research/constants-local.md; docs/research/local-direction.md, "Placement classifier").
#pragma once

#include "walkcompass/types.hpp"

namespace walkcompass {

/// Placement classifier (paper section 4.2.1).
struct PlacementSettings {
  double window = 4.0;              ///< s, length of the window the features are computed over
  /// s: samples are averaged over blocks this long before they enter the `window` averages (one
  /// exponential step per block instead of per sample: the classifier's per-sample cost fell by
  /// three quarters, docs/research/speed.md). Far below `window`, it changes the averages by less
  /// than block / window; 0 = one step per sample.
  double block = 0.1;
  double min_confidence = 0.5;      ///< 0..1, below this the placement is `unknown`
  /// 1, cosine of the angle between the phone's top edge (+y) and up above which it is not taken
  /// to swing in the hand (0.3: 17 deg above level): a phone swinging in a hanging hand hangs top
  /// edge down or level, at the ear it is up. > 1: no such rule
  /// (docs/research/constants-local.md).
  double swing_max_up_y = 0.3;
  /// When not unknown, skip the classifier and use this placement (e.g. from meta.json).
  Placement forced = Placement::unknown;
};

struct PlacementFeatures {
  Vec3 up = Vec3::UnitZ();     ///< mean unit up vector, device frame
  double gyro_rms = 0.0;       ///< rad/s, RMS angular rate
  double accel_rms = 0.0;      ///< m/s^2, RMS of |a| - g
  double peak = 0.0;           ///< m/s^2, mean heel-strike prominence
  double weight = 0.0;         ///< s of data behind the averages
};

struct PlacementDecision {
  Placement placement = Placement::unknown;
  double confidence = 0.0;  ///< 0..1
};

class PlacementClassifier {
 public:
  explicit PlacementClassifier(const PlacementSettings& settings = {});
  void update_accelerometer(double t, const Vec3& specific_force, const Vec3& up);
  void update_gyroscope(double t, const Vec3& rate);
  void update_heel_strike(double prominence);
  void reset();

  /// The current features, the samples of the block not yet folded in included (the RMS values
  /// are taken from their running mean squares here, not at every sample: the square roots are
  /// needed a few times a second).
  [[nodiscard]] PlacementFeatures features() const noexcept;
  [[nodiscard]] PlacementDecision decide() const;
  /// The rules alone, on given features (for tests and analysis).
  [[nodiscard]] static PlacementDecision decide(const PlacementFeatures& f,
                                                const PlacementSettings& s);

 private:
  // Time-weighted sums of the samples since the last exponential step (PlacementSettings::block).
  struct AccelBlock {
    double dt = 0.0;            // s
    Vec3 up = Vec3::Zero();     // s
    double dev2 = 0.0;          // s (m/s^2)^2
  };
  struct GyroBlock {
    double dt = 0.0;    // s
    double rate2 = 0.0; // s (rad/s)^2
  };
  void fold_accel_block() noexcept;
  void fold_gyro_block() noexcept;

  PlacementSettings s_;
  PlacementFeatures f_;
  double last_accel_t_ = -1.0;
  double last_gyro_t_ = -1.0;
  double gyro_ms_ = 0.0, accel_ms_ = 0.0, gyro_weight_ = 0.0;
  bool have_gyro_ = false;
  AccelBlock accel_block_;
  GyroBlock gyro_block_;
};

}  // namespace walkcompass
