// walkcompass — RTS smoothing of north (see global/smoother.hpp and docs/research/north.md "Smoothing").
#include "walkcompass/global/smoother.hpp"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "util/fast_math.hpp"

namespace walkcompass {
namespace {

using detail::wrap_pi;

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;

Mat2 transition(double dt) {
  Mat2 F;
  F << 1.0, dt, 0.0, 1.0;
  return F;
}

Mat2 process_noise(double dt, double qa, double qb) {
  Mat2 Q;
  Q << qa * dt + qb * dt * dt * dt / 3.0, qb * dt * dt / 2.0, qb * dt * dt / 2.0, qb * dt;
  return Q;
}

}  // namespace

NorthSmootherSettings NorthSmootherSettings::from(const GlobalDirectionSettings& g) {
  NorthSmootherSettings s;
  s.north_noise = g.north_noise;
  s.yaw_bias_noise = g.yaw_bias_noise;
  s.initial_bias_sigma = g.initial_bias_sigma;
  s.huber_k = g.huber_k;
  return s;
}

SmoothedNorth::SmoothedNorth(const std::vector<NorthMeasurement>& readings,
                             const NorthSmootherSettings& s)
    : s_(s) {
  const std::size_t n = readings.size();
  if (n == 0) return;
  const double qa = s.north_noise * s.north_noise, qb = s.yaw_bias_noise * s.yaw_bias_noise;
  // Forward pass (alpha kept unwrapped: each reading is unwrapped next to the prediction).
  std::vector<Vec2> xp(n), xf(n);
  std::vector<Mat2> Pp(n), Pf(n);
  std::vector<double> dts(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const NorthMeasurement& m = readings[k];
    if (k == 0) {
      xp[0] = Vec2(m.azimuth_rad, 0.0);
      Pp[0] << m.variance_rad2 * 1e6, 0.0, 0.0, s.initial_bias_sigma * s.initial_bias_sigma;
    } else {
      const double dt = std::max(m.t - readings[k - 1].t, 0.0);
      dts[k] = dt;
      const Mat2 F = transition(dt);
      xp[k] = F * xf[k - 1];
      Pp[k] = F * Pf[k - 1] * F.transpose() + process_noise(dt, qa, qb);
    }
    const double nu = wrap_pi(m.azimuth_rad - xp[k](0));
    double R = std::max(m.variance_rad2, 1e-12);
    const double r = std::abs(nu) / std::sqrt(Pp[k](0, 0) + R);
    if (k > 0 && r > s.huber_k) R *= r / s.huber_k;  // Huber: weight k/r
    const double S = Pp[k](0, 0) + R;
    const Vec2 K = Pp[k].col(0) / S;
    xf[k] = xp[k] + K * nu;
    Mat2 IKH = Mat2::Identity();
    IKH(0, 0) -= K(0);
    IKH(1, 0) -= K(1);
    Pf[k] = IKH * Pp[k];
    Pf[k] = 0.5 * (Pf[k] + Pf[k].transpose());
  }
  // Backward pass.
  std::vector<Vec2> xs(n);
  std::vector<Mat2> Ps(n);
  xs[n - 1] = xf[n - 1];
  Ps[n - 1] = Pf[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) {
    const Mat2 F = transition(dts[k + 1]);
    const Mat2 C = Pf[k] * F.transpose() * Pp[k + 1].inverse();
    xs[k] = xf[k] + C * (xs[k + 1] - xp[k + 1]);
    Ps[k] = Pf[k] + C * (Ps[k + 1] - Pp[k + 1]) * C.transpose();
    Ps[k] = 0.5 * (Ps[k] + Ps[k].transpose());
  }
  t_.resize(n);
  alpha_.resize(n);
  bias_.resize(n);
  p_aa_.resize(n);
  p_ab_.resize(n);
  p_bb_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    t_[k] = readings[k].t;
    alpha_[k] = xs[k](0);
    bias_[k] = xs[k](1);
    p_aa_[k] = Ps[k](0, 0);
    p_ab_[k] = Ps[k](0, 1);
    p_bb_[k] = Ps[k](1, 1);
  }
}

std::optional<std::pair<double, double>> SmoothedNorth::at(double t) const {
  if (t_.empty()) return std::nullopt;
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
  const double dt = t - t_[k];  // negative before the first reading
  const double adt = std::abs(dt);
  const double qa = s_.north_noise * s_.north_noise, qb = s_.yaw_bias_noise * s_.yaw_bias_noise;
  Mat2 P;
  P << p_aa_[k], p_ab_[k], p_ab_[k], p_bb_[k];
  const Mat2 F = transition(dt);
  P = F * P * F.transpose() + process_noise(adt, qa, qb);
  return std::pair{wrap_pi(alpha_[k] + bias_[k] * dt), std::sqrt(std::max(P(0, 0), 0.0))};
}

std::vector<std::optional<std::pair<double, double>>> centred_robust_north(
    const std::vector<NorthMeasurement>& readings, const std::vector<double>& times,
    const RobustNorthSettings& settings) {
  std::vector<std::optional<std::pair<double, double>>> out(times.size());
  // The causal fit, fed until half a window past each query time, evaluated back at that time:
  // its window is then the one centred on it.
  RobustNorth fit(settings);
  const double half = 0.5 * settings.window;
  std::size_t r = 0;
  double last = -1e300;
  for (std::size_t i = 0; i < times.size(); ++i) {
    while (r < readings.size() && readings[r].t <= times[i] + half) {
      if (readings[r].t >= last + settings.bucket - 1e-6) {  // one reading per bucket
        fit.add_reading(readings[r].t, readings[r].azimuth_rad, fit.ready() ? fit.drift() : 0.0,
                        readings[r].field_spread_ut);
        last = readings[r].t;
      }
      ++r;
    }
    if (const auto a = fit.azimuth(times[i])) out[i] = std::pair{*a, fit.sigma()};
  }
  return out;
}

}  // namespace walkcompass
