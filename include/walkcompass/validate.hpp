// walkcompass — the one check of the estimator's settings: which values are possible, with their
// units. The command-line tool and the C API call it instead of keeping their own ranges.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "walkcompass/settings.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass {

/// The values a numeric setting may take: lo..hi (each end open or closed), in `unit`.
struct SettingRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;  ///< true: lo itself is refused
  bool hi_open = false;  ///< true: hi itself is refused
  std::string_view unit;  ///< e.g. "s", "deg", "uT"; empty for a count or a fraction
  /// Interval notation with the unit, e.g. "(0, 60] s" or "[0, 1]".
  [[nodiscard]] std::string text() const;
  [[nodiscard]] bool contains(double v) const noexcept;  ///< false for NaN and infinities
};

/// One refused setting.
struct SettingError {
  std::string setting;  ///< member path in EstimatorSettings, e.g. "local.palm_turn_lead"
  double value = 0.0;   ///< the value refused (an enum as its number)
  std::string allowed;  ///< what is allowed, e.g. "[0, 2] s" or "> steps.min_interval"
  /// "local.palm_turn_lead = 3: allowed [0, 2] s"
  [[nodiscard]] std::string message() const;
};

/// Every setting that is out of its range, in declaration order (empty: the settings are
/// usable). Impossible values are refused: NaN, infinities, negative times, windows that do not
/// fit the bounded memory, fractions outside 0..1, enums outside their values, a longest step
/// interval not above the shortest, an even sign vote.
[[nodiscard]] std::vector<SettingError> validate(const EstimatorSettings& settings);

/// The site policy, one for the CLI, meta.json and the C API (docs/bad-input.md, "Site"): a date is
/// a decimal year in kSiteYearMin..kSiteYearMax (outside the magnetic model's own span it is used
/// with a warning: io::site_date_warning), a height in kSiteAltMinM..kSiteAltMaxM (the World
/// Magnetic Model's range, m above the WGS-84 ellipsoid).
inline constexpr double kSiteYearMin = 1900.0;     ///< decimal year
inline constexpr double kSiteYearMax = 2100.0;     ///< decimal year
inline constexpr double kSiteAltMinM = -1000.0;    ///< m
inline constexpr double kSiteAltMaxM = 850000.0;   ///< m

/// The site given for the World Magnetic Model (global/batch.hpp, settings_for_site): latitude,
/// longitude, height and date within the site policy above. Settings names "site.lat_deg",
/// "site.lon_deg", "site.alt_m", "site.date_year"; an absent location or date is no error.
[[nodiscard]] std::vector<SettingError> validate_site(const TraceMeta& site);

/// The range of a numeric setting by its member path ("history", "local.palm_turn_lead",
/// "site.lat_deg", ...), for help texts; nullopt for a name without one.
[[nodiscard]] std::optional<SettingRange> setting_range(std::string_view setting);

}  // namespace walkcompass
