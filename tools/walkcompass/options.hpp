// Options shared by the sub-commands that run the estimator.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "walkcompass/io/input_summary.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/settings.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass::cli {

struct EstimatorOptions {
  std::string method = "hwa";
  std::string placement = "auto";
  std::string anchor = "auto";
  double palm_axis_prior = LocalDirectionSettings{}.palm_axis_prior;
  double palm_turn_lead = LocalDirectionSettings{}.palm_turn_lead;  // s
  std::string north = "robust";
  /// Offline: north smoothed forward and backward over the whole recording (reads it whole).
  bool smooth = false;
  double imt_clean_field_ut = 2.0;  ///< µT, IMT's clean-field rule (0: the paper's IMT alone)
  double north_spread_ut = RobustNorthSettings{}.spread_scale_ut;  ///< µT (0: readings alike)
  double attitude_bias_rate = AttitudeSettings{}.bias_rate_scale;  ///< rad/s (0: every rate)
  double attitude_rejection = AttitudeSettings{}.accel_rejection;  ///< m/s^2
  double north_window = RobustNorthSettings{}.window;  ///< s, the robust fit's readings
  int north_lost_readings = RobustNorthSettings{}.lost_readings;  ///< readings (0: scheduled only)
  double north_tracking_time = GlobalDirectionSettings{}.tracking_time;  ///< s
  int north_palm_complementary = GlobalDirectionSettings{}.palm_complementary ? 1 : 0;  ///< 0 or 1
  std::optional<double> lat_deg, lon_deg, alt_km;
  std::string date;  ///< decimal year or YYYY-MM-DD; empty: meta.json's
  std::vector<std::string> set;  ///< --set PATH=VALUE, applied last (set_option.hpp)
};

/// A refused option value or combination: the command exits with code 2 (usage).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The estimator's options of a sub-command; after parsing, check_options() refuses values out
/// of range (validate.hpp) before the command runs.
void add_estimator_options(CLI::App& cmd, EstimatorOptions& o);
/// Throws UsageError naming each option whose value validate() or validate_site() refuses.
void check_options(const EstimatorOptions& o);
/// Settings from the options; "--placement meta" takes meta.json's placement. Location and date
/// for the World Magnetic Model (declination, field, dip) come from --lat/--lon/--date, else
/// from meta.json; `quiet` = false says on stderr when there is neither (magnetic north).
EstimatorSettings make_settings(const EstimatorOptions& o, const TraceMeta& meta,
                                bool quiet = true);

/// The --strict flag of every command that reads input (docs/bad-input.md).
void add_strict_option(CLI::App& cmd, bool& strict);
/// The --columns option (a CSV file of any layout: docs/formats.md "Any CSV file"); `spec`
/// receives the map as written.
void add_columns_option(CLI::App& cmd, std::string& spec);
/// The parsed map of --columns (nullopt when it was not given); throws InputError naming
/// --columns for a bad map.
[[nodiscard]] std::optional<io::ColumnMap> column_map(const std::string& spec);

/// The input summary of `path` on stderr, every line starting with `prefix` (e.g.
/// "walkcompass: "): rows read, used, rejected per stream (with reasons and the first line
/// numbers when some were rejected), then the warnings.
void print_input_summary(std::string_view prefix, const std::string& path,
                         const io::InputSummary& summary);

}  // namespace walkcompass::cli
