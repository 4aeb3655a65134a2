// walkcompass — re-mounting a recording: the same walk with the phone turned in its holder by
// one fixed rotation of the device frame, applied to every sensor vector and to the truth's
// local walking direction. Physically exact: the phone is the same rigid body in the same
// motion, only its axes are named differently. What `walkcompass eval --remount` scores
// (docs/research/generalisation.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "walkcompass/trace.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::eval {

/// The trace as a phone turned by `q` would have recorded it: every accelerometer, gyroscope
/// and magnetometer vector v becomes q v (q maps the recorded device frame to the new one), and
/// so does truth.csv's local_*. walk_heading_deg is unchanged (the walk is the same);
/// device_heading_deg is dropped (the device's y axis is another one). Times, meta, steps as given.
[[nodiscard]] Trace remount(const Trace& trace, const Quat& q);

/// Which rotations a mount may be.
enum class MountKind : std::uint8_t {
  any,   ///< uniform over all rotations (a phone in a pocket, a bag, a swinging hand)
  palm,  ///< about the screen normal by 0, 90, 180 or 270 deg (portrait, landscape either way,
         ///< upside down), then tilted by up to +-max_tilt_deg about the phone's x and y
};

/// `n` rotations drawn from `seed` (std::mt19937_64; the same seed and n give the same ones;
/// the first n of a larger draw are the n of a smaller one). max_tilt_deg: palm only, degrees.
[[nodiscard]] std::vector<Quat> draw_mounts(std::size_t n, std::uint64_t seed, MountKind kind,
                                            double max_tilt_deg = 20.0);

/// The seed of the palm's draw from the seed of a run (`eval --remount-seed`): palm and other
/// walks draw from separate streams, so that adding one kind does not move the other's mounts.
[[nodiscard]] constexpr std::uint64_t palm_mount_seed(std::uint64_t seed) noexcept {
  return seed ^ 0x9e3779b97f4a7c15ULL;
}

/// The kind of mount that fits a placement: palm for the palm, any rotation for the others.
[[nodiscard]] MountKind mount_kind_of(Placement placement) noexcept;

}  // namespace walkcompass::eval
