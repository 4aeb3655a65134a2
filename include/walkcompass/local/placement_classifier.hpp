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
  /// (docs/research/constants-local.md). Not used by the frame-free rules.
  double swing_max_up_y = 0.3;
  /// false: nearest centroid on the phone's orientation to gravity, gyroscope and impact
  /// energies (fitted on two walkers' grips; wrong on most re-mounted pocket and swing steps).
  /// true: the frame-free rules below (docs/research/placement.md). Off by default: right on
  /// more steps in every placement and under every pocket and swing mount, but on the shared
  /// sets the steps it now calls swing (phones swung in the hand) get the swing rules' sign
  /// wrong on some walkers, and the heading there gets worse.
  bool frame_free = false;
  // The decision uses only features that a fixed rotation of the phone in its holder leaves
  // unchanged, except the screen's facing, which only tells palm from ear
  // (docs/research/placement.md; thresholds fitted by scripts/fit_placement.py).
  /// rad/s, RMS rotation rate across gravity above which the phone is on a limb (thigh pocket,
  /// swinging hand): a limb pitches at every stride, a hand held in front or the head mostly
  /// turns with the body, about gravity.
  double limb_min_rotation = 0.604;
  /// deg, swing amplitude of the device-frame up vector (2 sqrt(1 - |mean up|)) that a phone with
  /// its screen up must also reach to be on a limb before two heel strikes give the step chord.
  /// Without a gyroscope the frame-free rules hand over to the nearest centroid (the up vector
  /// is then the low-passed accelerometer and does not follow a limb).
  double limb_min_swing_deg = 9.4;
  /// 1 (chord), mean distance between the device-frame up vectors at successive heel strikes
  /// above which the phone is on a limb, whatever its rotation rate; with the screen up it
  /// alone decides (0 = not used): a thigh or a swinging arm is at the other end of its swing
  /// one step later, a hand held in front or the head keeps its orientation (0.15: 8.6 deg; a
  /// back pocket, which rotates little, moves by 11..16 deg, the palm and the ear by 2..6 deg).
  double limb_min_step_chord = 0.15;
  /// 1 (ln), with the screen up: ln(horizontal / vertical acceleration RMS) that the phone must
  /// also exceed for its step chord to count as a limb's (-20 = not used): a thigh carries the
  /// phone along an arc, across gravity more than along it, while a hand held in front follows
  /// the trunk's vertical bounce, which dominates (0: the two equal; docs/research/placement.md,
  /// "A palm that sways").
  double screen_up_limb_min_hv = 0.0;
  /// 1 (ln), on a limb: ln(horizontal / vertical acceleration RMS) + ln(swing amplitude / 2,
  /// rad) above which it swings in the hand rather than sits in a pocket: a swinging hand
  /// travels a wider arc than a thigh and accelerates more across gravity than along it.
  double swing_min_score = -1.288;
  /// 1, |cosine| between the screen normal and up above which a phone off the limbs is in the
  /// palm rather than at the ear (0.5: 60 deg; at the ear the screen faces the cheek, near
  /// vertical; read in the palm it faces up).
  double palm_min_up_z = 0.5;
  /// s, time constant of the short mean of the device-frame up vector that detects a posture
  /// change (frame-free rules only): about one stride, over which a limb's swing returns to
  /// where it was and a change of posture (raising the phone to the ear, putting it away) does
  /// not.
  double posture_window = 1.0;
  /// deg, angle between the short mean up vector and the `window` mean beyond which the phone's
  /// posture has changed and the averages restart from the next sample (frame-free rules only;
  /// 0 = never): a single rotation (a phone raised to the ear) would otherwise read as a limb's
  /// rotation for several windows. A limb swinging +-40 deg moves the one-stride mean by under
  /// 10 deg; a phone raised from the hand to the ear turns by 60..120 deg.
  double posture_change_deg = 30.0;
  /// When not unknown, skip the classifier and use this placement (e.g. from meta.json).
  Placement forced = Placement::unknown;
};

struct PlacementFeatures {
  Vec3 up = Vec3::UnitZ();     ///< mean unit up vector, device frame
  double gyro_rms = 0.0;       ///< rad/s, RMS angular rate
  double accel_rms = 0.0;      ///< m/s^2, RMS of |a| - g
  double peak = 0.0;           ///< m/s^2, mean heel-strike prominence
  double weight = 0.0;         ///< s of data behind the averages
  // Frame-free features (unchanged by any fixed rotation of the device frame;
  // docs/research/placement.md). `up`'s length is one too: 1 for a phone that keeps its
  // orientation to gravity, less the more it wanders (a swinging limb).
  double gyro_vertical_rms = 0.0;  ///< rad/s, RMS of the rotation rate about gravity (yaw)
  double accel_vertical_rms = 0.0;    ///< m/s^2, RMS of the specific force along up, minus g
  double accel_horizontal_rms = 0.0;  ///< m/s^2, RMS of the specific force across up
  /// 1 (chord), mean distance between the device-frame up vectors at successive heel strikes:
  /// a limb (thigh, swinging arm) is at the other end of its swing one step later.
  double step_swing = 0.0;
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
  /// The nearest-centroid rules (PlacementSettings::frame_free false).
  [[nodiscard]] static PlacementDecision decide_mounted(const PlacementFeatures& f,
                                                        const PlacementSettings& s);
  /// The frame-free rules (PlacementSettings::frame_free true).
  [[nodiscard]] static PlacementDecision decide_frame_free(const PlacementFeatures& f,
                                                           const PlacementSettings& s);

 private:
  // Time-weighted sums of the samples since the last exponential step (PlacementSettings::block).
  struct AccelBlock {
    double dt = 0.0;            // s
    Vec3 up = Vec3::Zero();     // s
    double dev2 = 0.0;          // s (m/s^2)^2
    double vert2 = 0.0;         // s (m/s^2)^2, along up, minus g
    double horiz2 = 0.0;        // s (m/s^2)^2, across up
  };
  struct GyroBlock {
    double dt = 0.0;    // s
    double rate2 = 0.0; // s (rad/s)^2
    double vert2 = 0.0; // s (rad/s)^2, about up
  };
  void fold_accel_block() noexcept;
  void fold_gyro_block() noexcept;
  void restart_on_posture_change() noexcept;
  [[nodiscard]] PlacementFeatures folded_features() const noexcept;

  PlacementSettings s_;
  PlacementFeatures f_;
  double last_accel_t_ = -1e300;  // s; -1e300: no sample yet (a negative time is a sample)
  double last_gyro_t_ = -1e300;   // s; -1e300: no sample yet
  double gyro_ms_ = 0.0, accel_ms_ = 0.0, gyro_weight_ = 0.0;
  double gyro_vert_ms_ = 0.0, accel_vert_ms_ = 0.0, accel_horiz_ms_ = 0.0;
  Vec3 last_up_ = Vec3::UnitZ();    // device frame, unit: the latest accelerometer sample's
  Vec3 short_up_ = Vec3::Zero();    // device frame: mean up over `posture_window` (zero: none yet)
  bool restart_gyro_ = false;       // the gyroscope averages start again at the next sample
  Vec3 strike_up_ = Vec3::Zero();   // device frame, unit: up at the previous heel strike
  bool have_strike_up_ = false;
  bool have_gyro_ = false;
  AccelBlock accel_block_;
  GyroBlock gyro_block_;
};

}  // namespace walkcompass
