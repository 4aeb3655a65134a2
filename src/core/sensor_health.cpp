#include "walkcompass/sensor_health.hpp"

#include <cmath>

namespace walkcompass {

namespace {
constexpr double kG = 9.80665;  // m/s^2
// The full-scale ranges of phone accelerometers (MEMS parts are set to one of these), in g.
constexpr double kFullScales[] = {2.0, 4.0, 8.0, 16.0};
}  // namespace

bool at_full_scale(double v, double margin) noexcept {
  const double g = std::abs(v) / kG;
  for (const double fs : kFullScales)
    if (g >= fs * (1.0 - margin) && g <= fs * 1.02) return true;
  return false;
}

AccelVerdict AccelerometerHealth::update(const Vec3& a) {
  if (!(a.squaredNorm() <= s_.max_body_accel * s_.max_body_accel)) {
    ++implausible_;
    return AccelVerdict::implausible;
  }
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    const double v = a[i];
    run_[i] = (v == last_[i] && at_full_scale(v, s_.saturation_margin)) ? run_[i] + 1 : 1;
    last_[i] = v;
    // run_ counts the readings in the run, this one included.
    if (run_[i] >= s_.saturation_run) clipped = true;
  }
  if (!clipped) return AccelVerdict::ok;
  ++saturated_;
  return AccelVerdict::saturated;
}

}  // namespace walkcompass
