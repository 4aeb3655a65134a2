// Tests of the table of north-source names and of the sources behind the one interface.
#include "walkcompass/global/north_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <set>
#include <string>

#include "walkcompass/global/compass_north.hpp"
#include "walkcompass/global/complementary_north.hpp"
#include "walkcompass/global/fusion_north.hpp"
#include "walkcompass/global/imt_north.hpp"
#include "walkcompass/global/robust_window_north.hpp"
#include "walkcompass/global/tracking_north.hpp"

namespace walkcompass {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(NorthSourceNames, OneRowPerSourceEachWayRound) {
  std::set<std::string> names;
  std::set<std::int32_t> codes;
  std::set<NorthSource> sources;
  for (const auto& n : kNorthSourceNames) {
    names.emplace(n.name);
    codes.insert(n.c_code);
    sources.insert(n.source);
    EXPECT_EQ(to_string(n.source), n.name);
    EXPECT_EQ(north_source_from_string(n.name), n.source);
    EXPECT_EQ(north_source_from_c_code(n.c_code), n.source);
  }
  EXPECT_EQ(names.size(), kNorthSourceNames.size());
  EXPECT_EQ(codes.size(), kNorthSourceNames.size());
  EXPECT_EQ(sources.size(), kNorthSourceNames.size());
  EXPECT_EQ(*codes.begin(), 0);  // the C codes are 0..5
  EXPECT_EQ(*codes.rbegin(), static_cast<std::int32_t>(kNorthSourceNames.size()) - 1);
  EXPECT_FALSE(north_source_from_string("gps").has_value());
  EXPECT_FALSE(north_source_from_string("Robust").has_value());
  EXPECT_FALSE(north_source_from_c_code(6).has_value());
  EXPECT_FALSE(north_source_from_c_code(-1).has_value());
}

// A steady field with north at 40 deg in the levelled frame: every source, through the
// interface only, finds it (IMT, which needs steps and a disturbance to triangulate, by its
// clean-field rule), and reset() forgets it.
TEST(NorthFilter, EverySourceFindsASteadyNorthAndForgetsItOnReset) {
  const GlobalDirectionSettings s{.reference_field_ut = 48.0, .reference_dip_deg = 60.0};
  const double f = 48.0, dip = 60.0 * kDeg, north = 40.0 * kDeg;
  const Vec3 level(f * std::cos(dip) * std::sin(north), f * std::cos(dip) * std::cos(north),
                   -f * std::sin(dip));
  CompassNorth compass(s);
  std::vector<std::unique_ptr<NorthFilter>> sources;
  sources.push_back(std::make_unique<ComplementaryNorth>(s, std::nullopt));
  sources.push_back(std::make_unique<ComplementaryNorth>(s, s.north_block));
  sources.push_back(std::make_unique<TrackingNorth>(s));
  sources.push_back(std::make_unique<RobustWindowNorth>(s));
  sources.push_back(std::make_unique<FusionNorth>(s));
  auto imt_owned = std::make_unique<ImtNorth>(s, compass);
  const ImtNorth* imt = imt_owned.get();
  sources.push_back(std::move(imt_owned));
  for (auto& src : sources) EXPECT_FALSE(src->north(0.0).has_value());
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.02 * k;
    compass.update(t, level);
    for (auto& src : sources) {
      if (k % 50 == 0) src->update_step(t, Vec3::UnitY());
      src->update(t, level);
    }
  }
  ASSERT_TRUE(compass.north(20.0).has_value());
  EXPECT_NEAR(compass.north(20.0)->azimuth_rad, north, 1e-9);
  EXPECT_GT(imt->fixes(), 0u);      // the clean field: the compass is the fix
  EXPECT_EQ(imt->triplets(), 0u);   // nothing was triangulated
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const auto n = sources[i]->north(20.0);
    ASSERT_TRUE(n.has_value()) << i;
    EXPECT_NEAR(n->azimuth_rad, north, 1e-6) << i;
    EXPECT_GT(n->sigma_rad, 0.0) << i;
    ASSERT_TRUE(sources[i]->fix_age_s(20.0).has_value()) << i;
    EXPECT_LT(*sources[i]->fix_age_s(20.0), 1.0) << i;
    sources[i]->reset();
    EXPECT_FALSE(sources[i]->north(20.0).has_value()) << i;
  }
}

}  // namespace
}  // namespace walkcompass
