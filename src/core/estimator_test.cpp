// The streaming core end to end: on the committed real fixtures (out of sample: the check user's
// walks, the constants were fitted on the other's) and on stream-handling cases.
#include "walkcompass/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass {
namespace {

const std::string kSample = std::string(WALKCOMPASS_SOURCE_DIR) + "/data/sample";
const std::string kPalmFixture =
    std::string(WALKCOMPASS_SOURCE_DIR) + "/data/fixtures/inria-iphone5-palm";

eval::ErrorStats score(const Trace& trace, const EstimatorSettings& s) {
  const auto result = eval::evaluate_trace(trace, run_estimator(trace, s));
  return result.methods.at(eval::kMethodWalkCompass);
}

TEST(EstimatorRealFixture, FrontPocketWalkWithClassifier) {
  const Trace trace = io::read_trace(kSample);
  const auto events = run_estimator(trace);
  ASSERT_GT(events.size(), 150u);
  std::size_t pocket = 0;
  for (const auto& e : events) pocket += e.placement == Placement::pocket;
  EXPECT_GT(static_cast<double>(pocket) / static_cast<double>(events.size()), 0.9);
  const auto r = eval::evaluate_trace(trace, events);
  const auto& s = r.methods.at(eval::kMethodWalkCompass);
  EXPECT_LE(s.median, 12.0);
  EXPECT_LE(s.flip_share, 0.05);
  EXPECT_GE(r.coverage.share(), 0.9);
}

TEST(EstimatorRealFixture, PalmWalkWithBiasedIosGyroscope) {
  const Trace trace = io::read_trace(kPalmFixture);
  EstimatorSettings s;
  s.placement.forced = Placement::palm;
  const auto st = score(trace, s);
  EXPECT_LE(st.median, 22.0);  // 18.2 when written; the palm target (12) is not met yet
  EXPECT_LE(st.flip_share, 0.05);
}

TEST(EstimatorRealFixture, PaperRulesFlipTheSignOnRealWalks) {
  // The finding that motivated the HWA rules (docs/research/human-walk-analysis.md): the paper's segment rule, as written,
  // picks the propulsion phase and reverses most steps.
  const Trace trace = io::read_trace(kSample);
  EstimatorSettings s;
  s.local.method = LdeMethod::paper;
  s.placement.forced = Placement::pocket;
  EXPECT_GT(score(trace, s).flip_share, 0.4);
}

TEST(EstimatorStream, EventsInTimeOrderAndNumbered) {
  const Trace trace = io::read_trace(kSample);
  const auto events = run_estimator(trace);
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_GT(events[i].t, events[i - 1].t);
    EXPECT_EQ(events[i].step, events[i - 1].step + 1);
  }
  for (const auto& e : events)
    if (e.local) {
      EXPECT_NEAR(e.local->norm(), 1.0, 1e-9);
      EXPECT_NEAR(e.local->dot(e.gravity_dir), 0.0, 1e-6);  // perpendicular to gravity
    }
}

TEST(EstimatorStream, SameEventsWhenPolledLateOrEarly) {
  const Trace trace = io::read_trace(kSample);
  const auto eager = run_estimator(trace);
  Estimator est;
  for (const auto& s : merged_samples(trace)) est.push(s);
  est.finish();
  std::vector<StepEvent> lazy;
  StepEvent e;
  while (est.poll(e)) lazy.push_back(e);
  ASSERT_EQ(eager.size(), lazy.size());
  for (std::size_t i = 0; i < eager.size(); ++i) EXPECT_DOUBLE_EQ(eager[i].t, lazy[i].t);
}

TEST(EstimatorStream, RejectsAndCountsOutOfOrderAndNonFiniteSamples) {
  Estimator est;
  est.push({SensorKind::accelerometer, 1.0, Vec3(0, 0, 9.8)});
  est.push({SensorKind::accelerometer, 0.5, Vec3(0, 0, 9.8)});  // backwards
  est.push({SensorKind::gyroscope, 1.0, Vec3(NAN, 0, 0)});      // not finite
  est.push({SensorKind::gyroscope, 1.1, Vec3(0, 0, 0)});        // fine
  EXPECT_EQ(est.rejected_samples(), 2u);
}

TEST(EstimatorStream, GapResetsAndFlagsTheNextStep) {
  Trace trace = io::read_trace(kSample);
  // Cut a 3 s hole in every sensor in the middle of the walk.
  auto cut = [](std::vector<SensorSample>& v) {
    std::erase_if(v, [](const SensorSample& s) { return s.t > 50.0 && s.t < 53.0; });
  };
  cut(trace.accelerometer);
  cut(trace.gyroscope);
  cut(trace.magnetometer);
  const auto events = run_estimator(trace);
  bool flagged = false;
  for (const auto& e : events)
    if (e.t > 53.0 && (e.flags & kStepGapReset)) flagged = true;
  EXPECT_TRUE(flagged);
  for (const auto& e : events) EXPECT_FALSE(e.t > 50.0 && e.t < 53.0) << e.t;
  // One reset (the three sensors' gaps are one gap: the first sample after it resets, the
  // others then follow within a second of it), reported with its time and length.
  Estimator est;
  for_each_merged(trace, [&](const SensorSample& s) { est.push(s); });
  EXPECT_EQ(est.gap_resets(), 1U);
  EXPECT_NEAR(est.last_gap_t(), 53.0, 0.05);
  EXPECT_NEAR(est.last_gap_length(), 3.0, 0.05);
}

TEST(EstimatorStream, StillPhoneGivesNoSteps) {
  Estimator est;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 0.01;
    est.push({SensorKind::accelerometer, t, Vec3(0.01 * std::sin(t * 7), 0, 9.81)});
    est.push({SensorKind::gyroscope, t, Vec3(0, 0, 0.001)});
  }
  est.finish();
  StepEvent e;
  EXPECT_FALSE(est.poll(e));
}

TEST(EstimatorStream, WithoutGyroscopeStillEstimatesAndFlags) {
  Trace trace = io::read_trace(kSample);
  trace.gyroscope.clear();
  EstimatorSettings s;
  s.placement.forced = Placement::pocket;
  const auto events = run_estimator(trace, s);
  ASSERT_GT(events.size(), 100u);
  EXPECT_TRUE(events.back().flags & kStepNoGyroscope);
  EXPECT_TRUE(events.back().local.has_value());
  // Degraded mode: north from the compass (a gyro-carried north means nothing without a gyro),
  // whatever --north asked for; the heading is then the compass heading.
  std::size_t with_heading = 0;
  for (const auto& e : events) {
    if (!e.heading_deg) continue;
    ++with_heading;
    EXPECT_EQ(e.north_source, "compass");
    ASSERT_TRUE(e.compass_heading_deg);
    EXPECT_DOUBLE_EQ(*e.heading_deg, *e.compass_heading_deg);
    ASSERT_TRUE(e.north_device);
    EXPECT_NEAR(e.north_device->norm(), 1.0, 1e-9);
    EXPECT_NEAR(e.north_device->dot(e.gravity_dir), 0.0, 0.05);  // horizontal
  }
  EXPECT_GT(with_heading, 100u);
}

}  // namespace
}  // namespace walkcompass

namespace walkcompass {
namespace {

TEST(EstimatorGlobal, HeadingFilledWithMagnetometerAndNorthIsHorizontalUnit) {
  const Trace trace = io::read_trace(kSample);
  const auto events = run_estimator(trace);
  std::size_t with_heading = 0;
  for (const auto& e : events) {
    if (!e.heading_deg) continue;
    ++with_heading;
    EXPECT_GE(*e.heading_deg, 0.0);
    EXPECT_LT(*e.heading_deg, 360.0);
    ASSERT_TRUE(e.heading_sigma_deg && e.compass_heading_deg && e.north_device);
    EXPECT_GT(*e.heading_sigma_deg, 0.0);
    EXPECT_NEAR(e.north_device->norm(), 1.0, 1e-9);
    EXPECT_NEAR(e.north_device->dot(e.gravity_dir), 0.0, 1e-6);
    EXPECT_EQ(e.north_source, "robust");
  }
  EXPECT_GT(with_heading, events.size() / 2);
}

TEST(EstimatorGlobal, NoMagnetometerNoHeading) {
  Trace trace = io::read_trace(kSample);
  trace.magnetometer.clear();
  for (const auto& e : run_estimator(trace)) {
    EXPECT_FALSE(e.heading_deg.has_value());
    EXPECT_FALSE(e.compass_heading_deg.has_value());
  }
}

}  // namespace
}  // namespace walkcompass

namespace walkcompass {
namespace {

TEST(TraceMerge, ForEachMergedMatchesMergedSamples) {
  const Trace trace = io::read_trace(kSample);
  const auto merged = merged_samples(trace);
  std::size_t i = 0;
  bool same = true;
  for_each_merged(trace, [&](const SensorSample& s) {
    if (i >= merged.size() || merged[i].t != s.t || merged[i].kind != s.kind) same = false;
    ++i;
  });
  EXPECT_TRUE(same);
  EXPECT_EQ(i, merged.size());
}

}  // namespace
}  // namespace walkcompass

namespace walkcompass {
namespace {

TEST(TraceStream, StreamSamplesMatchesReadTraceOrder) {
  const Trace trace = io::read_trace(kSample);
  const auto merged = merged_samples(trace);
  std::size_t i = 0;
  bool same = true;
  const auto counts = io::stream_samples(kSample, [&](const SensorSample& s) {
    if (i >= merged.size() || merged[i].t != s.t || merged[i].kind != s.kind ||
        merged[i].v != s.v)
      same = false;
    ++i;
  });
  EXPECT_TRUE(same);
  EXPECT_EQ(i, merged.size());
  EXPECT_EQ(counts.samples[0], trace.accelerometer.size());
  EXPECT_EQ(counts.samples[1], trace.gyroscope.size());
  EXPECT_EQ(counts.samples[2], trace.magnetometer.size());
}

TEST(TraceStream, MissingAccelerometerIsAnError) {
  const auto dir = std::filesystem::temp_directory_path() / "wc_stream_no_accel";
  std::filesystem::create_directories(dir);
  EXPECT_THROW(io::stream_samples(dir.string(), [](const SensorSample&) {}), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace walkcompass
