// walkcompass — the C API's settings checked and mapped onto the C++ ones (settings.hpp).
#include "capi/settings.hpp"

#include <cmath>
#include <cstdint>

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
