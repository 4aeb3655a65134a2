// walkcompass — synthetic walker: see include/walkcompass/sim/simulator.hpp for the model.
#include "walkcompass/sim/simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace walkcompass::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kGridDt = 1e-3;           // s, internal pose grid (1 kHz)
constexpr double kTruthDt = 0.1;           // s, truth rows (10 Hz)
constexpr double kMaxDuration = 3600.0;    // s, memory guard (the grid is ~100 bytes per ms)
constexpr double kStepMinEnvelope = 0.3;   // gait envelope above which a heel strike is a step
constexpr double kValidMinSpeed = 0.5;     // |speed factor| for a valid truth row
constexpr double kValidMaxTurnRate = 45.0;  // deg/s

// Geometry of the body (carrier frames: x right, y forward, z up), metres.
constexpr double kHipHalfWidth = 0.09;
constexpr double kPocketForward = 0.07;
constexpr double kShoulderHalfWidth = 0.20;
constexpr double kShoulderAbovePelvis = 0.45;
constexpr double kHeadAbovePelvis = 0.60;
constexpr double kEarHalfWidth = 0.09;


Quat rot_x(double a) { return Quat(std::cos(0.5 * a), std::sin(0.5 * a), 0.0, 0.0); }
Quat rot_y(double a) { return Quat(std::cos(0.5 * a), 0.0, std::sin(0.5 * a), 0.0); }
Quat rot_z(double a) { return Quat(std::cos(0.5 * a), 0.0, 0.0, std::sin(0.5 * a)); }

Quat from_rotation_vector(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-15) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, r / angle));
}

// Phone axes (columns x, y, z) in the carrier frame, before the user rotation.
Quat mount_of(Placement p, bool right) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  switch (p) {
    case Placement::pocket:  // top edge up the thigh, screen facing forward
      m.col(0) = Vec3(-1, 0, 0);
      m.col(1) = Vec3(0, 0, 1);
      m.col(2) = Vec3(0, 1, 0);
      break;
    case Placement::swing:  // x down, top edge forward, screen facing right
      m.col(0) = Vec3(0, 0, -1);
      m.col(1) = Vec3(0, 1, 0);
      m.col(2) = Vec3(1, 0, 0);
      break;
    case Placement::ear: {  // screen towards the head, top edge up and 30 deg backward
      const Vec3 y(0.0, -std::sin(30.0 * kDeg), std::cos(30.0 * kDeg));
      const Vec3 z = right ? Vec3(-1, 0, 0) : Vec3(1, 0, 0);
      m.col(0) = y.cross(z);
      m.col(1) = y;
      m.col(2) = z;
      break;
    }
    case Placement::palm:
    case Placement::unknown:
      break;
  }
  return Quat(m).normalized();
}

// Impact gains (phone-side leg, other leg) per placement.
std::pair<double, double> impact_gains(Placement p) {
  switch (p) {
    case Placement::pocket: return {1.1, 0.9};
    case Placement::swing: return {1.0, 0.9};
    case Placement::ear: return {1.2, 1.05};
    case Placement::palm:
    case Placement::unknown: break;
  }
  return {1.0, 0.85};  // palm
}

// A smooth random signal: a sum of a few sinusoids with random frequencies and phases.
struct SineSum {
  std::array<double, 4> amp{}, freq{}, phase{};
  double operator()(double t) const {
    double s = 0.0;
    for (std::size_t k = 0; k < amp.size(); ++k) s += amp[k] * std::sin(2.0 * kPi * freq[k] * t + phase[k]);
    return s;
  }
};

SineSum make_sine_sum(std::mt19937_64& rng, double std_dev, double f_lo, double f_hi) {
  std::uniform_real_distribution<double> uf(f_lo, f_hi), up(0.0, 2.0 * kPi);
  SineSum s;
  const double a = std_dev / std::sqrt(static_cast<double>(s.amp.size()) / 2.0);
  for (std::size_t k = 0; k < s.amp.size(); ++k) {
    s.amp[k] = a;
    s.freq[k] = uf(rng);
    s.phase[k] = up(rng);
  }
  return s;
}

Quat random_rotation(std::mt19937_64& rng) {  // Shoemake's uniform quaternion
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2), b * std::sin(2 * kPi * u3),
              b * std::cos(2 * kPi * u3))
      .normalized();
}

// Body-frame rotation vector taking q0 to q1 (q1 = q0 * exp(r)).
Vec3 rotation_between(const Quat& q0, const Quat& q1) {
  Quat d = q0.conjugate() * q1;
  if (d.w() < 0.0) d.coeffs() = -d.coeffs();
  const Vec3 v = d.vec();
  const double n = v.norm();
  if (n < 1e-300) return Vec3::Zero();
  return (2.0 * std::atan2(n, d.w()) / n) * v;
}

double wrap360(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

// ---- the path as functions of time ---------------------------------------------------------

struct TimedSegment {
  SegmentKind kind;
  double t0, t1;
  double turn_deg;
  double heading0_deg;  // facing at t0
  double speed0;        // signed speed factor at t0
  double target;        // signed speed factor to reach
  double ramp_s;        // s to reach it
};

struct PathState {
  double heading_deg = 0.0;    // direction the body faces
  double turn_rate_dps = 0.0;  // deg/s
  double speed = 0.0;          // signed speed factor: +1 forward at full speed, -1 backward
};

class Timeline {
 public:
  Timeline(const std::vector<PathSegment>& path, const SimSettings& s) {
    double t = 0.0, heading = s.initial_heading_deg, speed = 0.0, last_sign = 1.0;
    for (const PathSegment& p : path) {
      TimedSegment seg{p.kind, t, t + p.duration_s, 0.0, heading, speed, 0.0, 0.0};
      switch (p.kind) {
        case SegmentKind::stand: seg.target = 0.0; break;
        case SegmentKind::walk: last_sign = 1.0; seg.target = 1.0; break;
        case SegmentKind::back: last_sign = -1.0; seg.target = -1.0; break;
        case SegmentKind::turn: seg.target = last_sign; seg.turn_deg = p.turn_deg; break;
        case SegmentKind::uturn:
          seg.target = last_sign * s.uturn_speed_factor;
          seg.turn_deg = p.turn_deg;
          break;
      }
      seg.ramp_s = s.speed_ramp_s * std::abs(seg.target - seg.speed0);
      segs_.push_back(seg);
      const PathState end = eval_in(segs_.back(), seg.t1);
      heading = end.heading_deg;
      speed = end.speed;
      t = seg.t1;
    }
    total_ = t;
  }

  [[nodiscard]] double total() const { return total_; }

  [[nodiscard]] PathState at(double t) const {
    auto it = std::upper_bound(segs_.begin(), segs_.end(), t,
                               [](double v, const TimedSegment& sg) { return v < sg.t1; });
    if (it == segs_.end()) return eval_in(segs_.back(), segs_.back().t1);
    return eval_in(*it, std::max(t, it->t0));
  }

 private:
  static PathState eval_in(const TimedSegment& sg, double t) {
    PathState st;
    const double dur = sg.t1 - sg.t0;
    const double tau = std::clamp(t - sg.t0, 0.0, dur);
    st.heading_deg = sg.heading0_deg;
    if (sg.turn_deg != 0.0 && dur > 0.0) {
      const double x = tau / dur;
      st.heading_deg += sg.turn_deg * (x - std::sin(2.0 * kPi * x) / (2.0 * kPi));
      st.turn_rate_dps = sg.turn_deg / dur * (1.0 - std::cos(2.0 * kPi * x));
    }
    if (sg.ramp_s <= 0.0 || tau >= sg.ramp_s) {
      st.speed = sg.target;
    } else {
      const double x = tau / sg.ramp_s;
      st.speed = sg.speed0 + (sg.target - sg.speed0) * 0.5 * (1.0 - std::cos(kPi * x));
    }
    return st;
  }

  std::vector<TimedSegment> segs_;
  double total_ = 0.0;
};

// ---- sensor sampling ------------------------------------------------------------------------

std::vector<double> sample_times(double rate_hz, double jitter_s, double total_s,
                                 std::mt19937_64& rng) {
  std::vector<double> ts;
  if (rate_hz <= 0.0) return ts;
  const double period = 1.0 / rate_hz;
  std::uniform_real_distribution<double> u(0.0, period);
  std::normal_distribution<double> n(0.0, 1.0);
  const double offset = u(rng);
  ts.reserve(static_cast<std::size_t>(total_s * rate_hz) + 2);
  for (std::size_t k = 0;; ++k) {
    const double nominal = offset + static_cast<double>(k) * period;
    if (nominal > total_s) break;
    const double j = std::clamp(jitter_s * n(rng), -0.45 * period, 0.45 * period);
    ts.push_back(std::clamp(nominal + j, 0.0, total_s));
  }
  // Clamping at the ends could break the order; keep strictly sorted.
  for (std::size_t k = 1; k < ts.size(); ++k) ts[k] = std::max(ts[k], ts[k - 1]);
  return ts;
}

Vec3 noise3(std::mt19937_64& rng, double std_dev) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double a = n(rng), b = n(rng), c = n(rng);
  return std_dev * Vec3(a, b, c);
}

void check(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("simulate: ") + what);
}

void validate(const SimSettings& s, const std::vector<PathSegment>& path) {
  check(s.placement != Placement::unknown, "placement must be palm, pocket, swing or ear");
  check(s.accel_rate_hz > 0.0, "accelerometer rate must be > 0 Hz");
  check(s.gyro_rate_hz >= 0.0 && s.mag_rate_hz >= 0.0, "sensor rates must be >= 0 Hz");
  check(s.cadence_steps_per_s > 0.0 && s.cadence_steps_per_s < 5.0, "cadence must be in (0, 5) steps/s");
  check(s.step_length_m >= 0.0 && s.step_length_m < 3.0, "step length must be in [0, 3) m");
  check(s.cadence_variation >= 0.0 && s.cadence_variation < 0.3, "cadence variation must be in [0, 0.3)");
  check(s.jitter_s >= 0.0, "jitter must be >= 0 s");
  check(s.speed_ramp_s >= 0.0, "speed ramp must be >= 0 s");
  check(s.impact_width_s > 0.0, "impact width must be > 0 s");
  check(s.accel_noise_mps2 >= 0.0 && s.gyro_noise_radps >= 0.0 && s.mag_noise_uT >= 0.0,
        "noise std must be >= 0");
  check(s.accel_saturation_mps2 >= 0.0, "accelerometer saturation must be >= 0 (0 = off)");
  check(s.pocket_depth_m >= 0.0 && s.pocket_depth_m <= 0.6, "pocket depth must be in [0, 0.6] m");
  check(std::isfinite(s.arm_swing_phase_deg), "arm swing phase must be finite");
  check(!path.empty(), "empty path");
  for (const PathSegment& p : path) {
    check(std::isfinite(p.duration_s) && p.duration_s > 0.0, "path segment durations must be > 0 s");
    check(std::isfinite(p.turn_deg), "turn angles must be finite");
  }
}

std::string vec_str(const Vec3& v) {
  std::ostringstream o;
  o << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return o.str();
}

std::string notes_of(const SimSettings& s, const std::vector<PathSegment>& path) {
  std::ostringstream o;
  o << "walkcompass simulate: placement " << to_string(s.placement) << " ("
    << (s.phone_on_right ? "right" : "left") << " side); path " << describe_path(path)
    << "; initial heading " << s.initial_heading_deg << " deg; cadence " << s.cadence_steps_per_s
    << " steps/s (variation " << s.cadence_variation << "); step length " << s.step_length_m
    << " m; phone yaw/pitch/roll " << s.phone_yaw_deg << '/' << s.phone_pitch_deg << '/'
    << s.phone_roll_deg << " deg" << (s.random_orientation ? " + random rotation" : "")
    << "; seed " << s.seed << "; rates accel/gyro/mag " << s.accel_rate_hz << '/' << s.gyro_rate_hz
    << '/' << s.mag_rate_hz << " Hz; jitter " << s.jitter_s << " s; noise accel "
    << s.accel_noise_mps2 << " m/s^2, gyro " << s.gyro_noise_radps << " rad/s, mag "
    << s.mag_noise_uT << " uT; bias accel " << vec_str(s.accel_bias_mps2) << " m/s^2, gyro "
    << vec_str(s.gyro_bias_radps) << " rad/s, mag " << vec_str(s.mag_bias_uT) << " uT";
  if (s.accel_saturation_mps2 > 0.0) o << "; accel clipped at +-" << s.accel_saturation_mps2 << " m/s^2";
  // Said only when not the default, so that a default walk's notes stay as they were.
  if (s.arm_swing_phase_deg != 0.0) o << "; arm swing phase " << s.arm_swing_phase_deg << " deg";
  if (s.pocket_depth_m != 0.20) o << "; pocket depth " << s.pocket_depth_m << " m";
  o << "; Earth field NED " << vec_str(s.earth_field_ned_uT) << " uT";
  if (s.dipoles.empty()) {
    o << "; no magnetic interferers";
  } else {
    o << "; dipoles (ENU m, A*m^2):";
    for (const Dipole& d : s.dipoles) o << ' ' << vec_str(d.position_m) << ' ' << vec_str(d.moment_Am2);
  }
  o << ". Truth: walk heading = nominal travel direction, valid while |speed| >= "
    << kValidMinSpeed << " of walking speed and |turn rate| < " << kValidMaxTurnRate
    << " deg/s; steps = heel strikes of both feet.";
  return o.str();
}

}  // namespace

Vec3 dipole_field_uT(const Vec3& r_m, const Vec3& moment_Am2) {
  constexpr double kMu0Over4PiUT = 1e-7 * 1e6;  // T*m/A -> microtesla
  Vec3 r = r_m;
  double d = r.norm();
  if (d < 0.05) {
    r = d > 0.0 ? Vec3(r * (0.05 / d)) : Vec3(0.0, 0.0, 0.05);
    d = 0.05;
  }
  const double d3 = d * d * d;
  return kMu0Over4PiUT * (3.0 * moment_Am2.dot(r) * r / (d3 * d * d) - moment_Am2 / d3);
}

namespace {

// The walker on the internal 1 kHz grid: path state, gait phase (rad) and base position (m, ENU).
struct GaitGrid {
  double h = kGridDt;  // s
  std::size_t n = 0;   // grid points; t_i = (i - 1) h
  std::vector<PathState> state;
  std::vector<double> phase;
  std::vector<Vec3> base;
  [[nodiscard]] double t(std::size_t i) const { return (static_cast<double>(i) - 1.0) * h; }
};

// Pass 1: the path state, the gait phase (with the slow cadence drift) and the base position.
GaitGrid walk_grid(const SimSettings& s, const Timeline& timeline, double total,
                   std::mt19937_64& gait_rng) {
  GaitGrid g;
  const double h = g.h;
  g.n = static_cast<std::size_t>(std::ceil(total / h)) + 3;
  const double stride_hz = s.cadence_steps_per_s / 2.0;
  const double speed_mps = s.cadence_steps_per_s * s.step_length_m;
  const SineSum drift = make_sine_sum(gait_rng, 1.0, 0.02, 0.2);
  std::uniform_real_distribution<double> uphase(0.0, 2.0 * kPi);
  const double phase0 = uphase(gait_rng);
  g.state.resize(g.n);
  g.phase.resize(g.n);
  g.base.resize(g.n);
  for (std::size_t i = 0; i < g.n; ++i) {
    g.state[i] = timeline.at(g.t(i));
    if (i == 0) {
      g.phase[i] = phase0;
      g.base[i] = Vec3::Zero();
    } else {
      const double f = stride_hz * std::max(0.1, 1.0 + s.cadence_variation * drift(g.t(i - 1)));
      g.phase[i] = g.phase[i - 1] + 2.0 * kPi * f * h;
      auto vel = [&](std::size_t k) -> Vec3 {
        const double psi = g.state[k].heading_deg * kDeg;
        return Vec3(std::sin(psi), std::cos(psi), 0.0) * (g.state[k].speed * speed_mps);
      };
      g.base[i] = g.base[i - 1] + 0.5 * h * (vel(i - 1) + vel(i));
    }
  }
  return g;
}

struct HeelStrike {
  double t;
  bool primary;
  double amplitude;  // gait envelope at the strike
  double sign;       // +1 walking forward, -1 backward
};

// Heel strikes: every multiple of pi the gait phase crosses while the walker walks.
std::vector<HeelStrike> heel_strikes(const GaitGrid& g, double total) {
  std::vector<HeelStrike> strikes;
  for (std::size_t i = 0; i + 1 < g.n; ++i) {
    const double m = std::floor(g.phase[i + 1] / kPi);
    if (m * kPi <= g.phase[i]) continue;  // no multiple of pi crossed in (phase_i, phase_i+1]
    const double t = g.t(i) + (m * kPi - g.phase[i]) / (g.phase[i + 1] - g.phase[i]) * g.h;
    const double env = std::abs(g.state[i].speed);
    if (t < 0.0 || t > total || env < kStepMinEnvelope) continue;
    const bool primary = std::fmod(m, 2.0) == 0.0;
    strikes.push_back({t, primary, env, g.state[i].speed >= 0.0 ? 1.0 : -1.0});
  }
  return strikes;
}

// Displacement (m) the heel-strike transients add on the grid: world up and along the travel.
struct Impact {
  std::vector<double> up, fwd;
};

// Heel-strike transient (world up, and along the travel direction): three Gaussian lobes of
// acceleration (up, down, up; areas 1, 1.5, 0.5; widths w, 2w, 3w; at 0, ring, 3 ring after
// the first), whose zeroth and first moments vanish, so that the displacement they add (the
// exact double integral, below) is zero before the strike and again once the ringing has died.
Impact impact_displacement(const SimSettings& s, const GaitGrid& g,
                           const std::vector<HeelStrike>& strikes) {
  const auto [gain_primary, gain_secondary] = impact_gains(s.placement);
  Impact out{std::vector<double>(g.n, 0.0), std::vector<double>(g.n, 0.0)};
  const double h = g.h;
  const double w = s.impact_width_s, ring = s.impact_ring_s;
  const std::array<double, 3> lobe_dt{0.0, ring, 3.0 * ring};
  const std::array<double, 3> lobe_w{w, 2.0 * w, 3.0 * w};
  const std::array<double, 3> lobe_area{1.0, -1.5, 0.5};  // times peak * w * sqrt(2 pi)
  const double area_unit = w * std::sqrt(2.0 * kPi);
  // Double integral of a unit-area Gaussian of width sd centred at 0: u Phi(u/sd) + sd phi(u/sd).
  auto ramp = [](double u, double sd) {
    const double z = u / sd;
    return u * 0.5 * std::erfc(-z / std::sqrt(2.0)) + sd * std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
  };
  for (const HeelStrike& hs : strikes) {
    const double gain = (hs.primary ? gain_primary : gain_secondary) * hs.amplitude;
    const double t1 = hs.t + s.impact_delay_s;
    const double lo = std::max(0.0, (t1 - 7.0 * w) / h + 1.0);
    const double hi = std::min(static_cast<double>(g.n - 1), (t1 + 3.0 * ring + 21.0 * w) / h + 1.0);
    for (auto i = static_cast<std::size_t>(std::ceil(lo)); static_cast<double>(i) <= hi; ++i) {
      double d = 0.0;
      for (std::size_t k = 0; k < 3; ++k) d += lobe_area[k] * ramp(g.t(i) - t1 - lobe_dt[k], lobe_w[k]);
      d *= area_unit * gain;
      out.up[i] += s.impact_accel_mps2 * d;
      out.fwd[i] -= s.impact_backward_mps2 * d * hs.sign;
    }
  }
  return out;
}

// The phone's pose on the grid: position (m, ENU) and attitude (phone to world).
struct PhonePose {
  std::vector<Vec3> pos;
  std::vector<Quat> att;
};

// Upper arm, m (shoulder to elbow; the forearm is the rest of arm_length_m).
constexpr double kUpperArm = 0.30;
// The curve of hip_flexion (its peak at 90% of the stride) is advanced by 4% of a stride: most
// flexed at 86%, which is what the real front-pocket profiles ask for (within normative variation).
constexpr double kThighLead = 2.0 * kPi * 0.04;

// Hip flexion over the stride (phase 0 = heel strike of the phone's leg), a normative curve
// (Winter) as a Fourier series, scaled by `thigh_scale` (rad per degree of the curve).
double hip_flexion(double thigh_scale, double p) {
  return thigh_scale * (9.0 + 16.8 * std::cos(p) - 1.5 * std::sin(p) - 2.31 * std::cos(2.0 * p) -
                        2.85 * std::sin(2.0 * p) - 0.69 * std::cos(3.0 * p) + 0.56 * std::sin(3.0 * p));
}

// What phone_pose needs that does not change along the walk.
struct CarrierModel {
  bool hand_tremor = false;
  std::array<SineSum, 6> tremor;  // 3 rotation (rad), 3 displacement (m)
  Quat phone_in_carrier;          // the mount and the phone's rotation in it
  double side = 1.0;              // +1: the phone on the right
  double step_omega = 0.0;        // rad/s
  double transmission = 1.0;      // translation of the trunk reaching the phone
  double thigh_scale = 0.0;       // rad per degree of the hip-flexion curve
  double forearm = 0.0;           // m
};

CarrierModel carrier_model(const SimSettings& s, std::mt19937_64& tremor_rng, const Quat& random_q) {
  CarrierModel c;
  c.hand_tremor = s.placement == Placement::palm || s.placement == Placement::ear;
  for (std::size_t k = 0; k < 3; ++k) c.tremor[k] = make_sine_sum(tremor_rng, s.tremor_deg * kDeg, 0.5, 3.0);
  for (std::size_t k = 3; k < 6; ++k) c.tremor[k] = make_sine_sum(tremor_rng, s.tremor_mm * 1e-3, 1.0, 4.0);
  c.phone_in_carrier =
      (mount_of(s.placement, s.phone_on_right) * rot_z(s.phone_yaw_deg * kDeg) *
       rot_x(s.phone_pitch_deg * kDeg) * rot_y(s.phone_roll_deg * kDeg) *
       (s.random_orientation ? random_q : Quat::Identity()))
          .normalized();
  c.side = s.phone_on_right ? 1.0 : -1.0;
  c.step_omega = 2.0 * kPi * s.cadence_steps_per_s;
  // The rest of the trunk's translation is absorbed by the arm or the neck.
  c.transmission = s.placement == Placement::palm  ? s.palm_transmission
                   : s.placement == Placement::ear   ? s.ear_transmission
                   : s.placement == Placement::swing ? s.swing_transmission
                                                     : 1.0;
  // Scaled by thigh_swing_deg / 16.9 (the curve's first harmonic).
  c.thigh_scale = s.thigh_swing_deg / 16.87 * kDeg;
  c.forearm = std::max(0.05, s.arm_length_m - kUpperArm);
  return c;
}

// Pass 2: the trunk, the limb that carries the phone and the mount give the phone's pose.
PhonePose phone_pose(const SimSettings& s, const GaitGrid& g, const Impact& impact,
                     std::mt19937_64& tremor_rng, const Quat& random_q) {
  const CarrierModel c = carrier_model(s, tremor_rng, random_q);
  const bool hand_tremor = c.hand_tremor;
  const std::array<SineSum, 6>& tremor = c.tremor;
  const Quat& phone_in_carrier = c.phone_in_carrier;
  const double side = c.side, step_omega = c.step_omega, transmission = c.transmission;
  const double forearm = c.forearm;

  PhonePose pose{std::vector<Vec3>(g.n), std::vector<Quat>(g.n)};
  for (std::size_t i = 0; i < g.n; ++i) {
    const double t = g.t(i);
    const PathState& st = g.state[i];
    const double env = std::abs(st.speed);
    const double ph = g.phase[i];
    const Quat heading_q = rot_z(-st.heading_deg * kDeg);
    const double yaw_osc = s.trunk_yaw_deg * kDeg * env * std::sin(ph);
    const double roll_osc = s.trunk_roll_deg * kDeg * env * std::sin(ph);
    const double pitch_osc = s.trunk_pitch_deg * kDeg * env * std::cos(2.0 * ph);
    const Quat trunk = heading_q * rot_z(yaw_osc) * rot_x(pitch_osc) * rot_y(roll_osc);

    // Pelvis in the heading frame (x right, y forward, z up): sway toward the stance leg; fastest
    // at heel strike, slowest at mid-stance; lowest just after heel strike, highest at mid-stance.
    const Vec3 imp(0.0, impact.fwd[i], impact.up[i]);
    const Vec3 gait =
        Vec3(side * s.sway_amplitude_m * env * std::sin(ph),
             st.speed * s.forward_velocity_amplitude_mps / step_omega *
                 std::sin(2.0 * ph - step_omega * s.forward_velocity_lag_s),
             -s.bounce_amplitude_m * env * std::cos(2.0 * ph - step_omega * s.bounce_lag_s)) +
        imp;
    const Vec3 ground = g.base[i] + Vec3(0.0, 0.0, s.pelvis_height_m);
    const Vec3 pelvis = ground + heading_q * gait;

    Quat carrier = trunk;
    Vec3 p = pelvis;
    Vec3 tremor_pos = Vec3::Zero();
    Quat tremor_rot = Quat::Identity();
    if (hand_tremor) {
      tremor_rot = from_rotation_vector(Vec3(tremor[0](t), tremor[1](t), tremor[2](t)));
      tremor_pos = Vec3(tremor[3](t), tremor[4](t), tremor[5](t));
    }
    switch (s.placement) {
      case Placement::palm:
        // The hand is steadied: it follows the heading and a fraction of the trunk's translation,
        // and tilts with the trunk.
        carrier = trunk * tremor_rot;
        p = ground + heading_q * (transmission * gait + s.palm_offset_m) + tremor_pos;
        break;
      case Placement::pocket: {
        const double thigh = env * hip_flexion(c.thigh_scale, ph + kThighLead);  // flexion: the knee forward
        carrier = trunk * rot_x(thigh);
        p = pelvis + trunk * Vec3(side * kHipHalfWidth, 0.0, 0.0) +
            carrier * Vec3(0.0, kPocketForward, -s.pocket_depth_m);
        break;
      }
      case Placement::swing: {
        const double arm = s.arm_swing_deg * kDeg * env * std::sin(ph + s.arm_swing_phase_deg * kDeg);  // + = forward
        const double elbow = env * (s.elbow_flexion_deg * kDeg + s.elbow_gain * arm);
        const double twist = s.wrist_twist_deg * kDeg * env * std::sin(ph);
        const Quat upper = trunk * rot_x(arm);
        carrier = upper * rot_x(elbow) * rot_z(twist);
        p = ground + heading_q * (transmission * gait) +
            trunk * Vec3(side * kShoulderHalfWidth, 0.0, kShoulderAbovePelvis) + upper * Vec3(0.0, 0.0, -kUpperArm) + carrier * Vec3(0.0, 0.0, -forearm);
        break;
      }
      case Placement::ear: {
        // The head is stabilised in space: it keeps the heading (small residual rotations) and
        // takes a fraction of the trunk's translation.
        const Quat head = heading_q * rot_z(0.3 * yaw_osc) * rot_x(0.5 * pitch_osc) *
                          rot_y(0.5 * roll_osc) * tremor_rot;
        carrier = head;
        p = ground + heading_q * (transmission * gait + Vec3(0.0, 0.0, kHeadAbovePelvis)) +
            head * Vec3(side * kEarHalfWidth, 0.0, 0.0) + tremor_pos;
        break;
      }
      case Placement::unknown: break;
    }
    pose.pos[i] = p;
    pose.att[i] = (carrier * phone_in_carrier).normalized();
  }
  return pose;
}

// The exact signals on the grid and their interpolation at any time.
class PoseSignals {
 public:
  PoseSignals(const PhonePose& pose, double h, double gravity_mps2)
      : pose_(pose), h_(h), n_(pose.pos.size()), force_(n_, Vec3::Zero()), rate_(n_ - 1) {
    const Vec3 up_g(0.0, 0.0, gravity_mps2);
    for (std::size_t i = 1; i + 1 < n_; ++i) {  // force_ valid for i in [1, n-2]
      const Vec3 acc = (pose.pos[i + 1] - 2.0 * pose.pos[i] + pose.pos[i - 1]) / (h * h);
      force_[i] = pose.att[i].conjugate() * (acc + up_g);
    }
    // rate_[i] at t = grid_t(i) + h/2
    for (std::size_t i = 0; i + 1 < n_; ++i) rate_[i] = rotation_between(pose.att[i], pose.att[i + 1]) / h;
  }
  /// m/s^2, phone frame (specific force, no noise).
  [[nodiscard]] Vec3 force(double t) const {
    const auto [i, f] = locate(t, 1.0, 1, n_ - 2);
    return force_[i] + f * (force_[i + 1] - force_[i]);
  }
  /// rad/s, phone frame.
  [[nodiscard]] Vec3 rate(double t) const {
    const auto [i, f] = locate(t, 0.5, 0, n_ - 1);
    return rate_[i] + f * (rate_[i + 1] - rate_[i]);
  }
  [[nodiscard]] Quat attitude(double t) const {
    const auto [i, f] = locate(t, 1.0, 0, n_ - 1);
    return pose_.att[i].slerp(f, pose_.att[i + 1]).normalized();
  }
  [[nodiscard]] Vec3 position(double t) const {
    const auto [i, f] = locate(t, 1.0, 0, n_ - 1);
    return Vec3(pose_.pos[i] + f * (pose_.pos[i + 1] - pose_.pos[i]));
  }

 private:
  [[nodiscard]] std::pair<std::size_t, double> locate(double t, double shift, std::size_t lo,
                                                      std::size_t hi) const {
    const double u = std::clamp(t / h_ + shift, static_cast<double>(lo), static_cast<double>(hi) - 1e-9);
    const auto i = static_cast<std::size_t>(std::floor(u));
    return {i, u - static_cast<double>(i)};
  }
  const PhonePose& pose_;
  double h_;
  std::size_t n_;
  std::vector<Vec3> force_;
  std::vector<Vec3> rate_;
};

// Each sensor sampled at its own rate with jitter, noise, bias and (accelerometer) clipping.
void sample_sensors(const SimSettings& s, const PoseSignals& sig, double total,
                    std::mt19937_64& accel_rng, std::mt19937_64& gyro_rng,
                    std::mt19937_64& mag_rng, Trace& trace) {
  for (double t : sample_times(s.accel_rate_hz, s.jitter_s, total, accel_rng)) {
    Vec3 v = sig.force(t) + s.accel_bias_mps2 + noise3(accel_rng, s.accel_noise_mps2);
    if (s.accel_saturation_mps2 > 0.0) {
      v = v.cwiseMax(-s.accel_saturation_mps2).cwiseMin(s.accel_saturation_mps2);
    }
    trace.accelerometer.push_back({SensorKind::accelerometer, t, v});
  }
  for (double t : sample_times(s.gyro_rate_hz, s.jitter_s, total, gyro_rng)) {
    const Vec3 v = sig.rate(t) + s.gyro_bias_radps + noise3(gyro_rng, s.gyro_noise_radps);
    trace.gyroscope.push_back({SensorKind::gyroscope, t, v});
  }
  const Vec3 earth_enu(s.earth_field_ned_uT.y(), s.earth_field_ned_uT.x(), -s.earth_field_ned_uT.z());
  for (double t : sample_times(s.mag_rate_hz, s.jitter_s, total, mag_rng)) {
    const Vec3 p = sig.position(t);
    Vec3 b = earth_enu;
    for (const Dipole& d : s.dipoles) b += dipole_field_uT(p - d.position_m, d.moment_Am2);
    const Vec3 v = sig.attitude(t).conjugate() * b + s.mag_bias_uT + noise3(mag_rng, s.mag_noise_uT);
    trace.magnetometer.push_back({SensorKind::magnetometer, t, v});
  }
}

// Truth every 0.1 s: walking heading, validity, local walking direction, device heading.
std::vector<TruthRow> truth_rows(const Timeline& timeline, const PoseSignals& sig, double total) {
  std::vector<TruthRow> rows;
  double last_sign = 1.0;
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * kTruthDt;
    if (t > total + 1e-9) break;
    const PathState st = timeline.at(t);
    if (std::abs(st.speed) > 1e-9) last_sign = st.speed > 0.0 ? 1.0 : -1.0;
    const double walk_deg = wrap360(st.heading_deg + (last_sign < 0.0 ? 180.0 : 0.0));
    const Quat q = sig.attitude(t);
    const Vec3 travel(std::sin(walk_deg * kDeg), std::cos(walk_deg * kDeg), 0.0);
    const Vec3 y_world = q * Vec3::UnitY();
    TruthRow row;
    row.t = t;
    row.walk_heading_deg = walk_deg;
    row.valid = std::abs(st.speed) >= kValidMinSpeed && std::abs(st.turn_rate_dps) < kValidMaxTurnRate;
    row.local = (q.conjugate() * travel).normalized();
    row.device_heading_deg = wrap360(std::atan2(y_world.x(), y_world.y()) / kDeg);
    rows.push_back(row);
  }
  return rows;
}

TraceMeta sim_meta(const SimSettings& s, const std::vector<PathSegment>& path) {
  TraceMeta m;
  m.dataset = "sim";
  m.trace = "sim_" + std::string(to_string(s.placement)) + "_seed" + std::to_string(s.seed);
  m.device = "simulated phone";
  m.placement_label = std::string(to_string(s.placement));
  m.placement = s.placement;
  {
    std::ostringstream d;
    d << "simulated " << to_string(s.placement) << ", " << (s.phone_on_right ? "right" : "left")
      << " side, yaw/pitch/roll " << s.phone_yaw_deg << '/' << s.phone_pitch_deg << '/'
      << s.phone_roll_deg << " deg" << (s.random_orientation ? " + random" : "");
    m.placement_detail = d.str();
  }
  m.magnetic_disturbance = !s.dipoles.empty();
  m.environment = "simulated";
  m.truth_kind = "sim";
  m.licence = "generated by walkcompass simulate";
  m.notes = notes_of(s, path);
  return m;
}

}  // namespace

Trace simulate(const SimSettings& s) {
  const std::vector<PathSegment> path = s.path.empty() ? parse_path("straight", s.duration_s) : s.path;
  validate(s, path);
  const Timeline timeline(path, s);
  const double total = timeline.total();
  check(total <= kMaxDuration, "the walk must not be longer than 3600 s");

  // Independent random streams, so that e.g. the noise level does not change the gait.
  std::mt19937_64 master(s.seed);
  std::mt19937_64 gait_rng(master()), tremor_rng(master()), orient_rng(master()),
      accel_rng(master()), gyro_rng(master()), mag_rng(master());

  const GaitGrid grid = walk_grid(s, timeline, total, gait_rng);
  const Quat random_q = random_rotation(orient_rng);  // always drawn: the stream stays the same
  const std::vector<HeelStrike> strikes = heel_strikes(grid, total);
  const Impact impact = impact_displacement(s, grid, strikes);
  const PhonePose pose = phone_pose(s, grid, impact, tremor_rng, random_q);
  const PoseSignals signals(pose, grid.h, s.gravity_mps2);

  Trace trace;
  sample_sensors(s, signals, total, accel_rng, gyro_rng, mag_rng, trace);
  trace.truth = truth_rows(timeline, signals, total);
  trace.has_truth = true;
  for (const HeelStrike& hs : strikes) trace.steps.push_back(hs.t);
  trace.has_steps = true;
  trace.meta = sim_meta(s, path);
  return trace;
}

}  // namespace walkcompass::sim
