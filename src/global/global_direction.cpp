// walkcompass — the global walking heading: four north sources (see global_direction.hpp and
// docs/global.md).
#include "walkcompass/global/global_direction.hpp"
#include "walkcompass/ring_buffer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "walkcompass/global/imt.hpp"
#include "util/fast_math.hpp"

namespace walkcompass {
namespace {

using detail::wrap_pi;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double wrap_360(double d) {
  d = std::fmod(d, 360.0);
  return d < 0.0 ? d + 360.0 : d;
}
double azimuth(const Vec3& v) { return std::atan2(v.x(), v.y()); }

constexpr double kMaxMagnetometerRate = 250.0;  // Hz, sizes the fixed sample buffers

// Median of v, reordering v (no copy).
double median_in_place(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Kalman filter on x = (alpha, b): north azimuth in the levelled frame and its drift rate (the
// frame's unobserved yaw bias), alpha' = b.
struct HeadingKalman {
  bool init = false;
  double t = 0.0;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();

  static void propagate(Eigen::Vector2d& x, Eigen::Matrix2d& P, double dt, double qa, double qb) {
    if (dt <= 0.0) return;
    Eigen::Matrix2d F;
    F << 1.0, dt, 0.0, 1.0;
    Eigen::Matrix2d Q;
    Q << qa * dt + qb * dt * dt * dt / 3.0, qb * dt * dt / 2.0, qb * dt * dt / 2.0, qb * dt;
    x = F * x;
    x(0) = wrap_pi(x(0));
    P = F * P * F.transpose() + Q;
  }
  void predict(double to, double qa, double qb) {
    if (!init) return;
    propagate(x, P, std::min(to - t, 5.0), qa, qb);
    if (to > t) t = to;
  }
  // Robust (Huber) update with an azimuth measurement z of variance R. Returns the weight used.
  double update(double z, double R, double huber_k) {
    const double nu = wrap_pi(z - x(0));
    double S = P(0, 0) + R;
    const double r = std::abs(nu) / std::sqrt(S);
    double w = 1.0;
    if (r > huber_k) {
      w = huber_k / r;
      S = P(0, 0) + R / w;
    }
    const Eigen::Vector2d K = P.col(0) / S;
    x += K * nu;
    x(0) = wrap_pi(x(0));
    Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity();
    I_KH(0, 0) -= K(0);
    I_KH(1, 0) -= K(1);
    P = I_KH * P;
    P = 0.5 * (P + P.transpose());
    return w;
  }
};

struct MagSample {
  double t;
  Vec3 level;
};

}  // namespace

std::string_view to_string(NorthSource s) noexcept {
  switch (s) {
    case NorthSource::compass: return "compass";
    case NorthSource::complementary: return "complementary";
    case NorthSource::fusion: return "fusion";
    case NorthSource::imt: return "imt";
    case NorthSource::tracking: return "tracking";
    case NorthSource::robust: return "robust";
  }
  return "fusion";
}

std::optional<NorthSource> north_source_from_string(std::string_view s) noexcept {
  for (NorthSource n : {NorthSource::compass, NorthSource::complementary, NorthSource::fusion,
                        NorthSource::imt, NorthSource::tracking, NorthSource::robust}) {
    if (s == to_string(n)) return n;
  }
  return std::nullopt;
}

struct GlobalDirection::Impl {
  GlobalDirectionSettings s;
  // compass baseline
  // Fixed-capacity buffers (no allocation per sample): sized for a magnetometer at up to
  // kMaxMagnetometerRate over their time windows.
  RingBuffer<MagSample> compass;
  Vec3 compass_sum = Vec3::Zero();
  bool have_mag = false;
  double last_mag_t = 0.0;
  // complementary baseline
  bool have_comp = false;
  double comp_alpha = 0.0;
  double palm_alpha = 0.0;  // rad, the palm's complementary north (palm_complementary), per block
  double track_alpha = 0.0;  // rad, north in the levelled frame (tracking filter)
  double track_drift = 0.0;  // rad/s, its drift
  RobustNorth robust;        // NorthSource::robust (the tracking loop runs beside it)
  Vec3 north_block_sum = Vec3::Zero();  // µT, levelled field summed since the filters' last step
  double north_step_t = 0.0;            // s, time of that step
  double north_block_end = 0.0;         // s, the next step at the first sample from then on
  // End of the block (on the grid of s.north_block) after time t; with blocks of 0, t itself.
  [[nodiscard]] double next_block_end(double t) const {
    if (!(s.north_block > 0.0)) return t;
    return (std::floor(t / s.north_block) + 1.0) * s.north_block;
  }
  // fusion / imt
  HeadingKalman kf;
  std::optional<double> last_fix_t;
  RingBuffer<MagSample> window;
  double next_update = -1e300;
  struct RefEntry {
    double t, field, dip;
  };
  RingBuffer<RefEntry> ref_buf;
  std::vector<double> ref_f, ref_d;  // scratch for the reference medians, reserved once
  double ref_field = 0.0, ref_dip = 0.0;
  bool have_ref = false;
  // imt
  Vec3 lp = Vec3::Zero();
  bool have_lp = false;
  double last_triplet_t = -1e300;
  RingBuffer<imt::ImtSample> recent{4};
  Vec3 pos_step = Vec3::Zero();
  Vec3 vel = Vec3::Zero();
  Vec3 walk_dir = Vec3::UnitY();
  double t_step = 0.0;
  bool have_step = false;
  std::size_t fixes = 0, triplets = 0;
  std::vector<NorthMeasurement>* sink = nullptr;  // offline recording (record_measurements)

  void record(double t, double z, double variance, double spread_ut = 0.0) {
    if (sink) sink->push_back(NorthMeasurement{t, z, variance, spread_ut});
  }

  explicit Impl(const GlobalDirectionSettings& st)
      : s(st),
        compass(capacity_for(st.compass_average)),
        robust(st.robust),
        window(capacity_for(st.fusion_window)),
        ref_buf(static_cast<std::size_t>(std::ceil(st.reference_memory /
                                                   std::max(st.fusion_interval, 0.01))) + 8) {
    ref_f.reserve(ref_buf.capacity());
    ref_d.reserve(ref_buf.capacity());
    reset();
  }
  static std::size_t capacity_for(double seconds) {
    return static_cast<std::size_t>(std::ceil(std::max(seconds, 0.0) * kMaxMagnetometerRate)) + 8;
  }

  void reset() {
    compass.clear();
    compass_sum.setZero();
    have_mag = false;
    have_comp = false;
    track_alpha = track_drift = 0.0;
    robust.reset();
    north_block_sum.setZero();
    kf = HeadingKalman{};
    last_fix_t.reset();
    window.clear();
    next_update = -1e300;
    ref_buf.clear();
    have_ref = s.reference_field_ut > 0.0;
    ref_field = s.reference_field_ut;
    ref_dip = s.reference_dip_deg;
    have_lp = false;
    last_triplet_t = -1e300;
    recent.clear();
    pos_step.setZero();
    vel.setZero();
    walk_dir = Vec3::UnitY();
    have_step = false;
    fixes = triplets = 0;
  }

  [[nodiscard]] double qa() const { return s.north_noise * s.north_noise; }
  [[nodiscard]] double qb() const { return s.yaw_bias_noise * s.yaw_bias_noise; }

  [[nodiscard]] std::optional<double> compass_azimuth() const {
    const Vec3 h(compass_sum.x(), compass_sum.y(), 0.0);
    if (compass.empty() || h.norm() < 1e-9) return std::nullopt;
    return azimuth(h);
  }

  [[nodiscard]] Vec3 position_at(double t) const {
    if (!have_step) return Vec3::Zero();
    return pos_step + vel * std::clamp(t - t_step, 0.0, 1.5);
  }

  void kalman_start(double t, double z, double sigma) {
    kf.init = true;
    kf.t = t;
    kf.x = Eigen::Vector2d(z, 0.0);
    kf.P.setZero();
    kf.P(0, 0) = sigma * sigma;
    kf.P(1, 1) = s.initial_bias_sigma * s.initial_bias_sigma;
  }

  void fusion_update(double t) {
    if (window.size() < 3 || window.back().t - window.front().t < 0.7 * s.fusion_window) return;
    Vec3 mean = Vec3::Zero();
    double mag = 0.0;
    for (const auto& m : window) {
      mean += m.level;
      mag += m.level.norm();
    }
    const double n = static_cast<double>(window.size());
    mean /= n;
    mag /= n;
    double var = 0.0;
    for (const auto& m : window) var += (m.level - mean).squaredNorm();
    const double rms = std::sqrt(var / n);  // quasi-static test: the levelled field is constant
    const double hnorm = std::hypot(mean.x(), mean.y());
    if (hnorm < 1e-6) return;
    const double dip = std::atan2(-mean.z(), hnorm) / kDeg;
    const double z = azimuth(mean);

    // Adaptive reference (magnitude and dip of the building's quasi-static field).
    if (rms <= s.reference_static_max) {
      if (ref_buf.full()) ref_buf.pop_front();
      ref_buf.push_back(RefEntry{t, mag, dip});
      while (!ref_buf.empty() && ref_buf.front().t < t - s.reference_memory) ref_buf.pop_front();
      if (static_cast<int>(ref_buf.size()) >= s.reference_min_count) {
        ref_f.clear();
        ref_d.clear();
        for (const auto& e : ref_buf) {
          ref_f.push_back(e.field);
          ref_d.push_back(e.dip);
        }
        double mf = median_in_place(ref_f), md = median_in_place(ref_d);
        if (s.reference_field_ut > 0.0) {
          mf = std::clamp(mf, s.reference_field_ut - s.reference_max_offset_ut,
                          s.reference_field_ut + s.reference_max_offset_ut);
          md = std::clamp(md, s.reference_dip_deg - s.reference_max_offset_deg,
                          s.reference_dip_deg + s.reference_max_offset_deg);
        }
        ref_field = mf;
        ref_dip = md;
        have_ref = true;
      }
    }

    if (s.source != NorthSource::fusion) {  // recording for the smoother: ungated readings
      record(t, z, s.compass_sigma * s.compass_sigma, rms);
      return;
    }
    if (!kf.init) {
      kalman_start(t, z, s.initial_north_sigma);
      record(t, z, s.initial_north_sigma * s.initial_north_sigma);
      return;
    }
    kf.predict(t, qa(), qb());
    if (rms > s.static_max) return;
    double factor = 1.0 + (rms / s.static_scale) * (rms / s.static_scale);
    if (have_ref) {
      const double df = std::abs(mag - ref_field);
      const double dd = std::abs(dip - ref_dip);
      if (df > s.magnitude_max || dd > s.dip_max) return;
      factor *= 1.0 + (df / s.magnitude_scale) * (df / s.magnitude_scale);
      factor *= 1.0 + (dd / s.dip_scale) * (dd / s.dip_scale);
    }
    kf.update(z, s.compass_sigma * s.compass_sigma * factor, s.huber_k);
    record(t, z, s.compass_sigma * s.compass_sigma * factor);
    kf.x(1) = std::clamp(kf.x(1), -s.max_yaw_drift, s.max_yaw_drift);
    if (factor < 4.0) last_fix_t = t;
  }

  void imt_sample(double t, const Vec3& level) {
    const double dt = have_mag ? std::clamp(t - last_mag_t, 0.0, 0.5) : 0.0;
    if (!have_lp) {
      lp = level;
      have_lp = true;
    } else {
      const double a = detail::one_minus_exp_neg(2.0 * kPi * s.imt_lowpass_hz * dt);
      lp += a * (level - lp);
    }
    if (!have_step || t - last_triplet_t < s.imt_spacing) return;
    last_triplet_t = t;
    if (imt_clean_fix(t)) return;
    if (recent.full()) recent.pop_front();
    recent.push_back(imt::ImtSample{t, lp, position_at(t)});
    while (recent.size() > 3) recent.pop_front();
    if (recent.size() < 3 || recent.back().t - recent.front().t > 3.0 * s.imt_spacing) return;
    const std::array<imt::ImtSample, 3> tri = {recent[0], recent[1], recent[2]};
    imt::ImtSettings is;
    is.step_deg = s.imt_step_deg;
    is.field_ut = s.reference_field_ut > 0.0 ? s.reference_field_ut : lp.norm();
    is.dip_deg = s.reference_field_ut > 0.0 ? s.reference_dip_deg
                                             : std::atan2(-lp.z(), std::hypot(lp.x(), lp.y())) / kDeg;
    const Vec3 sway(-walk_dir.y(), walk_dir.x(), 0.0);
    if (!imt::triplet_qualifies(tri, sway.normalized(), is)) return;
    ++triplets;
    const auto ca = compass_azimuth();
    const auto fix = imt::solve(tri, ca ? *ca : azimuth(lp), is);
    if (!fix || fix->confidence < s.imt_min_confidence) return;
    ++fixes;
    const double R = s.imt_fix_sigma * s.imt_fix_sigma / fix->confidence;
    record(t, fix->azimuth, R);
    if (!kf.init) {
      kalman_start(t, fix->azimuth, std::sqrt(R));
    } else {
      kf.predict(t, qa(), qb());
      kf.update(fix->azimuth, R, s.huber_k);
    }
    last_fix_t = t;
  }

  // The clean-field rule (GlobalDirectionSettings::imt_clean_field_ut): the field equals the
  // Earth's, so north is where the compass says. Returns whether it made a fix.
  bool imt_clean_fix(double t) {
    if (s.imt_clean_field_ut <= 0.0 || s.reference_field_ut <= 0.0) return false;
    const double h = std::hypot(lp.x(), lp.y());
    if (h < 1e-6) return false;
    const double dip = std::atan2(-lp.z(), h) / kDeg;
    if (std::abs(lp.norm() - s.reference_field_ut) > s.imt_clean_field_ut ||
        std::abs(dip - s.reference_dip_deg) > s.imt_clean_dip_deg)
      return false;
    const double z = azimuth(lp);
    const double R = s.imt_fix_sigma * s.imt_fix_sigma;
    ++fixes;
    record(t, z, R);
    if (!kf.init) {
      kalman_start(t, z, std::sqrt(R));
    } else {
      kf.predict(t, qa(), qb());
      kf.update(z, R, s.huber_k);
    }
    last_fix_t = t;
    return true;
  }

  void magnetometer(double t, const Vec3& field, const Quat& q) {
    const Vec3 level = q * field;
    if (!level.allFinite()) return;
    // compass: 1 s average
    if (compass.full()) {  // faster than kMaxMagnetometerRate: the window shortens
      compass_sum -= compass.front().level;
      compass.pop_front();
    }
    compass.push_back(MagSample{t, level});
    compass_sum += level;
    while (!compass.empty() && compass.front().t < t - s.compass_average) {
      compass_sum -= compass.front().level;
      compass.pop_front();
    }
    // Azimuths by atan2_fast (a few ulp from std::atan2, a third of its cost). Only the selected
    // source's filter runs (north() reads no other).
    if (!have_comp) {
      comp_alpha = track_alpha = palm_alpha = detail::atan2_fast(level.x(), level.y());
      track_drift = 0.0;
      have_comp = true;
      north_block_sum.setZero();
      north_step_t = t;
      north_block_end = next_block_end(t);
    } else if (s.source == NorthSource::complementary) {
      // The baseline as issue 3 defines it: one step per sample.
      const double raw = detail::atan2_fast(level.x(), level.y());
      const double dt = std::clamp(t - north_step_t, 0.0, 1.0);
      comp_alpha = complementary_step(comp_alpha, raw, dt);
      north_step_t = t;
    } else if (s.source == NorthSource::tracking || s.source == NorthSource::robust) {
      // One step per block of samples (s.north_block) on the azimuth of their mean levelled
      // field. (Their mean unit horizontal direction, each sample counting alike as in one step
      // per sample, scored the same on the corpus, within 0.1 deg, at a square root and a
      // division more per sample.) Blocks end on a fixed time grid, so that which samples
      // share a block does not depend on where the trace starts (a raw recording and its
      // corpus copy, shifted by 0.07 ms, differed by up to 2.5 deg with blocks counted from
      // their first sample: RawReadersEqualNative).
      north_block_sum += level;
      if (t >= north_block_end) {
        const double raw = detail::atan2_fast(north_block_sum.x(), north_block_sum.y());
        const double dt = std::clamp(t - north_step_t, 0.0, 1.0);
        track(raw, dt);
        if (s.source == NorthSource::robust && s.palm_complementary)
          palm_alpha = complementary_step(palm_alpha, raw, dt);
        north_block_sum.setZero();
        north_step_t = t;
        north_block_end = next_block_end(t);
      }
      if (s.source == NorthSource::robust) robust.update(t, level, track_drift);
    }
    if (s.source == NorthSource::fusion ||
        (sink && (s.source == NorthSource::compass || s.source == NorthSource::complementary ||
                  s.source == NorthSource::tracking || s.source == NorthSource::robust))) {
      if (window.full()) window.pop_front();
      window.push_back(MagSample{t, level});
      while (!window.empty() && window.front().t < t - s.fusion_window) window.pop_front();
      if (t >= next_update) {
        fusion_update(t);
        next_update = t + s.fusion_interval;
      }
    } else if (s.source == NorthSource::imt) {
      imt_sample(t, level);
    }
    have_mag = true;
    last_mag_t = t;
  }

  // One step of the first-order complementary filter (tau complementary_tau) toward `raw`: the
  // baseline per sample, the palm's north (palm_complementary) per block.
  [[nodiscard]] double complementary_step(double alpha, double raw, double dt) const {
    return wrap_pi(alpha + std::min(dt / s.complementary_tau, 1.0) * wrap_pi(raw - alpha));
  }

  // Tracking filter: north in the levelled frame drifts at the gyroscope's residual bias about
  // gravity (unobservable to the attitude filter's accelerometer correction; iOS gyroscopes are
  // not bias-corrected). A first-order complementary filter lags such a ramp by bias x tau; this
  // one (a type-2 loop, critically damped, natural frequency 1 / tracking_time) learns the drift
  // and follows it without lag.
  void track(double raw, double dt) {
    const double wn = 1.0 / s.tracking_time;
    const double e = wrap_pi(raw - track_alpha);
    track_alpha = wrap_pi(track_alpha + track_drift * dt + std::min(2.0 * wn * dt, 1.0) * e);
    track_drift = std::clamp(track_drift + wn * wn * dt * e, -s.tracking_max_drift, s.tracking_max_drift);
  }

  void step(double t, const Vec3& walk) {
    const Vec3 w(walk.x(), walk.y(), 0.0);
    if (w.norm() < 1e-9) return;
    const Vec3 u = w.normalized();
    if (!have_step) {
      pos_step = Vec3::Zero();
      vel.setZero();
      have_step = true;
    } else {
      const double dt = t - t_step;
      pos_step = position_at(t);
      vel = dt > 0.25 && dt < 2.0 ? Vec3(u * (s.imt_step_length / dt)) : Vec3(Vec3::Zero());
    }
    t_step = t;
    walk_dir = u;
  }

  // North azimuth and its 1-sigma (rad) of the selected source at t.
  [[nodiscard]] bool palm_north(Placement placement) const {
    return s.source == NorthSource::robust && s.palm_complementary && placement == Placement::palm && have_comp;
  }

  [[nodiscard]] std::optional<std::pair<double, double>> north(double t, Placement placement = Placement::unknown) const {
    if (palm_north(placement)) return std::pair{palm_alpha, s.complementary_sigma_deg * kDeg};
    switch (s.source) {
      case NorthSource::compass: {
        const auto a = compass_azimuth();
        if (!a) return std::nullopt;
        return std::pair{*a, s.compass_sigma_deg * kDeg};
      }
      case NorthSource::complementary:
        if (!have_comp) return std::nullopt;
        return std::pair{comp_alpha, s.complementary_sigma_deg * kDeg};
      case NorthSource::tracking:
        if (!have_comp) return std::nullopt;
        return std::pair{track_alpha, s.tracking_sigma_deg * kDeg};
      case NorthSource::robust:
        // Until its first reading (one bucket), the tracking loop's north.
        if (const auto a = robust.azimuth(t)) return std::pair{*a, robust.sigma()};
        if (!have_comp) return std::nullopt;
        return std::pair{track_alpha, s.tracking_sigma_deg * kDeg};
      case NorthSource::fusion:
      case NorthSource::imt: {
        if (!kf.init) return std::nullopt;
        Eigen::Vector2d x = kf.x;
        Eigen::Matrix2d P = kf.P;
        HeadingKalman::propagate(x, P, std::min(t - kf.t, 5.0), qa(), qb());
        return std::pair{wrap_pi(x(0)), std::sqrt(std::max(P(0, 0), 0.0))};
      }
    }
    return std::nullopt;
  }
};

GlobalDirection::GlobalDirection(const GlobalDirectionSettings& settings)
    : impl_(std::make_shared<Impl>(settings)) {}

void GlobalDirection::update_magnetometer(double t, const Vec3& field_ut, const Quat& device_to_level) {
  impl_->magnetometer(t, field_ut, device_to_level);
}

void GlobalDirection::record_measurements(std::vector<NorthMeasurement>* sink) {
  impl_->sink = sink;
}

void GlobalDirection::update_step(double t, const Vec3& walk_level, const Quat& /*device_to_level*/) {
  impl_->step(t, walk_level);
}

std::optional<GlobalHeading> GlobalDirection::heading(double t, const Vec3& walk_level,
                                                      const Quat& device_to_level,
                                                      std::optional<double> local_sigma_deg,
                                                      Placement placement) const {
  const Impl& m = *impl_;
  const Vec3 w(walk_level.x(), walk_level.y(), 0.0);
  if (w.norm() < 1e-9) return std::nullopt;
  const auto n = m.north(t, placement);
  if (!n) return std::nullopt;
  const double decl = m.s.have_declination ? m.s.declination_deg : 0.0;
  GlobalHeading h;
  h.source = m.palm_north(placement) ? NorthSource::complementary : m.s.source;
  h.heading_deg = wrap_360((azimuth(w) - n->first) / kDeg + decl);
  const double sn = n->second / kDeg;
  const double sl = local_sigma_deg.value_or(m.s.local_sigma_deg);
  h.sigma_deg = std::sqrt(sn * sn + sl * sl);
  if (const auto ca = m.compass_azimuth()) {
    h.compass_heading_deg = wrap_360((azimuth(w) - *ca) / kDeg + decl);
  }
  const Vec3 north_level(std::sin(n->first), std::cos(n->first), 0.0);
  h.north_device = (device_to_level.conjugate() * north_level).normalized();
  if (m.s.source == NorthSource::compass || m.s.source == NorthSource::complementary ||
      m.s.source == NorthSource::tracking || m.s.source == NorthSource::robust) {
    h.fix_age_s = 0.0;
  } else if (m.last_fix_t) {
    h.fix_age_s = std::max(0.0, t - *m.last_fix_t);
  }
  return h;
}

void GlobalDirection::reset() { impl_->reset(); }
const GlobalDirectionSettings& GlobalDirection::settings() const noexcept { return impl_->s; }
std::optional<double> GlobalDirection::north_azimuth(double t) const {
  const auto n = impl_->north(t);
  if (!n) return std::nullopt;
  return n->first;
}
double GlobalDirection::reference_field_ut() const noexcept { return impl_->ref_field; }
double GlobalDirection::reference_dip_deg() const noexcept { return impl_->ref_dip; }
std::size_t GlobalDirection::imt_fixes() const noexcept { return impl_->fixes; }
std::size_t GlobalDirection::imt_triplets() const noexcept { return impl_->triplets; }

void apply_heading(StepEvent& e, const GlobalHeading& h) {
  e.heading_deg = h.heading_deg;
  e.heading_sigma_deg = h.sigma_deg;
  e.compass_heading_deg = h.compass_heading_deg;
  e.north_device = h.north_device;
  e.north_source = to_string(h.source);
  e.magnetic_fix_age_s = h.fix_age_s;
}

}  // namespace walkcompass
