// Real-data check of the offline north smoother (`run --smooth`, docs/global.md "Smoothing") on
// inria-attitude: north alone (the true local direction with the event's north) against motion
// capture, causal complementary vs the same readings smoothed forward and backward. Label "real".
#include <gtest/gtest.h>

#include <map>

#include "corpus.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass {
namespace {

TEST(InriaNorthSmoothing, SmoothedNorthBeatsTheCausalOneAndReachesTheNoDistTarget) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  std::vector<eval::TraceResult> causal, smoothed;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/inria-attitude")) {
    const Trace trace = io::read_trace(dir);
    EstimatorSettings s;
    s.placement.forced = trace.meta.placement;
    s.global = settings_for_site(trace.meta, s.global);
    std::vector<StepEvent> events = run_estimator(trace, s);
    causal.push_back(eval::evaluate_trace(trace, events));
    attach_headings(events, smoothed_headings_for(trace, events, s.global, s.attitude));
    smoothed.push_back(eval::evaluate_trace(trace, events));
  }
  // Pool north-only errors over placements, per disturbance.
  auto pooled = [](const std::vector<eval::TraceResult>& traces, bool dist) {
    std::vector<double> e;
    for (const auto& t : traces) {
      if (t.magnetic_disturbance != dist) continue;
      for (const auto& h : t.heading_scored)
        if (h.north_only_error_deg) e.push_back(*h.north_only_error_deg);
    }
    return eval::heading_stats(e);
  };
  for (bool dist : {false, true}) {
    const auto c = pooled(causal, dist), sm = pooled(smoothed, dist);
    ASSERT_GT(c.n, 1000u);
    // Nearly the same events (the batch run's attitude starts a sample or two apart).
    ASSERT_NEAR(static_cast<double>(sm.n), static_cast<double>(c.n), 0.02 * static_cast<double>(c.n));
    RecordProperty(dist ? "dist_north_only_median_causal" : "nodist_north_only_median_causal",
                   std::to_string(c.median));
    RecordProperty(dist ? "dist_north_only_median_smoothed" : "nodist_north_only_median_smoothed",
                   std::to_string(sm.median));
    EXPECT_LT(sm.median, c.median) << (dist ? "dist" : "nodist");
    EXPECT_LT(sm.p90, c.p90) << (dist ? "dist" : "nodist");
  }
  // Issue 3's north target without disturbance: median <= 3 deg (causal: ~4.5).
  EXPECT_LE(pooled(smoothed, false).median, 3.0);
}

// The default north (drift tracking, docs/global.md "Drift tracking") against the plain
// complementary baseline, causal, north alone, per placement and disturbance: better where the
// gyroscope's drift dominates (no disturbance, every placement), and issue 3's no-disturbance
// target (median <= 3 deg) met in the palm and the pocket.
TEST(InriaNorthTracking, BeatsTheComplementaryWithoutDisturbanceAndMeetsTheTarget) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  std::map<NorthSource, std::vector<eval::TraceResult>> by;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/inria-attitude")) {
    const Trace trace = io::read_trace(dir);
    for (NorthSource src : {NorthSource::complementary, NorthSource::tracking}) {
      EstimatorSettings s;
      s.placement.forced = trace.meta.placement;
      s.global.source = src;
      s.global = settings_for_site(trace.meta, s.global);
      by[src].push_back(eval::evaluate_trace(trace, run_estimator(trace, s)));
    }
  }
  auto median = [](const std::vector<eval::TraceResult>& traces, Placement p, bool dist) {
    std::vector<double> e;
    for (const auto& t : traces) {
      if (t.magnetic_disturbance != dist || t.meta_placement != p) continue;
      for (const auto& h : t.heading_scored)
        if (h.north_only_error_deg) e.push_back(*h.north_only_error_deg);
    }
    EXPECT_GT(e.size(), 300u);
    return eval::heading_stats(e).median;
  };
  for (Placement p : {Placement::palm, Placement::pocket, Placement::ear, Placement::swing}) {
    const double c = median(by[NorthSource::complementary], p, false);
    const double t = median(by[NorthSource::tracking], p, false);
    RecordProperty(std::string(to_string(p)) + "_nodist_tracking", std::to_string(t));
    EXPECT_LT(t, c) << to_string(p);
  }
  EXPECT_LE(median(by[NorthSource::tracking], Placement::palm, false), 3.0);
  EXPECT_LE(median(by[NorthSource::tracking], Placement::pocket, false), 3.0);
}

}  // namespace
}  // namespace walkcompass
