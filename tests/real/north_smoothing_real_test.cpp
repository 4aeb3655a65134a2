// Real-data check of the offline north (`run --smooth`, docs/research/north.md "Smoothing") on
// inria-attitude: north alone (the true local direction with the event's north) against motion
// capture, causal vs offline for the default source (robust: its window fit centred on each
// event instead of ending there), and the north sources against each other. Label "real".
#include <gtest/gtest.h>

#include <iostream>
#include <map>

#include "corpus.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass {
namespace {

// North-only errors (the true local direction with the event's north) of the traces of one
// meta placement and disturbance, as statistics.
eval::HeadingStats north_only(const std::vector<eval::TraceResult>& traces, Placement p, bool dist) {
  std::vector<double> e;
  for (const auto& t : traces) {
    if (t.magnetic_disturbance != dist || t.meta_placement != p) continue;
    for (const auto& h : t.heading_scored)
      if (h.north_only_error_deg) e.push_back(*h.north_only_error_deg);
  }
  EXPECT_GT(e.size(), 300u);
  return eval::heading_stats(e);
}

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
  // Issue 3's north target without disturbance: median <= 3 deg.
  EXPECT_LE(pooled(smoothed, false).median, 3.0);
  // Per placement, offline (the default robust source: its fit centred on each event): the
  // no-disturbance target in palm and pocket, and the disturbance target (median <= 5, p75 <= 10
  // deg) in the pocket and, for the median, in the palm (measured 2.6 / 5.3 and 3.9 / 11.7).
  EXPECT_LE(north_only(smoothed, Placement::palm, false).median, 3.0);
  EXPECT_LE(north_only(smoothed, Placement::pocket, false).median, 3.0);
  EXPECT_LE(north_only(smoothed, Placement::pocket, true).median, 5.0);
  EXPECT_LE(north_only(smoothed, Placement::pocket, true).p75, 10.0);
  EXPECT_LE(north_only(smoothed, Placement::palm, true).median, 5.0);
  RecordProperty("palm_dist_smoothed_p75", std::to_string(north_only(smoothed, Placement::palm, true).p75));
}

// The north sources against the plain complementary baseline, causal, north alone (the true
// local direction with the event's north), per placement and disturbance, placement given.
// - The drift-tracking loop (docs/research/north.md "Drift tracking"): better where the gyroscope's
//   drift dominates (no disturbance, every placement); the no-disturbance target (median <= 3
//   deg) in the palm and the pocket.
// - The robust window fit, the default (docs/research/north.md "Robust window"): better than the
//   complementary on every row but the disturbed palm (measured 6.4 against 5.3 deg), better
//   than the tracking loop on the disturbed pocket, ear and swing (75th percentile) and on the
//   sum of the 8 medians; the no-disturbance target in the palm and the pocket.
// The whole heading's errors (the project's own local direction with the event's north).
eval::HeadingStats whole_heading(const std::vector<eval::TraceResult>& traces, Placement p, bool dist) {
  std::vector<double> e;
  for (const auto& t : traces) {
    if (t.magnetic_disturbance != dist || t.meta_placement != p) continue;
    for (const auto& h : t.heading_scored) e.push_back(h.error_deg);
  }
  EXPECT_GT(e.size(), 300u);
  return eval::heading_stats(e);
}

TEST(InriaNorthSources, TrackingAndRobustAgainstTheComplementaryAndTheTargets) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  const NorthSource sources[] = {NorthSource::complementary, NorthSource::tracking, NorthSource::robust};
  std::map<NorthSource, std::vector<eval::TraceResult>> by;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/inria-attitude")) {
    const Trace trace = io::read_trace(dir);
    for (NorthSource src : sources) {
      EstimatorSettings s;
      s.placement.forced = trace.meta.placement;
      s.global.source = src;
      s.global = settings_for_site(trace.meta, s.global);
      by[src].push_back(eval::evaluate_trace(trace, run_estimator(trace, s)));
    }
  }
  double sum_tracking = 0.0, sum_robust = 0.0;
  for (Placement p : {Placement::palm, Placement::pocket, Placement::ear, Placement::swing}) {
    for (bool dist : {false, true}) {
      const auto c = north_only(by[NorthSource::complementary], p, dist);
      const auto t = north_only(by[NorthSource::tracking], p, dist);
      const auto r = north_only(by[NorthSource::robust], p, dist);
      const std::string row = std::string(to_string(p)) + (dist ? "_dist" : "_nodist");
      RecordProperty(row + "_tracking", std::to_string(t.median));
      RecordProperty(row + "_robust", std::to_string(r.median));
      std::cout << row << " north only, median / p75: complementary " << c.median << " / " << c.p75
                << ", tracking " << t.median << " / " << t.p75 << ", robust " << r.median << " / "
                << r.p75 << "\n";
      sum_tracking += t.median;
      sum_robust += r.median;
      if (!dist) {
        EXPECT_LT(t.median, c.median) << row;
      }
      if (p == Placement::palm) {
        // In the palm the default's north is the complementary's, one step per 0.1 s block
        // (GlobalDirectionSettings::palm_complementary): the same to a fraction of a degree.
        EXPECT_NEAR(r.median, c.median, 0.3) << row;
      } else {
        EXPECT_LT(r.median, c.median) << row;
      }
      if (dist && p != Placement::palm) {
        EXPECT_LT(r.p75, t.p75) << row;
      }
    }
  }
  EXPECT_LT(sum_robust, sum_tracking);
  // The palm's whole heading with its own local direction: 13.3 / 17.3 deg (nodist / dist)
  // before the turn lead, 7.4 / 14.1 when written (docs/research/local-direction.md, "Turn lead in the palm").
  EXPECT_LE(whole_heading(by[NorthSource::robust], Placement::palm, false).median, 9.0);
  EXPECT_LE(whole_heading(by[NorthSource::robust], Placement::palm, true).median, 15.5);
  for (NorthSource src : {NorthSource::tracking, NorthSource::robust}) {
    EXPECT_LE(north_only(by[src], Placement::palm, false).median, 3.0) << to_string(src);
    EXPECT_LE(north_only(by[src], Placement::pocket, false).median, 3.0) << to_string(src);
  }
  // Issue 3's disturbance target in the pocket (median <= 5, p75 <= 10 deg), met since the
  // readings of an unsteady field count less (RobustNorthSettings::spread_scale_ut; 5.2 / 10.6
  // without, 4.9 / 9.7 with: docs/research/north.md "The readings of an unsteady field count less"). Narrowly: a change that loses it
  // must say so.
  const auto pocket_dist = north_only(by[NorthSource::robust], Placement::pocket, true);
  EXPECT_LE(pocket_dist.median, 5.0);
  EXPECT_LE(pocket_dist.p75, 10.0);
}

}  // namespace
}  // namespace walkcompass
