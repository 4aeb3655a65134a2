// Tests of the C API's counters (include/walkcompass/walkcompass.h): events lost to an unpolled
// queue, and samples pushed late.
#include "walkcompass/walkcompass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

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


// Sensor health through the C API (docs/bad-input.md, "Sensor health"): the committed sample
// walk with one stream made faulty. Each case: the status bit a caller can read, the flag on the
// affected rows, and the heading of the rows without the flag against the clean run's.
struct HealthRun {
  std::size_t steps = 0, flagged = 0, with_heading = 0;
  std::uint32_t status = 0;
  std::uint64_t late = 0;
  std::vector<double> t, heading;  // deg, NaN without
  std::vector<std::uint32_t> flags;
  std::vector<std::int32_t> placement;
};

// `edit` may change a sample and returns false to drop it; `gyro_delay` (s) holds the gyroscope
// back that long behind the accelerometer (delivered late).
template <class Edit>
HealthRun run_health(const Trace& trace, Edit edit, double gyro_delay = 0.0) {
  wc_estimator* h = nullptr;
  HealthRun r;
  if (wc_create(nullptr, &h) != WC_OK) return r;
  wc_step_event e;
  const auto drain = [&] {
    while (wc_poll(h, &e) == 1) {
      ++r.steps;
      r.t.push_back(e.t);
      r.heading.push_back(e.has_heading ? e.heading_deg : std::nan(""));
      r.flags.push_back(e.flags);
      r.placement.push_back(e.placement);
      if (e.has_heading) ++r.with_heading;
    }
  };
  std::vector<SensorSample> held;  // gyroscope samples not yet delivered
  std::size_t next_held = 0;
  for_each_merged(trace, [&](SensorSample s) {
    if (!edit(s)) return;
    if (gyro_delay > 0.0 && s.kind == SensorKind::gyroscope) {
      held.push_back(s);
      return;
    }
    while (next_held < held.size() && held[next_held].t + gyro_delay <= s.t)
      EXPECT_EQ(push(h, held[next_held++], 0.0), WC_OK);
    EXPECT_EQ(push(h, s, 0.0), WC_OK);
    drain();
  });
  wc_finish(h);
  drain();
  r.status = wc_sensor_status(h);
  r.late = wc_late_samples(h);
  wc_destroy(h);
  return r;
}

std::size_t count_flag(const HealthRun& r, std::uint32_t flag, double after_t = -1e300) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.steps; ++i)
    if (r.t[i] > after_t && (r.flags[i] & flag)) ++n;
  return n;
}
std::size_t count_after(const HealthRun& r, double after_t) {
  std::size_t n = 0;
  for (const double t : r.t) n += t > after_t ? 1 : 0;
  return n;
}

// deg, median |heading - the clean run's heading at the same heel strike| over the rows of `r`
// after `after_t` that have a heading and none of `flags` (NaN when there are none).
double median_error(const HealthRun& r, const HealthRun& clean, double after_t, std::uint32_t flags) {
  std::vector<double> d;
  for (std::size_t i = 0; i < r.steps; ++i) {
    if (r.t[i] <= after_t || (r.flags[i] & flags) || std::isnan(r.heading[i])) continue;
    for (std::size_t j = 0; j < clean.steps; ++j)
      if (std::abs(clean.t[j] - r.t[i]) < 0.05 && !std::isnan(clean.heading[j]))
        d.push_back(std::abs(std::remainder(r.heading[i] - clean.heading[j], 360.0)));
  }
  if (d.empty()) return std::nan("");
  std::sort(d.begin(), d.end());
  return d[d.size() / 2];
}

class CapiHealth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    trace_ = new Trace(io::read_trace(std::string(WALKCOMPASS_SOURCE_DIR) + "/data/sample"));
    clean_ = new HealthRun(run_health(*trace_, [](SensorSample&) { return true; }));
  }
  static void TearDownTestSuite() {
    delete trace_;
    delete clean_;
  }
  static const Trace* trace_;
  static const HealthRun* clean_;
};
const Trace* CapiHealth::trace_ = nullptr;
const HealthRun* CapiHealth::clean_ = nullptr;

TEST_F(CapiHealth, TheSampleIsHealthy) {
  EXPECT_EQ(clean_->status & ~std::uint32_t{WC_SENSOR_ACCEL_SATURATED}, 0u);  // it clips at 2 g
  EXPECT_EQ(count_flag(*clean_, WC_FLAG_STREAM_DEGRADED | WC_FLAG_LATE_SAMPLES |
                                    WC_FLAG_UNITS_RESCALED | WC_FLAG_NO_COMPASS),
            0u);
  EXPECT_GT(clean_->with_heading, 50u);
  EXPECT_STREQ(wc_sensor_status_message(WC_SENSOR_OK), "");
  EXPECT_STREQ(wc_sensor_status_message(WC_SENSOR_GYRO_STOPPED | WC_SENSOR_MAG_STOPPED), "");
  EXPECT_NE(std::string(wc_sensor_status_message(WC_SENSOR_GYRO_STOPPED)), "");
  EXPECT_EQ(wc_sensor_status(nullptr), 0u);
}

// The gyroscope stops half-way: degraded mode (flags 2 and 2048) from a second later, headings
// from the compass; no row after the stop without the flags.
TEST_F(CapiHealth, AGyroscopeThatStopsGivesTheDegradedMode) {
  const double t_stop = trace_->gyroscope[trace_->gyroscope.size() / 2].t;
  const HealthRun r = run_health(*trace_, [&](SensorSample& s) {
    return s.kind != SensorKind::gyroscope || s.t < t_stop;
  });
  EXPECT_TRUE(r.status & WC_SENSOR_GYRO_STOPPED);
  const double after = t_stop + 1.0 + 1.5;  // detected after gap_reset_s, plus one window
  EXPECT_GT(count_after(r, after), 20u);
  EXPECT_EQ(count_flag(r, WC_FLAG_STREAM_DEGRADED | WC_FLAG_NO_GYROSCOPE, after),
            count_after(r, after));
  std::printf("gyroscope stopped: median |heading - clean| of the degraded rows %.1f deg\n",
              median_error(r, *clean_, after, 0));
  EXPECT_EQ(r.with_heading, r.steps - count_flag(r, WC_FLAG_WARMING_UP));
}

// One gyroscope row, then none: the same.
TEST_F(CapiHealth, AGyroscopeWithOneRowGivesTheDegradedMode) {
  bool first = true;
  const HealthRun r = run_health(*trace_, [&](SensorSample& s) {
    if (s.kind != SensorKind::gyroscope) return true;
    const bool keep = first;
    first = false;
    return keep;
  });
  EXPECT_TRUE(r.status & WC_SENSOR_GYRO_STOPPED);
  EXPECT_EQ(count_flag(r, WC_FLAG_STREAM_DEGRADED | WC_FLAG_NO_GYROSCOPE, 3.0), count_after(r, 3.0));
}

// A gyroscope at 5 Hz (every 40th sample of 200 Hz): starved, degraded mode.
TEST_F(CapiHealth, AStarvedGyroscopeGivesTheDegradedMode) {
  std::size_t n = 0;
  const HealthRun r = run_health(*trace_, [&](SensorSample& s) {
    return s.kind != SensorKind::gyroscope || n++ % 40 == 0;
  });
  EXPECT_TRUE(r.status & WC_SENSOR_GYRO_STARVED);
  EXPECT_EQ(count_flag(r, WC_FLAG_STREAM_DEGRADED | WC_FLAG_NO_GYROSCOPE, 5.0), count_after(r, 5.0));
  std::printf("gyroscope at 5 Hz: median |heading - clean| %.1f deg\n",
              median_error(r, *clean_, 5.0, 0));
}

// The gyroscope delivered 0.5 s late: every call OK, the late samples counted, the status set
// and the steps flagged.
TEST_F(CapiHealth, ALateGyroscopeIsCountedAndFlagged) {
  const HealthRun r = run_health(*trace_, [](SensorSample&) { return true; }, 0.5);
  EXPECT_TRUE(r.status & WC_SENSOR_LATE_SAMPLES);
  EXPECT_GT(r.late, trace_->gyroscope.size() / 2);
  EXPECT_EQ(count_flag(r, WC_FLAG_LATE_SAMPLES, 2.0), count_after(r, 2.0));
  std::printf("gyroscope 0.5 s late: median |heading - clean| of the flagged rows %.1f deg\n",
              median_error(r, *clean_, 2.0, 0));
}

// An accelerometer in g: decided from the data, rescaled, the steps found as in m/s^2.
TEST_F(CapiHealth, AnAccelerometerInGIsRescaled) {
  const HealthRun r = run_health(*trace_, [](SensorSample& s) {
    if (s.kind == SensorKind::accelerometer) s.v /= 9.80665;
    return true;
  });
  EXPECT_TRUE(r.status & WC_SENSOR_ACCEL_IN_G);
  EXPECT_NEAR(static_cast<double>(r.steps), static_cast<double>(clean_->steps), 3.0);
  EXPECT_EQ(count_flag(r, WC_FLAG_UNITS_RESCALED), r.steps);
  EXPECT_LT(median_error(r, *clean_, 5.0, 0), 5.0);
}

// A gyroscope in deg/s: decided from the data (the tilt ratio), rescaled.
TEST_F(CapiHealth, AGyroscopeInDegreesIsRescaled) {
  const HealthRun r = run_health(*trace_, [](SensorSample& s) {
    if (s.kind == SensorKind::gyroscope) s.v *= 180.0 / 3.14159265358979323846;
    return true;
  });
  EXPECT_TRUE(r.status & WC_SENSOR_GYRO_IN_DEGREES);
  EXPECT_EQ(count_flag(r, WC_FLAG_UNITS_RESCALED, 10.0), count_after(r, 10.0));
  std::printf("gyroscope in deg/s: median |heading - clean| after 10 s %.1f deg\n",
              median_error(r, *clean_, 10.0, 0));
  EXPECT_LT(median_error(r, *clean_, 20.0, 0), 10.0);
}

// A magnetometer reading zeros, or 1e6 x uT: no compass from it, every row flagged.
TEST_F(CapiHealth, AMagnetometerOfZerosOrNeitherUnitGivesNoCompass) {
  for (const double scale : {0.0, 1e6}) {
    const HealthRun r = run_health(*trace_, [&](SensorSample& s) {
      if (s.kind == SensorKind::magnetometer) s.v *= scale;
      return true;
    });
    EXPECT_TRUE(r.status & WC_SENSOR_MAG_IMPLAUSIBLE) << scale;
    EXPECT_EQ(r.with_heading, 0u) << scale;
    EXPECT_EQ(count_flag(r, WC_FLAG_NO_COMPASS), r.steps) << scale;
  }
}

// A magnetometer in nT: rescaled after its first 32 samples, the headings as in uT.
TEST_F(CapiHealth, AMagnetometerInNanoteslaIsRescaled) {
  const HealthRun r = run_health(*trace_, [](SensorSample& s) {
    if (s.kind == SensorKind::magnetometer) s.v *= 1000.0;
    return true;
  });
  EXPECT_TRUE(r.status & WC_SENSOR_MAG_RESCALED);
  EXPECT_EQ(count_flag(r, WC_FLAG_UNITS_RESCALED), r.steps);
  EXPECT_LT(median_error(r, *clean_, 5.0, 0), 2.0);
}

// A clock that starts below 0 (here -1000 s): the same walk, the same placements (the
// classifier once took a negative time for "no sample yet" and stayed unknown).
TEST_F(CapiHealth, NegativeTimesClassifyAsTheSameWalk) {
  const HealthRun r = run_health(*trace_, [](SensorSample& s) {
    s.t -= 1000.0;
    return true;
  });
  ASSERT_EQ(r.steps, clean_->steps);
  std::size_t same = 0, known = 0;
  for (std::size_t i = 0; i < r.steps; ++i) {
    same += r.placement[i] == clean_->placement[i] ? 1 : 0;
    known += r.placement[i] != WC_PLACEMENT_UNKNOWN ? 1 : 0;
  }
  EXPECT_GE(same, r.steps - 2);  // times shifted: rounding may move a decision by a sample
  EXPECT_GT(known, r.steps / 2);
}

}  // namespace
}  // namespace walkcompass
