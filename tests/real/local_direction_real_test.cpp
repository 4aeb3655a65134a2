// Real-data targets of the local walking direction (issue 2) on inria-attitude (motion-capture
// truth) and step detection on oxford-steps (foot switches). Label "real".
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <mutex>

#include "corpus.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass {
namespace {

struct CorpusRun {
  std::vector<eval::TraceResult> traces;
  std::vector<eval::GroupResult> groups;
};

// Evaluates every trace of `dataset` once per process (placement: meta.json's, or classified).
const CorpusRun& run_dataset(const std::string& dataset, bool placement_from_meta,
                             const std::string& os_filter = "") {
  static std::map<std::string, CorpusRun> cache;
  static std::mutex m;
  std::lock_guard lock(m);
  const std::string key = dataset + (placement_from_meta ? "/meta" : "/auto") + "/" + os_filter;
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  CorpusRun run;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/" + dataset)) {
    const Trace trace = io::read_trace(dir);
    if (!os_filter.empty() && trace.meta.os != os_filter) continue;
    EstimatorSettings s;
    if (placement_from_meta) s.placement.forced = trace.meta.placement;
    run.traces.push_back(eval::evaluate_trace(trace, run_estimator(trace, s)));
  }
  run.groups = eval::aggregate(run.traces);
  return cache.emplace(key, std::move(run)).first->second;
}

const eval::ErrorStats& stats(const CorpusRun& run, const std::string& placement,
                              const std::string& method = eval::kMethodWalkCompass) {
  for (const auto& g : run.groups)
    if (g.placement_label == placement) return g.methods.at(method);
  throw std::runtime_error("no group " + placement);
}

const eval::GroupResult& group(const CorpusRun& run, const std::string& placement) {
  for (const auto& g : run.groups)
    if (g.placement_label == placement) return g;
  throw std::runtime_error("no group " + placement);
}

// ---- targets met ---------------------------------------------------------------------------

TEST(InriaLocalDirection, SwingMedianAndFlips) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  const auto& s = stats(run_dataset("inria-attitude", true), "swing");
  EXPECT_LE(s.median, 25.0);
  EXPECT_LE(s.flip_share, 0.10);
  EXPECT_LE(s.median_straight, 12.0);
  // Lower than the PCA baseline with the sign taken from the truth.
  EXPECT_LT(s.median, stats(run_dataset("inria-attitude", true), "swing", eval::kMethodPca).median);
}

TEST(InriaLocalDirection, EarMedianAndFlips) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  const auto& s = stats(run_dataset("inria-attitude", true), "ear");
  EXPECT_LE(s.median, 20.0);
  EXPECT_LE(s.flip_share, 0.05);
  EXPECT_LT(s.median, stats(run_dataset("inria-attitude", true), "ear", eval::kMethodPca).median);
}

TEST(InriaLocalDirection, CoverageAfterThreeSteps) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  for (const char* p : {"palm", "pocket", "swing", "ear"})
    EXPECT_GE(group(run_dataset("inria-attitude", true), p).coverage.share(), 0.90) << p;
}

TEST(InriaLocalDirection, IosTracesCopeWithGyroscopeBias) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  // The iOS gyroscopes are not bias-corrected; the same per-placement targets must hold there.
  const auto& run = run_dataset("inria-attitude", true, "ios");
  EXPECT_LE(stats(run, "swing").median, 25.0);
  EXPECT_LE(stats(run, "ear").median, 20.0);
  // The palm's too since the turn lead (12.5 before it, 8.4 when written).
  EXPECT_LE(stats(run, "palm").median, 12.0);
  EXPECT_LE(stats(run, "pocket").median, 15.0);
}

TEST(OxfordSteps, HeelStrikeF1) {
  WALKCOMPASS_REQUIRE_CORPUS("oxford-steps");
  const auto& run = run_dataset("oxford-steps", true);
  for (const char* p : {"palm", "pocket", "swing"}) {
    const auto& g = group(run, p);
    ASSERT_TRUE(g.step_match) << p;
    EXPECT_GE(g.step_match->f1(), 0.95) << p;
  }
}

TEST(InriaLocalDirection, PocketMedianAndFlips) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  const auto& run = run_dataset("inria-attitude", true);
  EXPECT_LE(stats(run, "pocket").median, 15.0);
  EXPECT_LE(stats(run, "pocket").median_straight, 8.0);
  EXPECT_LE(stats(run, "pocket").flip_share, 0.05);  // met since the 5-step sign vote
  EXPECT_LT(stats(run, "pocket").median, stats(run, "pocket", eval::kMethodPca).median);
}

TEST(InriaLocalDirection, EarStraightRows) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  EXPECT_LE(stats(run_dataset("inria-attitude", true), "ear").median_straight, 12.0);
}

TEST(InriaLocalDirection, PlacementClassifierAgreesWithMeta) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  // Per step event, classifier vs meta.json, levels reached when written (docs/research/local-direction.md).
  const auto m = eval::confusion_matrix(run_dataset("inria-attitude", false).traces);
  const std::map<std::string, std::pair<Placement, double>> floor = {
      {"palm", {Placement::palm, 0.95}}, {"pocket", {Placement::pocket, 0.85}},
      {"swing", {Placement::swing, 0.85}}, {"ear", {Placement::ear, 0.55}}};
  for (std::size_t r = 0; r < m.labels.size(); ++r) {
    auto it = floor.find(m.labels[r]);
    if (it == floor.end()) continue;
    std::size_t total = 0;
    for (auto n : m.per_event[r]) total += n;
    const double agree = static_cast<double>(m.per_event[r][static_cast<int>(it->second.first)]) /
                         static_cast<double>(total);
    EXPECT_GE(agree, it->second.second) << m.labels[r];
    if (m.labels[r] == "ear") {
      // Since swing needs the top edge down or level (PlacementSettings::swing_max_up_y): 112
      // of the ear's 1761 steps were called swing before, none after.
      const double as_swing =
          static_cast<double>(m.per_event[r][static_cast<int>(Placement::swing)]) /
          static_cast<double>(total);
      EXPECT_LE(as_swing, 0.02);
    }
  }
}

TEST(InriaLocalDirection, AutoPlacementKeepsTheTargets) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  // What a user gets: the classifier chooses the variant.
  const auto& run = run_dataset("inria-attitude", false);
  EXPECT_LE(stats(run, "pocket").median, 15.0);
  EXPECT_LE(stats(run, "swing").median, 25.0);
  EXPECT_LE(stats(run, "ear").median, 20.0);
  // Met with the classifier too since strides whose steps disagree give no estimate of their own
  // (PlacementRule::max_step_disagreement_deg; docs/research/local-direction.md, "Steps that disagree").
  EXPECT_LE(stats(run, "ear").flip_share, 0.05);
  EXPECT_LE(stats(run, "ear").median_straight, 12.0);
}

TEST(InriaLocalDirection, PalmMedianAndStraightRows) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  // Met since the evidence-gated screen-axis prior (11.8 and 7.2 then; 12.6 and 9.2 without
  // it, docs/research/local-direction.md "Palm screen-axis prior"); 7.6 and 7.0 since the turn lead.
  const auto& run = run_dataset("inria-attitude", true);
  const auto& s = stats(run, "palm");
  EXPECT_LE(s.median, 12.0);
  EXPECT_LE(s.median_straight, 8.0);
  EXPECT_LE(s.flip_share, 0.05);
  // Lower than both baselines ("the phone points where the user walks" tied it at 11.8 before
  // the turn lead, docs/research/local-direction.md "Turn lead in the palm").
  EXPECT_LT(s.median, stats(run, "palm", eval::kMethodDeviceY).median - 2.0);
  EXPECT_LT(s.median, stats(run, "palm", eval::kMethodPca).median);
}

// ms-ilc (130 mall walks, phones held flat by surveyors, waypoint truth: the heading is all
// there is to score): the phones bounce with the body, so the palm rule's estimates stray 20-60
// deg off the phone's y axis, which is nearer the walk. Held in front the bar is the naive phone
// compass (device y levelled + tilt-compensated compass + declination, at the same events):
// the heading must be below it on median, p75 and p90, with under 1% of it more than 90 deg off
// (the target; docs/research/local-direction.md, "Palm: the phone's own axis" and "Palm: the
// edge ahead").
TEST(MsIlcPalm, HeadingBelowThePhoneCompass) {
  WALKCOMPASS_REQUIRE_CORPUS("ms-ilc");
  std::vector<double> ours, phone, estimate_alone;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/ms-ilc")) {
    const Trace trace = io::read_trace(dir);
    EstimatorSettings s;
    s.global = settings_for_site(trace.meta, s.global);
    for (const auto& h : eval::evaluate_trace(trace, run_estimator(trace, s)).heading_scored) {
      if (!h.phone_compass_error_deg) continue;
      ours.push_back(h.error_deg);
      phone.push_back(*h.phone_compass_error_deg);
    }
    EstimatorSettings no_prior = s;
    no_prior.local.palm_axis_prior = 0.0;
    for (const auto& h : eval::evaluate_trace(trace, run_estimator(trace, no_prior)).heading_scored)
      estimate_alone.push_back(h.error_deg);
  }
  ASSERT_GT(ours.size(), 4000u);
  const auto a = eval::heading_stats(ours), p = eval::heading_stats(phone),
             e = eval::heading_stats(estimate_alone);
  RecordProperty("heading_median", std::to_string(a.median));
  RecordProperty("phone_compass_median", std::to_string(p.median));
  EXPECT_LT(a.median, p.median);
  EXPECT_LT(a.p75, p.p75);
  EXPECT_LT(a.p90, p.p90);
  const auto flips = std::count_if(ours.begin(), ours.end(), [](double x) { return x > 90.0; });
  RecordProperty("flip_share", std::to_string(static_cast<double>(flips) / static_cast<double>(ours.size())));
  EXPECT_LT(static_cast<double>(flips) / static_cast<double>(ours.size()), 0.01);
  // The estimate alone is the worse: the prior is what brings the heading below the bar.
  EXPECT_GT(e.p90, p.p90);
}

}  // namespace
}  // namespace walkcompass
