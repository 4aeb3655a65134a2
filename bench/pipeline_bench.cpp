// walkcompass benchmarks (Google Benchmark): what the streaming pipeline costs per sample and per
// step, against a plain Madgwick AHRS as the yardstick, and how it scales with the trace length.
//
// Every trace is simulated once, outside the timed loops (walkcompass::sim::simulate: a walker
// with the phone in a front trouser pocket on the "turns" path, accelerometer and gyroscope at
// 100 Hz, magnetometer at 50 Hz: 250 samples per second of walk).
//
//   BM_Pipeline/minutes:10         Estimator::push of every sample + poll, 10-minute walk
//   BM_CApi/minutes:10             the same through the C API (walkcompass.h)
//   BM_Madgwick/minutes:10         the same stream through a Madgwick MARG filter (one update
//                                  per gyroscope sample, latest accelerometer and magnetometer)
//   BM_MadgwickUpdate              one Madgwick update alone (ns per update)
//   BM_ImtSearch/refine:0|1        one IMT search (imt::solve) on one triplet; 1: with magnitude
//                                  refinements
//   BM_StepEvent/minutes:10        the pipeline with every push timed: the pushes that emit an
//                                  event against the others (marginal cost of one step event)
//   BM_PipelineScaling/minutes:M   the pipeline on walks of M = 1, 10, 60 minutes (linear growth)
//   BM_PipelineAllocations         heap allocations per sample and per event (counting new)
//
// Counters: ns_per_sample (all sensors), ns_per_accel (per accelerometer sample), events.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <vector>

#include "alloc_counter.hpp"
#include "madgwick.hpp"
#include "walkcompass/walkcompass.h"
#include "walkcompass/estimator.hpp"
#include "walkcompass/global/imt.hpp"
#include "walkcompass/sim/simulator.hpp"
#include "walkcompass/trace.hpp"

namespace {

using walkcompass::Estimator;
using walkcompass::SensorKind;
using walkcompass::SensorSample;
using walkcompass::StepEvent;

struct Stream {
  std::vector<SensorSample> samples;
  std::size_t accel = 0;
};

// The merged sample stream of a simulated walk of `minutes`, cached.
const Stream& stream(int minutes) {
  static std::map<int, Stream> cache;
  auto it = cache.find(minutes);
  if (it != cache.end()) return it->second;
  walkcompass::sim::SimSettings s;
  s.seed = 7;
  s.placement = walkcompass::Placement::pocket;
  s.duration_s = 60.0 * minutes;
  s.path = walkcompass::sim::parse_path("turns", s.duration_s);
  s.accel_rate_hz = 100.0;
  s.gyro_rate_hz = 100.0;
  s.mag_rate_hz = 50.0;
  const walkcompass::Trace trace = walkcompass::sim::simulate(s);
  Stream st;
  st.samples = walkcompass::merged_samples(trace);
  st.accel = trace.accelerometer.size();
  return cache.emplace(minutes, std::move(st)).first->second;
}

// One pass of the pipeline over the stream; returns the number of events.
std::size_t run_pipeline(const Stream& st) {
  Estimator est;
  StepEvent e;
  std::size_t events = 0;
  for (const auto& s : st.samples) {
    est.push(s);
    while (est.poll(e)) ++events;
  }
  est.finish();
  while (est.poll(e)) ++events;
  return events;
}

// The fastest repetition: on a shared machine the least disturbed one (scripts/bench.sh uses it).
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void set_per_sample(benchmark::State& state, const Stream& st, std::size_t events) {
  using benchmark::Counter;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * st.samples.size()));
  state.counters["samples"] = static_cast<double>(st.samples.size());
  state.counters["events"] = static_cast<double>(events);
  state.counters["ns_per_sample"] =
      Counter(static_cast<double>(st.samples.size()) * 1e-9,
              Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["ns_per_accel"] =
      Counter(static_cast<double>(st.accel) * 1e-9,
              Counter::kIsIterationInvariantRate | Counter::kInvert);
}

// (a) The whole streaming pipeline, 10-minute walk.
void BM_Pipeline(benchmark::State& state) {
  const Stream& st = stream(static_cast<int>(state.range(0)));
  std::size_t events = 0;
  for (auto _ : state) {
    events = run_pipeline(st);
    benchmark::DoNotOptimize(events);
  }
  set_per_sample(state, st, events);
}
BENCHMARK(BM_Pipeline)
    ->ComputeStatistics("min", min_of)
    ->Arg(10)
    ->ArgName("minutes")
    ->Unit(benchmark::kMillisecond);

// (a') The same through the C API (walkcompass.h): the cost of the wrapper.
void BM_CApi(benchmark::State& state) {
  const Stream& st = stream(static_cast<int>(state.range(0)));
  std::size_t events = 0;
  for (auto _ : state) {
    wc_estimator* h = nullptr;
    if (wc_create(nullptr, &h) != WC_OK) {
      state.SkipWithError("wc_create failed");
      return;
    }
    wc_step_event e;
    std::size_t n = 0;
    for (const auto& s : st.samples) {
      const double x = s.v.x(), y = s.v.y(), z = s.v.z();
      switch (s.kind) {
        case SensorKind::accelerometer: wc_push_accelerometer(h, s.t, x, y, z); break;
        case SensorKind::gyroscope: wc_push_gyroscope(h, s.t, x, y, z); break;
        case SensorKind::magnetometer: wc_push_magnetometer(h, s.t, x, y, z); break;
      }
      while (wc_poll(h, &e) == 1) ++n;
    }
    wc_finish(h);
    while (wc_poll(h, &e) == 1) ++n;
    wc_destroy(h);
    events = n;
    benchmark::DoNotOptimize(events);
  }
  set_per_sample(state, st, events);
}
BENCHMARK(BM_CApi)
    ->ComputeStatistics("min", min_of)
    ->Arg(10)
    ->ArgName("minutes")
    ->Unit(benchmark::kMillisecond);

// (b) The yardstick on the same stream.
void BM_Madgwick(benchmark::State& state) {
  const Stream& st = stream(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    walkcompass::bench::Madgwick f(0.1);
    walkcompass::Vec3 a(0.0, 0.0, 9.81), m = walkcompass::Vec3::Zero();
    double last_gyro_t = -1.0;
    for (const auto& s : st.samples) {
      switch (s.kind) {
        case SensorKind::accelerometer: a = s.v; break;
        case SensorKind::magnetometer: m = s.v; break;
        case SensorKind::gyroscope: {
          const double dt = last_gyro_t < 0.0 ? 0.01 : s.t - last_gyro_t;
          last_gyro_t = s.t;
          f.update(s.v.x(), s.v.y(), s.v.z(), a.x(), a.y(), a.z(), m.x(), m.y(), m.z(), dt);
          break;
        }
      }
    }
    benchmark::DoNotOptimize(f.w());
  }
  set_per_sample(state, st, 0);
}
BENCHMARK(BM_Madgwick)
    ->ComputeStatistics("min", min_of)
    ->Arg(10)
    ->ArgName("minutes")
    ->Unit(benchmark::kMillisecond);

// (b') One Madgwick update alone (the textbook "per sample" cost).
void BM_MadgwickUpdate(benchmark::State& state) {
  const Stream& st = stream(10);
  struct Imu {
    double g[3], a[3], m[3], dt;
  };
  std::vector<Imu> rows;
  walkcompass::Vec3 a(0.0, 0.0, 9.81), m = walkcompass::Vec3::Zero();
  double last = -1.0;
  for (const auto& s : st.samples) {
    if (s.kind == SensorKind::accelerometer) a = s.v;
    if (s.kind == SensorKind::magnetometer) m = s.v;
    if (s.kind != SensorKind::gyroscope) continue;
    rows.push_back({{s.v.x(), s.v.y(), s.v.z()}, {a.x(), a.y(), a.z()}, {m.x(), m.y(), m.z()},
                    last < 0.0 ? 0.01 : s.t - last});
    last = s.t;
  }
  walkcompass::bench::Madgwick f(0.1);
  std::size_t i = 0;
  for (auto _ : state) {
    const Imu& r = rows[i];
    f.update(r.g[0], r.g[1], r.g[2], r.a[0], r.a[1], r.a[2], r.m[0], r.m[1], r.m[2], r.dt);
    benchmark::DoNotOptimize(f.w());
    if (++i == rows.size()) i = 0;
  }
}
BENCHMARK(BM_MadgwickUpdate)->ComputeStatistics("min", min_of);

// (b') One IMT search (paper section 4.3, Algorithm 1; walkcompass::imt::solve) on one triplet:
// the paper's model, Earth field (48 µT, dip 60 deg) plus the field of one far interferer
// pointing at the phone (12 µT), three positions 0.4 m apart; 1 deg candidates, local minima
// refined to 0.05 deg. range(0) = 1: the magnitude-refinement variant (no locus jump tolerated,
// so the magnitude is reduced several times before the locus is regular: the expensive case).
void BM_ImtSearch(benchmark::State& state) {
  using namespace walkcompass;
  imt::ImtSettings st;
  st.field_ut = 48.0;
  st.dip_deg = 60.0;
  if (state.range(0) == 1) {
    st.max_jump_share = 0.0;
    st.min_field_fraction = 0.3;
  }
  const Vec3 g = imt::earth_vector(st.field_ut, st.dip_deg, 37.0 * 3.14159265358979 / 180.0);
  const Vec3 source(5.0, 8.0, 1.0);
  std::array<imt::ImtSample, 3> tri;
  for (int k = 0; k < 3; ++k) {
    const Vec3 p(0.05 * k, 0.4 * k, 0.0);
    tri[static_cast<std::size_t>(k)] = {0.3 * k, g + 12.0 * (p - source).normalized(), p};
  }
  int refinements = 0;
  for (auto _ : state) {
    const auto fix = imt::solve(tri, 1.0, st);
    benchmark::DoNotOptimize(fix);
    refinements = fix ? fix->refinements : -1;
  }
  state.counters["refinements"] = refinements;
}
BENCHMARK(BM_ImtSearch)->ComputeStatistics("min", min_of)->Arg(0)->Arg(1)->ArgName("refine");

// (c) Cost of one step event: every push is timed (steady_clock, wall); the pushes after which an
// event can be polled (they run the step's window extraction, direction rule and median filter)
// against the accelerometer pushes that emit nothing. The clock's own cost is in both and cancels
// in the difference.
void BM_StepEvent(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  using benchmark::Counter;
  const Stream& st = stream(static_cast<int>(state.range(0)));
  std::vector<double> emit, plain;  // ns per push
  emit.reserve(4096);
  plain.reserve(st.accel + 16);
  double emit_ns = 0.0, plain_ns = 0.0, events = 0.0;
  for (auto _ : state) {
    Estimator est;
    StepEvent e;
    emit.clear();
    plain.clear();
    for (const auto& s : st.samples) {
      const auto t0 = clock::now();
      est.push(s);
      const auto t1 = clock::now();
      const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
      std::size_t n = 0;
      while (est.poll(e)) ++n;
      if (n > 0) {
        emit.push_back(ns);
        emit_ns += ns;
        events += static_cast<double>(n);
      } else if (s.kind == SensorKind::accelerometer) {
        plain.push_back(ns);
        plain_ns += ns;
      }
    }
    est.finish();
    while (est.poll(e)) events += 1.0;
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double n = static_cast<double>(state.iterations());
  const double plain_mean = plain_ns / (n * static_cast<double>(plain.size()));
  const double emit_mean = emit_ns / (n * static_cast<double>(emit.size()));
  state.counters["events"] = Counter(events, Counter::kAvgIterations);
  state.counters["emit_push_ns"] = emit_mean;
  state.counters["plain_accel_push_ns"] = plain_mean;
  // What a step event adds on top of an ordinary accelerometer sample: means (what the events
  // cost in total) and medians (robust to preemption on a loaded machine).
  state.counters["marginal_ns_per_event"] =
      (emit_ns - n * static_cast<double>(emit.size()) * plain_mean) / events;
  state.counters["marginal_median_ns"] = median(emit) - median(plain);
  // (The amortised cost, pipeline time / events, comes from BM_Pipeline: this loop's own time
  // includes two clock reads per push.)
}
BENCHMARK(BM_StepEvent)
    ->ComputeStatistics("min", min_of)
    ->Arg(10)
    ->ArgName("minutes")
    ->Unit(benchmark::kMillisecond);

// (d) Linear growth: 1, 10, 60 minutes.
void BM_PipelineScaling(benchmark::State& state) {
  const Stream& st = stream(static_cast<int>(state.range(0)));
  std::size_t events = 0;
  for (auto _ : state) {
    events = run_pipeline(st);
    benchmark::DoNotOptimize(events);
  }
  set_per_sample(state, st, events);
  state.counters["minutes"] = static_cast<double>(state.range(0));
  state.SetComplexityN(static_cast<std::int64_t>(st.samples.size()));
}
BENCHMARK(BM_PipelineScaling)->ComputeStatistics("min", min_of)
    ->ArgName("minutes")
    ->Arg(1)
    ->Arg(10)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

// Heap traffic of the pipeline (operator new calls; after the Estimator is built).
void BM_PipelineAllocations(benchmark::State& state) {
  const Stream& st = stream(10);
  double allocs = 0.0, bytes = 0.0, events = 0.0, ctor_allocs = 0.0;
  for (auto _ : state) {
    const std::size_t a0 = walkcompass::bench::allocation_count();
    Estimator est;
    const std::size_t a1 = walkcompass::bench::allocation_count();
    const std::size_t b1 = walkcompass::bench::allocated_bytes();
    StepEvent e;
    for (const auto& s : st.samples) {
      est.push(s);
      while (est.poll(e)) events += 1.0;
    }
    est.finish();
    while (est.poll(e)) events += 1.0;
    ctor_allocs += static_cast<double>(a1 - a0);
    allocs += static_cast<double>(walkcompass::bench::allocation_count() - a1);
    bytes += static_cast<double>(walkcompass::bench::allocated_bytes() - b1);
  }
  const double n = static_cast<double>(state.iterations());
  const double samples = static_cast<double>(st.samples.size());
  state.counters["ctor_allocs"] = ctor_allocs / n;
  state.counters["allocs_per_sample"] = allocs / (n * samples);
  state.counters["allocs_per_event"] = allocs / events;
  state.counters["bytes_per_sample"] = bytes / (n * samples);
}
BENCHMARK(BM_PipelineAllocations)
    ->ComputeStatistics("min", min_of)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
