// Tests of the settings' one check (include/walkcompass/validate.hpp).
#include "walkcompass/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace walkcompass {
namespace {

// The names of the errors, joined by spaces (to see which settings were refused).
std::string names(const std::vector<SettingError>& errors) {
  std::string out;
  for (const SettingError& e : errors) (out += e.setting) += ' ';
  return out;
}

TEST(Validate, TheDefaultsAreValid) {
  EXPECT_EQ(names(validate(EstimatorSettings{})), "");
}

TEST(Validate, AnErrorNamesTheSettingItsValueAndItsRange) {
  EstimatorSettings s;
  s.local.palm_turn_lead = 3.0;
  const auto errors = validate(s);
  ASSERT_EQ(errors.size(), 1u) << names(errors);
  EXPECT_EQ(errors[0].setting, "local.palm_turn_lead");
  EXPECT_EQ(errors[0].value, 3.0);
  EXPECT_EQ(errors[0].allowed, "[0, 2] s");
  EXPECT_EQ(errors[0].message(), "local.palm_turn_lead = 3: allowed [0, 2] s");
}

TEST(Validate, ImpossibleValuesAreRefused) {
  // A history too long for the bounded memory (no step would get a direction), NaN, infinity.
  for (double bad : {1e19, 0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EstimatorSettings s;
    s.history = bad;
    EXPECT_EQ(names(validate(s)), "history ") << bad;
  }
  EstimatorSettings s;
  s.placement.min_confidence = 1.5;
  s.global.robust.window = -60.0;
  s.local.palm.median_steps = 0;
  s.local.swing.step_part_weight = 1.5;
  s.local.swing_sign.min_majority_steps = -1.0;
  EXPECT_EQ(names(validate(s)),
            "local.palm.median_steps local.swing.step_part_weight "
            "local.swing_sign.min_majority_steps placement.min_confidence global.robust.window ");
}

TEST(Validate, TheEndsOfARange) {
  EstimatorSettings s;
  s.local.palm_axis_prior = 0.0;  // closed at both ends
  EXPECT_TRUE(validate(s).empty());
  s.local.palm_axis_prior = 1.0;
  EXPECT_TRUE(validate(s).empty());
  s.gap_reset = 0.0;  // open at 0
  EXPECT_EQ(names(validate(s)), "gap_reset ");
}

TEST(Validate, RelationsAndEnums) {
  EstimatorSettings s;
  s.steps.max_interval = s.steps.min_interval;
  s.local.sign_steps = 4;
  s.global.source = static_cast<NorthSource>(9);
  s.placement.forced = static_cast<Placement>(7);
  EXPECT_EQ(names(validate(s)),
            "steps.max_interval local.sign_steps placement.forced global.source ");
}

TEST(Validate, Site) {
  TraceMeta site;
  EXPECT_TRUE(validate_site(site).empty());  // no site: magnetic north, no error
  site.location = GeoLocation{91.0, 400.0, 0.0};
  site.date_year = 1850.0;  // before any magnetic model this one could extrapolate
  EXPECT_EQ(names(validate_site(site)), "site.lat_deg site.lon_deg site.date_year ");
  site.location = GeoLocation{45.2, 5.8, 200.0};
  site.date_year = 2026.5;
  EXPECT_TRUE(validate_site(site).empty());
  site.date_year = 2016.4;  // outside WMM2025: used (with a warning where there is a channel)
  EXPECT_TRUE(validate_site(site).empty());
  site.date_year = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(names(validate_site(site)), "site.date_year ");
}

TEST(Validate, RangesByName) {
  const auto r = setting_range("local.palm_axis_prior");
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->text(), "[0, 1]");
  EXPECT_EQ(setting_range("history")->text(), "(0, 60] s");
  EXPECT_TRUE(setting_range("site.lat_deg")->contains(-90.0));
  EXPECT_FALSE(setting_range("no.such.setting").has_value());
}

}  // namespace
}  // namespace walkcompass
