// Tests of the C API's settings mapping (src/capi/settings.hpp), shared by wc_create and the fuzz
// target of the streaming core.
#include "capi/settings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "walkcompass/global/batch.hpp"

namespace walkcompass::capi {
namespace {

TEST(CapiSettings, EveryFieldIsMapped) {
  wc_settings c;
  wc_settings_default(&c);
  c.placement = WC_PLACEMENT_SWING;
  c.method = WC_METHOD_PAPER;
  c.history_s = 7.0;
  c.gap_reset_s = 2.5;
  c.attitude_gain = 0.25;
  c.step_min_interval_s = 0.3;
  c.step_max_interval_s = 2.0;
  c.step_min_prominence = 0.7;
  c.max_turn_rate = 1.5;
  c.warmup_steps = 5;
  c.placement_min_confidence = 0.8;
  c.palm_turn_lead_s = 0.0;
  c.palm_complementary_north = 0;
  c.north_spread_scale_ut = 0.0;
  EstimatorSettings s;
  std::string why;
  ASSERT_TRUE(to_estimator_settings(c, s, why)) << why;
  EXPECT_EQ(s.local.palm_turn_lead, 0.0);
  EXPECT_FALSE(s.global.palm_complementary);
  EXPECT_EQ(s.global.robust.spread_scale_ut, 0.0);
  EXPECT_EQ(s.placement.forced, Placement::swing);
  EXPECT_EQ(s.local.method, LdeMethod::paper);
  EXPECT_EQ(s.history, 7.0);
  EXPECT_EQ(s.gap_reset, 2.5);
  EXPECT_EQ(s.attitude.gain, 0.25);
  EXPECT_EQ(s.steps.min_interval, 0.3);
  EXPECT_EQ(s.steps.max_interval, 2.0);
  EXPECT_EQ(s.steps.min_prominence, 0.7);
  EXPECT_EQ(s.local.max_turn_rate, 1.5);
  EXPECT_EQ(s.local.warmup_steps, 5);
  EXPECT_EQ(s.placement.min_confidence, 0.8);
}

TEST(CapiSettings, DefaultsMapToTheDefaults) {
  wc_settings c;
  wc_settings_default(&c);
  EstimatorSettings s;
  std::string why;
  ASSERT_TRUE(to_estimator_settings(c, s, why)) << why;
  const EstimatorSettings d{};
  EXPECT_EQ(s.placement.forced, d.placement.forced);
  EXPECT_EQ(s.local.method, d.local.method);
  EXPECT_EQ(s.history, d.history);
  EXPECT_EQ(s.steps.min_interval, d.steps.min_interval);
  EXPECT_EQ(s.local.warmup_steps, d.local.warmup_steps);
  EXPECT_EQ(s.global.source, d.global.source);
  EXPECT_EQ(s.global.have_declination, d.global.have_declination);  // magnetic north
  EXPECT_EQ(s.local.palm_turn_lead, d.local.palm_turn_lead);
  EXPECT_EQ(s.global.palm_complementary, d.global.palm_complementary);
  EXPECT_EQ(s.global.robust.spread_scale_ut, d.global.robust.spread_scale_ut);
}

TEST(CapiSettings, NorthSourceAndSite) {
  wc_settings c;
  wc_settings_default(&c);
  EstimatorSettings s;
  std::string why;
  const std::pair<std::int32_t, NorthSource> sources[] = {
      {WC_NORTH_ROBUST, NorthSource::robust},   {WC_NORTH_TRACKING, NorthSource::tracking},
      {WC_NORTH_COMPLEMENTARY, NorthSource::complementary}, {WC_NORTH_FUSION, NorthSource::fusion},
      {WC_NORTH_IMT, NorthSource::imt},         {WC_NORTH_COMPASS, NorthSource::compass}};
  for (const auto& [code, src] : sources) {
    c.north_source = code;
    ASSERT_TRUE(to_estimator_settings(c, s, why)) << why;
    EXPECT_EQ(s.global.source, src) << code;
  }
  // The site: the World Magnetic Model's declination, intensity and dip there, as for a trace
  // whose meta.json gives it (the Inria hall near Grenoble, at a date in WMM2025's span).
  c.has_site = 1;
  c.site_lat_deg = 45.218;
  c.site_lon_deg = 5.807;
  c.site_alt_km = 0.2;
  c.site_year = 2026.5;
  ASSERT_TRUE(to_estimator_settings(c, s, why)) << why;
  TraceMeta meta;
  meta.location = GeoLocation{45.218, 5.807, 200.0};
  meta.date_year = 2026.5;
  const GlobalDirectionSettings g = settings_for_site(meta, s.global);
  EXPECT_TRUE(s.global.have_declination);
  EXPECT_DOUBLE_EQ(s.global.declination_deg, g.declination_deg);
  EXPECT_GT(s.global.declination_deg, 1.0);  // ~3 deg east there
  EXPECT_LT(s.global.declination_deg, 5.0);
  EXPECT_DOUBLE_EQ(s.global.reference_field_ut, g.reference_field_ut);
  EXPECT_DOUBLE_EQ(s.global.reference_dip_deg, g.reference_dip_deg);
  // Out of range or not finite: refused, the field named.
  const auto refused = [&](auto set, const char* field) {
    wc_settings b = c;
    set(b);
    EXPECT_FALSE(to_estimator_settings(b, s, why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
  };
  refused([](wc_settings& b) { b.north_source = 6; }, "settings.north_source");
  refused([](wc_settings& b) { b.has_site = 2; }, "settings.has_site");
  refused([](wc_settings& b) { b.site_lat_deg = 91.0; }, "settings.site_lat_deg");
  refused([](wc_settings& b) { b.site_lon_deg = std::nan(""); }, "settings.site_lon_deg");
  refused([](wc_settings& b) { b.site_alt_km = 900.0; }, "settings.site_alt_km");
  refused([](wc_settings& b) { b.site_year = 1850.0; }, "settings.site_year");
  // Without has_site the site fields are not read.
  c.has_site = 0;
  c.site_lat_deg = std::nan("");
  ASSERT_TRUE(to_estimator_settings(c, s, why)) << why;
  EXPECT_FALSE(s.global.have_declination);
}

TEST(CapiSettings, ABadFieldIsNamed) {
  wc_settings c;
  wc_settings_default(&c);
  c.placement = 9;
  EstimatorSettings s;
  std::string why;
  EXPECT_FALSE(to_estimator_settings(c, s, why));
  EXPECT_NE(why.find("settings.placement"), std::string::npos) << why;
  wc_settings_default(&c);
  c.history_s = std::nan("");
  EXPECT_FALSE(to_estimator_settings(c, s, why));
  EXPECT_NE(why.find("settings.history_s"), std::string::npos) << why;
  wc_settings_default(&c);
  c.palm_turn_lead_s = 2.5;
  EXPECT_FALSE(to_estimator_settings(c, s, why));
  EXPECT_NE(why.find("settings.palm_turn_lead_s"), std::string::npos) << why;
  wc_settings_default(&c);
  c.palm_complementary_north = 2;
  EXPECT_FALSE(to_estimator_settings(c, s, why));
  EXPECT_NE(why.find("settings.palm_complementary_north"), std::string::npos) << why;
  for (const double bad : {-1.0, 101.0, std::numeric_limits<double>::quiet_NaN()}) {
    wc_settings_default(&c);
    c.north_spread_scale_ut = bad;
    EXPECT_FALSE(to_estimator_settings(c, s, why)) << bad;
    EXPECT_NE(why.find("settings.north_spread_scale_ut"), std::string::npos) << why;
  }
}

}  // namespace
}  // namespace walkcompass::capi
