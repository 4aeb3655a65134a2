// walkcompass — the complementary north source (see global/complementary_north.hpp).
#include "walkcompass/global/complementary_north.hpp"

#include <algorithm>
#include <numbers>

#include "util/fast_math.hpp"

namespace walkcompass {

using detail::wrap_pi;

double complementary_step(double alpha, double raw, double dt, double tau) noexcept {
  return wrap_pi(alpha + std::min(dt / tau, 1.0) * wrap_pi(raw - alpha));
}

ComplementaryNorth::ComplementaryNorth(const GlobalDirectionSettings& settings,
                                       std::optional<double> block_s)
    : tau_s_(settings.complementary_tau),
      sigma_rad_(settings.complementary_sigma_deg * (std::numbers::pi / 180.0)),
      blocks_(block_s) {}

void ComplementaryNorth::update(double t, const Vec3& level) {
  const auto r = blocks_.add(t, level);
  if (!r) return;
  alpha_ = r->first ? r->azimuth_rad : complementary_step(alpha_, r->azimuth_rad, r->dt_s, tau_s_);
}

std::optional<NorthEstimate> ComplementaryNorth::north(double /*t*/) const {
  if (!blocks_.started()) return std::nullopt;
  return NorthEstimate{alpha_, sigma_rad_};
}

void ComplementaryNorth::reset() { blocks_.reset(); }

}  // namespace walkcompass
