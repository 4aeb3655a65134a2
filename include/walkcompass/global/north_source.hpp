// walkcompass — the north sources (paper section 4.3, and beyond it): their one table of names
// and the one interface each implements. GlobalDirection (global_direction.hpp) composes them.
//
// Every source estimates alpha(t), the azimuth of magnetic north in the levelled frame
// (attitude/attitude_filter.hpp: z up, yaw the gyroscope's integral), from magnetometer samples
// rotated into that frame. Azimuths are atan2(x, y) there (clockwise from +y seen from above).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// Which estimate of north the heading uses (`--north`). docs/research/constants-north.md has
/// each source's constants; docs/research/north.md compares them.
enum class NorthSource : std::uint8_t {
  compass,        ///< the raw tilt-compensated magnetometer, 1 s average (baseline)
  complementary,  ///< gyro + compass complementary filter, time constant `tau` (baseline)
  fusion,         ///< Kalman filter on (north azimuth, yaw bias), gated compass updates
  imt,            ///< Iterative Magnetic Triangulation fixes (paper, Algorithm 1) + gyro between
  /// Second-order complementary filter: also tracks the drift of the gyroscope's heading (its
  /// bias about gravity), which a first-order one turns into a lag of bias x tau (beyond the
  /// paper; docs/research/north.md, "Drift tracking")
  tracking,
  /// Robust (Tukey biweight) fit of north's azimuth and drift over the last minute of compass
  /// readings, its scale from their own scatter: the readings where most agree, disturbed ones
  /// left out (beyond the paper; robust_north.hpp, docs/research/north.md "Robust window")
  robust,
};

/// One row of the table of north sources: the source, its name (`--north`, the north_source
/// output column) and its C API code (wc_north_source in walkcompass.h).
struct NorthSourceName {
  NorthSource source;
  std::string_view name;
  std::int32_t c_code;
};

/// The one table of north-source names, in the order of their C API codes.
inline constexpr std::array<NorthSourceName, 6> kNorthSourceNames{{
    {NorthSource::robust, "robust", 0},
    {NorthSource::tracking, "tracking", 1},
    {NorthSource::complementary, "complementary", 2},
    {NorthSource::fusion, "fusion", 3},
    {NorthSource::imt, "imt", 4},
    {NorthSource::compass, "compass", 5},
}};

/// The source's name in kNorthSourceNames.
[[nodiscard]] std::string_view to_string(NorthSource s) noexcept;
/// The source of that name in kNorthSourceNames; nullopt otherwise.
[[nodiscard]] std::optional<NorthSource> north_source_from_string(std::string_view s) noexcept;
/// The source of that C API code (wc_north_source) in kNorthSourceNames; nullopt otherwise.
[[nodiscard]] std::optional<NorthSource> north_source_from_c_code(std::int32_t code) noexcept;

/// North as a source states it: azimuth in the levelled frame and its 1-sigma.
struct NorthEstimate {
  double azimuth_rad = 0.0;  ///< rad, atan2(x, y) of magnetic north in the levelled frame
  double sigma_rad = 0.0;    ///< rad, 1-sigma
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

/// The interface of a north source. Samples come in non-decreasing time.
class NorthFilter {
 public:
  NorthFilter() = default;
  NorthFilter(const NorthFilter&) = default;
  NorthFilter& operator=(const NorthFilter&) = default;
  virtual ~NorthFilter() = default;

  /// One magnetometer sample (µT) rotated into the levelled frame, at time t (s); finite.
  virtual void update(double t, const Vec3& level_ut) = 0;
  /// A step's walking direction (levelled frame, horizontal unit) at heel-strike time t (s):
  /// only IMT places the phone with it.
  virtual void update_step(double t, const Vec3& walk_level);
  /// North at time t (s); empty until the source knows it.
  [[nodiscard]] virtual std::optional<NorthEstimate> north(double t) const = 0;
  /// s since the last magnetic update the source accepted at time t (s); continuous sources
  /// (every sample counts): 0. Empty before any.
  [[nodiscard]] virtual std::optional<double> fix_age_s(double t) const;
  /// Whether the source records its own accepted readings (record_to); the others get the
  /// ungated 1 s compass readings (GlobalDirection::record_measurements).
  [[nodiscard]] virtual bool records_own_readings() const noexcept;
  /// Offline only: every reading accepted from now on goes to `sink` (nullptr stops).
  virtual void record_to(std::vector<NorthMeasurement>* sink);
  virtual void reset() = 0;
};

}  // namespace walkcompass
