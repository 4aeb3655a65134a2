#include "walkcompass/attitude/attitude_filter.hpp"

#include <algorithm>
#include <cmath>

namespace walkcompass {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2

// Rotation by the rotation vector `theta` (rad), as a unit quaternion: (cos h, sin(h)/h theta/2)
// with h = |theta|/2. Per sample the rotation is small (|h| < 0.1 rad up to 20 rad/s at 100 Hz):
// there cos h and sin(h)/h are their Taylor series up to h^8, whose truncation error (< 3e-17)
// is below the rounding of a double, so the quaternion agrees with the sincos form to ~1e-16
// without a square root, a division or sincos (docs/research/speed.md). Larger rotations take the
// exact form.
//
// The exact form is out of line so that the Taylor path inlines into both updates: called, the
// quaternion came back through memory on the attitude's serial dependency chain (~10% of the
// pipeline in a perf profile).
Quat exp_rotation_large(const Vec3& theta, double h2);

inline Quat exp_rotation(const Vec3& theta) {
  const double h2 = 0.25 * theta.squaredNorm();
  if (h2 < 1e-5) {
    // The accelerometer's corrections (gain dt |error| < 6 mrad after the first second) and
    // slow turns (< 0.6 rad/s at 100 Hz): the terms from h^6 on are below 2e-18, far under the
    // rounding of 1 (1.1e-16), and the shorter series takes two multiply-adds off the
    // attitude's serial dependency chain.
    const double c = 1.0 + h2 * (-1.0 / 2 + h2 * (1.0 / 24));
    const double sinc = 1.0 + h2 * (-1.0 / 6 + h2 * (1.0 / 120));
    const double k = 0.5 * sinc;
    return Quat(c, k * theta.x(), k * theta.y(), k * theta.z());
  }
  if (h2 < 0.01) [[likely]] {
    const double c = 1.0 + h2 * (-1.0 / 2 + h2 * (1.0 / 24 + h2 * (-1.0 / 720 + h2 * (1.0 / 40320))));
    const double sinc =
        1.0 + h2 * (-1.0 / 6 + h2 * (1.0 / 120 + h2 * (-1.0 / 5040 + h2 * (1.0 / 362880))));
    const double k = 0.5 * sinc;
    return Quat(c, k * theta.x(), k * theta.y(), k * theta.z());
  }
  return exp_rotation_large(theta, h2);
}

Quat exp_rotation_large(const Vec3& theta, double h2) {
  const double angle = std::sqrt(4.0 * h2);
  return Quat(Eigen::AngleAxisd(angle, theta / angle));
}

// Product of two unit quaternions brought back to unit length. It is unit up to rounding (~1e-16),
// so one Newton step of 1/sqrt (q (3 - |q|^2) / 2) restores it to the same precision as a
// division by the norm, without the square root and the division.
Quat renormalised(const Quat& q) {
  const double k = 1.5 - 0.5 * q.squaredNorm();
  return Quat(k * q.w(), k * q.x(), k * q.y(), k * q.z());
}

// The rotation that takes the measured up onto +z, out of line: inlined, Quat::FromTwoVectors
// (with its SVD for opposite vectors) gave update_accelerometer a ~1 kB stack frame and spills on
// the path every sample takes (docs/research/speed.md).
[[gnu::noinline, gnu::cold]] Quat levelling_rotation(const Vec3& measured_up) {
  return Quat::FromTwoVectors(measured_up, Vec3::UnitZ());
}

}  // namespace

AttitudeFilter::AttitudeFilter(const AttitudeSettings& settings) : s_(settings) {}

void AttitudeFilter::reset() {
  q_ = Quat::Identity();
  bias_.setZero();
  last_rate_.setZero();
  rate2_ = 0.0;
  correction_.setZero();
  have_gyro_ = false;
  initialised_ = false;
  unnormalised_steps_ = 0;
}

void AttitudeFilter::update_gyroscope(double t, const Vec3& rate) {
  if (have_gyro_) {
    const double dt = t - last_gyro_t_;
    if (dt > 0.0 && dt <= s_.max_dt && initialised_) {
      // Trapezoidal rate over the interval; body-frame rates: q <- q * exp(w dt).
      // The accelerometer's pending correction rides on the same rotation (Mahony's usual form):
      // one exponential and one quaternion product per sample pair instead of two.
      const Vec3 w = 0.5 * (rate + last_rate_) - bias_;
      q_ = q_ * exp_rotation(w * dt + correction_);
      if (s_.bias_rate_scale > 0.0) {
        // The rate about a horizontal axis only: a turn about the vertical leaves the tilt alone.
        const double vertical = w.dot(up_in_device());
        const double tilting2 = w.squaredNorm() - vertical * vertical;
        rate2_ += std::min(1.0, dt / s_.bias_rate_time) * (tilting2 - rate2_);
      }
      correction_.setZero();
      // The product of unit quaternions leaves |q| within ~1e-16 of 1, so it is renormalised
      // every few steps only: a Newton step less per sample on the attitude's serial dependency
      // chain (docs/research/speed.md; unit test: |q| stays within 1e-14 of 1).
      if (++unnormalised_steps_ >= kMaxUnnormalisedSteps) {
        q_ = renormalised(q_);
        unnormalised_steps_ = 0;
      }
    }
  }
  last_rate_ = rate;
  last_gyro_t_ = t;
  have_gyro_ = true;
}

Vec3 AttitudeFilter::update_accelerometer(double t, const Vec3& specific_force) {
  const double norm = specific_force.norm();
  if (!(norm > 1e-6)) return up_in_device();
  if (!initialised_) {
    // Level the frame on the first reading; yaw is arbitrary (zero).
    q_ = levelling_rotation(specific_force / norm);
    first_t_ = t;
    last_accel_t_ = t;
    initialised_ = true;
    return up_in_device();
  }
  double dt = t - last_accel_t_;
  last_accel_t_ = t;
  if (!(dt > 0.0)) return up_in_device();
  dt = std::min(dt, s_.max_dt);
  // Mahony: the error is the rotation that brings the predicted up onto the measured one.
  // error = (f / |f|) x predicted up, weighted: readings far from 1 g carry the limb's own
  // acceleration, so trust them less, weight = 1 / (1 + ((|f| - g) / rejection)^2). The
  // normalisation and the weight share one division: weight / |f| = r^2 / (|f| (r^2 + (|f| - g)^2)).
  Vec3 predicted_up = up_in_device();
  const Vec3 error_times_norm = specific_force.cross(predicted_up);
  const double r2 = s_.accel_rejection * s_.accel_rejection;
  const double excess = norm - kGravity;
  const double weight_per_norm = r2 / (norm * (r2 + excess * excess));
  double gain = (t - first_t_ < s_.initial_time) ? s_.initial_gain : s_.gain;
  if (!have_gyro_) gain = std::max(gain, s_.accel_only_gain);  // nothing else to follow
  const Vec3 weighted_error = (weight_per_norm * dt) * error_times_norm;  // rad/s per 1/s gain
  const Vec3 correction = gain * weighted_error;  // rad, rotation vector, device frame
  if (!have_gyro_ || !correction_.isZero(0.0)) {
    // No gyroscope to carry it, or the last correction is still waiting (no gyroscope sample
    // since the previous accelerometer sample: a gap, or a slower gyroscope): apply now.
    q_ = renormalised(q_ * exp_rotation(correction_ + correction));
    correction_.setZero();
    unnormalised_steps_ = 0;
    predicted_up = up_in_device();  // q_ has moved
  } else {
    // Deferred to the next gyroscope step (~1 sample later; the correction is below 6 mrad per
    // sample after the first second, so the delay is far under the filter's 2 s time constant).
    correction_ = correction;
  }
  if (have_gyro_) {
    // Learnt where the phone turns slowly (AttitudeSettings::bias_rate_scale).
    double ki = s_.integral_gain;
    if (s_.bias_rate_scale > 0.0)
      ki /= 1.0 + rate2_ / (s_.bias_rate_scale * s_.bias_rate_scale);
    bias_ -= ki * weighted_error;
    for (int i = 0; i < 3; ++i) bias_[i] = std::clamp(bias_[i], -s_.max_bias, s_.max_bias);
  }
  return predicted_up;
}

}  // namespace walkcompass
