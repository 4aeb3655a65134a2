// walkcompass — the tracking north source (see global/tracking_north.hpp).
#include "walkcompass/global/tracking_north.hpp"

#include <algorithm>
#include <numbers>

#include "util/fast_math.hpp"

namespace walkcompass {

using detail::wrap_pi;

TrackingNorth::TrackingNorth(const GlobalDirectionSettings& settings)
    : time_s_(settings.tracking_time),
      max_drift_(settings.tracking_max_drift),
      sigma_rad_(settings.tracking_sigma_deg * (std::numbers::pi / 180.0)),
      blocks_(settings.north_block) {}

void TrackingNorth::update(double t, const Vec3& level) {
  const auto r = blocks_.add(t, level);
  if (!r) return;
  if (r->first) {
    alpha_ = r->azimuth_rad;
    drift_ = 0.0;
  } else {
    track(r->azimuth_rad, r->dt_s);
  }
}

void TrackingNorth::track(double raw, double dt) {
  const double wn = 1.0 / time_s_;
  const double e = wrap_pi(raw - alpha_);
  alpha_ = wrap_pi(alpha_ + drift_ * dt + std::min(2.0 * wn * dt, 1.0) * e);
  drift_ = std::clamp(drift_ + wn * wn * dt * e, -max_drift_, max_drift_);
}

std::optional<NorthEstimate> TrackingNorth::north(double /*t*/) const {
  if (!blocks_.started()) return std::nullopt;
  return NorthEstimate{alpha_, sigma_rad_};
}

void TrackingNorth::reset() {
  blocks_.reset();
  alpha_ = drift_ = 0.0;
}

}  // namespace walkcompass
