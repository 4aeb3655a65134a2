#include "options.hpp"

#include <iostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "walkcompass/geomag/decimal_year.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/validate.hpp"
#include "set_option.hpp"

namespace walkcompass::cli {

namespace {

// The setting (validate.hpp's member path) behind each numeric option, for its allowed range in
// the help text and for naming the option in an error.
struct OptionSetting {
  std::string_view option;
  std::string_view setting;
};
constexpr OptionSetting kOptionSettings[] = {
    {"--palm-axis-prior", "local.palm_axis_prior"},
    {"--palm-turn-lead", "local.palm_turn_lead"},
    {"--imt-clean-field", "global.imt_clean_field_ut"},
    {"--north-spread", "global.robust.spread_scale_ut"},
    {"--attitude-bias-rate", "attitude.bias_rate_scale"},
    {"--attitude-rejection", "attitude.accel_rejection"},
    {"--north-window", "global.robust.window"},
    {"--north-lost-readings", "global.robust.lost_readings"},
    {"--north-tracking-time", "global.tracking_time"},
    {"--lat", "site.lat_deg"},
    {"--lon", "site.lon_deg"},
    {"--date", "site.date_year"},
};

// "--palm-turn-lead: local.palm_turn_lead = 3: allowed [0, 2] s; ..." for every refused value.
std::string describe(const std::vector<SettingError>& errors) {
  std::string why;
  for (const SettingError& e : errors) {
    if (!why.empty()) why += "; ";
    for (const OptionSetting& m : kOptionSettings)
      if (m.setting == e.setting) (why += m.option) += ": ";
    why += e.message();
  }
  return why;
}

// The site that --lat, --lon, --alt-km and --date give (nothing of meta.json's).
TraceMeta option_site(const EstimatorOptions& o) {
  TraceMeta site;
  if (o.lat_deg || o.lon_deg) {
    if (!o.lat_deg || !o.lon_deg) throw UsageError("--lat and --lon go together");
    site.location = GeoLocation{*o.lat_deg, *o.lon_deg, o.alt_km.value_or(0.0) * 1000.0};
  }
  if (!o.date.empty()) {
    site.date_year = geomag::parse_decimal_year(o.date);
    if (!site.date_year)
      throw UsageError("--date: '" + o.date + "' is neither a decimal year nor YYYY-MM-DD");
  }
  return site;
}

}  // namespace

void check_options(const EstimatorOptions& o) {
  std::vector<SettingError> errors = validate_site(option_site(o));
  const std::vector<SettingError> more = validate(make_settings(o, TraceMeta{}));
  errors.insert(errors.end(), more.begin(), more.end());
  if (!errors.empty()) throw UsageError(describe(errors));
}

// The options that tune the estimator's constants, listed after the others in --help.
constexpr const char* kResearchGroup = "Research (the constants of docs/research/constants-*.md)";

void add_estimator_options(CLI::App& cmd, EstimatorOptions& o) {
  cmd.add_option("--method", o.method,
                 "local-direction rules: 'hwa' (from the human-walk analysis) or 'paper' (the\n"
                 "MobiSys 2014 paper's section 4.2 as written)")
      ->check(CLI::IsMember({"hwa", "paper"}))
      ->capture_default_str();
  cmd.add_option("--placement", o.placement,
                 "where the phone is carried: auto (classify), palm, pocket, swing, ear, or meta\n"
                 "(meta.json's placement)")
      ->check(CLI::IsMember({"auto", "palm", "pocket", "swing", "ear", "meta"}))
      ->capture_default_str();
  cmd.add_option("--palm-axis-prior", o.palm_axis_prior,
                 "in the palm, the output is the phone's own axis (portrait, landscape by its\n"
                 "tilt): a phone held in front points where you walk. 0 = the estimate")
      ->capture_default_str();
  cmd.add_option("--palm-turn-lead", o.palm_turn_lead,
                 "s: in the palm, turn the direction toward a turn by atan(lead x turn rate), the\n"
                 "phone's own direction of travel. 0 = the body's direction")
      ->capture_default_str();
  cmd.add_option("--anchor", o.anchor,
                 "heel-strike signal: auto (by placement), gravity (acceleration along gravity) or\n"
                 "sum (of the three axes: the paper's pocket rule)")
      ->check(CLI::IsMember({"auto", "gravity", "sum"}))
      ->capture_default_str();
  cmd.add_option("--north", o.north,
                 "north for heading_deg: robust (a robust fit of the last 60 s of compass\n"
                 "readings; in the palm the complementary's north), tracking (gyro + compass,\n"
                 "learns the drift), complementary (gyro + compass, tau 10 s), fusion (Kalman),\n"
                 "imt (paper section 4.3) or compass (raw). docs/research/north.md compares them")
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const auto& n : kNorthSourceNames) names.emplace_back(n.name);
        return names;
      }()))
      ->capture_default_str();
  cmd.add_option("--imt-clean-field", o.imt_clean_field_ut,
                 "uT, with --north imt: where the field matches the WMM within this, the compass\n"
                 "is the fix. 0 = the paper's IMT alone")
      ->capture_default_str();
  cmd.add_option("--north-spread", o.north_spread_ut,
                 "uT, with --north robust: a 1 s compass reading counts by 1 / (1 + (spread /\n"
                 "this)^2), spread = how much the levelled field changed within it. 0 = every\n"
                 "reading alike")
      ->capture_default_str();
  cmd.add_option("--north-window", o.north_window,
                 "s, with --north robust: the fit uses the 1 s compass readings of the last this")
      ->capture_default_str();
  cmd.add_option("--north-lost-readings", o.north_lost_readings,
                 "with --north robust: search for north again as soon as this many newest readings\n"
                 "all lie beyond the fit's scale. 0 = only every 20 s")
      ->capture_default_str();
  cmd.add_option("--north-tracking-time", o.north_tracking_time,
                 "s, the tracking loop's 1 / natural frequency (--north tracking, and robust's north\n"
                 "before its first reading and its drift hint)")
      ->capture_default_str();
  cmd.add_option("--north-palm-complementary", o.north_palm_complementary,
                 "with --north robust: 1 = steps in the palm take the complementary's north, 0 = the\n"
                 "robust fit's")
      ->check(CLI::Range(0, 1))
      ->capture_default_str();
  cmd.add_option("--attitude-bias-rate", o.attitude_bias_rate,
                 "rad/s: the attitude learns the gyroscope's bias by 1 / (1 + (r / this)^2), r =\n"
                 "the RMS rate about horizontal axes over 1 s (a swinging arm tilts it). 0 = at\n"
                 "every rate alike")
      ->capture_default_str();
  cmd.add_option("--attitude-rejection", o.attitude_rejection,
                 "m/s^2: an accelerometer reading corrects the attitude by 1 / (1 + ((|a| - g) /\n"
                 "this)^2) (heel strikes, arm swing)")
      ->capture_default_str();
  cmd.add_flag("--smooth", o.smooth,
               "offline: north from the readings before and after each step (more accurate, not\n"
               "what a phone gets live). Reads the recording whole");
  cmd.add_option("--lat", o.lat_deg, "site latitude, degrees north (default: meta.json)");
  cmd.add_option("--lon", o.lon_deg, "site longitude, degrees east (default: meta.json)");
  cmd.add_option("--alt-km", o.alt_km,
                 "site height above the WGS-84 ellipsoid, km, with --lat --lon (default 0)");
  cmd.add_option("--date", o.date,
                 "date of the recording, decimal year or YYYY-MM-DD (default: meta.json)");
  cmd.add_option("--set", o.set,
                 "PATH=VALUE: one estimator constant by its member path, e.g. local.trim_deg=20,\n"
                 "for the leave-one-walker-out fits (scripts/lowo.sh; repeatable). An unknown path\n"
                 "lists the paths")
      ->group(kResearchGroup);
  for (const char* name : {"--imt-clean-field", "--north-spread", "--north-window", "--north-lost-readings",
                           "--north-tracking-time", "--north-palm-complementary", "--attitude-bias-rate",
                           "--attitude-rejection"})
    cmd.get_option(name)->group(kResearchGroup);
  for (const OptionSetting& m : kOptionSettings) {
    CLI::Option* opt = cmd.get_option_no_throw(std::string(m.option));
    if (const auto range = setting_range(m.setting); opt != nullptr && range)
      opt->description(opt->get_description() + "\nallowed: " + range->text());
  }
  // Refused values are usage errors (exit code 2), found before any recording is read.
  cmd.parse_complete_callback([&o] { check_options(o); });
}

void add_strict_option(CLI::App& cmd, bool& strict) {
  cmd.add_flag("--strict", strict,
               "stop at the first bad row with FILE:LINE: what is wrong (exit code 2)");
}

void add_columns_option(CLI::App& cmd, std::string& spec) {
  cmd.add_option("--columns", spec,
                 "read a CSV file of any layout with this column map, KEY=COLUMN[:UNIT],... (keys\n"
                 "t, ax ay az with gravity, gx gy gz, mx my mz; units s ms us ns, m/s^2 g, rad/s\n"
                 "deg/s, uT nT mT G). Example, docs/formats.md 'Any CSV file' has more:\n"
                 "  --columns t=timestamp_ms:ms,ax=acc_x:g,ay=acc_y,az=acc_z");
}

std::optional<io::ColumnMap> column_map(const std::string& spec) {
  if (spec.empty()) return std::nullopt;
  return io::parse_column_map(spec);
}

void print_input_summary(std::string_view prefix, const std::string& path,
                         const io::InputSummary& summary) {
  const std::string p = std::string(prefix) + path + ": ";
  io::print_summary(std::cerr, summary, p);
}

EstimatorSettings make_settings(const EstimatorOptions& o, const TraceMeta& meta, bool quiet) {
  EstimatorSettings s;
  if (auto src = north_source_from_string(o.north)) s.global.source = *src;
  s.global.imt_clean_field_ut = o.imt_clean_field_ut;
  s.global.robust.spread_scale_ut = o.north_spread_ut;
  s.attitude.bias_rate_scale = o.attitude_bias_rate;
  s.attitude.accel_rejection = o.attitude_rejection;
  s.global.robust.window = o.north_window;
  s.global.robust.lost_readings = o.north_lost_readings;
  s.global.tracking_time = o.north_tracking_time;
  s.global.palm_complementary = o.north_palm_complementary != 0;
  TraceMeta site = meta;
  const TraceMeta given = option_site(o);
  if (given.location) site.location = given.location;
  if (given.date_year) site.date_year = given.date_year;
  s.global = settings_for_site(site, s.global);
  if (!quiet && !s.global.have_declination)
    std::cerr << "walkcompass: no location/date (meta.json or --lat --lon --date): headings are "
                 "relative to MAGNETIC north\n";
  s.local.method = o.method == "paper" ? LdeMethod::paper : LdeMethod::hwa;
  if (o.placement == "meta")
    s.placement.forced = meta.placement;
  else if (o.placement != "auto")
    s.placement.forced = placement_from_string(o.placement);
  s.local.palm_axis_prior = o.palm_axis_prior;
  s.local.palm_turn_lead = o.palm_turn_lead;
  if (o.anchor != "auto") {
    s.steps.force_anchor = true;
    s.steps.sum_of_axes = o.anchor == "sum";
  }
  for (const std::string& a : o.set) apply_set(s, a);
  return s;
}

}  // namespace walkcompass::cli
