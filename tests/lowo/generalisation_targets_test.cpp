// The generalisation targets (docs/research/generalisation.md): per walker with the classifier's
// placement, held in front against the naive phone compass, re-mounting with the placement
// given, and a small simulated population. A target met today is asserted; one not met is
// guarded at today's level (so that a regression fails) and named in the message (so that the
// gap stays visible). CTest labels "real" and "lowo"; the corpus tests are skipped, saying so,
// when ../shared/data/real (or $WALKCOMPASS_CORPUS) is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "../real/corpus.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/eval/remount.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/sim/population.hpp"

namespace walkcompass {
namespace {

// Local direction errors (deg) pooled per key.
struct Pool {
  std::vector<double> errors;
  [[nodiscard]] double median() const { return eval::heading_stats(errors).median; }
  [[nodiscard]] double flips() const {
    if (errors.empty()) return std::nan("");
    const auto n = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 90.0; });
    return static_cast<double>(n) / static_cast<double>(errors.size());
  }
};

// "front pocket", "back pocket" or meta.json's placement label, from the trace's name.
std::string detail_of(const eval::TraceResult& r) {
  if (r.trace.find("FrontPocket") != std::string::npos) return "front pocket";
  if (r.trace.find("BackPocket") != std::string::npos) return "back pocket";
  return r.placement_label;
}

// Inria, every trace, the classifier's placement (what a user gets): errors per (placement
// detail, walker), and the share of steps the classifier placed as meta.json says.
struct PerWalker {
  std::map<std::pair<std::string, std::string>, Pool> local;
  std::map<std::pair<std::string, std::string>, std::pair<std::size_t, std::size_t>> agree;
};

const PerWalker& inria_per_walker() {
  static PerWalker out;
  static std::once_flag once;
  std::call_once(once, [] {
    for (const auto& dir : io::find_traces(testing::corpus_root() + "/inria-attitude")) {
      const Trace trace = io::read_trace(dir);
      eval::EvalSettings es;
      es.baselines = false;
      const eval::TraceResult r = eval::evaluate_trace(trace, run_estimator(trace, {}), es);
      const std::pair key{detail_of(r), r.walker};
      for (const auto& e : r.scored) out.local[key].errors.push_back(e.error_deg);
      auto& [right, all] = out.agree[key];
      for (std::size_t p = 0; p < r.placement_counts.size(); ++p) {
        all += r.placement_counts[p];
        if (static_cast<Placement>(p) == r.meta_placement) right += r.placement_counts[p];
      }
    }
  });
  return out;
}

// The per-placement median targets (docs/research/generalisation.md) on the left-out walker, classifier placement, deg.
const std::map<std::string, double> kMedianTarget = {{"palm", 8.0},
                                                     {"front pocket", 12.0},
                                                     {"back pocket", 15.0},
                                                     {"ear", 15.0},
                                                     {"swing", 12.0}};

// Placements where a walker misses the target: today's level (median deg, flip share) is the
// guard for every walker, and the target must still hold for the best walker. The
// target is in the message. When written: back pocket 14.4 and 24.1 deg, 2.3% and 12.5% flips;
// ear 17.0 and 12.5 deg, 4.4% and 0.9%; swing 8.8 and 7.3 deg, 3.2% and 0.0% (the table in
// docs/research/constants-local.md, "Generalisation tests").
struct Guard {
  double median = 0.0, flips = 0.0;
};
const std::map<std::string, Guard> kGuard = {
    {"back pocket", {25.5, 0.14}}, {"ear", {18.0, 0.05}}, {"swing", {12.0, 0.04}}};

TEST(Generalisation, InriaPerWalkerMedianAndFlipsWithTheClassifier) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  const PerWalker& w = inria_per_walker();
  ASSERT_EQ(w.local.size(), 10u) << "5 placements x 2 walkers expected";
  std::map<std::string, Guard> best;  // per placement, the best walker's median and flips
  for (const auto& [key, pool] : w.local) {
    const auto& [placement, walker] = key;
    ASSERT_GT(pool.errors.size(), 100u) << placement << " " << walker;
    std::printf("%-12s %-9s n %4zu median %5.1f flips %4.1f%%\n", placement.c_str(),
                walker.c_str(), pool.errors.size(), pool.median(), 100.0 * pool.flips());
    const double target = kMedianTarget.at(placement);
    auto [it, first] = best.try_emplace(placement, Guard{pool.median(), pool.flips()});
    if (!first) it->second = {std::min(it->second.median, pool.median()),
                              std::min(it->second.flips, pool.flips())};
    if (auto g = kGuard.find(placement); g != kGuard.end()) {
      EXPECT_LE(pool.median(), std::max(target, g->second.median))
          << placement << " " << walker << ": above today's level; target " << target
          << " deg median (generalisation target), not met";
      EXPECT_LE(pool.flips(), std::max(0.03, g->second.flips))
          << placement << " " << walker << ": above today's level; target 3% flips, not met";
    } else {
      EXPECT_LE(pool.median(), target) << placement << " " << walker << " (generalisation target)";
      EXPECT_LE(pool.flips(), 0.03) << placement << " " << walker << " (generalisation target)";
    }
  }
  for (const auto& [placement, b] : best) {
    EXPECT_LE(b.median, kMedianTarget.at(placement)) << placement << ", best walker";
    EXPECT_LE(b.flips, 0.03) << placement << ", best walker";
  }
}

TEST(Generalisation, InriaClassifierRightPerWalker) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  // Target: the classifier right on >= 90% of steps per placement (generalisation target). Met on the
  // recorded mount except at the ear (84% / 59% when written) and one walker's swing (81%):
  // guarded at today's level.
  const std::map<std::string, double> guard = {{"ear", 0.57}, {"swing", 0.79}};
  for (const auto& [key, counts] : inria_per_walker().agree) {
    const double share = static_cast<double>(counts.first) / static_cast<double>(counts.second);
    const auto g = guard.find(key.first);
    const double floor = g == guard.end() ? 0.90 : g->second;
    std::printf("%-12s %-9s classifier right on %5.1f%% of steps\n", key.first.c_str(),
                key.second.c_str(), 100.0 * share);
    EXPECT_GE(share, floor) << key.first << " " << key.second
                            << (g != guard.end() ? ": below today's level; target 90%, not met"
                                                 : " (generalisation target 90%)");
  }
}

// Held in front: heading against the naive phone compass at the same events.
struct HeadingPair {
  std::vector<double> ours, phone;
};
HeadingPair held_in_front(const std::string& dataset, const std::string& placement_label) {
  HeadingPair h;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/" + dataset)) {
    const Trace trace = io::read_trace(dir);
    if (trace.meta.placement_label != placement_label) continue;
    EstimatorSettings s;
    s.global = settings_for_site(trace.meta, s.global);
    eval::EvalSettings es;
    es.baselines = false;
    for (const auto& e : eval::evaluate_trace(trace, run_estimator(trace, s), es).heading_scored) {
      if (!e.phone_compass_error_deg) continue;
      h.ours.push_back(e.error_deg);
      h.phone.push_back(*e.phone_compass_error_deg);
    }
  }
  return h;
}

void expect_below_phone_compass(const HeadingPair& h, const std::string& what) {
  ASSERT_GT(h.ours.size(), 200u) << what;
  const auto a = eval::heading_stats(h.ours), p = eval::heading_stats(h.phone);
  std::printf("%s: heading %.1f / %.1f / %.1f, phone compass %.1f / %.1f / %.1f (n %zu)\n",
              what.c_str(), a.median, a.p75, a.p90, p.median, p.p75, p.p90, h.ours.size());
  EXPECT_LT(a.median, p.median) << what << " (generalisation target: below the phone compass)";
  EXPECT_LT(a.p75, p.p75) << what << " (generalisation target: below the phone compass)";
  EXPECT_LT(a.p90, p.p90) << what << " (generalisation target: below the phone compass)";
}

// (ms-ilc: tests/real/local_direction_real_test.cpp, MsIlcPalm.HeadingBelowThePhoneCompass.)
TEST(Generalisation, NjuPdrPalmHeadingBelowThePhoneCompass) {
  WALKCOMPASS_REQUIRE_CORPUS("nju-pdr");
  expect_below_phone_compass(held_in_front("nju-pdr", "palm"), "nju-pdr palm");
}

TEST(Generalisation, InriaPalmHeadingBelowThePhoneCompass) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  expect_below_phone_compass(held_in_front("inria-attitude", "palm"), "inria palm");
}

TEST(Generalisation, NjuPdrHandHeadingGuard) {
  WALKCOMPASS_REQUIRE_CORPUS("nju-pdr");
  // Not met (target: below the phone compass, 13.8 / 25.3 / 41.8 when written): most of its
  // steps are not classified palm. Guarded at today's level, 15.2 / 27.3 / 53.4.
  const HeadingPair h = held_in_front("nju-pdr", "hand");
  ASSERT_GT(h.ours.size(), 200u);
  const auto a = eval::heading_stats(h.ours), p = eval::heading_stats(h.phone);
  std::printf("nju-pdr hand: heading %.1f / %.1f / %.1f, phone compass %.1f / %.1f / %.1f\n",
              a.median, a.p75, a.p90, p.median, p.p75, p.p90);
  const std::string why = " deg: above today's level; target: below the phone compass (" +
                          std::to_string(p.median) + " / " + std::to_string(p.p75) + " / " +
                          std::to_string(p.p90) + "), not met";
  EXPECT_LE(a.median, 16.0) << "median " << a.median << why;
  EXPECT_LE(a.p75, 28.5) << "p75 " << a.p75 << why;
  EXPECT_LE(a.p90, 56.0) << "p90 " << a.p90 << why;
}

// Re-mounting, placement given: a subset (the Nexus 5 walks of both walkers, 20 traces) under 4
// mounts of seed 1 (as `eval --remount 4 --remount-seed 1`).
TEST(Generalisation, RemountMovesNoPlacementGivenMedianByMoreThanTwoDegrees) {
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude");
  const auto any = eval::draw_mounts(4, 1, eval::MountKind::any);
  const auto palm = eval::draw_mounts(4, eval::palm_mount_seed(1), eval::MountKind::palm);
  std::map<std::string, std::vector<Pool>> per_mount;  // placement -> mount 0..4
  eval::EvalSettings es;
  es.baselines = false;
  for (const auto& dir : io::find_traces(testing::corpus_root() + "/inria-attitude")) {
    if (dir.find("Nexus5") == std::string::npos) continue;
    const Trace trace = io::read_trace(dir);
    EstimatorSettings s;
    s.placement.forced = trace.meta.placement;
    const auto& qs = trace.meta.placement == Placement::palm ? palm : any;
    auto& pools = per_mount[detail_of(eval::evaluate_trace(trace, {}, es))];
    pools.resize(qs.size() + 1);
    for (std::size_t m = 0; m <= qs.size(); ++m) {
      const Trace moved = m == 0 ? trace : eval::remount(trace, qs[m - 1]);
      for (const auto& e : eval::evaluate_trace(moved, run_estimator(moved, s), es).scored)
        pools[m].errors.push_back(e.error_deg);
    }
  }
  ASSERT_EQ(per_mount.size(), 5u);
  for (const auto& [placement, pools] : per_mount) {
    ASSERT_GT(pools[0].errors.size(), 50u) << placement;
    std::printf("%-12s recorded %5.1f, mounts", placement.c_str(), pools[0].median());
    for (std::size_t m = 1; m < pools.size(); ++m) std::printf(" %5.1f", pools[m].median());
    std::printf("\n");
    for (std::size_t m = 1; m < pools.size(); ++m)
      EXPECT_LE(std::abs(pools[m].median() - pools[0].median()), 2.0)
          << placement << " mount " << m << ": " << pools[m].median() << " against "
          << pools[0].median() << " deg recorded (generalisation target: <= 2 deg)";
  }
}

// A small population (24 walkers, 6 per placement; seed 1, path "turns", 30 s), placement given.
// Target (docs/research/generalisation.md, 200 walkers): per placement median <= 8 deg, flips <= 2%. Met except in
// swing (guarded at today's level, 14.5 deg and 36% flips here when written: the sign rule
// fails for walkers who phase or hold the arm differently, docs/research/generalisation.md).
TEST(Generalisation, SmallPopulationPerPlacement) {
  sim::SimSettings base;
  base.duration_s = 30.0;
  base.path = sim::parse_path("turns", base.duration_s);
  std::map<Placement, Pool> pools;
  eval::EvalSettings es;
  es.baselines = false;
  for (const auto& m : sim::draw_population(base, 24, 1)) {
    const Trace trace = sim::simulate(m.settings);
    EstimatorSettings s;
    s.placement.forced = m.settings.placement;
    for (const auto& e : eval::evaluate_trace(trace, run_estimator(trace, s), es).scored)
      pools[m.settings.placement].errors.push_back(e.error_deg);
  }
  ASSERT_EQ(pools.size(), 4u);
  for (const auto& [p, pool] : pools) {
    ASSERT_GT(pool.errors.size(), 100u) << to_string(p);
    std::printf("population %-7s n %5zu median %5.1f flips %4.1f%%\n",
                std::string(to_string(p)).c_str(), pool.errors.size(), pool.median(),
                100.0 * pool.flips());
    if (p == Placement::swing) {
      EXPECT_LE(pool.median(), 16.0) << "swing: above today's level; target 8 deg, not met";
      EXPECT_LE(pool.flips(), 0.40) << "swing: above today's level; target 2% flips, not met";
    } else {
      EXPECT_LE(pool.median(), 8.0) << to_string(p) << " (generalisation target)";
      EXPECT_LE(pool.flips(), 0.02) << to_string(p) << " (generalisation target)";
    }
  }
}

}  // namespace
}  // namespace walkcompass
