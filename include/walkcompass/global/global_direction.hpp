// walkcompass — the global walking heading (paper section 4.3): where magnetic north lies in the
// estimator's levelled reference frame, despite indoor magnetic interference, and the walking
// heading from true north that follows.
//
// The levelled frame (attitude/attitude_filter.hpp) has z up and a yaw that is the gyroscope's
// integral: it drifts slowly (unobserved yaw bias) but is blind to magnetic interference. North
// is therefore an azimuth alpha(t) in that frame, nearly constant; the north sources differ in
// how they estimate it from magnetometer readings rotated into the frame. Azimuths are
// atan2(x, y) in the levelled frame (clockwise from +y seen from above). The heading of a
// horizontal walking vector w is azimuth(w) - alpha + declination. docs/global.md has the details.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "walkcompass/global/robust_north.hpp"
#include "walkcompass/step_event.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass {

/// Which estimate of north the heading uses (`--north`).
enum class NorthSource : std::uint8_t {
  compass,        ///< the raw tilt-compensated magnetometer, 1 s average (baseline)
  complementary,  ///< gyro + compass complementary filter, time constant `tau` (baseline)
  fusion,         ///< Kalman filter on (north azimuth, yaw bias), gated compass updates
  imt,            ///< Iterative Magnetic Triangulation fixes (paper, Algorithm 1) + gyro between
  /// Second-order complementary filter: also tracks the drift of the gyroscope's heading (its
  /// bias about gravity), which a first-order one turns into a lag of bias x tau (beyond the
  /// paper; docs/global.md, "Drift tracking")
  tracking,
  /// Robust (Tukey biweight) fit of north's azimuth and drift over the last minute of compass
  /// readings, its scale from their own scatter: the readings where most agree, disturbed ones
  /// left out (beyond the paper; robust_north.hpp, docs/global.md "Robust window")
  robust,
};

[[nodiscard]] std::string_view to_string(NorthSource s) noexcept;
/// "compass", "complementary", "fusion", "imt", "tracking", "robust"; nullopt otherwise.
[[nodiscard]] std::optional<NorthSource> north_source_from_string(std::string_view s) noexcept;

struct GlobalDirectionSettings {
  NorthSource source = NorthSource::fusion;
  double declination_deg = 0.0;  ///< deg east, added to magnetic headings (from the WMM)
  bool have_declination = false; ///< false: headings are relative to MAGNETIC north
  double reference_field_ut = 0.0;  ///< µT, WMM total intensity at the site (0: unknown)
  double reference_dip_deg = 0.0;   ///< deg, WMM inclination at the site (positive down)
  double complementary_tau = 10.0;  ///< s, time constant of the complementary baseline
  double compass_average = 1.0;     ///< s, averaging of the raw compass baseline
  /// deg, 1-sigma of the local walking direction, combined in quadrature into a heading's sigma
  /// when the step brings none of its own (StepEvent::local_sigma_deg; docs/global.md)
  double local_sigma_deg = 10.0;
  double compass_sigma_deg = 15.0;        ///< deg, stated 1-sigma of the compass baseline's north
  double complementary_sigma_deg = 10.0;  ///< deg, stated 1-sigma of the complementary's north
  /// s, 1/natural frequency of the tracking filter (critically damped); fitted on Guillaume's
  /// traces among 10, 15, 20, 30 s, and also the best on Thibaud's (docs/global.md)
  double tracking_time = 15.0;
  double tracking_max_drift = 0.2;   ///< rad/s, clamp of its drift (iOS gyroscopes: up to 0.1)
  double tracking_sigma_deg = 10.0;  ///< deg, stated 1-sigma of the tracking filter's north
  /// s: the tracking filter steps once per block of magnetometer samples this long, on the
  /// azimuth of the block's mean levelled field, instead of once per sample (one azimuth per
  /// block: docs/performance.md). Far below its time, `tracking_time`; 0 = every sample. (The
  /// complementary baseline keeps one step per sample.)
  double north_block = 0.1;
  /// The robust window fit (NorthSource::robust; its tracking loop above supplies a drift
  /// candidate and north until its first reading)
  RobustNorthSettings robust;
  /// With NorthSource::robust, causal only: for a step in the palm (heading()'s placement),
  /// north from the complementary filter (complementary_tau, one step per north_block) instead
  /// of the robust fit. In the palm the phone is held level and steady and the plain mean beat
  /// the fit on both Inria users (north only, placement given, disturbed / undisturbed
  /// medians: Guillaume 4.4 / 3.1 against 5.8 / 3.2 deg, Thibaud 6.2 / 2.4 against 8.7 / 2.2),
  /// whose slope, extrapolated to the window's end, carries a disturbance on (docs/global.md,
  /// "North in the palm"). Offline (--smooth) the centred fit has no such end and is kept.
  bool palm_complementary = true;
  // Fusion (Kalman) tunables, each with its unit:
  double yaw_bias_noise = 1e-4;     ///< rad/s/sqrt(s), random walk of the frame's yaw drift
  double north_noise = 1e-3;        ///< rad/sqrt(s), random walk of north in the frame
  double compass_sigma = 0.35;      ///< rad, 1-sigma of one quasi-static compass reading
  double initial_north_sigma = 0.5;  ///< rad, 1-sigma of the first (ungated) reading
  double initial_bias_sigma = 0.01;  ///< rad/s, 1-sigma of the yaw drift at start
  double fusion_window = 1.0;       ///< s, window of the quasi-static field test
  double fusion_interval = 0.25;    ///< s, one compass update per this
  /// µT RMS: deviation of the levelled field from its window mean that halves a reading's
  /// weight (noise and tilt errors give ~0.5-1); readings above `static_max` are rejected.
  double static_scale = 3.0;
  double static_max = 18.0;
  double magnitude_scale = 3.0;     ///< µT, |field| - reference that halves the weight
  double magnitude_max = 15.0;      ///< µT, rejected beyond
  double dip_scale = 3.0;           ///< deg, dip - reference that halves the weight
  double dip_max = 15.0;            ///< deg, rejected beyond
  double max_yaw_drift = 0.02;      ///< rad/s, clamp of the learnt drift of north in the frame
  double huber_k = 1.5;             ///< normalised innovation beyond which Huber down-weights
  /// Adaptive reference: median of the magnitude and dip of quasi-static windows (static RMS below
  /// `reference_static_max` µT) over the last `reference_memory` s, once `reference_min_count`
  /// exist; clamped to the WMM +- `reference_max_offset_ut` µT / `reference_max_offset_deg`.
  double reference_static_max = 2.0;
  double reference_memory = 60.0;
  int reference_min_count = 8;
  double reference_max_offset_ut = 15.0;
  double reference_max_offset_deg = 15.0;
  // IMT (imt.hpp has the triangulation's own settings; these are the streaming part):
  double imt_lowpass_hz = 1.0;      ///< Hz, first-order low-pass of the levelled magnetometer
  double imt_spacing = 0.3;         ///< s between the vectors of a triplet
  double imt_step_length = 0.7;     ///< m per step, for the phone's positions
  double imt_step_deg = 1.0;        ///< deg, candidate spacing
  double imt_fix_sigma = 0.25;      ///< rad, 1-sigma of a fix of confidence 1 (grows 1/sqrt(c))
  double imt_min_confidence = 0.2;  ///< fixes below this are dropped
  /// Beyond the paper: where the low-passed field matches the reference (WMM magnitude within
  /// this many µT and dip within imt_clean_dip_deg) there is no interference to triangulate
  /// (every candidate fits: the pick is arbitrary, docs/global.md "Simulated corridor"), so
  /// the compass azimuth itself is the fix, with confidence 1. 0 disables: the paper's IMT alone
  /// (on the simulated corridor the rule brings IMT's fixes from 13.7 to 2.3 deg; on the corpus
  /// it helps or is neutral nearly everywhere: docs/global.md "IMT's clean-field rule").
  double imt_clean_field_ut = 2.0;
  double imt_clean_dip_deg = 2.0;  ///< deg
  double fix_max_age = 2.0;         ///< s, a magnetic update at most this old counts as a fix
};

/// One reading of north that a source accepted (offline smoothing, global/smoother.hpp): the
/// azimuth of magnetic north in the levelled frame (rad) and the variance it was weighted with
/// (rad^2, before the Huber down-weighting).
struct NorthMeasurement {
  double t = 0.0;            ///< s
  double azimuth_rad = 0.0;  ///< rad, atan2(x, y) of north in the levelled frame
  double variance_rad2 = 0.0;
  /// µT, RMS deviation of the levelled field over the reading's window from its mean (how
  /// steady the field was; 0 where the source does not say: RobustNorthSettings::spread_scale_ut)
  double field_spread_ut = 0.0;
};

/// What the estimator attaches to a step event.
struct GlobalHeading {
  double heading_deg = 0.0;        ///< walking heading, degrees clockwise from (true) north
  double sigma_deg = 0.0;          ///< 1-sigma (north and local direction)
  std::optional<double> compass_heading_deg;  ///< same walking direction, raw compass as north
  Vec3 north_device = Vec3::UnitY();          ///< magnetic north, device frame, unit, horizontal
  NorthSource source = NorthSource::fusion;
  /// s since the last magnetic update the source accepted (compass / complementary: 0); empty
  /// before any.
  std::optional<double> fix_age_s;
};

/// Copies a heading into a step event's global fields.
void apply_heading(StepEvent& event, const GlobalHeading& heading);

class GlobalDirection {
 public:
  explicit GlobalDirection(const GlobalDirectionSettings& settings = {});
  /// One magnetometer sample (µT, device frame) with the attitude at its time (device -> levelled).
  /// Samples must come in non-decreasing time.
  void update_magnetometer(double t, const Vec3& field_ut, const Quat& device_to_level);
  /// A step's walking direction (levelled frame, horizontal unit) at heel-strike time t, with the
  /// attitude then (for IMT: the phone's positions advance one step length along it).
  void update_step(double t, const Vec3& walk_level, const Quat& device_to_level);
  /// The heading of `walk_level` at time t; empty until north is known. `local_sigma_deg`: the
  /// walking direction's own 1-sigma (deg, StepEvent::local_sigma_deg), combined in quadrature
  /// with north's; empty: settings().local_sigma_deg.
  /// `placement`: where the phone is at this step (the palm may take another north:
  /// GlobalDirectionSettings::palm_complementary).
  [[nodiscard]] std::optional<GlobalHeading> heading(
      double t, const Vec3& walk_level, const Quat& device_to_level,
      std::optional<double> local_sigma_deg = std::nullopt,
      Placement placement = Placement::unknown) const;
  void reset();
  [[nodiscard]] const GlobalDirectionSettings& settings() const noexcept;

  /// Offline only: every north reading the source accepts from now on is appended to `sink`
  /// (nullptr stops). fusion: its gated, weighted compass readings; imt: its fixes; compass and
  /// complementary: the same 1 s compass readings every fusion_interval s, ungated, variance
  /// compass_sigma^2. Allocates (the sink grows): not for a phone's streaming loop.
  void record_measurements(std::vector<NorthMeasurement>* sink);

  /// Diagnostics: north azimuth (rad, levelled frame) of the selected source; the current
  /// reference magnitude (µT) and dip (deg) of the fusion gates; IMT fixes so far.
  [[nodiscard]] std::optional<double> north_azimuth(double t) const;
  [[nodiscard]] double reference_field_ut() const noexcept;
  [[nodiscard]] double reference_dip_deg() const noexcept;
  [[nodiscard]] std::size_t imt_fixes() const noexcept;
  [[nodiscard]] std::size_t imt_triplets() const noexcept;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace walkcompass
