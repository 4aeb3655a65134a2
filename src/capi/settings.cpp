// walkcompass — the C API's settings checked and mapped onto the C++ ones (settings.hpp).
#include "capi/settings.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

#include "walkcompass/global/batch.hpp"
#include "walkcompass/global/north_source.hpp"
#include "walkcompass/validate.hpp"

namespace walkcompass::capi {

namespace {

bool to_placement(std::int32_t v, Placement& out) noexcept {
  switch (v) {
    case WC_PLACEMENT_UNKNOWN: out = Placement::unknown; return true;
    case WC_PLACEMENT_PALM: out = Placement::palm; return true;
    case WC_PLACEMENT_POCKET: out = Placement::pocket; return true;
    case WC_PLACEMENT_SWING: out = Placement::swing; return true;
    case WC_PLACEMENT_EAR: out = Placement::ear; return true;
    default: return false;
  }
}

// The C API's codes are those of the table of north sources (global/north_source.hpp).
constexpr bool c_code_is(NorthSource s, std::int32_t code) {
  for (const auto& n : kNorthSourceNames)
    if (n.source == s) return n.c_code == code;
  return false;
}
static_assert(c_code_is(NorthSource::robust, WC_NORTH_ROBUST) &&
              c_code_is(NorthSource::tracking, WC_NORTH_TRACKING) &&
              c_code_is(NorthSource::complementary, WC_NORTH_COMPLEMENTARY) &&
              c_code_is(NorthSource::fusion, WC_NORTH_FUSION) &&
              c_code_is(NorthSource::imt, WC_NORTH_IMT) &&
              c_code_is(NorthSource::compass, WC_NORTH_COMPASS));

bool to_north_source(std::int32_t v, NorthSource& out) noexcept {
  const auto s = north_source_from_c_code(v);
  if (s) out = *s;
  return s.has_value();
}

// The C field that carries a C++ setting (validate() names C++ member paths).
struct FieldName {
  std::string_view setting;
  std::string_view field;
};
constexpr FieldName kFields[] = {
    {"history", "history_s"},
    {"gap_reset", "gap_reset_s"},
    {"attitude.gain", "attitude_gain"},
    {"steps.min_interval", "step_min_interval_s"},
    {"steps.max_interval", "step_max_interval_s"},
    {"steps.min_prominence", "step_min_prominence"},
    {"local.max_turn_rate", "max_turn_rate"},
    {"local.warmup_steps", "warmup_steps"},
    {"placement.min_confidence", "placement_min_confidence"},
    {"local.palm_turn_lead", "palm_turn_lead_s"},
    {"global.robust.spread_scale_ut", "north_spread_scale_ut"},
    {"site.lat_deg", "site_lat_deg"},
    {"site.lon_deg", "site_lon_deg"},
    {"site.alt_m", "site_alt_km"},
    {"site.date_year", "site_year"},
};

// "settings.history_s: history = 1e+19: allowed (0, 60] s; ..." for every refused setting.
std::string describe(const std::vector<SettingError>& errors) {
  std::string why;
  for (const SettingError& e : errors) {
    if (!why.empty()) why += "; ";
    for (const FieldName& f : kFields)
      if (f.setting == e.setting) ((why += "settings.") += f.field) += ": ";
    why += e.message();
  }
  return why;
}

}  // namespace

bool to_estimator_settings(const wc_settings& c, EstimatorSettings& s, std::string& why) {
  s = EstimatorSettings{};
  // The C representation first (enums as numbers, flags as 0 / 1); the ranges are validate()'s.
  if (!to_placement(c.placement, s.placement.forced)) {
    why = "settings.placement must be one of wc_placement (0..4)";
    return false;
  }
  if (c.method == WC_METHOD_HWA) {
    s.local.method = walkcompass::LdeMethod::hwa;
  } else if (c.method == WC_METHOD_PAPER) {
    s.local.method = walkcompass::LdeMethod::paper;
  } else {
    why = "settings.method must be WC_METHOD_HWA (0) or WC_METHOD_PAPER (1)";
    return false;
  }
  if (!to_north_source(c.north_source, s.global.source)) {
    why = "settings.north_source must be one of wc_north_source (0..5)";
    return false;
  }
  if (c.palm_complementary_north != 0 && c.palm_complementary_north != 1) {
    why = "settings.palm_complementary_north must be 0 or 1";
    return false;
  }
  if (c.has_site != 0 && c.has_site != 1) { why = "settings.has_site must be 0 or 1"; return false; }
  s.history = c.history_s;
  s.gap_reset = c.gap_reset_s;
  s.attitude.gain = c.attitude_gain;
  s.steps.min_interval = c.step_min_interval_s;
  s.steps.max_interval = c.step_max_interval_s;
  s.steps.min_prominence = c.step_min_prominence;
  s.local.max_turn_rate = c.max_turn_rate;
  s.local.warmup_steps = c.warmup_steps;
  s.placement.min_confidence = c.placement_min_confidence;
  s.local.palm_turn_lead = c.palm_turn_lead_s;
  s.global.palm_complementary = c.palm_complementary_north == 1;
  s.global.robust.spread_scale_ut = c.north_spread_scale_ut;
  std::vector<SettingError> errors = validate(s);
  TraceMeta site;
  if (c.has_site == 1) {
    site.location = GeoLocation{c.site_lat_deg, c.site_lon_deg, c.site_alt_km * 1000.0};
    site.date_year = c.site_year;
    const std::vector<SettingError> site_errors = validate_site(site);
    errors.insert(errors.end(), site_errors.begin(), site_errors.end());
  }
  if (!errors.empty()) {
    why = describe(errors);
    return false;
  }
  if (c.has_site == 1) s.global = settings_for_site(site, s.global);
  return true;
}

}  // namespace walkcompass::capi
