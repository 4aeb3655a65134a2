// walkcompass — re-mounting a recording (see remount.hpp).
#include "walkcompass/eval/remount.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace walkcompass::eval {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void rotate(std::vector<SensorSample>& samples, const Quat& q) {
  for (auto& s : samples) s.v = q * s.v;
}

// Shoemake's uniform random rotation (three uniforms in [0, 1)).
Quat uniform_rotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double t1 = 2.0 * std::numbers::pi * u2, t2 = 2.0 * std::numbers::pi * u3;
  return Quat(b * std::cos(t2), a * std::sin(t1), a * std::cos(t1), b * std::sin(t2)).normalized();
}

}  // namespace

Trace remount(const Trace& trace, const Quat& q_in) {
  const Quat q = q_in.normalized();
  Trace out = trace;
  rotate(out.accelerometer, q);
  rotate(out.gyroscope, q);
  rotate(out.magnetometer, q);
  for (auto& row : out.truth) {
    if (row.local) row.local = q * *row.local;
    row.device_heading_deg.reset();
  }
  return out;
}

std::vector<Quat> draw_mounts(std::size_t n, std::uint64_t seed, MountKind kind,
                              double max_tilt_deg) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> quarter(0, 3);
  std::uniform_real_distribution<double> tilt(-max_tilt_deg * kDeg, max_tilt_deg * kDeg);
  std::vector<Quat> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind == MountKind::any) {
      out.push_back(uniform_rotation(rng));
      continue;
    }
    // The new device frame's axes in the recorded one: turned about the screen normal, then
    // tilted; q maps recorded coordinates to new ones, so it is the inverse of that turn.
    const double yaw = 90.0 * kDeg * quarter(rng);
    const double pitch = tilt(rng);
    const double roll = tilt(rng);
    const Quat turn = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) *
                      Quat(Eigen::AngleAxisd(pitch, Vec3::UnitX())) *
                      Quat(Eigen::AngleAxisd(roll, Vec3::UnitY()));
    out.push_back(turn.conjugate().normalized());
  }
  return out;
}

MountKind mount_kind_of(Placement placement) noexcept {
  return placement == Placement::palm ? MountKind::palm : MountKind::any;
}

}  // namespace walkcompass::eval
