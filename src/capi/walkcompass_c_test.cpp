// Tests of the C API's counters (include/walkcompass/walkcompass.h): events lost to an unpolled
// queue, and samples pushed late.
#include "walkcompass/walkcompass.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass {
namespace {

wc_status push(wc_estimator* h, const SensorSample& s, double dt) {
  const double t = s.t + dt;
  switch (s.kind) {
    case SensorKind::accelerometer: return wc_push_accelerometer(h, t, s.v.x(), s.v.y(), s.v.z());
    case SensorKind::gyroscope: return wc_push_gyroscope(h, t, s.v.x(), s.v.y(), s.v.z());
    case SensorKind::magnetometer: return wc_push_magnetometer(h, t, s.v.x(), s.v.y(), s.v.z());
  }
  return WC_ERR_INTERNAL;
}

TEST(CapiCounters, NullHandlesCountNothing) {
  EXPECT_EQ(wc_dropped_events(nullptr), 0u);
  EXPECT_EQ(wc_saturated_samples(nullptr), 0u);
  EXPECT_EQ(wc_late_samples(nullptr), 0u);
}

// The committed sample walked four times over without polling: more than the 512 events the
// queue holds, and the count of those lost plus those still queued is every event.
TEST(CapiCounters, EventsBeyondTheQueueAreCounted) {
  const Trace trace = io::read_trace(std::string(WALKCOMPASS_SOURCE_DIR) + "/data/sample");
  wc_estimator* h = nullptr;
  ASSERT_EQ(wc_create(nullptr, &h), WC_OK);
  double dt = 0.0;
  for (int k = 0; k < 4; ++k) {
    for_each_merged(trace, [&](const SensorSample& s) { ASSERT_EQ(push(h, s, dt), WC_OK); });
    dt += trace.accelerometer.back().t + 1.0;
  }
  ASSERT_EQ(wc_finish(h), WC_OK);
  wc_step_event e;
  std::uint64_t queued = 0;
  while (wc_poll(h, &e) == 1) ++queued;
  EXPECT_EQ(queued, 512u);
  const std::uint64_t dropped = wc_dropped_events(h);
  EXPECT_GT(dropped, 0u);
  // The same walk polled after every push: nothing lost, every event seen.
  ASSERT_EQ(wc_reset(h), WC_OK);
  EXPECT_EQ(wc_dropped_events(h), 0u);
  std::uint64_t polled = 0;
  dt = 0.0;
  for (int k = 0; k < 4; ++k) {
    for_each_merged(trace, [&](const SensorSample& s) {
      ASSERT_EQ(push(h, s, dt), WC_OK);
      while (wc_poll(h, &e) == 1) ++polled;
    });
    dt += trace.accelerometer.back().t + 1.0;
  }
  ASSERT_EQ(wc_finish(h), WC_OK);
  while (wc_poll(h, &e) == 1) ++polled;
  EXPECT_EQ(wc_dropped_events(h), 0u);
  EXPECT_EQ(polled, queued + dropped);
  wc_destroy(h);
}

// A gyroscope sample 0.5 s behind the accelerometer is used (WC_OK) but counted as late; one
// within 0.1 s is not; misordered within one sensor stays an error, not a late sample.
TEST(CapiCounters, LateSamplesAreCounted) {
  wc_estimator* h = nullptr;
  ASSERT_EQ(wc_create(nullptr, &h), WC_OK);
  for (int i = 0; i <= 100; ++i) ASSERT_EQ(wc_push_accelerometer(h, i * 0.01, 0, 0, 9.81), WC_OK);
  EXPECT_EQ(wc_late_samples(h), 0u);
  EXPECT_EQ(wc_push_gyroscope(h, 0.95, 0, 0, 0), WC_OK);  // 0.05 s behind: in time
  EXPECT_EQ(wc_late_samples(h), 0u);
  EXPECT_EQ(wc_push_magnetometer(h, 0.5, 20, 0, -40), WC_OK);  // 0.5 s behind: late
  EXPECT_EQ(wc_late_samples(h), 1u);
  EXPECT_EQ(wc_push_accelerometer(h, 0.2, 0, 0, 9.81), WC_ERR_OUT_OF_ORDER);
  EXPECT_EQ(wc_late_samples(h), 1u);
  EXPECT_EQ(wc_rejected_samples(h), 1u);
  ASSERT_EQ(wc_reset(h), WC_OK);
  EXPECT_EQ(wc_late_samples(h), 0u);
  wc_destroy(h);
}

// One accelerometer sample of 1e5 m/s^2 in the committed sample walk (a phone that clips at
// 2 g: some of its steps are flagged already): counted, the steps around it flagged
// WC_FLAG_SATURATED, and the walk's steps all still found.
struct SpikeRun {
  std::size_t steps = 0, flagged = 0;
  std::uint64_t saturated = 0;
};

SpikeRun run_with_spike(const Trace& trace, double t_spike) {
  wc_estimator* h = nullptr;
  SpikeRun r;
  if (wc_create(nullptr, &h) != WC_OK) return r;
  wc_step_event e;
  const auto drain = [&] {
    while (wc_poll(h, &e) == 1) {
      ++r.steps;
      if (e.flags & WC_FLAG_SATURATED) ++r.flagged;
    }
  };
  for_each_merged(trace, [&](SensorSample s) {
    if (s.kind == SensorKind::accelerometer && s.t == t_spike) s.v.z() = 1e5;
    EXPECT_EQ(push(h, s, 0.0), WC_OK);
    drain();
  });
  wc_finish(h);
  drain();
  r.saturated = wc_saturated_samples(h);
  EXPECT_EQ(wc_reset(h), WC_OK);
  EXPECT_EQ(wc_saturated_samples(h), 0u);
  wc_destroy(h);
  return r;
}

TEST(CapiCounters, ASpikeIsCountedAndFlaggedAndDoesNotSilenceTheSteps) {
  const Trace trace = io::read_trace(std::string(WALKCOMPASS_SOURCE_DIR) + "/data/sample");
  const SpikeRun clean = run_with_spike(trace, -1.0);
  const SpikeRun spiked =
      run_with_spike(trace, trace.accelerometer[trace.accelerometer.size() / 2].t);
  EXPECT_EQ(spiked.saturated, clean.saturated + 1);
  EXPECT_GE(spiked.flagged, clean.flagged + 1);
  EXPECT_LE(spiked.flagged, clean.flagged + 4);  // the strides whose window holds the spike
  EXPECT_NEAR(static_cast<double>(spiked.steps), static_cast<double>(clean.steps), 1.0);
  EXPECT_GT(clean.steps, 50u);
}

}  // namespace
}  // namespace walkcompass
