// walkcompass — the IMT north source (see global/imt_north.hpp).
#include "walkcompass/global/imt_north.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "util/fast_math.hpp"

namespace walkcompass {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double azimuth(const Vec3& v) { return std::atan2(v.x(), v.y()); }

}  // namespace

ImtNorth::ImtNorth(const GlobalDirectionSettings& settings, const CompassNorth& compass)
    : KalmanNorth(settings), s_(settings), compass_(&compass) {}

void ImtNorth::update(double t, const Vec3& level) {
  sample(t, level);
  have_sample_ = true;
  last_sample_t_ = t;
}

void ImtNorth::sample(double t, const Vec3& level) {
  const double dt = have_sample_ ? std::clamp(t - last_sample_t_, 0.0, 0.5) : 0.0;
  if (!have_lp_) {
    lp_ = level;
    have_lp_ = true;
  } else {
    const double a = detail::one_minus_exp_neg(2.0 * kPi * s_.imt_lowpass_hz * dt);
    lp_ += a * (level - lp_);
  }
  if (!have_step_ || t - last_triplet_t_ < s_.imt_spacing) return;
  last_triplet_t_ = t;
  if (clean_fix(t)) return;
  triangulate(t);
}

void ImtNorth::triangulate(double t) {
  if (recent_.full()) recent_.pop_front();
  recent_.push_back(imt::ImtSample{t, lp_, position_at(t)});
  while (recent_.size() > 3) recent_.pop_front();
  if (recent_.size() < 3 || recent_.back().t - recent_.front().t > 3.0 * s_.imt_spacing) return;
  const std::array<imt::ImtSample, 3> tri = {recent_[0], recent_[1], recent_[2]};
  imt::ImtSettings is;
  is.step_deg = s_.imt_step_deg;
  is.field_ut = s_.reference_field_ut > 0.0 ? s_.reference_field_ut : lp_.norm();
  is.dip_deg = s_.reference_field_ut > 0.0
                   ? s_.reference_dip_deg
                   : std::atan2(-lp_.z(), std::hypot(lp_.x(), lp_.y())) / kDeg;
  const Vec3 sway(-walk_dir_.y(), walk_dir_.x(), 0.0);
  if (!imt::triplet_qualifies(tri, sway.normalized(), is)) return;
  ++triplets_;
  const auto ca = compass_->azimuth();
  const auto fix = imt::solve(tri, ca ? *ca : azimuth(lp_), is);
  if (!fix || fix->confidence < s_.imt_min_confidence) return;
  accept_fix(t, fix->azimuth, s_.imt_fix_sigma * s_.imt_fix_sigma / fix->confidence);
}

// The clean-field rule (GlobalDirectionSettings::imt_clean_field_ut): the field equals the
// Earth's, so north is where the compass says. Returns whether it made a fix.
bool ImtNorth::clean_fix(double t) {
  if (s_.imt_clean_field_ut <= 0.0 || s_.reference_field_ut <= 0.0) return false;
  const double h = std::hypot(lp_.x(), lp_.y());
  if (h < 1e-6) return false;
  const double dip = std::atan2(-lp_.z(), h) / kDeg;
  if (std::abs(lp_.norm() - s_.reference_field_ut) > s_.imt_clean_field_ut ||
      std::abs(dip - s_.reference_dip_deg) > s_.imt_clean_dip_deg)
    return false;
  accept_fix(t, azimuth(lp_), s_.imt_fix_sigma * s_.imt_fix_sigma);
  return true;
}

void ImtNorth::accept_fix(double t, double z, double R) {
  ++fixes_;
  record(t, z, R);
  kf_.fix(t, z, R);
  last_fix_t_ = t;
}

Vec3 ImtNorth::position_at(double t) const {
  if (!have_step_) return Vec3::Zero();
  return pos_step_ + vel_ * std::clamp(t - t_step_, 0.0, 1.5);
}

void ImtNorth::update_step(double t, const Vec3& walk) {
  const Vec3 w(walk.x(), walk.y(), 0.0);
  if (w.norm() < 1e-9) return;
  const Vec3 u = w.normalized();
  if (!have_step_) {
    pos_step_ = Vec3::Zero();
    vel_.setZero();
    have_step_ = true;
  } else {
    const double dt = t - t_step_;
    pos_step_ = position_at(t);
    vel_ = dt > 0.25 && dt < 2.0 ? Vec3(u * (s_.imt_step_length / dt)) : Vec3(Vec3::Zero());
  }
  t_step_ = t;
  walk_dir_ = u;
}

void ImtNorth::reset() {
  reset_kalman();
  have_sample_ = false;
  have_lp_ = false;
  last_triplet_t_ = -1e300;
  recent_.clear();
  pos_step_.setZero();
  vel_.setZero();
  walk_dir_ = Vec3::UnitY();
  have_step_ = false;
  fixes_ = triplets_ = 0;
}

}  // namespace walkcompass
