#include "options.hpp"

#include <iostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "walkcompass/geomag/decimal_year.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/validate.hpp"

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
    {"--palm-axis-tilt", "local.palm_axis_tilt_deg"},
    {"--palm-turn-lead", "local.palm_turn_lead"},
    {"--imt-clean-field", "global.imt_clean_field_ut"},
    {"--north-spread", "global.robust.spread_scale_ut"},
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

void add_estimator_options(CLI::App& cmd, EstimatorOptions& o) {
  cmd.add_option("--method", o.method,
                 "local-direction rules: 'hwa' (corrected from the human-walk analysis: matched\n"
                 "filter of a stride against the measured forward profile) or 'paper' (MobiSys\n"
                 "2014 section 4.2 as written: maximum deceleration before the heel strike)")
      ->check(CLI::IsMember({"hwa", "paper"}))
      ->capture_default_str();
  cmd.add_option("--placement", o.placement,
                 "where the phone is: auto (classify), palm, pocket, swing, ear, or meta\n"
                 "(take meta.json's placement)")
      ->check(CLI::IsMember({"auto", "palm", "pocket", "swing", "ear", "meta"}))
      ->capture_default_str();
  cmd.add_option("--palm-axis-prior", o.palm_axis_prior,
                 "in the palm, pull the walking direction toward the phone's nearest\n"
                 "screen axis (within 40 deg) while the walk's own estimates say the phone is\n"
                 "held square (their median within 10 deg of that axis over the last 40 steps,\n"
                 "or within what --palm-axis-tilt says they cannot resolve); a phone held\n"
                 "further off square keeps its estimate. 0 = no prior at all")
      ->capture_default_str();
  cmd.add_option("--palm-axis-tilt", o.palm_axis_tilt_deg,
                 "deg: error of the vertical that the palm's direction cannot see (accelerometer\n"
                 "bias, a hand rocking with the bounce); where the vertical bounce dwarfs the\n"
                 "forward signal it turns the estimate by this x the rule's sensitivity, so an\n"
                 "offset from the screen axis within that is no evidence of a phone held off\n"
                 "square, and the prior pulls (docs/accuracy.md, \"ms-ilc palm\"). 0 = off")
      ->capture_default_str();
  cmd.add_option("--palm-turn-lead", o.palm_turn_lead,
                 "s: in the palm, turn the walking direction toward a turn by\n"
                 "atan(lead x turn rate): held ahead of the body, the phone moves sideways in a\n"
                 "turn, so its own direction of travel leads the body's (0.5 s: the motion-capture\n"
                 "fit, docs/accuracy.md). 0 = the body's direction (e.g. for truth from a path)")
      ->capture_default_str();
  cmd.add_option("--anchor", o.anchor,
                 "heel-strike anchor signal: auto (by placement), gravity (acceleration along\n"
                 "gravity), sum (sum of the three axes, the paper's pocket rule)")
      ->check(CLI::IsMember({"auto", "gravity", "sum"}))
      ->capture_default_str();
  cmd.add_option("--north", o.north,
                 "north source for heading_deg: robust (north where most compass readings of\n"
                 "the last 60 s agree, with its drift: a Tukey-biweight fit that leaves the\n"
                 "disturbed ones out; for steps in the palm, held level and steady, the plain\n"
                 "complementary filter's north, which was the better there, and north_source\n"
                 "says so), tracking (gyro + compass complementary filter that also\n"
                 "learns the gyroscope's drift, time 15 s), complementary (the plain baseline,\n"
                 "tau 10 s), fusion (Kalman filter with gated, adaptive compass updates), imt\n"
                 "(Iterative Magnetic Triangulation, paper section 4.3), compass (raw\n"
                 "tilt-compensated magnetometer). docs/global.md compares them")
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const auto& n : kNorthSourceNames) names.emplace_back(n.name);
        return names;
      }()))
      ->capture_default_str();
  cmd.add_option("--imt-clean-field", o.imt_clean_field_ut,
                 "uT; with --north imt: where the field matches the WMM within this (and its\n"
                 "dip within 2 deg) there is nothing to triangulate and the compass is the fix\n"
                 "(beyond the paper; 0 = the paper's IMT alone; docs/global.md)")
      ->capture_default_str();
  cmd.add_option("--north-spread", o.north_spread_ut,
                 "uT; with --north robust: a 1 s compass reading counts by\n"
                 "1 / (1 + (spread / this)^2), spread = how much the field (in the levelled\n"
                 "frame) changed within that second: walking past steel changes it, a clean\n"
                 "field is steady (docs/global.md, \"Session 10\"). 0 = every reading alike\n"
                 "(e.g. a phone loose in a bag, whose own motion looks like an unsteady field)")
      ->capture_default_str();
  cmd.add_flag("--smooth", o.smooth,
               "offline: north from the readings before AND after each step (robust: the\n"
               "window fit centred on the step instead of ending at it; other sources: a\n"
               "Rauch-Tung-Striebel pass over the readings they accepted); not what a phone\n"
               "gets live. Reads the recording whole (docs/global.md, Smoothing)");
  cmd.add_option("--lat", o.lat_deg, "site latitude, degrees north (default: meta.json)");
  cmd.add_option("--lon", o.lon_deg, "site longitude, degrees east (default: meta.json)");
  cmd.add_option("--alt-km", o.alt_km, "site height above the WGS-84 ellipsoid, km");
  cmd.add_option("--date", o.date,
                 "date of the recording, decimal year or YYYY-MM-DD (default: meta.json)");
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
               "stop at the first bad row (malformed or non-finite number, wrong number of\n"
               "fields, truncated last line, time going backwards or repeated) with\n"
               "FILE:LINE: what is wrong, exit code 2; by default such rows are skipped and\n"
               "counted in the summary on stderr (docs/bad-input.md)");
}

void add_columns_option(CLI::App& cmd, std::string& spec) {
  cmd.add_option("--columns", spec,
                 "read the recording as a CSV file of any layout, with this column map:\n"
                 "  KEY=COLUMN[:UNIT],KEY=COLUMN[:UNIT],...\n"
                 "KEY: t (time), ax ay az (accelerometer, WITH gravity), gx gy gz (gyroscope),\n"
                 "mx my mz (magnetometer); t and ax ay az required, gyroscope and magnetometer\n"
                 "optional (all three axes or none). COLUMN: a header name, or a column number\n"
                 "(1 = first) for a file without a header; -COLUMN flips the sign. UNIT on t:\n"
                 "s (default), ms, us, ns; on any one axis of a sensor, for its three axes:\n"
                 "m/s^2 (default) or g; rad/s (default) or deg/s; uT (default), nT, mT or G.\n"
                 "Axes: the phone's, Android convention (x right, y top edge, z out of the\n"
                 "screen); map and negate columns to get there. Separator: ';' or tab when the\n"
                 "first line has one (then decimal commas are read), else ','. Example:\n"
                 "  --columns t=timestamp_ms:ms,ax=acc_x:g,ay=acc_y,az=acc_z,gx=gyr_x:deg/s,gy=gyr_y,gz=gyr_z\n"
                 "(docs/formats.md, 'Any CSV file')");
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
  s.local.palm_axis_tilt_deg = o.palm_axis_tilt_deg;
  if (o.anchor != "auto") {
    s.steps.force_anchor = true;
    s.steps.sum_of_axes = o.anchor == "sum";
  }
  return s;
}

}  // namespace walkcompass::cli
