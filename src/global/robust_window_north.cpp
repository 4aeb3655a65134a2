// walkcompass — the robust north source (see global/robust_window_north.hpp).
#include "walkcompass/global/robust_window_north.hpp"

namespace walkcompass {

RobustWindowNorth::RobustWindowNorth(const GlobalDirectionSettings& settings)
    : tracking_(settings), fit_(settings.robust) {}

void RobustWindowNorth::update(double t, const Vec3& level) {
  const bool first = !tracking_.started();  // the first sample only starts the loop
  tracking_.update(t, level);
  if (!first) fit_.update(t, level, tracking_.drift());
}

std::optional<NorthEstimate> RobustWindowNorth::north(double t) const {
  // Until its first reading (one bucket), the tracking loop's north.
  if (const auto a = fit_.azimuth(t)) return NorthEstimate{*a, fit_.sigma()};
  return tracking_.north(t);
}

void RobustWindowNorth::reset() {
  tracking_.reset();
  fit_.reset();
}

}  // namespace walkcompass
