// walkcompass — the phone's attitude from accelerometer and gyroscope: a complementary filter
// (paper section 4.2, "Projection to Horizontal", its ref. [1]; Mahony-style with an integral
// term so a gyroscope bias of up to ~0.1 rad/s is learnt on roll and pitch).
//
// The orientation is kept as a quaternion q that maps device-frame vectors to a "levelled" frame
// whose z axis is up. Its yaw is the gyroscope's integral and drifts: it is a reference frame for
// rotating a few seconds of samples into one frame (paper: gyroscope dead reckoning), not north.
#pragma once

#include "walkcompass/types.hpp"

namespace walkcompass {

struct AttitudeSettings {
  double gain = 0.5;            ///< 1/s, proportional gain of the accelerometer correction
  double integral_gain = 0.02;  ///< 1/s^2, integral gain (gyroscope bias learning)
  double max_bias = 0.2;        ///< rad/s, clamp of the learnt bias per axis
  /// rad/s: the bias is learnt with the weight 1 / (1 + (rms rate / this)^2), rms rate = the
  /// RMS rotation rate about horizontal axes over the last `bias_rate_time`. While the phone
  /// tilts fast (a swinging arm, a thigh) the slow part of the accelerometer error also holds the gyroscope's scale and
  /// axis errors times the rotation and the limb's acceleration: learnt as a bias, they tilt
  /// the attitude (docs/research/north.md, "The tilt of a swinging phone"). 0: learnt at every
  /// rate alike.
  double bias_rate_scale = 0.0;
  double bias_rate_time = 1.0;  ///< s, time constant of that RMS rate (about one stride)
  /// m/s^2: accelerometer readings whose norm differs from 9.81 by more than this correct the
  /// attitude with a reduced weight (heel strikes, arm swing).
  double accel_rejection = 3.0;
  double initial_gain = 5.0;    ///< 1/s, gain used during the first `initial_time`
  double initial_time = 1.0;    ///< s
  double max_dt = 0.2;          ///< s, longer gaps between samples are not integrated
  double accel_only_gain = 3.0; ///< 1/s, gain when there is no gyroscope (degraded mode)
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeSettings& settings = {});

  /// Feed one gyroscope sample (rad/s) at time t (s): integrates the rotation since the last one.
  void update_gyroscope(double t, const Vec3& rate);
  /// Feed one accelerometer sample (m/s^2, gravity included): corrects roll and pitch. With a
  /// gyroscope, the correction rides on the next update_gyroscope() (Mahony's usual form: one
  /// rotation per sample pair), so orientation() shows it one gyroscope sample later; without
  /// one, or when no gyroscope sample came since the last accelerometer sample, it applies at
  /// once. Returns up_in_device() after the update (the streaming core needs it at every sample,
  /// and when the correction is deferred it is the prediction the update has just computed).
  Vec3 update_accelerometer(double t, const Vec3& specific_force);
  void reset();

  [[nodiscard]] bool initialised() const noexcept { return initialised_; }
  /// Device -> levelled frame (z up); unit to within a few 1e-16.
  [[nodiscard]] const Quat& orientation() const noexcept { return q_; }
  /// Unit "up" vector in the device frame (opposite to gravity).
  /// (q^-1 (0, 0, 1), the third row of R(q); inline: asked once per accelerometer sample.)
  [[nodiscard]] Vec3 up_in_device() const noexcept {
    return Vec3(2.0 * (q_.x() * q_.z() - q_.w() * q_.y()), 2.0 * (q_.y() * q_.z() + q_.w() * q_.x()),
                1.0 - 2.0 * (q_.x() * q_.x() + q_.y() * q_.y()));
  }
  [[nodiscard]] const Vec3& gyro_bias() const noexcept { return bias_; }

 private:
  AttitudeSettings s_;
  Quat q_ = Quat::Identity();
  Vec3 bias_ = Vec3::Zero();
  Vec3 last_rate_ = Vec3::Zero();
  double rate2_ = 0.0;  // (rad/s)^2, low-passed squared rotation rate (bias_rate_time)
  // rad, rotation vector (device frame): the last accelerometer correction, applied with the next
  // gyroscope step (update_accelerometer).
  Vec3 correction_ = Vec3::Zero();
  double last_gyro_t_ = 0.0;
  double last_accel_t_ = 0.0;
  double first_t_ = 0.0;
  bool have_gyro_ = false;
  bool initialised_ = false;
  // Gyroscope steps since q_ was last renormalised (update_gyroscope).
  static constexpr int kMaxUnnormalisedSteps = 4;
  int unnormalised_steps_ = 0;
};

}  // namespace walkcompass
