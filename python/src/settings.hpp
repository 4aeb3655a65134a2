// walkcompass Python package — the settings of `walkcompass run` by their option names
// (--north robust -> north="robust"), checked with the CLI's ranges and mapped onto
// walkcompass::EstimatorSettings the way the CLI maps them (tools/walkcompass/options.cpp).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "walkcompass/global/global_direction.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/settings.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass::python {

/// A setting that is unknown or out of range; `name` is the setting's name (Python ValueError).
class SettingError : public std::invalid_argument {
 public:
  SettingError(std::string name, const std::string& what)
      : std::invalid_argument("setting '" + name + "': " + what), name_(std::move(name)) {}
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
};

/// One setting's value as given from Python (kept as text, a number or a flag).
struct SettingValue {
  enum class Kind { text, number, flag } kind = Kind::text;
  std::string text;
  double number = 0.0;
  bool flag = false;
};

/// The CLI's estimator options (names as `walkcompass run --help`, '-' written '_').
struct RunOptions {
  std::string method = "hwa";
  std::string placement = "auto";
  std::string anchor = "auto";
  double palm_axis_prior = LocalDirectionSettings{}.palm_axis_prior;
  double palm_turn_lead = LocalDirectionSettings{}.palm_turn_lead;         // s
  std::string north = "robust";
  bool smooth = false;                   ///< offline: north smoothed forward and backward
  double imt_clean_field_ut = 2.0;       ///< µT
  double north_spread_ut = RobustNorthSettings{}.spread_scale_ut;  ///< µT
  std::optional<double> lat_deg, lon_deg, alt_km;
  std::string date;                      ///< decimal year or YYYY-MM-DD
  bool strict = false;                   ///< reading: the first bad row is an error
  std::optional<io::ColumnMap> columns;  ///< reading: a CSV file of any layout
};

/// The names parse_options accepts, in `walkcompass run --help` order.
[[nodiscard]] std::vector<std::string> setting_names();

/// Checks every (name, value) and returns the options; throws SettingError naming the setting.
[[nodiscard]] RunOptions parse_options(const std::vector<std::pair<std::string, SettingValue>>& kv);

/// The estimator settings for `options` and a recording's `meta` (site and placement "meta"),
/// as `walkcompass run` makes them.
[[nodiscard]] EstimatorSettings make_settings(const RunOptions& options, const TraceMeta& meta);

}  // namespace walkcompass::python
