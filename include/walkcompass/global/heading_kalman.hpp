// walkcompass — the Kalman filter of the fusion and IMT north sources (paper section 4.3): state
// x = (alpha, b), north's azimuth in the levelled frame (rad) and its drift (rad/s, the frame's
// unobserved yaw bias), alpha' = b; azimuth measurements with a Huber down-weighting.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/north_source.hpp"

namespace walkcompass {

class HeadingKalman {
 public:
  /// Its tunables: settings' north_noise, yaw_bias_noise, initial_bias_sigma and huber_k.
  explicit HeadingKalman(const GlobalDirectionSettings& settings)
      : north_noise_(settings.north_noise),
        yaw_bias_noise_(settings.yaw_bias_noise),
        initial_bias_sigma_(settings.initial_bias_sigma),
        huber_k_(settings.huber_k) {}

  [[nodiscard]] bool initialised() const noexcept { return init_; }
  /// Starts at azimuth z (rad) with 1-sigma `sigma` (rad), drift 0 +- initial_bias_sigma.
  void start(double t, double z, double sigma);
  /// Propagates to time `to` (s; at most 5 s at once: a long gap does not blow up P).
  void predict(double to);
  /// Robust (Huber) update with an azimuth z (rad) of variance R (rad^2). Returns the weight.
  double update(double z, double R);
  /// Starts at z if not yet started, else predicts to t and updates (an IMT fix).
  void fix(double t, double z, double R);
  /// Clamps the drift to +-max (rad/s).
  void clamp_drift(double max);
  /// North propagated to t (s), the state unchanged; empty before start().
  [[nodiscard]] std::optional<NorthEstimate> north(double t) const;
  void reset() { init_ = false; t_ = 0.0; x_.setZero(); P_.setZero(); }

 private:
  static void propagate(Eigen::Vector2d& x, Eigen::Matrix2d& P, double dt, double qa, double qb);
  [[nodiscard]] double qa() const { return north_noise_ * north_noise_; }
  [[nodiscard]] double qb() const { return yaw_bias_noise_ * yaw_bias_noise_; }

  double north_noise_;         // rad/sqrt(s)
  double yaw_bias_noise_;      // rad/s/sqrt(s)
  double initial_bias_sigma_;  // rad/s
  double huber_k_;             // normalised innovation
  bool init_ = false;
  double t_ = 0.0;  // s, time of the state
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Zero();
};

/// The part the fusion and IMT sources share: the filter, the time of the last fix and the
/// recording of the readings each accepts.
class KalmanNorth : public NorthFilter {
 public:
  explicit KalmanNorth(const GlobalDirectionSettings& settings) : kf_(settings) {}
  [[nodiscard]] std::optional<NorthEstimate> north(double t) const override { return kf_.north(t); }
  [[nodiscard]] std::optional<double> fix_age_s(double t) const override;
  [[nodiscard]] bool records_own_readings() const noexcept override { return true; }
  void record_to(std::vector<NorthMeasurement>* sink) override { sink_ = sink; }

 protected:
  /// Appends a reading (azimuth z, rad; variance, rad^2) to the sink, if any.
  void record(double t, double z, double variance) const;
  void reset_kalman();

  HeadingKalman kf_;
  std::optional<double> last_fix_t_;  // s

 private:
  std::vector<NorthMeasurement>* sink_ = nullptr;
};

}  // namespace walkcompass
