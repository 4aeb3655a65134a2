// walkcompass — the C API's settings checked and mapped onto the C++ ones (settings.hpp).
#include "capi/settings.hpp"

#include <cmath>
#include <cstdint>

#include "walkcompass/global/batch.hpp"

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

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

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

bool in_range(double v, double lo, double hi) { return v >= lo && v <= hi; }  // false for NaN

}  // namespace

bool to_estimator_settings(const wc_settings& c, EstimatorSettings& s, std::string& why) {
  s = EstimatorSettings{};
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
  if (!finite_positive(c.history_s)) { why = "settings.history_s must be > 0 s"; return false; }
  if (!finite_positive(c.gap_reset_s)) { why = "settings.gap_reset_s must be > 0 s"; return false; }
  if (!std::isfinite(c.attitude_gain) || c.attitude_gain < 0.0) {
    why = "settings.attitude_gain must be >= 0 1/s";
    return false;
  }
  if (!finite_positive(c.step_min_interval_s)) {
    why = "settings.step_min_interval_s must be > 0 s";
    return false;
  }
  if (!std::isfinite(c.step_max_interval_s) || c.step_max_interval_s <= c.step_min_interval_s) {
    why = "settings.step_max_interval_s must be > step_min_interval_s";
    return false;
  }
  if (!std::isfinite(c.step_min_prominence) || c.step_min_prominence < 0.0) {
    why = "settings.step_min_prominence must be >= 0 m/s^2";
    return false;
  }
  if (!finite_positive(c.max_turn_rate)) {
    why = "settings.max_turn_rate must be > 0 rad/s";
    return false;
  }
  if (c.warmup_steps < 0) { why = "settings.warmup_steps must be >= 0"; return false; }
  if (!(c.placement_min_confidence >= 0.0 && c.placement_min_confidence <= 1.0)) {
    why = "settings.placement_min_confidence must be in [0, 1]";
    return false;
  }
  if (!to_north_source(c.north_source, s.global.source)) {
    why = "settings.north_source must be one of wc_north_source (0..5)";
    return false;
  }
  if (!in_range(c.palm_turn_lead_s, 0.0, 2.0)) {
    why = "settings.palm_turn_lead_s must be in [0, 2] s";
    return false;
  }
  if (c.palm_complementary_north != 0 && c.palm_complementary_north != 1) {
    why = "settings.palm_complementary_north must be 0 or 1";
    return false;
  }
  if (!in_range(c.palm_axis_tilt_deg, 0.0, 45.0)) {
    why = "settings.palm_axis_tilt_deg must be in [0, 45] deg";
    return false;
  }
  if (!in_range(c.north_spread_scale_ut, 0.0, 100.0)) {
    why = "settings.north_spread_scale_ut must be in [0, 100] uT";
    return false;
  }
  s.local.palm_turn_lead = c.palm_turn_lead_s;
  s.local.palm_axis_tilt_deg = c.palm_axis_tilt_deg;
  s.global.palm_complementary = c.palm_complementary_north == 1;
  s.global.robust.spread_scale_ut = c.north_spread_scale_ut;
  if (c.has_site != 0 && c.has_site != 1) { why = "settings.has_site must be 0 or 1"; return false; }
  if (c.has_site == 1) {
    if (!in_range(c.site_lat_deg, -90.0, 90.0)) {
      why = "settings.site_lat_deg must be in [-90, 90] degrees";
      return false;
    }
    if (!in_range(c.site_lon_deg, -180.0, 360.0)) {
      why = "settings.site_lon_deg must be in [-180, 360] degrees";
      return false;
    }
    if (!in_range(c.site_alt_km, -1.0, 850.0)) {
      why = "settings.site_alt_km must be in [-1, 850] km (the World Magnetic Model's range)";
      return false;
    }
    if (!in_range(c.site_year, 2024.0, 2031.0)) {
      why = "settings.site_year must be a decimal year in [2024, 2031] (WMM2025: 2025-2030)";
      return false;
    }
    TraceMeta site;
    site.location = GeoLocation{c.site_lat_deg, c.site_lon_deg, c.site_alt_km * 1000.0};
    site.date_year = c.site_year;
    s.global = settings_for_site(site, s.global);
  }
  s.history = c.history_s;
  s.gap_reset = c.gap_reset_s;
  s.attitude.gain = c.attitude_gain;
  s.steps.min_interval = c.step_min_interval_s;
  s.steps.max_interval = c.step_max_interval_s;
  s.steps.min_prominence = c.step_min_prominence;
  s.local.max_turn_rate = c.max_turn_rate;
  s.local.warmup_steps = c.warmup_steps;
  s.placement.min_confidence = c.placement_min_confidence;
  return true;
}

}  // namespace walkcompass::capi
