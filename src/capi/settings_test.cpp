// Tests of the C API's settings mapping (src/capi/settings.hpp), shared by wc_create and the fuzz
// target of the streaming core.
#include "capi/settings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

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
  EstimatorSettings s;
  std::string why;
  ASSERT_TRUE(to_estimator_settings(c, s, why)) << why;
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
}

}  // namespace
}  // namespace walkcompass::capi
