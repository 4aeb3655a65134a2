// Tests of re-mounting (remount.hpp): the rotation itself, the mounts drawn, and what the
// estimator does with a re-mounted recording of the committed fixture and sample.
#include "walkcompass/eval/remount.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::eval {
namespace {

const std::string kSource = WALKCOMPASS_SOURCE_DIR;

Trace small_trace() {
  Trace t;
  t.accelerometer = {{SensorKind::accelerometer, 0.0, Vec3(0.1, 0.2, 9.8)},
                     {SensorKind::accelerometer, 0.01, Vec3(-0.3, 0.5, 9.7)}};
  t.gyroscope = {{SensorKind::gyroscope, 0.005, Vec3(0.01, -0.02, 0.3)}};
  t.magnetometer = {{SensorKind::magnetometer, 0.0, Vec3(20.0, -5.0, -40.0)}};
  TruthRow r;
  r.t = 0.0;
  r.walk_heading_deg = 123.0;
  r.valid = true;
  r.local = Vec3(0.0, 1.0, 0.0);
  r.device_heading_deg = 10.0;
  t.truth = {r};
  t.has_truth = true;
  return t;
}

TEST(Remount, RotatesEverySensorAndTheTruthLocal) {
  const Trace in = small_trace();
  const Quat q(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()));
  const Trace out = remount(in, q);
  ASSERT_EQ(out.accelerometer.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out.accelerometer[i].t, in.accelerometer[i].t);
    EXPECT_TRUE(out.accelerometer[i].v.isApprox(q * in.accelerometer[i].v, 1e-12));
  }
  EXPECT_TRUE(out.gyroscope[0].v.isApprox(q * in.gyroscope[0].v, 1e-12));
  EXPECT_TRUE(out.magnetometer[0].v.isApprox(q * in.magnetometer[0].v, 1e-12));
  ASSERT_TRUE(out.truth[0].local);
  EXPECT_TRUE(out.truth[0].local->isApprox(q * Vec3(0.0, 1.0, 0.0), 1e-12));
  EXPECT_EQ(out.truth[0].walk_heading_deg, 123.0);  // the walk is the same
  EXPECT_FALSE(out.truth[0].device_heading_deg);     // device y is another axis now
  // Lengths (and so every frame-free quantity) are kept.
  EXPECT_NEAR(out.accelerometer[1].v.norm(), in.accelerometer[1].v.norm(), 1e-12);
}

TEST(Remount, DrawsReproducibleMountsOfTheRightKind) {
  const auto a = draw_mounts(8, 5, MountKind::any);
  const auto b = draw_mounts(8, 5, MountKind::any);
  const auto c = draw_mounts(8, 6, MountKind::any);
  ASSERT_EQ(a.size(), 8U);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].coeffs() == b[i].coeffs());
    EXPECT_NEAR(a[i].norm(), 1.0, 1e-12);
  }
  EXPECT_FALSE(a[0].coeffs() == c[0].coeffs());
  // Palm mounts: the screen normal stays within the tilt of the recorded one (z stays z, up to
  // 20 deg about x and about y: at most ~28 deg), and the turn about it is a quarter turn.
  int quarter_seen[4] = {0, 0, 0, 0};
  for (const Quat& q : draw_mounts(200, 9, MountKind::palm, 20.0)) {
    const Vec3 z = q * Vec3::UnitZ();
    EXPECT_GT(z.z(), std::cos(29.0 * 3.14159265358979 / 180.0));
    const Vec3 y = q * Vec3::UnitY();
    const double yaw = std::atan2(-y.x(), y.y()) * 180.0 / 3.14159265358979;
    const double quarter = std::round(yaw / 90.0);
    const int k = (static_cast<int>(quarter) + 4) % 4;
    EXPECT_LT(std::abs(yaw - 90.0 * quarter), 25.0) << yaw;
    ++quarter_seen[k];
  }
  for (int k : quarter_seen) EXPECT_GT(k, 20);
}

// With the placement given the direction rules should be frame-free: a re-mounted recording
// should give the same events, the local directions turned by the same rotation. Measured
// today it does not hold to 1e-9 (the attitude filter and some per-axis steps see the frame:
// docs/research/generalisation.md, "Re-mounting"), so this test holds the estimator to what it
// does today and fails if re-mounting moves it more: the same steps at the same times, the
// median local direction and heading moved by less than `median_deg` (degrees), and at most
// `share_far` of the local directions by more than 10 deg.
struct RemountMoves {
  std::vector<double> local_deg, heading_deg;
};

RemountMoves remount_moves(const std::string& dir, double palm_axis_prior) {
  const Trace trace = io::read_trace(dir);
  EstimatorSettings settings;
  settings.placement.forced = trace.meta.placement;
  settings.local.palm_axis_prior = palm_axis_prior;
  const auto base = run_estimator(trace, settings);
  EXPECT_GT(base.size(), 20U) << dir;
  RemountMoves m;
  for (const Quat& q : draw_mounts(3, 11, mount_kind_of(trace.meta.placement))) {
    const auto moved = run_estimator(remount(trace, q), settings);
    EXPECT_EQ(moved.size(), base.size()) << dir;
    for (std::size_t i = 0; i < std::min(base.size(), moved.size()); ++i) {
      EXPECT_NEAR(moved[i].t, base[i].t, 1e-9) << dir << " event " << i;
      EXPECT_EQ(moved[i].placement, base[i].placement) << dir << " event " << i;
      if (base[i].local && moved[i].local) {
        const Vec3 back = q.conjugate() * *moved[i].local;
        m.local_deg.push_back(std::acos(std::clamp(back.normalized().dot(base[i].local->normalized()), -1.0, 1.0)) *
                              180.0 / 3.14159265358979);
      }
      if (base[i].heading_deg && moved[i].heading_deg) {
        m.heading_deg.push_back(std::abs(std::remainder(*moved[i].heading_deg - *base[i].heading_deg, 360.0)));
      }
    }
  }
  return m;
}

void expect_moves_below(const std::string& dir, double median_deg, double share_far,
                        double palm_axis_prior = 1.0) {
  const RemountMoves m = remount_moves(dir, palm_axis_prior);
  ASSERT_FALSE(m.local_deg.empty()) << dir;
  const auto far = std::count_if(m.local_deg.begin(), m.local_deg.end(), [](double d) { return d > 10.0; });
  const double far_share = static_cast<double>(far) / static_cast<double>(m.local_deg.size());
  std::cout << dir << ": local direction moved by re-mounting: median " << median(m.local_deg)
            << " deg, " << 100.0 * far_share << "% by more than 10 deg; heading median "
            << median(m.heading_deg) << " deg\n";
  EXPECT_LT(median(m.local_deg), median_deg) << dir;
  EXPECT_LE(far_share, share_far) << dir;
  ASSERT_FALSE(m.heading_deg.empty()) << dir;
  EXPECT_LT(median(m.heading_deg), median_deg) << dir;
}

TEST(Remount, PlacementGivenFixtureEventsNearlyUnchanged) {
  // The direction rules, without the palm prior: the prior takes the phone's own axis, so a
  // quarter turn about the screen normal is a real change of where the phone points.
  expect_moves_below(kSource + "/data/fixtures/inria-iphone5-palm", 1.0, 0.05, 0.0);
}

TEST(Remount, PlacementGivenSampleEventsNearlyUnchanged) {
  expect_moves_below(kSource + "/data/sample", 1e-6, 0.05);
}

// What the evaluation reports for the classifier under re-mounting equals what the estimator
// does: the share of events placed as meta.json says, per mount, counted here directly.
TEST(Remount, ClassifierAgreementAsReported) {
  const Trace trace = io::read_trace(kSource + "/data/sample");
  std::vector<RemountRun> runs;
  std::vector<double> direct;
  const auto mounts = draw_mounts(3, 4, MountKind::any);
  for (std::size_t m = 0; m <= mounts.size(); ++m) {
    const Trace t = m == 0 ? trace : remount(trace, mounts[m - 1]);
    const auto events = run_estimator(t);
    std::size_t right = 0;
    for (const auto& e : events) right += e.placement == trace.meta.placement ? 1 : 0;
    direct.push_back(static_cast<double>(right) / static_cast<double>(events.size()));
    runs.push_back({"classifier", m, evaluate_trace(t, events)});
  }
  const auto groups = aggregate_remount(runs);
  ASSERT_EQ(groups.size(), 1U);
  const RemountGroup& g = groups[0];
  EXPECT_EQ(g.mounts, 3U);
  EXPECT_DOUBLE_EQ(g.agree_recorded, direct[0]);
  EXPECT_DOUBLE_EQ(g.agree_min, *std::min_element(direct.begin() + 1, direct.end()));
  EXPECT_DOUBLE_EQ(g.agree_max, *std::max_element(direct.begin() + 1, direct.end()));
  // As recorded the classifier names the sample's placement on most steps.
  EXPECT_GT(g.agree_recorded, 0.9);
  std::cout << "classifier right under re-mounting (sample, pocket): recorded "
            << 100.0 * g.agree_recorded << "%, mounts " << 100.0 * g.agree_min << ".."
            << 100.0 * g.agree_max << "%\n";
}

}  // namespace
}  // namespace walkcompass::eval
