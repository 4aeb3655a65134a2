// walkcompass — the heading Kalman filter (see global/heading_kalman.hpp).
#include "walkcompass/global/heading_kalman.hpp"

#include <algorithm>
#include <cmath>

#include "util/fast_math.hpp"

namespace walkcompass {

using detail::wrap_pi;

void HeadingKalman::propagate(Eigen::Vector2d& x, Eigen::Matrix2d& P, double dt, double qa, double qb) {
  if (dt <= 0.0) return;
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d Q;
  Q << qa * dt + qb * dt * dt * dt / 3.0, qb * dt * dt / 2.0, qb * dt * dt / 2.0, qb * dt;
  x = F * x;
  x(0) = wrap_pi(x(0));
  P = F * P * F.transpose() + Q;
}

void HeadingKalman::start(double t, double z, double sigma) {
  init_ = true;
  t_ = t;
  x_ = Eigen::Vector2d(z, 0.0);
  P_.setZero();
  P_(0, 0) = sigma * sigma;
  P_(1, 1) = initial_bias_sigma_ * initial_bias_sigma_;
}

void HeadingKalman::predict(double to) {
  if (!init_) return;
  propagate(x_, P_, std::min(to - t_, 5.0), qa(), qb());
  if (to > t_) t_ = to;
}

double HeadingKalman::update(double z, double R) {
  const double huber_k = huber_k_;
  const double nu = wrap_pi(z - x_(0));
  double S = P_(0, 0) + R;
  const double r = std::abs(nu) / std::sqrt(S);
  double w = 1.0;
  if (r > huber_k) {
    w = huber_k / r;
    S = P_(0, 0) + R / w;
  }
  const Eigen::Vector2d K = P_.col(0) / S;
  x_ += K * nu;
  x_(0) = wrap_pi(x_(0));
  Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity();
  I_KH(0, 0) -= K(0);
  I_KH(1, 0) -= K(1);
  P_ = I_KH * P_;
  P_ = 0.5 * (P_ + P_.transpose());
  return w;
}

void HeadingKalman::fix(double t, double z, double R) {
  if (!init_) {
    start(t, z, std::sqrt(R));
  } else {
    predict(t);
    update(z, R);
  }
}

void HeadingKalman::clamp_drift(double max) { x_(1) = std::clamp(x_(1), -max, max); }

std::optional<NorthEstimate> HeadingKalman::north(double t) const {
  if (!init_) return std::nullopt;
  Eigen::Vector2d x = x_;
  Eigen::Matrix2d P = P_;
  propagate(x, P, std::min(t - t_, 5.0), qa(), qb());
  return NorthEstimate{wrap_pi(x(0)), std::sqrt(std::max(P(0, 0), 0.0))};
}

std::optional<double> KalmanNorth::fix_age_s(double t) const {
  if (!last_fix_t_) return std::nullopt;
  return std::max(0.0, t - *last_fix_t_);
}

void KalmanNorth::record(double t, double z, double variance) const {
  if (sink_) sink_->push_back(NorthMeasurement{t, z, variance, 0.0});
}

void KalmanNorth::reset_kalman() {
  kf_.reset();
  last_fix_t_.reset();
}

}  // namespace walkcompass
