#include "walkcompass/local/placement_classifier.hpp"

#include <algorithm>
#include <cmath>
#include "util/fast_math.hpp"

namespace walkcompass {
namespace {
constexpr double kGravity = 9.80665;  // m/s^2
}

PlacementClassifier::PlacementClassifier(const PlacementSettings& settings) : s_(settings) {}

void PlacementClassifier::reset() { *this = PlacementClassifier(s_); }

// One exponential step of the `window` average per block of samples (PlacementSettings::block):
// the block's time-weighted mean enters with the gain its duration earns. For a constant input
// this is exactly the per-sample average; otherwise the samples inside a block are weighted
// alike instead of by up to exp(block / window) apart.
void PlacementClassifier::update_accelerometer(double t, const Vec3& specific_force,
                                               const Vec3& up) {
  const double dt = last_accel_t_ < 0.0 ? 0.0 : std::clamp(t - last_accel_t_, 0.0, 0.2);
  last_accel_t_ = t;
  const double dev = specific_force.norm() - kGravity;
  if (f_.weight == 0.0 && accel_block_.dt == 0.0) {
    f_.up = up;
    accel_ms_ = dev * dev;
  }
  accel_block_.dt += dt;
  accel_block_.up += dt * up;
  accel_block_.dev2 += dt * (dev * dev);
  if (accel_block_.dt >= s_.block) fold_accel_block();
}

void PlacementClassifier::update_gyroscope(double t, const Vec3& rate) {
  const double dt = last_gyro_t_ < 0.0 ? 0.0 : std::clamp(t - last_gyro_t_, 0.0, 0.2);
  last_gyro_t_ = t;
  if (!have_gyro_) gyro_ms_ = rate.squaredNorm();
  have_gyro_ = true;
  gyro_block_.dt += dt;
  gyro_block_.rate2 += dt * rate.squaredNorm();
  if (gyro_block_.dt >= s_.block) fold_gyro_block();
}

void PlacementClassifier::fold_accel_block() noexcept {
  const AccelBlock& b = accel_block_;
  if (b.dt > 0.0) {
    const double a = detail::one_minus_exp_neg(b.dt / s_.window);
    f_.up += a * (b.up / b.dt - f_.up);
    accel_ms_ += a * (b.dev2 / b.dt - accel_ms_);
    f_.weight += b.dt;
  }
  accel_block_ = {};
}

void PlacementClassifier::fold_gyro_block() noexcept {
  const GyroBlock& b = gyro_block_;
  if (b.dt > 0.0) {
    const double a = detail::one_minus_exp_neg(b.dt / s_.window);
    gyro_ms_ += a * (b.rate2 / b.dt - gyro_ms_);
    gyro_weight_ += b.dt;
  }
  gyro_block_ = {};
}

PlacementFeatures PlacementClassifier::features() const noexcept {
  // A copy with the open blocks folded in: the features are those of every sample so far.
  PlacementClassifier c = *this;
  c.fold_accel_block();
  c.fold_gyro_block();
  PlacementFeatures f = c.f_;
  f.accel_rms = std::sqrt(c.accel_ms_);
  f.gyro_rms = c.have_gyro_ ? std::sqrt(c.gyro_ms_) : 0.0;
  return f;
}

void PlacementClassifier::update_heel_strike(double prominence) {
  f_.peak = f_.peak == 0.0 ? prominence : 0.8 * f_.peak + 0.2 * prominence;
}

PlacementDecision PlacementClassifier::decide() const {
  if (s_.forced != Placement::unknown) return {s_.forced, 1.0};
  const PlacementFeatures f = features();
  if (f.weight < 0.5 * s_.window) return {};
  return decide(f, s_);
}

PlacementDecision PlacementClassifier::decide(const PlacementFeatures& f,
                                              const PlacementSettings& s) {
  // Nearest centroid in a normalised feature space: |up_z| (screen facing up: palm), |up_y| (phone
  // upright: pocket, ear), ln(gyroscope RMS) (limb rotation: swing > pocket > ear > palm) and
  // ln(acceleration RMS / heel-strike peak) (how much of the motion is impact). Centroids and the
  // pooled within-class spread were measured on motion-capture traces (fit and check:
  // docs/research/constants-local.md). Without a gyroscope the rotation feature is left out.
  struct Centroid {
    Placement placement;
    double f[4];
  };
  static constexpr Centroid kCentroids[] = {
      {Placement::palm, {0.995, 0.055, -0.686, -0.570}},
      {Placement::pocket, {0.270, 0.927, 0.227, -0.336}},
      {Placement::swing, {0.183, 0.639, 0.525, -0.713}},
      {Placement::ear, {0.348, 0.750, -0.417, -0.679}},
  };
  static constexpr double kSpread[4] = {0.099, 0.141, 0.183, 0.130};
  const Vec3 up = f.up.normalized();
  const bool have_gyro = f.gyro_rms > 0.0;
  const double x[4] = {std::abs(up.z()), std::abs(up.y()),
                       std::log(std::max(f.gyro_rms, 0.05)),
                       std::log(std::max(f.accel_rms, 0.05)) - std::log(std::max(f.peak, 0.05))};
  double best = 1e300, second = 1e300;
  Placement placement = Placement::unknown;
  for (const auto& c : kCentroids) {
    // A phone swinging in a hanging hand hangs top edge down or level; one with its top edge
    // well up is at the ear, in a pocket or held up (the features above take |up_y|, which
    // cannot tell; docs/research/local-direction.md, "Placement classifier").
    if (c.placement == Placement::swing && up.y() > s.swing_max_up_y) continue;
    double d2 = 0.0;
    for (int i = 0; i < 4; ++i) {
      if (i == 2 && !have_gyro) continue;
      const double z = (x[i] - c.f[i]) / kSpread[i];
      d2 += z * z;
    }
    const double d = std::sqrt(d2);
    if (d < best) {
      second = best;
      best = d;
      placement = c.placement;
    } else if (d < second) {
      second = d;
    }
  }
  // Confidence from the margin to the runner-up (in spreads): 0.5 spreads -> 0.5.
  const double confidence = 1.0 - std::exp(-(second - best) * std::log(2.0) / 0.5);
  return {placement, confidence};
}

}  // namespace walkcompass
