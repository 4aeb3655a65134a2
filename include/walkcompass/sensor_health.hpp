// walkcompass — sensor health in the streaming core: readings a walking body cannot produce
// (docs/bad-input.md, "Sensor health"). Per sample, no allocation, no I/O.
#pragma once

#include <cstddef>
#include <cstdint>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// Values and their reasons: docs/research/constants-local.md, "Sensor health".
struct HealthSettings {
  /// m/s^2, an accelerometer sample whose magnitude is beyond this is not a walking body's (8 g:
  /// heel strikes at a phone reach 3-5 g): it is replaced by the last plausible sample.
  double max_body_accel = 78.4532;
  /// samples, a run of at least this many equal readings of one axis at a full-scale value
  /// (2, 4, 8 or 16 g) is the sensor clipping at its range
  int saturation_run = 3;
  /// 1, a clipped reading lies this fraction of full scale below it (calibration, last bit)
  double saturation_margin = 0.05;
  /// deg, a step whose heading sigma (or local sigma without a heading) is above this carries
  /// kStepLowConfidence: a direction a user should not trust
  double low_confidence_sigma_deg = 45.0;

  // Streams (StreamHealth). A stream silent for longer than EstimatorSettings::gap_reset while
  // another goes on has stopped (the same bound as the gap reset: one policy).
  /// Hz, an accelerometer or gyroscope slower than this is starved: a heel-strike peak lasts
  /// ~50 ms and a walking phone turns at the step rate and its harmonics (2-6 Hz), which fewer
  /// than 20 samples a second do not follow (the same bound as `info`'s "too slow")
  double min_rate_hz = 20.0;
  /// intervals, the rate is the mean interval over about this many (exponential average)
  int rate_intervals = 16;
  /// s, a sample this far behind the newest sample of another sensor is late: the estimator
  /// has already used the others' samples of that time without it
  double late_s = 0.1;

  // Units, decided from the data (docs/bad-input.md, "Sensor health").
  /// samples, the accelerometer's first this many decide m/s^2 or g (0.25-1 s at 50-200 Hz)
  int accel_unit_samples = 50;
  /// raw units, mean |a| within [0.5, 2] with a mean vector of at least 0.5 is gravity in g: a
  /// walking body's mean specific force is 1 g +- 10%, in m/s^2 it is 9.8, and gravity removed
  /// (linear acceleration) leaves a mean vector near 0
  double accel_g_min = 0.5;
  double accel_g_max = 2.0;
  double accel_g_min_mean_vector = 0.5;
  /// rad, the gravity direction must have tilted this much (path length, accelerometer low-passed
  /// over `tilt_lowpass_s`) before the gyroscope's units are decided
  double tilt_path_rad = 1.0;
  /// s, time constant of the accelerometer low-pass that gives the gravity direction
  double tilt_lowpass_s = 0.1;
  /// 1, the gyroscope is in deg/s when the tilt it predicts for gravity (its rate across
  /// gravity, integrated) is more than this times the tilt the accelerometer shows: in rad/s the
  /// ratio is ~1 (above with the low-pass), in deg/s ~57; 8 is their geometric middle
  double gyro_degree_ratio = 8.0;
  /// rad/s, a reading beyond this is not rad/s: phone gyroscopes clip at 2000 deg/s (34.9 rad/s)
  double max_gyro_rad_s = 40.0;
  /// uT, a field whose mean magnitude is outside [min, max] is not a field in uT: zeros, nT
  /// (x 1000) or gauss (/ 100). The Earth's is 22-67 uT; a factor 10 either side separates the
  /// units from disturbances, which the north sources weigh themselves (the corpus's largest
  /// mean over `field_samples`: 257 uT beside a magnet). With a site
  /// (GlobalDirectionSettings::reference_field_ut) the bounds are that field / and x `field_factor`
  double min_field_ut = 2.5;
  double max_field_ut = 650.0;
  double field_factor = 10.0;
  /// uT, after `field_samples` samples a mean field magnitude within these bounds x 1000 is in
  /// nT, within them / 100 in gauss: rescaled (the Earth's is 22-67 uT anywhere; the ranges do
  /// not overlap the plausible one above)
  double earth_field_min_ut = 10.0;
  double earth_field_max_ut = 200.0;
  /// samples, magnetometer samples whose mean dip (against the accelerometer's gravity) is
  /// compared with the model's at the site; deg, only where the model's dip is at least
  /// `dip_min_deg` (near the magnetic equator the sign says nothing) and the measured one too
  int dip_samples = 500;
  double dip_min_deg = 20.0;
  /// samples, the field's magnitude is the mean over about this many (exponential average)
  int field_samples = 32;
  /// s, a magnetometer repeating the same vector this long is stuck (a real one's noise moves
  /// its last bits every sample; the corpus's longest repeat is 2.07 s, an app repeating its
  /// last reading)
  double constant_field_s = 3.0;
};

/// What the accelerometer health check says about one sample.
enum class AccelVerdict : std::uint8_t {
  ok,
  saturated,    ///< the sensor clips at its range (kept: a clipped walk still has its steps)
  implausible,  ///< beyond a body's acceleration (replaced by the last plausible sample)
};

/// Accelerometer health over a stream: saturation runs and implausible magnitudes, counted.
class AccelerometerHealth {
 public:
  explicit AccelerometerHealth(const HealthSettings& settings = {}) : s_(settings) {}

  /// One sample (m/s^2, gravity included).
  AccelVerdict update(const Vec3& a);
  void reset() { *this = AccelerometerHealth(s_); }

  [[nodiscard]] std::size_t saturated() const noexcept { return saturated_; }
  [[nodiscard]] std::size_t implausible() const noexcept { return implausible_; }

 private:
  HealthSettings s_;
  double last_[3] = {0.0, 0.0, 0.0};
  int run_[3] = {0, 0, 0};  // equal full-scale readings in a row, per axis
  std::size_t saturated_ = 0;
  std::size_t implausible_ = 0;
};

/// What StreamHealth found over a recording (bit set; mirrored as WC_SENSOR_* in walkcompass.h).
/// Each bit, once set, stays set; the current state is StreamHealth's *_usable().
enum SensorStatus : std::uint32_t {
  kSensorOk = 0,
  kSensorAccelInG = 1u << 0,         ///< accelerometer in g: rescaled to m/s^2 (decided from data)
  kSensorAccelNoGravity = 1u << 1,   ///< accelerometer without gravity (linear acceleration)
  kSensorGyroInDegrees = 1u << 2,    ///< gyroscope in deg/s: rescaled to rad/s (decided from data)
  kSensorAccelStopped = 1u << 3,     ///< the accelerometer stopped while others went on
  kSensorGyroStopped = 1u << 4,      ///< the gyroscope stopped (or had one sample): degraded mode
  kSensorMagStopped = 1u << 5,       ///< the magnetometer stopped while others went on
  kSensorAccelStarved = 1u << 6,     ///< accelerometer below min_rate_hz
  kSensorGyroStarved = 1u << 7,      ///< gyroscope below min_rate_hz: degraded mode
  kSensorMagImplausible = 1u << 8,   ///< field zero, stuck, or its magnitude not the Earth's
  kSensorLateSamples = 1u << 9,      ///< samples arrived late_s or more behind another sensor's
  kSensorAccelSaturated = 1u << 10,  ///< accelerometer clipped or beyond a body's (AccelerometerHealth)
  kSensorMagRescaled = 1u << 11,     ///< magnetometer in nT or gauss: rescaled to uT (decided from data)
  /// the field's dip has the opposite sign of the model's at the site: an axis convention is
  /// wrong (said, not corrected: which sensor is flipped is not told by the dip alone)
  kSensorDipOpposite = 1u << 12,
};
/// SensorStatus bits in use (bit i for i < kSensorStatusBits).
inline constexpr int kSensorStatusBits = 13;

/// A static English sentence for one SensorStatus bit ("" for none or several).
[[nodiscard]] const char* sensor_status_message(std::uint32_t bit) noexcept;

/// Health of the three streams, one sample at a time in the order they are used: stopped and
/// starved streams, late samples, and units decided from the data. Fixed memory, no I/O.
class StreamHealth {
 public:
  /// `stop_s` (s): a stream silent longer than this while another goes on has stopped.
  /// `reference_field_ut` (uT, 0: unknown): the model's field at the site, `reference_dip_deg`
  /// (deg, positive down) its dip.
  StreamHealth(const HealthSettings& settings, double stop_s, double reference_field_ut,
               double reference_dip_deg = 0.0);

  /// What update() says about one sample.
  struct Verdict {
    double scale = 1.0;           ///< multiply the reading by this (units rescaled)
    bool units_decided = false;   ///< a unit was decided with this sample: what came before was
                                  ///< read in the wrong one (the caller restarts its state)
    bool late = false;            ///< behind another sensor's newest by late_s or more
  };
  /// One sample (kind 0 accelerometer, 1 gyroscope, 2 magnetometer), time s, raw reading.
  Verdict update(SensorKind kind, double t, const Vec3& v);

  /// False while the gyroscope is stopped or starved (or never seen): use the degraded mode.
  [[nodiscard]] bool gyro_usable() const noexcept { return gyro_seen_ && !stopped_[1] && !starved_[1]; }
  [[nodiscard]] bool accel_usable() const noexcept { return !stopped_[0] && !starved_[0]; }
  /// False while the field is zero, stuck or of an implausible magnitude: no compass from it.
  [[nodiscard]] bool mag_usable() const noexcept { return !mag_bad_; }
  [[nodiscard]] std::uint32_t status() const noexcept { return status_; }
  /// s, the time at which `bit` was first set (NaN if never).
  [[nodiscard]] double first_time(std::uint32_t bit) const noexcept;
  [[nodiscard]] std::size_t late_samples() const noexcept { return late_; }
  /// Mean field magnitude (uT, raw units) and the gyroscope/accelerometer tilt ratio so far
  /// (0 before any tilt): the numbers behind the unit decisions, for `info`.
  [[nodiscard]] double field_magnitude() const noexcept { return field_; }
  [[nodiscard]] double tilt_ratio() const noexcept {
    return tilt_accel_ > 0.0 ? tilt_gyro_ / tilt_accel_ : 0.0;
  }
  /// Hz, the current rate estimate of a stream (0 before two samples).
  [[nodiscard]] double rate_hz(SensorKind kind) const noexcept;

 private:
  void set(std::uint32_t bit, double t) noexcept;
  void update_rate(int k, double t) noexcept;
  void on_accelerometer(double t, const Vec3& v, Verdict& r);
  void on_gyroscope(double t, const Vec3& v, double prev_t, Verdict& r);
  void on_magnetometer(double t, const Vec3& v, Verdict& r);

  HealthSettings s_;
  double stop_s_;
  double field_min_, field_max_;  // uT
  std::uint32_t status_ = kSensorOk;
  double first_t_[kSensorStatusBits];
  double newest_t_ = -1e300;
  double last_t_[3] = {0.0, 0.0, 0.0};
  bool seen_[3] = {false, false, false};
  double segment_start_[3] = {0.0, 0.0, 0.0};  // s, first sample after the stream's last gap
  bool gyro_seen_ = false;
  bool stopped_[3] = {false, false, false};
  bool starved_[3] = {false, false, false};
  double mean_dt_[3] = {0.0, 0.0, 0.0};  // s, exponential average of the intervals
  int intervals_[3] = {0, 0, 0};
  std::size_t late_ = 0;
  // Accelerometer units.
  int accel_n_ = 0;
  double accel_norm_sum_ = 0.0;
  Vec3 accel_sum_ = Vec3::Zero();
  double accel_scale_ = 1.0;
  // Gyroscope units: tilt of gravity seen by the accelerometer and predicted by the gyroscope.
  bool gyro_decided_ = false;
  double gyro_scale_ = 1.0;
  Vec3 up_lp_ = Vec3::Zero();  // low-passed unit specific force (0: none yet)
  double last_accel_t_ = 0.0;
  double tilt_accel_ = 0.0, tilt_gyro_ = 0.0;  // rad, path lengths
  // Magnetometer.
  double field_ = 0.0;  // uT, exponential average of |m| (rescaled)
  double field_scale_ = 1.0;  // uT per unit of the readings
  int field_n_ = 0;
  Vec3 last_field_ = Vec3::Zero();
  double constant_since_ = 0.0;  // s, first sample of the current run of equal vectors
  bool mag_bad_ = false;
  // The dip's sign against the model's (only with a site whose dip is large enough).
  double model_dip_deg_ = 0.0;
  bool dip_pending_ = false;
  int dip_n_ = 0;
  double dip_sine_sum_ = 0.0;  // sum of (unit field . down)
};

/// True when `v` (m/s^2) is within `margin` (fraction) below a common full-scale range
/// (2, 4, 8 or 16 g) or at most 2% above it.
[[nodiscard]] bool at_full_scale(double v, double margin) noexcept;

}  // namespace walkcompass
