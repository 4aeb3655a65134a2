#include "walkcompass/sensor_health.hpp"

#include <algorithm>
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

namespace walkcompass {

const char* sensor_status_message(std::uint32_t bit) noexcept {
  switch (bit) {
    case kSensorAccelInG:
      return "accelerometer in g (mean |a| near 1 with gravity's direction): rescaled to m/s^2 "
             "(x 9.80665); pass m/s^2 to avoid the restart at the decision";
    case kSensorAccelNoGravity:
      return "accelerometer without gravity (mean |a| below half of 1 g: linear acceleration?): "
             "pass the raw accelerometer, gravity included (Android TYPE_ACCELEROMETER)";
    case kSensorGyroInDegrees:
      return "gyroscope in deg/s (the tilt it predicts for gravity is many times the tilt the "
             "accelerometer shows, or a reading beyond 2000 deg/s in rad/s): rescaled to rad/s";
    case kSensorAccelStopped:
      return "accelerometer stopped while other sensors went on: no steps after it";
    case kSensorGyroStopped:
      return "gyroscope stopped while the accelerometer went on: degraded mode (no gyroscope) "
             "from there";
    case kSensorMagStopped:
      return "magnetometer stopped while other sensors went on: north carried by the gyroscope "
             "from there";
    case kSensorAccelStarved:
      return "accelerometer below the usable rate (20 Hz): heel strikes are missed or late";
    case kSensorGyroStarved:
      return "gyroscope below the usable rate (20 Hz): degraded mode (no gyroscope) while it is";
    case kSensorMagImplausible:
      return "magnetometer implausible (zero, stuck, or a field magnitude that is not the Earth's: "
             "nT or gauss instead of uT?): no compass from it";
    case kSensorLateSamples:
      return "samples arrived late (behind another sensor's newest sample): push every sensor as "
             "it arrives, in time order";
    case kSensorAccelSaturated:
      return "accelerometer clipped at its range or beyond a body's acceleration";
    case kSensorDipOpposite:
      return "the magnetic field dips the other way than the model's at the site: an axis sign "
             "convention is wrong (an iOS recording read as Android or the reverse? --format, "
             "meta.json \"os\"): headings may be 180 deg off";
    case kSensorMagRescaled:
      return "magnetometer in nT or gauss (its mean field is the Earth's x 1000 or / 100): "
             "rescaled to uT; no compass before the decision";
    default:
      return "";
  }
}

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr std::uint32_t kStoppedBit[3] = {kSensorAccelStopped, kSensorGyroStopped,
                                          kSensorMagStopped};
constexpr std::uint32_t kStarvedBit[3] = {kSensorAccelStarved, kSensorGyroStarved, 0};
// Intervals before a rate is judged (a few, so that 5 Hz is found within ~2 s).
constexpr int kMinIntervals = 8;
// Starved until the rate is back above min_rate_hz by this factor (hysteresis).
constexpr double kRateHysteresis = 1.25;
}  // namespace

StreamHealth::StreamHealth(const HealthSettings& settings, double stop_s,
                           double reference_field_ut, double reference_dip_deg)
    : s_(settings), stop_s_(stop_s) {
  model_dip_deg_ = reference_dip_deg;
  dip_pending_ = reference_field_ut > 0.0 && std::abs(reference_dip_deg) >= s_.dip_min_deg;
  for (double& t : first_t_) t = std::nan("");
  if (reference_field_ut > 0.0) {
    field_min_ = reference_field_ut / s_.field_factor;
    field_max_ = reference_field_ut * s_.field_factor;
  } else {
    field_min_ = s_.min_field_ut;
    field_max_ = s_.max_field_ut;
  }
}

void StreamHealth::set(std::uint32_t bit, double t) noexcept {
  if (status_ & bit) return;
  status_ |= bit;
  for (int i = 0; i < kSensorStatusBits; ++i)
    if (bit == (1u << i)) first_t_[i] = t;
}

double StreamHealth::first_time(std::uint32_t bit) const noexcept {
  for (int i = 0; i < kSensorStatusBits; ++i)
    if (bit == (1u << i)) return first_t_[i];
  return std::nan("");
}

double StreamHealth::rate_hz(SensorKind kind) const noexcept {
  const double dt = mean_dt_[static_cast<int>(kind)];
  return dt > 0.0 ? 1.0 / dt : 0.0;
}

StreamHealth::Verdict StreamHealth::update(SensorKind kind, double t, const Vec3& v) {
  const int k = static_cast<int>(kind);
  Verdict r;
  if (t < newest_t_ - s_.late_s) {
    r.late = true;
    ++late_;
    set(kSensorLateSamples, t);
  }
  // Stopped: another stream silent for longer than stop_s while this one went on without a gap
  // since before that stream's last sample (a gap shared by all is a gap, not a stop).
  if (seen_[k] && t - last_t_[k] <= stop_s_) {
    for (int j = 0; j < 3; ++j) {
      if (j == k || !seen_[j] || stopped_[j]) continue;
      if (segment_start_[k] <= last_t_[j] && t - last_t_[j] > stop_s_) {
        stopped_[j] = true;
        set(kStoppedBit[j], last_t_[j]);
      }
    }
  }
  update_rate(k, t);
  const double prev_t = last_t_[k];
  last_t_[k] = t;
  if (t > newest_t_) newest_t_ = t;

  switch (kind) {
    case SensorKind::accelerometer: on_accelerometer(t, v, r); break;
    case SensorKind::gyroscope: on_gyroscope(t, v, prev_t, r); break;
    case SensorKind::magnetometer: on_magnetometer(t, v, r); break;
  }
  return r;
}

// The stream's rate (starved below min_rate_hz) and its segments between gaps.
void StreamHealth::update_rate(int k, double t) noexcept {
  if (seen_[k]) {
    const double dt = t - last_t_[k];
    stopped_[k] = false;  // going again (the estimator's gap reset restarts after it)
    if (dt > stop_s_) {
      intervals_[k] = 0;
      segment_start_[k] = t;
    } else if (dt > 0.0) {
      const double w = 1.0 / static_cast<double>(std::max(s_.rate_intervals, 1));
      mean_dt_[k] = intervals_[k] == 0 ? dt : mean_dt_[k] + w * (dt - mean_dt_[k]);
      ++intervals_[k];
      if (kStarvedBit[k] != 0 && intervals_[k] >= kMinIntervals) {
        const double limit = 1.0 / s_.min_rate_hz;  // s
        if (!starved_[k] && mean_dt_[k] > limit) {
          starved_[k] = true;
          set(kStarvedBit[k], t);
        } else if (starved_[k] && mean_dt_[k] * kRateHysteresis < limit) {
          starved_[k] = false;
        }
      }
    }
  } else {
    seen_[k] = true;
    segment_start_[k] = t;
  }
}

// Units of the accelerometer (g or m/s^2, from its first samples) and the tilt of gravity it
// shows (low-passed), for the gyroscope's units.
void StreamHealth::on_accelerometer(double t, const Vec3& v, Verdict& r) {
  if (accel_n_ < s_.accel_unit_samples) {
    accel_norm_sum_ += v.norm();
    accel_sum_ += v;
    if (++accel_n_ == s_.accel_unit_samples) {
      const double n = static_cast<double>(accel_n_);
      const double mean = accel_norm_sum_ / n, mean_vector = accel_sum_.norm() / n;
      if (mean >= s_.accel_g_min && mean <= s_.accel_g_max &&
          mean_vector >= s_.accel_g_min_mean_vector) {
        accel_scale_ = kG;
        set(kSensorAccelInG, t);
        r.units_decided = true;
      } else if (mean < 0.5 * kG) {
        set(kSensorAccelNoGravity, t);
      }
    }
  }
  r.scale = accel_scale_;
  const bool tilt = !gyro_decided_ && gyro_seen_;  // the gyroscope's units still to decide
  if (!(tilt || dip_pending_) || accel_n_ < s_.accel_unit_samples) return;
  const Vec3 a = v * accel_scale_;
  const double n = a.norm();
  if (!(n > 1e-6)) return;
  const Vec3 u = a / n;
  if (up_lp_.isZero(0.0)) {
    up_lp_ = u;
  } else {
    const double dt = std::clamp(t - last_accel_t_, 0.0, 0.2);
    const Vec3 next = (up_lp_ + (dt / (s_.tilt_lowpass_s + dt)) * (u - up_lp_)).normalized();
    if (tilt) tilt_accel_ += (next - up_lp_).norm();  // chord = angle for small steps
    up_lp_ = next;
  }
  last_accel_t_ = t;
}

// Units of the gyroscope: the tilt of gravity it predicts against the accelerometer's.
void StreamHealth::on_gyroscope(double t, const Vec3& v, double prev_t, Verdict& r) {
  const bool first = !gyro_seen_;
  gyro_seen_ = true;
  if (!gyro_decided_) {
    bool degrees = v.norm() > s_.max_gyro_rad_s;
    if (!degrees && !first && !up_lp_.isZero(0.0)) {
      const double dt = std::clamp(t - prev_t, 0.0, 0.2);
      tilt_gyro_ += (v - v.dot(up_lp_) * up_lp_).norm() * dt;  // rad, rate across gravity
    }
    if (degrees || tilt_accel_ >= s_.tilt_path_rad) {
      gyro_decided_ = true;
      if (degrees || tilt_gyro_ > s_.gyro_degree_ratio * tilt_accel_) {
        gyro_scale_ = kDegToRad;
        set(kSensorGyroInDegrees, t);
        r.units_decided = true;
      }
    }
  }
  r.scale = gyro_scale_;
}

// Units of the magnetometer (nT, gauss) and whether its field is the Earth's.
void StreamHealth::on_magnetometer(double t, const Vec3& v, Verdict& r) {
  const double n = v.norm() * field_scale_;
  ++field_n_;
  const int window = std::max(s_.field_samples, 1);
  field_ += (n - field_) / static_cast<double>(std::min(field_n_, window));
  if (field_n_ == window && field_scale_ == 1.0) {
    // nT or gauss: the Earth's field x 1000 or / 100.
    const double lo = s_.earth_field_min_ut, hi = s_.earth_field_max_ut;
    if (field_ >= lo * 1e3 && field_ <= hi * 1e3) field_scale_ = 1e-3;
    if (field_ >= lo * 1e-2 && field_ <= hi * 1e-2) field_scale_ = 1e2;
    if (field_scale_ != 1.0) {
      field_ *= field_scale_;
      set(kSensorMagRescaled, t);
    }
  }
  r.scale = field_scale_;
  if (dip_pending_ && !up_lp_.isZero(0.0) && n > 1e-6) {
    // The dip: the angle of the field below the horizontal, positive down.
    dip_sine_sum_ -= v.dot(up_lp_) / v.norm();
    if (++dip_n_ >= s_.dip_samples) {
      dip_pending_ = false;
      const double dip_deg =
          std::asin(std::clamp(dip_sine_sum_ / static_cast<double>(dip_n_), -1.0, 1.0)) / kDegToRad;
      if (dip_deg * model_dip_deg_ < 0.0 && std::abs(dip_deg) >= s_.dip_min_deg)
        set(kSensorDipOpposite, t);
    }
  }
  if (field_n_ == 1 || v != last_field_) constant_since_ = t;
  last_field_ = v;
  // Before the unit is decided a field that is not in uT is set aside (no compass).
  const bool stuck = t - constant_since_ >= s_.constant_field_s;
  const bool bad = stuck || !(field_ >= field_min_) || !(field_ <= field_max_);
  // Said once the unit had its chance (the first `field_samples`), or when stuck.
  if (bad && (stuck || field_n_ >= window)) set(kSensorMagImplausible, t);
  mag_bad_ = bad;
}

}  // namespace walkcompass
