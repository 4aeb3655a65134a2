// walkcompass — a synthetic walker carrying a phone, with exact ground truth.
//
// World frame: ENU (x east, y north, z up), origin on the ground where the walk starts. A body
// walks a path (straight segments, smooth turns, U-turns, backward walking, standing). The gait
// model (pelvis bounce at step frequency, braking after each heel strike, lateral sway at stride
// frequency, trunk rotations, heel-strike impact pulses) and the limb that carries the phone
// (trunk for palm, thigh for pocket, arm pendulum for swing, head for ear) give the phone's
// position and orientation on a 1 kHz internal grid. The sensors are derived from that pose
// consistently: specific force = R^T (p'' - g) with g = (0, 0, -gravity) (a phone face up at rest
// reads (0, 0, +gravity)), angular rate = 2 log(q_k^-1 q_k+1) / dt in the phone frame, magnetic
// field = R^T (Earth field + point dipoles at the phone's position). Each sensor is sampled at
// its own rate with timing jitter, white noise, constant bias and optional clipping.
//
// Phone frame: Android convention (x right of the screen, y top edge, z out of the screen).
// Carrier frames: x right of the walker, y forward (the way the body faces), z up when standing.
// Mounts (the phone's axes in its carrier frame before the user rotation):
//   palm   phone flat, screen up, top edge forward (x right, y forward, z up)
//   pocket front of the thigh, top edge up along the thigh, screen facing forward
//   swing  in the hand at the end of the arm, top edge forward, x down, screen facing right
//   ear    against the ear, screen towards the head, top edge up and 30 deg back
// The user rotation (phone_yaw/pitch/roll) is applied in the phone's own frame after the mount:
// R = R_mount * Rz(yaw) * Rx(pitch) * Ry(roll) (yaw about the screen normal, pitch about the
// phone's x, roll about its y; all counter-clockwise positive), then the optional random one.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "walkcompass/trace.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::sim {

/// What the walker does during one piece of the path.
enum class SegmentKind : std::uint8_t {
  stand,  ///< standing still (the phone keeps its carrier's posture)
  walk,   ///< walking forward in the direction the body faces
  back,   ///< walking backward: the body keeps facing the same way, travel is opposite
  turn,   ///< turning by turn_deg while walking (forward, or backward if the last walk was)
  uturn,  ///< turning by turn_deg (default 180) while walking slowly
};

/// One piece of the path.
struct PathSegment {
  SegmentKind kind = SegmentKind::walk;
  double duration_s = 10.0;  ///< s, > 0
  double turn_deg = 0.0;     ///< deg, turn and uturn only; positive = clockwise (to the right)
};

/// A point magnetic dipole (a steel beam, a motor, a loudspeaker...) fixed in the world.
struct Dipole {
  Vec3 position_m = Vec3::Zero();  ///< m, ENU world (origin: the ground at the start point)
  Vec3 moment_Am2 = Vec3::Zero();  ///< A*m^2, ENU world
};

/// Everything the simulator needs. Defaults give a one-minute straight walk, phone flat in the
/// palm, typical phone sensor quality.
struct SimSettings {
  // ---- run --------------------------------------------------------------------------------
  std::uint64_t seed = 1;  ///< random seed (std::mt19937_64); same seed -> identical trace
  /// The path. Empty: parse_path("straight", duration_s).
  std::vector<PathSegment> path;
  double duration_s = 60.0;          ///< s, total length when `path` is empty (default 60)
  double initial_heading_deg = 30.0;  ///< deg clockwise from north the body faces at t=0 (30)
  double gravity_mps2 = 9.81;         ///< m/s^2, magnitude of gravity (9.81)

  // ---- walker -----------------------------------------------------------------------------
  double cadence_steps_per_s = 1.8;   ///< steps/s (1.8; a stride is two steps: 0.9 Hz)
  double step_length_m = 0.7;         ///< m per step (0.7); speed = cadence * step length
  double cadence_variation = 0.02;    ///< relative std of a slow cadence drift (0.02; 0 = exact)
  double speed_ramp_s = 1.0;          ///< s to go from standing to full speed (1.0)
  double uturn_speed_factor = 0.6;    ///< speed during a U-turn relative to walking (0.6)
  // Gait timing below: step phase 0 = heel strike (of either foot), 0.5 = mid-stance.
  /// m, pelvis vertical bounce, half peak-to-peak (0.015): lowest in double support, highest at
  /// mid-stance (inverted pendulum), so its acceleration peaks at heel strike.
  double bounce_amplitude_m = 0.015;
  double bounce_lag_s = 0.02;         ///< s, pelvis lowest this long after heel strike (0.02)
  /// m/s, pelvis forward speed modulation (0.12): fastest at heel strike (double support),
  /// slowest at mid-stance (rising over the stance leg), so it decelerates in the first half of
  /// each step and re-accelerates (push-off) in the second.
  double forward_velocity_amplitude_mps = 0.12;
  double forward_velocity_lag_s = 0.03;  ///< s, fastest this long after heel strike (0.03)
  double sway_amplitude_m = 0.02;     ///< m, lateral sway toward the stance leg (stride frequency) (0.02)
  /// m/s^2, upward peak of the heel-strike transient on the pelvis (3.0). The transient is the
  /// damped ringing of the body after the foot lands: an upward lobe, a downward rebound
  /// impact_ring_s later (0.75 of the first's peak, twice as wide) and a small third lobe; it
  /// changes neither velocity nor position once it has died out.
  double impact_accel_mps2 = 3.0;
  double impact_backward_mps2 = 1.5;  ///< m/s^2, backward (braking) peak of the transient (1.5)
  double impact_width_s = 0.015;      ///< s, Gaussian width of its first lobe (0.015)
  double impact_delay_s = 0.015;      ///< s, first lobe peak after the heel strike (0.015)
  double impact_ring_s = 0.08;        ///< s, first to second lobe (0.08)
  double trunk_yaw_deg = 3.0;         ///< deg, trunk yaw oscillation at stride frequency (3)
  double trunk_roll_deg = 2.0;        ///< deg, trunk roll oscillation at stride frequency (2)
  double trunk_pitch_deg = 1.0;       ///< deg, trunk pitch oscillation at step frequency (1)
  /// Fraction of the trunk's step-frequency translation (bounce, speed modulation, sway, impact)
  /// that reaches a phone held in front of the body (palm) or at the ear: the shoulder, elbow
  /// and wrist (and the neck) act as a soft suspension and the holder steadies the phone
  /// (0.35 palm, 0.4 ear).
  double palm_transmission = 0.35;
  double ear_transmission = 0.4;
  /// The same for the shoulder carrying a swinging arm (1.0: rigidly on the trunk).
  double swing_transmission = 1.0;
  /// deg, thigh flexion first-harmonic amplitude (pocket) (13). The thigh angle follows a
  /// normative hip-flexion curve scaled to it (at 13: mean 7 deg flexed; most flexed, ~20 deg,
  /// late in swing at 86% of the stride; most extended, ~-8 deg, near toe-off at ~50%), so the
  /// thigh extends (the pocket is pulled back) through the stance after the heel strike.
  double thigh_swing_deg = 13.0;
  /// deg, upper-arm swing amplitude about the shoulder (swing) (14). The arm swings against
  /// the leg of its side, a quarter stride ahead of exact anti-phase: it passes through the
  /// vertical (moving forward) at the heel strike of the leg of its side and again (moving
  /// back) at the other heel strike; most forward at its leg's mid-stance, most backward at its
  /// leg's mid-swing.
  double arm_swing_deg = 14.0;
  /// deg, the arm's swing advanced by this much of a stride (360 deg) from the timing above
  /// (swing) (0): walkers differ in how the arm's swing is phased to the legs.
  double arm_swing_phase_deg = 0.0;
  double arm_length_m = 0.65;         ///< m, shoulder to phone (swing) (0.65; upper arm 0.3)
  /// deg, elbow flexion when the arm hangs vertically (swing) (15); it adds elbow_gain times the
  /// arm angle (0.6): the elbow bends more in front, so the hand is higher in front than behind.
  double elbow_flexion_deg = 15.0;
  double elbow_gain = 0.6;
  double wrist_twist_deg = 5.0;       ///< deg, twist about the arm at stride frequency (swing) (5)
  /// deg, std of hand tremor rotation per axis, 0.5-3 Hz (palm, ear) (0.3)
  double tremor_deg = 0.3;
  /// mm, std of hand tremor displacement per axis, 1-4 Hz (palm, ear) (0.5)
  double tremor_mm = 0.5;
  double pelvis_height_m = 1.0;       ///< m, pelvis above the ground (1.0)
  /// m, palm phone relative to the pelvis in the trunk frame (x right, y fwd, z up)
  /// (default (0, 0.30, 0.35)).
  Vec3 palm_offset_m = Vec3(0.0, 0.30, 0.35);
  /// m, pocket below the hip joint along the thigh (pocket) (0.20): a deep or a shallow pocket.
  double pocket_depth_m = 0.20;

  // ---- phone ------------------------------------------------------------------------------
  Placement placement = Placement::palm;  ///< palm | pocket | swing | ear (palm)
  bool phone_on_right = true;   ///< phone on the walker's right side (hand, pocket, ear) (true)
  double phone_yaw_deg = 0.0;   ///< deg, rotation about the phone's z after the mount (0)
  double phone_pitch_deg = 0.0;  ///< deg, then about its x (0); palm texting posture ~ 30
  double phone_roll_deg = 0.0;  ///< deg, then about its y (0)
  bool random_orientation = false;  ///< add a uniformly random rotation drawn from the seed (false)

  // ---- sensors ----------------------------------------------------------------------------
  double accel_rate_hz = 100.0;  ///< Hz (100); must be > 0
  double gyro_rate_hz = 100.0;   ///< Hz (100); 0 = no gyroscope in the trace
  double mag_rate_hz = 50.0;     ///< Hz (50); 0 = no magnetometer in the trace
  double jitter_s = 0.0005;      ///< s, std of sample-time jitter (0.0005), clipped at 0.45 period
  double accel_noise_mps2 = 0.03;  ///< m/s^2, white noise std per axis (0.03)
  double gyro_noise_radps = 0.002;  ///< rad/s, white noise std per axis (0.002)
  double mag_noise_uT = 0.4;       ///< microtesla, white noise std per axis (0.4)
  Vec3 accel_bias_mps2 = Vec3::Zero();  ///< m/s^2, constant, phone frame (0)
  Vec3 gyro_bias_radps = Vec3::Zero();  ///< rad/s, constant, phone frame (0)
  Vec3 mag_bias_uT = Vec3::Zero();      ///< microtesla, constant hard-iron offset, phone frame (0)
  double accel_saturation_mps2 = 0.0;   ///< m/s^2, clip each axis at +-this; 0 = no clipping (0)

  // ---- magnetic field ---------------------------------------------------------------------
  /// microtesla, Earth field as (north, east, down) (default (23, 1, 40): mid-latitude north).
  Vec3 earth_field_ned_uT = Vec3(23.0, 1.0, 40.0);
  std::vector<Dipole> dipoles;  ///< interferers (none)
};

/// Builds a path from a name or a small path language.
///
/// Names (they use `duration_s`, including 1 s of standing at each end):
///   "straight"  walk straight
///   "uturn"     walk, U-turn (1.5 s), walk back
///   "turns"     walk 8 s, turn 90 deg right over 2 s, walk 8 s, turn left, ... (square-ish)
///   "backward"  walk forward half of the time, then backward
/// Language: comma-separated items, durations in seconds, angles in degrees (positive = right):
///   walk:S  back:S  stand:S  turn:DEG:S  uturn  uturn:S  uturn:S:DEG
/// e.g. "stand:2,walk:20,turn:90:3,walk:10,uturn,back:10,stand:1". The total length of a
/// language path is the sum of its items (duration_s is ignored).
/// Throws std::invalid_argument on a malformed item.
[[nodiscard]] std::vector<PathSegment> parse_path(std::string_view spec, double duration_s);

/// The path back in the path language (for meta.json notes).
[[nodiscard]] std::string describe_path(const std::vector<PathSegment>& path);

/// Field of a point dipole with moment m (A*m^2) at displacement r (m, from the dipole to the
/// point), microtesla: mu0/(4 pi) (3 (m.r) r / |r|^5 - m / |r|^3). |r| is clamped to >= 0.05 m.
[[nodiscard]] Vec3 dipole_field_uT(const Vec3& r_m, const Vec3& moment_Am2);

/// Runs the simulation. The trace has accelerometer, gyroscope and magnetometer samples (the last
/// two unless their rate is 0), truth rows every 0.1 s (walk heading, validity, local walking
/// direction, device heading), the true heel-strike times of both feet in `steps`, and meta
/// (dataset "sim", truth_kind "sim", notes listing the settings).
/// Throws std::invalid_argument for impossible settings (placement unknown, rates <= 0, ...).
[[nodiscard]] Trace simulate(const SimSettings& settings);

}  // namespace walkcompass::sim
