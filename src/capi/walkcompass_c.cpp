// walkcompass — the C API (include/walkcompass/walkcompass.h) over walkcompass::Estimator.
// Every entry point catches everything: no exception crosses the C boundary.
#include "walkcompass/walkcompass.h"

#include <cmath>
#include <cstdint>
#include <exception>
#include <new>
#include <string>

#include "capi/settings.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/step_event.hpp"

// The C flags are the C++ StepFlags, bit for bit (events are copied without translation).
static_assert(std::uint32_t{WC_FLAG_WEAK} == std::uint32_t{walkcompass::kStepWeak});
static_assert(std::uint32_t{WC_FLAG_OFF_PHONE_AXIS} == std::uint32_t{walkcompass::kStepOffPhoneAxis});
static_assert(std::uint32_t{WC_FLAG_SATURATED} == std::uint32_t{walkcompass::kStepSaturated});
static_assert(std::uint32_t{WC_FLAG_LOW_CONFIDENCE} == std::uint32_t{walkcompass::kStepLowConfidence});
static_assert(std::uint32_t{WC_FLAG_STREAM_DEGRADED} == std::uint32_t{walkcompass::kStepStreamDegraded});
static_assert(std::uint32_t{WC_FLAG_LATE_SAMPLES} == std::uint32_t{walkcompass::kStepLateSamples});
static_assert(std::uint32_t{WC_FLAG_UNITS_RESCALED} == std::uint32_t{walkcompass::kStepUnitsRescaled});
static_assert(std::uint32_t{WC_FLAG_NO_COMPASS} == std::uint32_t{walkcompass::kStepNoCompass});
// The sensor-status bits are the core's SensorStatus, bit for bit.
static_assert(std::uint32_t{WC_SENSOR_ACCEL_IN_G} == std::uint32_t{walkcompass::kSensorAccelInG});
static_assert(std::uint32_t{WC_SENSOR_ACCEL_NO_GRAVITY} == std::uint32_t{walkcompass::kSensorAccelNoGravity});
static_assert(std::uint32_t{WC_SENSOR_GYRO_IN_DEGREES} == std::uint32_t{walkcompass::kSensorGyroInDegrees});
static_assert(std::uint32_t{WC_SENSOR_ACCEL_STOPPED} == std::uint32_t{walkcompass::kSensorAccelStopped});
static_assert(std::uint32_t{WC_SENSOR_GYRO_STOPPED} == std::uint32_t{walkcompass::kSensorGyroStopped});
static_assert(std::uint32_t{WC_SENSOR_MAG_STOPPED} == std::uint32_t{walkcompass::kSensorMagStopped});
static_assert(std::uint32_t{WC_SENSOR_ACCEL_STARVED} == std::uint32_t{walkcompass::kSensorAccelStarved});
static_assert(std::uint32_t{WC_SENSOR_GYRO_STARVED} == std::uint32_t{walkcompass::kSensorGyroStarved});
static_assert(std::uint32_t{WC_SENSOR_MAG_IMPLAUSIBLE} == std::uint32_t{walkcompass::kSensorMagImplausible});
static_assert(std::uint32_t{WC_SENSOR_LATE_SAMPLES} == std::uint32_t{walkcompass::kSensorLateSamples});
static_assert(std::uint32_t{WC_SENSOR_ACCEL_SATURATED} == std::uint32_t{walkcompass::kSensorAccelSaturated});
static_assert(std::uint32_t{WC_SENSOR_MAG_RESCALED} == std::uint32_t{walkcompass::kSensorMagRescaled});
static_assert(std::uint32_t{WC_SENSOR_DIP_OPPOSITE} == std::uint32_t{walkcompass::kSensorDipOpposite});
static_assert(walkcompass::kSensorStatusBits == 13);

struct wc_estimator {
  explicit wc_estimator(const walkcompass::EstimatorSettings& s) : est(s) {}
  walkcompass::Estimator est;
  std::string last_error;
  std::uint64_t invalid = 0;  // samples refused here as not finite (the estimator never saw them)
  walkcompass::StepEvent scratch;  // reused by wc_poll (no StepEvent built per call)
};

namespace {

using walkcompass::EstimatorSettings;
using walkcompass::Placement;

// The last failure of a call that had no handle to record it in (wc_create, NULL handles).
thread_local std::string g_no_handle_error;

wc_status fail(wc_estimator* h, wc_status status, const char* what) noexcept {
  try {
    std::string& dst = h ? h->last_error : g_no_handle_error;
    dst = what ? what : wc_status_message(status);
  } catch (...) {
    // assigning the message can only fail for lack of memory: the code says enough
  }
  return status;
}

wc_status ok(wc_estimator* h) noexcept {
  h->last_error.clear();
  return WC_OK;
}

std::int32_t from_placement(Placement p) noexcept {
  switch (p) {
    case Placement::palm: return WC_PLACEMENT_PALM;
    case Placement::pocket: return WC_PLACEMENT_POCKET;
    case Placement::swing: return WC_PLACEMENT_SWING;
    case Placement::ear: return WC_PLACEMENT_EAR;
    case Placement::unknown: break;
  }
  return WC_PLACEMENT_UNKNOWN;
}

wc_status push(wc_estimator* h, walkcompass::SensorKind kind, double t, double x, double y,
               double z) noexcept {
  if (!h) return fail(nullptr, WC_ERR_NULL_ARGUMENT, "NULL estimator handle");
  if (!std::isfinite(t) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    ++h->invalid;
    return fail(h, WC_ERR_INVALID_ARGUMENT, "sample time or reading is NaN or infinite");
  }
  try {
    const std::size_t before = h->est.rejected_samples();
    h->est.push({kind, t, walkcompass::Vec3(x, y, z)});
    if (h->est.rejected_samples() != before)
      return fail(h, WC_ERR_OUT_OF_ORDER,
                  "sample older than the previous one of the same sensor: ignored");
    return ok(h);
  } catch (const std::bad_alloc&) {
    return fail(h, WC_ERR_OUT_OF_MEMORY, nullptr);
  } catch (const std::exception& e) {
    return fail(h, WC_ERR_INTERNAL, e.what());
  } catch (...) {
    return fail(h, WC_ERR_INTERNAL, nullptr);
  }
}

void copy3(double dst[3], const walkcompass::Vec3& v) noexcept {
  dst[0] = v.x();
  dst[1] = v.y();
  dst[2] = v.z();
}

}  // namespace

extern "C" {

void wc_settings_default(wc_settings* c) {
  if (!c) return;
  const EstimatorSettings s{};
  c->placement = from_placement(s.placement.forced);
  c->method = s.local.method == walkcompass::LdeMethod::paper ? WC_METHOD_PAPER : WC_METHOD_HWA;
  c->history_s = s.history;
  c->gap_reset_s = s.gap_reset;
  c->attitude_gain = s.attitude.gain;
  c->step_min_interval_s = s.steps.min_interval;
  c->step_max_interval_s = s.steps.max_interval;
  c->step_min_prominence = s.steps.min_prominence;
  c->max_turn_rate = s.local.max_turn_rate;
  c->warmup_steps = s.local.warmup_steps;
  c->placement_min_confidence = s.placement.min_confidence;
  c->north_source = WC_NORTH_ROBUST;  // = s.global.source: CapiSettings.DefaultsMapToTheDefaults
  c->has_site = 0;
  c->site_lat_deg = c->site_lon_deg = c->site_alt_km = 0.0;
  c->site_year = 2026.0;
  c->palm_turn_lead_s = s.local.palm_turn_lead;
  c->palm_complementary_north = s.global.palm_complementary ? 1 : 0;
  c->north_spread_scale_ut = s.global.robust.spread_scale_ut;
}

wc_status wc_create(const wc_settings* settings, wc_estimator** out) {
  if (!out) return fail(nullptr, WC_ERR_NULL_ARGUMENT, "wc_create: out is NULL");
  *out = nullptr;
  try {
    wc_settings c;
    if (settings) {
      c = *settings;
    } else {
      wc_settings_default(&c);
    }
    EstimatorSettings s;
    std::string why;
    if (!walkcompass::capi::to_estimator_settings(c, s, why))
      return fail(nullptr, WC_ERR_INVALID_SETTINGS, why.c_str());
    *out = new wc_estimator(s);
    g_no_handle_error.clear();
    return WC_OK;
  } catch (const std::bad_alloc&) {
    return fail(nullptr, WC_ERR_OUT_OF_MEMORY, nullptr);
  } catch (const std::exception& e) {
    return fail(nullptr, WC_ERR_INTERNAL, e.what());
  } catch (...) {
    return fail(nullptr, WC_ERR_INTERNAL, nullptr);
  }
}

void wc_destroy(wc_estimator* h) { delete h; }

wc_status wc_push_accelerometer(wc_estimator* h, double t_s, double x, double y, double z) {
  return push(h, walkcompass::SensorKind::accelerometer, t_s, x, y, z);
}
wc_status wc_push_gyroscope(wc_estimator* h, double t_s, double x, double y, double z) {
  return push(h, walkcompass::SensorKind::gyroscope, t_s, x, y, z);
}
wc_status wc_push_magnetometer(wc_estimator* h, double t_s, double x, double y, double z) {
  return push(h, walkcompass::SensorKind::magnetometer, t_s, x, y, z);
}

wc_status wc_finish(wc_estimator* h) {
  if (!h) return fail(nullptr, WC_ERR_NULL_ARGUMENT, "NULL estimator handle");
  try {
    h->est.finish();
    return ok(h);
  } catch (const std::bad_alloc&) {
    return fail(h, WC_ERR_OUT_OF_MEMORY, nullptr);
  } catch (const std::exception& e) {
    return fail(h, WC_ERR_INTERNAL, e.what());
  } catch (...) {
    return fail(h, WC_ERR_INTERNAL, nullptr);
  }
}

int wc_poll(wc_estimator* h, wc_step_event* out) {
  if (!h) return fail(nullptr, WC_ERR_NULL_ARGUMENT, "NULL estimator handle");
  if (!out) return fail(h, WC_ERR_NULL_ARGUMENT, "wc_poll: out is NULL");
  try {
    walkcompass::StepEvent& e = h->scratch;
    if (!h->est.poll(e)) {
      ok(h);
      return 0;
    }
    const double nan = std::nan("");
    out->t = e.t;
    out->step = e.step;
    out->leg = e.leg == walkcompass::Leg::primary ? WC_LEG_PRIMARY : WC_LEG_SECONDARY;
    out->placement = from_placement(e.placement);
    out->has_local = e.local ? 1 : 0;
    out->flags = e.flags;
    copy3(out->local, e.local ? *e.local : walkcompass::Vec3::Zero());
    copy3(out->gravity_dir, e.gravity_dir);
    out->step_period = e.step_period;
    out->impact = e.impact;
    out->has_heading = e.heading_deg ? 1 : 0;
    out->has_compass_heading = e.compass_heading_deg ? 1 : 0;
    out->heading_deg = e.heading_deg.value_or(nan);
    out->heading_sigma_deg = e.heading_sigma_deg.value_or(nan);
    out->compass_heading_deg = e.compass_heading_deg.value_or(nan);
    out->local_sigma_deg = e.local_sigma_deg.value_or(nan);
    ok(h);
    return 1;
  } catch (const std::bad_alloc&) {
    return fail(h, WC_ERR_OUT_OF_MEMORY, nullptr);
  } catch (const std::exception& e) {
    return fail(h, WC_ERR_INTERNAL, e.what());
  } catch (...) {
    return fail(h, WC_ERR_INTERNAL, nullptr);
  }
}

wc_status wc_reset(wc_estimator* h) {
  if (!h) return fail(nullptr, WC_ERR_NULL_ARGUMENT, "NULL estimator handle");
  try {
    h->est.reset();
    h->invalid = 0;
    return ok(h);
  } catch (const std::bad_alloc&) {
    return fail(h, WC_ERR_OUT_OF_MEMORY, nullptr);
  } catch (const std::exception& e) {
    return fail(h, WC_ERR_INTERNAL, e.what());
  } catch (...) {
    return fail(h, WC_ERR_INTERNAL, nullptr);
  }
}

uint64_t wc_rejected_samples(const wc_estimator* h) {
  return h ? static_cast<uint64_t>(h->est.rejected_samples()) + h->invalid : 0;
}

uint64_t wc_dropped_events(const wc_estimator* h) {
  return h ? static_cast<uint64_t>(h->est.dropped_events()) : 0;
}

// Late: HealthSettings::late_s (0.1 s) behind another sensor's newest; the estimator uses
// samples in the order they are pushed, so a gyroscope delivered late turns the attitude late.
uint64_t wc_late_samples(const wc_estimator* h) {
  return h ? static_cast<uint64_t>(h->est.late_samples()) : 0;
}

uint32_t wc_sensor_status(const wc_estimator* h) { return h ? h->est.sensor_status() : 0; }

const char* wc_sensor_status_message(uint32_t bit) {
  return walkcompass::sensor_status_message(bit);
}

uint64_t wc_saturated_samples(const wc_estimator* h) {
  return h ? static_cast<uint64_t>(h->est.saturated_samples()) : 0;
}

const char* wc_status_message(wc_status status) {
  switch (status) {
    case WC_OK: return "ok";
    case WC_ERR_NULL_ARGUMENT: return "a required pointer argument is NULL";
    case WC_ERR_INVALID_ARGUMENT: return "a sample time or reading is NaN or infinite";
    case WC_ERR_OUT_OF_ORDER: return "sample older than the previous one of the same sensor";
    case WC_ERR_INVALID_SETTINGS: return "a setting is out of range";
    case WC_ERR_OUT_OF_MEMORY: return "out of memory";
    case WC_ERR_INTERNAL: return "internal error";
  }
  return "unknown status code";
}

const char* wc_last_error(const wc_estimator* h) {
  return h ? h->last_error.c_str() : g_no_handle_error.c_str();
}

}  // extern "C"
