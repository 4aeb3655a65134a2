// walkcompass — the fusion north source (see global/fusion_north.hpp).
#include "walkcompass/global/fusion_north.hpp"

#include <algorithm>
#include <cmath>

namespace walkcompass {

FusionNorth::FusionNorth(const GlobalDirectionSettings& settings)
    : KalmanNorth(settings), s_(settings), window_(settings) {}

void FusionNorth::update(double t, const Vec3& level) {
  if (const auto r = window_.add(t, level)) accept(*r);
}

std::optional<double> FusionNorth::weight_factor(const FieldReading& r) const {
  if (r.rms_ut > s_.static_max) return std::nullopt;
  double factor = 1.0 + (r.rms_ut / s_.static_scale) * (r.rms_ut / s_.static_scale);
  if (window_.have_reference()) {
    const double df = std::abs(r.field_ut - window_.reference_field_ut());
    const double dd = std::abs(r.dip_deg - window_.reference_dip_deg());
    if (df > s_.magnitude_max || dd > s_.dip_max) return std::nullopt;
    factor *= 1.0 + (df / s_.magnitude_scale) * (df / s_.magnitude_scale);
    factor *= 1.0 + (dd / s_.dip_scale) * (dd / s_.dip_scale);
  }
  return factor;
}

void FusionNorth::accept(const FieldReading& r) {
  const double t = r.t, z = r.azimuth_rad;
  if (!kf_.initialised()) {  // the first reading starts the filter, ungated
    kf_.start(t, z, s_.initial_north_sigma);
    record(t, z, s_.initial_north_sigma * s_.initial_north_sigma);
    return;
  }
  kf_.predict(t);
  const auto factor = weight_factor(r);
  if (!factor) return;
  kf_.update(z, s_.compass_sigma * s_.compass_sigma * *factor);
  record(t, z, s_.compass_sigma * s_.compass_sigma * *factor);
  kf_.clamp_drift(s_.max_yaw_drift);
  if (*factor < 4.0) last_fix_t_ = t;  // weight above 1/4: a fix (fix_age_s)
}

void FusionNorth::reset() {
  window_.reset();
  reset_kalman();
}

}  // namespace walkcompass
