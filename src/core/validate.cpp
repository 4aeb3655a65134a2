// walkcompass — the settings' ranges (include/walkcompass/validate.hpp). One table: a setting's
// member path, its range and unit; the command-line tool and the C API read it through
// validate() and setting_range().
#include "walkcompass/validate.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>

namespace walkcompass {

namespace {

using Getter = double (*)(const EstimatorSettings&);

struct Entry {
  std::string_view setting;
  SettingRange range;
  Getter get;
};

// Bounds shared by many entries. Windows and memories are capped where the estimator sizes a
// buffer by them (bounded memory: a ring per window at the sensor's highest rate).
constexpr double kMaxWindow = 600.0;    // s, longest window over samples or readings
constexpr double kMaxTime = 3600.0;     // s, longest time constant, gap or interval
constexpr double kMaxGain = 1000.0;     // 1/s or 1/s^2, largest filter gain
constexpr double kMaxRate = 100.0;      // rad/s or Hz, largest rate
constexpr double kMaxField = 1000.0;    // µT, largest field deviation (the Earth's: 25-66)
constexpr double kMaxSteps = 64.0;      // steps kept for the median filter and the sign vote
constexpr double kMaxRing = 256.0;      // steps of the palm and strength medians
constexpr double kMaxCount = 1e6;       // readings or steps counted

constexpr SettingRange closed(double lo, double hi, std::string_view unit = {}) {
  return {lo, hi, false, false, unit};
}
constexpr SettingRange positive(double hi, std::string_view unit = {}) {  // (0, hi]
  return {0.0, hi, true, false, unit};
}

// WC_SETTING(member path, range): the path is both the accessor and the name.
#define WC_SETTING(path, range)                                                            \
  Entry {                                                                                  \
    #path, range, [](const EstimatorSettings& s) { return static_cast<double>(s.path); }   \
  }
// The numeric fields of a placement's per-step rule (LocalDirectionSettings::palm, ...).
#define WC_RULE(p)                                                                 \
  WC_SETTING(local.p.lag, closed(-1.0, 1.0, "step periods")),                      \
      WC_SETTING(local.p.median_steps, closed(1.0, kMaxSteps, "steps")),           \
      WC_SETTING(local.p.max_step_disagreement_deg, closed(0.0, 360.0, "deg")),    \
      WC_SETTING(local.p.sigma_per_spread, closed(0.0, 100.0)),                    \
      WC_SETTING(local.p.step_part_weight, closed(0.0, 1.0))

const Entry kEntries[] = {
    WC_SETTING(attitude.gain, closed(0.0, kMaxGain, "1/s")),
    WC_SETTING(attitude.integral_gain, closed(0.0, kMaxGain, "1/s^2")),
    WC_SETTING(attitude.max_bias, closed(0.0, 10.0, "rad/s")),
    WC_SETTING(attitude.bias_rate_scale, closed(0.0, kMaxRate, "rad/s")),
    WC_SETTING(attitude.bias_rate_time, positive(kMaxTime, "s")),
    WC_SETTING(attitude.accel_rejection, positive(100.0, "m/s^2")),
    WC_SETTING(attitude.initial_gain, closed(0.0, kMaxGain, "1/s")),
    WC_SETTING(attitude.initial_time, closed(0.0, kMaxTime, "s")),
    WC_SETTING(attitude.max_dt, positive(10.0, "s")),
    WC_SETTING(attitude.accel_only_gain, closed(0.0, kMaxGain, "1/s")),

    WC_SETTING(steps.lowpass_hz, positive(kMaxRate, "Hz")),
    WC_SETTING(steps.min_interval, positive(10.0, "s")),
    WC_SETTING(steps.confirm_delay, closed(0.0, 10.0, "s")),
    WC_SETTING(steps.max_interval, positive(10.0, "s")),
    WC_SETTING(steps.min_prominence, closed(0.0, 100.0, "m/s^2")),
    WC_SETTING(steps.relative_threshold, closed(0.0, 1.0)),
    WC_SETTING(steps.peak_memory, positive(kMaxTime, "s")),
    WC_SETTING(steps.reference_decay, positive(kMaxTime, "s")),

    WC_RULE(palm),
    WC_RULE(pocket),
    WC_RULE(swing),
    WC_RULE(ear),
    WC_RULE(unknown),
    WC_SETTING(local.segment_lowpass_hz, positive(kMaxRate, "Hz")),
    WC_SETTING(local.paper_half_window, positive(1.0, "s")),
    WC_SETTING(local.warmup_steps, closed(0.0, kMaxCount, "steps")),
    WC_SETTING(local.trim_deg, positive(180.0, "deg")),
    WC_SETTING(local.sign_steps, closed(1.0, kMaxSteps, "steps")),
    WC_SETTING(local.swing_sign.memory_steps, closed(0.0, kMaxCount, "steps")),
    WC_SETTING(local.swing_sign.min_majority_steps, closed(0.0, kMaxCount, "steps")),
    WC_SETTING(local.max_turn_rate, positive(kMaxRate, "rad/s")),
    WC_SETTING(local.palm_axis_prior, closed(0.0, 1.0)),
    WC_SETTING(local.palm_turn_lead, closed(0.0, 2.0, "s")),
    WC_SETTING(local.palm_axis_hold_steps, closed(1.0, kMaxRing, "steps")),
    WC_SETTING(local.palm_min_tilt_deg, closed(0.0, 90.0, "deg")),
    WC_SETTING(local.palm_reverse_steps, closed(1.0, kMaxSteps, "steps")),
    WC_SETTING(local.palm_sign_memory_steps, closed(1.0, kMaxSteps, "steps")),
    WC_SETTING(local.sigma_per_spread, closed(0.0, 100.0)),
    WC_SETTING(local.sigma_floor_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(local.min_relative_strength, closed(0.0, 1.0)),
    WC_SETTING(local.strength_steps, closed(1.0, kMaxRing, "steps")),
    WC_SETTING(local.min_strength_steps, closed(0.0, kMaxRing, "steps")),

    WC_SETTING(placement.window, positive(kMaxWindow, "s")),
    WC_SETTING(placement.block, closed(0.0, 10.0, "s")),
    WC_SETTING(placement.min_confidence, closed(0.0, 1.0)),
    WC_SETTING(placement.swing_max_up_y, closed(-1.0, 2.0)),
    WC_SETTING(placement.frame_free, closed(0.0, 1.0)),
    WC_SETTING(placement.limb_min_rotation, positive(100.0, "rad/s")),
    WC_SETTING(placement.limb_min_swing_deg, positive(180.0, "deg")),
    WC_SETTING(placement.limb_min_step_chord, closed(0.0, 2.0)),
    WC_SETTING(placement.screen_up_limb_min_hv, closed(-20.0, 20.0)),
    WC_SETTING(placement.swing_min_score, closed(-20.0, 20.0)),
    WC_SETTING(placement.palm_min_up_z, closed(0.0, 2.0)),
    WC_SETTING(placement.posture_window, positive(kMaxWindow, "s")),
    WC_SETTING(placement.posture_change_deg, closed(0.0, 180.0, "deg")),

    WC_SETTING(global.declination_deg, closed(-180.0, 180.0, "deg")),
    WC_SETTING(global.reference_field_ut, closed(0.0, 100.0, "uT")),
    WC_SETTING(global.reference_dip_deg, closed(-90.0, 90.0, "deg")),
    WC_SETTING(global.complementary_tau, positive(kMaxTime, "s")),
    WC_SETTING(global.compass_average, positive(60.0, "s")),
    WC_SETTING(global.local_sigma_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(global.compass_sigma_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(global.complementary_sigma_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(global.tracking_time, positive(kMaxTime, "s")),
    WC_SETTING(global.tracking_max_drift, closed(0.0, 10.0, "rad/s")),
    WC_SETTING(global.tracking_sigma_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(global.north_block, closed(0.0, 10.0, "s")),
    WC_SETTING(global.robust.bucket, closed(0.01, 60.0, "s")),
    WC_SETTING(global.robust.window, positive(kMaxWindow, "s")),
    WC_SETTING(global.robust.search_interval, closed(0.0, kMaxTime, "s")),
    WC_SETTING(global.robust.search_step_deg, positive(90.0, "deg")),
    WC_SETTING(global.robust.drift_step, closed(0.0, 1.0, "rad/s")),
    WC_SETTING(global.robust.drift_candidates, closed(0.0, 100.0)),
    WC_SETTING(global.robust.search_scale_deg, positive(180.0, "deg")),
    WC_SETTING(global.robust.tukey_k, positive(100.0)),
    WC_SETTING(global.robust.min_scale_deg, positive(180.0, "deg")),
    WC_SETTING(global.robust.max_scale_deg, positive(180.0, "deg")),
    WC_SETTING(global.robust.iterations, closed(0.0, 100.0)),
    WC_SETTING(global.robust.search_iterations, closed(0.0, 100.0)),
    WC_SETTING(global.robust.min_drift_readings, closed(0.0, kMaxCount, "readings")),
    WC_SETTING(global.robust.max_drift, closed(0.0, 10.0, "rad/s")),
    WC_SETTING(global.robust.lost_readings, closed(0.0, kMaxCount, "readings")),
    WC_SETTING(global.robust.spread_scale_ut, closed(0.0, 100.0, "uT")),
    WC_SETTING(global.robust.sigma_floor_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(global.yaw_bias_noise, closed(0.0, 1.0, "rad/s/sqrt(s)")),
    WC_SETTING(global.north_noise, closed(0.0, 1.0, "rad/sqrt(s)")),
    WC_SETTING(global.compass_sigma, positive(10.0, "rad")),
    WC_SETTING(global.initial_north_sigma, positive(10.0, "rad")),
    WC_SETTING(global.initial_bias_sigma, closed(0.0, 10.0, "rad/s")),
    WC_SETTING(global.fusion_window, positive(60.0, "s")),
    WC_SETTING(global.fusion_interval, closed(0.01, 60.0, "s")),
    WC_SETTING(global.static_scale, positive(kMaxField, "uT")),
    WC_SETTING(global.static_max, positive(kMaxField, "uT")),
    WC_SETTING(global.magnitude_scale, positive(kMaxField, "uT")),
    WC_SETTING(global.magnitude_max, positive(kMaxField, "uT")),
    WC_SETTING(global.dip_scale, positive(180.0, "deg")),
    WC_SETTING(global.dip_max, positive(180.0, "deg")),
    WC_SETTING(global.max_yaw_drift, closed(0.0, 10.0, "rad/s")),
    WC_SETTING(global.huber_k, positive(100.0)),
    WC_SETTING(global.reference_static_max, closed(0.0, kMaxField, "uT")),
    WC_SETTING(global.reference_memory, positive(kMaxWindow, "s")),
    WC_SETTING(global.reference_min_count, closed(1.0, kMaxCount, "windows")),
    WC_SETTING(global.reference_max_offset_ut, closed(0.0, kMaxField, "uT")),
    WC_SETTING(global.reference_max_offset_deg, closed(0.0, 180.0, "deg")),
    WC_SETTING(global.imt_lowpass_hz, positive(kMaxRate, "Hz")),
    WC_SETTING(global.imt_spacing, positive(10.0, "s")),
    WC_SETTING(global.imt_step_length, positive(10.0, "m")),
    WC_SETTING(global.imt_step_deg, positive(10.0, "deg")),
    WC_SETTING(global.imt_fix_sigma, positive(10.0, "rad")),
    WC_SETTING(global.imt_min_confidence, closed(0.0, 1.0)),
    WC_SETTING(global.imt_clean_field_ut, closed(0.0, 100.0, "uT")),
    WC_SETTING(global.imt_clean_dip_deg, closed(0.0, 90.0, "deg")),

    WC_SETTING(history, positive(60.0, "s")),
    WC_SETTING(gap_reset, positive(kMaxTime, "s")),
    WC_SETTING(health.max_body_accel, positive(1e6, "m/s^2")),
    WC_SETTING(health.saturation_run, closed(2.0, kMaxCount, "samples")),
    WC_SETTING(health.saturation_margin, closed(0.0, 0.5)),
    WC_SETTING(health.low_confidence_sigma_deg, closed(0.0, 180.0, "deg")),
};

#undef WC_RULE
#undef WC_SETTING

// The site policy (validate.hpp): the World Magnetic Model's heights; dates it does not cover are
// used with a warning (io::site_date_warning), impossible ones refused.
const struct {
  std::string_view setting;
  SettingRange range;
} kSite[] = {
    {"site.lat_deg", closed(-90.0, 90.0, "deg")},
    {"site.lon_deg", closed(-180.0, 360.0, "deg")},
    {"site.alt_m", closed(kSiteAltMinM, kSiteAltMaxM, "m")},
    {"site.date_year", closed(kSiteYearMin, kSiteYearMax, "decimal year")},
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void check(std::vector<SettingError>& out, std::string_view setting, const SettingRange& r,
           double v) {
  if (!r.contains(v)) out.push_back({std::string(setting), v, r.text()});
}

template <typename Enum>
void check_enum(std::vector<SettingError>& out, std::string_view setting, Enum v, int count,
                std::string_view allowed) {
  const auto i = static_cast<int>(v);
  if (i < 0 || i >= count)
    out.push_back({std::string(setting), static_cast<double>(i), std::string(allowed)});
}

}  // namespace

std::string SettingRange::text() const {
  std::string t = (lo_open ? "(" : "[") + number(lo) + ", " + number(hi) + (hi_open ? ")" : "]");
  if (!unit.empty()) (t += ' ') += unit;
  return t;
}

bool SettingRange::contains(double v) const noexcept {
  if (!std::isfinite(v)) return false;
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string SettingError::message() const {
  return setting + " = " + number(value) + ": allowed " + allowed;
}

std::vector<SettingError> validate(const EstimatorSettings& s) {
  std::vector<SettingError> out;
  for (const Entry& e : kEntries) check(out, e.setting, e.range, e.get(s));
  // Relations between settings and the enums (a value cast from a number may be none of them).
  if (std::isfinite(s.steps.max_interval) && !(s.steps.max_interval > s.steps.min_interval))
    out.push_back({"steps.max_interval", s.steps.max_interval, "> steps.min_interval"});
  if (s.local.sign_steps % 2 == 0)
    out.push_back({"local.sign_steps", static_cast<double>(s.local.sign_steps),
                   "an odd number (a majority vote)"});
  if (s.global.robust.max_scale_deg < s.global.robust.min_scale_deg)
    out.push_back({"global.robust.max_scale_deg", s.global.robust.max_scale_deg,
                   ">= global.robust.min_scale_deg"});
  check_enum(out, "placement.forced", s.placement.forced, 5,
             "unknown, palm, pocket, swing or ear (0..4)");
  check_enum(out, "local.method", s.local.method, 2, "paper or hwa (0..1)");
  check_enum(out, "global.source", s.global.source, 6,
             "compass, complementary, fusion, imt, tracking or robust (0..5)");
  const PlacementRule* rules[] = {&s.local.palm, &s.local.pocket, &s.local.swing, &s.local.ear,
                                  &s.local.unknown};
  const char* names[] = {"local.palm.rule", "local.pocket.rule", "local.swing.rule",
                         "local.ear.rule", "local.unknown.rule"};
  for (std::size_t i = 0; i < std::size(rules); ++i)
    check_enum(out, names[i], rules[i]->rule, 4,
               "template_match, vertical_covariance, axis_sign or best_of_pocket_templates "
               "(0..3)");
  return out;
}

std::vector<SettingError> validate_site(const TraceMeta& site) {
  std::vector<SettingError> out;
  if (site.location) {
    check(out, kSite[0].setting, kSite[0].range, site.location->lat_deg);
    check(out, kSite[1].setting, kSite[1].range, site.location->lon_deg);
    check(out, kSite[2].setting, kSite[2].range, site.location->alt_m);
  }
  if (site.date_year) check(out, kSite[3].setting, kSite[3].range, *site.date_year);
  return out;
}

std::optional<SettingRange> setting_range(std::string_view setting) {
  for (const Entry& e : kEntries)
    if (e.setting == setting) return e.range;
  for (const auto& e : kSite)
    if (e.setting == setting) return e.range;
  return std::nullopt;
}

}  // namespace walkcompass
