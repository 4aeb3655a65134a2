#include "walkcompass/local/placement_classifier.hpp"

#include <algorithm>
#include <cmath>
#include "util/fast_math.hpp"

namespace walkcompass {
namespace {
constexpr double kGravity = 9.80665;  // m/s^2
constexpr double kPi = 3.14159265358979323846;
// ln units, the distance from a threshold at which the confidence is 0.75: about one
// within-placement spread of the features (docs/research/placement.md).
constexpr double kMarginScale = 0.25;
// 1 (cosine) per ln unit: the screen's facing is compared in cosines, 0.25 of one ~ 15 deg.
constexpr double kUpZScale = 1.0;
}

PlacementClassifier::PlacementClassifier(const PlacementSettings& settings) : s_(settings) {}

void PlacementClassifier::reset() { *this = PlacementClassifier(s_); }

// One exponential step of the `window` average per block of samples (PlacementSettings::block):
// the block's time-weighted mean enters with the gain its duration earns. For a constant input
// this is exactly the per-sample average; otherwise the samples inside a block are weighted
// alike instead of by up to exp(block / window) apart.
void PlacementClassifier::update_accelerometer(double t, const Vec3& specific_force,
                                               const Vec3& up) {
  const double dt = last_accel_t_ <= -1e300 ? 0.0 : std::clamp(t - last_accel_t_, 0.0, 0.2);
  last_accel_t_ = t;
  const double dev = specific_force.norm() - kGravity;
  const double along = specific_force.dot(up);
  const double vert = along - kGravity;
  const double horiz2 = std::max(specific_force.squaredNorm() - along * along, 0.0);
  last_up_ = up;
  if (f_.weight == 0.0 && accel_block_.dt == 0.0) {
    f_.up = up;
    accel_ms_ = dev * dev;
    accel_vert_ms_ = vert * vert;
    accel_horiz_ms_ = horiz2;
  }
  accel_block_.dt += dt;
  accel_block_.up += dt * up;
  accel_block_.dev2 += dt * (dev * dev);
  accel_block_.vert2 += dt * (vert * vert);
  accel_block_.horiz2 += dt * horiz2;
  if (accel_block_.dt >= s_.block) fold_accel_block();
}

void PlacementClassifier::update_gyroscope(double t, const Vec3& rate) {
  const double dt = last_gyro_t_ <= -1e300 ? 0.0 : std::clamp(t - last_gyro_t_, 0.0, 0.2);
  last_gyro_t_ = t;
  const double yaw = rate.dot(last_up_);
  if (!have_gyro_ || restart_gyro_) {
    restart_gyro_ = false;
    gyro_ms_ = rate.squaredNorm();
    gyro_vert_ms_ = yaw * yaw;
  }
  have_gyro_ = true;
  gyro_block_.dt += dt;
  gyro_block_.rate2 += dt * rate.squaredNorm();
  gyro_block_.vert2 += dt * (yaw * yaw);
  if (gyro_block_.dt >= s_.block) fold_gyro_block();
}

void PlacementClassifier::fold_accel_block() noexcept {
  const AccelBlock& b = accel_block_;
  if (b.dt > 0.0) {
    const double a = detail::one_minus_exp_neg(b.dt / s_.window);
    f_.up += a * (b.up / b.dt - f_.up);
    accel_ms_ += a * (b.dev2 / b.dt - accel_ms_);
    accel_vert_ms_ += a * (b.vert2 / b.dt - accel_vert_ms_);
    accel_horiz_ms_ += a * (b.horiz2 / b.dt - accel_horiz_ms_);
    f_.weight += b.dt;
  }
  if (b.dt > 0.0 && s_.frame_free && s_.posture_change_deg > 0.0) {
    const Vec3 block_up = b.up / b.dt;
    if (short_up_.isZero()) {
      short_up_ = block_up;
    } else {
      short_up_ += detail::one_minus_exp_neg(b.dt / s_.posture_window) * (block_up - short_up_);
    }
    restart_on_posture_change();
  }
  accel_block_ = {};
}

// A posture change (docs/research/placement.md, "Current result"): when the one-stride mean
// of up has left the window mean by more than `posture_change_deg`, the averages restart from the
// next sample, so that the rotation of the change does not read as a limb's for the windows
// after it. decide() answers unknown until half a window of the new posture is in.
void PlacementClassifier::restart_on_posture_change() noexcept {
  const double n = f_.up.norm() * short_up_.norm();
  if (n <= 0.0) return;
  const double cos_limit = std::cos(s_.posture_change_deg * kPi / 180.0);
  if (f_.up.dot(short_up_) >= cos_limit * n) return;
  f_.weight = 0.0;  // update_accelerometer takes the next sample as the new averages
  f_.step_swing = 0.0;
  have_strike_up_ = false;
  gyro_weight_ = 0.0;
  restart_gyro_ = true;
  gyro_block_ = {};
}

void PlacementClassifier::fold_gyro_block() noexcept {
  const GyroBlock& b = gyro_block_;
  if (b.dt > 0.0) {
    const double a = detail::one_minus_exp_neg(b.dt / s_.window);
    gyro_ms_ += a * (b.rate2 / b.dt - gyro_ms_);
    gyro_vert_ms_ += a * (b.vert2 / b.dt - gyro_vert_ms_);
    gyro_weight_ += b.dt;
  }
  gyro_block_ = {};
}

PlacementFeatures PlacementClassifier::features() const noexcept {
  // A copy with the open blocks folded in: the features are those of every sample so far.
  PlacementClassifier c = *this;
  c.fold_accel_block();
  c.fold_gyro_block();
  return c.folded_features();
}

// The features of the samples folded in so far (the open blocks left out).
PlacementFeatures PlacementClassifier::folded_features() const noexcept {
  PlacementFeatures f = f_;
  f.accel_rms = std::sqrt(accel_ms_);
  f.gyro_rms = have_gyro_ ? std::sqrt(gyro_ms_) : 0.0;
  f.gyro_vertical_rms = have_gyro_ ? std::sqrt(gyro_vert_ms_) : 0.0;
  f.accel_vertical_rms = std::sqrt(accel_vert_ms_);
  f.accel_horizontal_rms = std::sqrt(accel_horiz_ms_);
  return f;
}

void PlacementClassifier::update_heel_strike(double prominence) {
  f_.peak = f_.peak == 0.0 ? prominence : 0.8 * f_.peak + 0.2 * prominence;
  // The same 5-strike average for the swing between successive strikes.
  if (have_strike_up_) {
    const double chord = (last_up_ - strike_up_).norm();
    f_.step_swing = f_.step_swing == 0.0 ? chord : 0.8 * f_.step_swing + 0.2 * chord;
  }
  strike_up_ = last_up_;
  have_strike_up_ = true;
}

PlacementDecision PlacementClassifier::decide() const {
  if (s_.forced != Placement::unknown) return {s_.forced, 1.0};
  const PlacementFeatures f = features();
  if (f.weight < 0.5 * s_.window) return {};
  return decide(f, s_);
}

PlacementDecision PlacementClassifier::decide(const PlacementFeatures& f,
                                              const PlacementSettings& s) {
  return s.frame_free ? decide_frame_free(f, s) : decide_mounted(f, s);
}

PlacementDecision PlacementClassifier::decide_mounted(const PlacementFeatures& f,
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

PlacementDecision PlacementClassifier::decide_frame_free(const PlacementFeatures& f,
                                                         const PlacementSettings& s) {
  // Three stages (docs/research/placement.md): on a limb or not (rotation across gravity, the
  // up vector's chord between heel strikes); on a limb, swinging hand or pocket; off the limbs,
  // palm or ear by the screen's facing. Every feature but the last is unchanged by a fixed
  // rotation of the device frame. Confidence from the deciding stage's margin.
  // Without a gyroscope the attitude's up vector is the low-passed accelerometer and does not
  // follow a limb's swing (oxford-steps: a swinging arm's and a pocket's amplitude 6 deg, as in
  // the palm), so these rules cannot see a limb: the nearest-centroid rules decide.
  if (f.gyro_rms <= 0.0) return decide_mounted(f, s);
  const double up_len = std::max(f.up.norm(), 1e-9);
  const double wander = std::max(1.0 - up_len, 1e-4);     // 1 - |mean up|
  const double swing_rad = 2.0 * std::sqrt(wander);       // rad, the up vector's swing amplitude
  const double up_z = std::abs(f.up.z()) / up_len;
  const bool screen_up = up_z > s.palm_min_up_z;
  // ln(1 - |mean up|) against its value at the threshold amplitude: 1 - |mean up| = (a / 2)^2.
  const double t = 0.5 * s.limb_min_swing_deg * kPi / 180.0;
  const double wander_margin = std::log(wander) - std::log(t * t);
  // ln(horizontal / vertical acceleration RMS): a limb's arc against the trunk's bounce.
  const double hv = std::log(std::max(f.accel_horizontal_rms, 0.05) /
                             std::max(f.accel_vertical_rms, 0.05));
  const double across = std::sqrt(
      std::max(f.gyro_rms * f.gyro_rms - f.gyro_vertical_rms * f.gyro_vertical_rms, 0.0));
  // ln units, > 0: on a limb.
  double limb_margin = std::log(std::max(across, 0.05)) - std::log(s.limb_min_rotation);
  // A phone with its screen up that rotates like a limb but does not swing like one is a hand
  // held in front turning with the body (the palm's re-mounts keep the screen up).
  if (screen_up) limb_margin = std::min(limb_margin, wander_margin);
  // A limb is at the other end of its swing one heel strike later, whatever its rotation rate
  // (a back pocket rotates little). With the screen up this alone decides: a hand held in front
  // that tilts as the walk starts or the arm settles wanders like a thigh over the window but
  // not from one step to the next.
  if (s.limb_min_step_chord > 0.0 && f.step_swing > 0.0) {
    double chord_margin = std::log(f.step_swing) - std::log(s.limb_min_step_chord);
    // With the screen up, a palm that sways with the stride has a limb's chord too; it is told
    // by its acceleration, which follows the trunk's vertical bounce rather than an arc.
    if (screen_up) chord_margin = std::min(chord_margin, hv - s.screen_up_limb_min_hv);
    limb_margin = screen_up ? chord_margin : std::max(limb_margin, chord_margin);
  }
  Placement placement = Placement::unknown;
  double margin = 0.0;
  if (limb_margin > 0.0) {
    const double score = hv + std::log(0.5 * swing_rad);
    placement = score > s.swing_min_score ? Placement::swing : Placement::pocket;
    margin = std::min(limb_margin, std::abs(score - s.swing_min_score));
  } else {
    placement = screen_up ? Placement::palm : Placement::ear;
    margin = std::min(-limb_margin, std::abs(up_z - s.palm_min_up_z) / kUpZScale);
  }
  // 0.5 at a threshold (a coin toss between two), 0.75 a quarter of a ln unit away.
  const double confidence = 1.0 - 0.5 * std::exp(-margin * std::log(2.0) / kMarginScale);
  return {placement, confidence};
}

}  // namespace walkcompass
