// Raw readers = native (issue 4): every corpus trace that has its raw recording in
// ../shared/data/formats (beside the corpus; see its README), read through its raw-format reader,
// gives the same evaluation as the corpus trace. Label "real"; skipped, saying so, without the
// shared data. What cannot be identical, and why, is in docs/formats.md ("Raw readers and the
// corpus"): the corpus rounds its numbers (accelerometer 1e-4 m/s^2, gyroscope 1e-5 rad/s,
// magnetometer 1e-3 uT, headings 0.01 deg), the Inria corpus clock carries a refinement fitted
// against the motion capture and is trimmed to its span, the nju-pdr trace is trimmed to 180 s,
// and the truth of inria-attitude (motion capture) and nju-pdr (GPS course) is not in the raw
// recordings: those are put on the corpus clock and given the corpus's truth before scoring.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "corpus.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass {
namespace {

// Measured (raw vs corpus): event times equal to 5 ms (one Nexus 5 accelerometer sample: one heel
// strike of Guillaume_Nexus5_Dist_Texting moves by a sample), errors to 0.09 deg.
constexpr double kTolS = 0.006;       // s, event times
constexpr double kTolDeg = 0.2;       // deg, any one event's error
constexpr double kTolStatDeg = 0.1;   // deg, median / p75 / p90 (the table's last digit)

std::string formats_root() { return testing::corpus_root() + "/../formats"; }

#define REQUIRE_RAW(sub)                                                                       \
  do {                                                                                         \
    if (!std::filesystem::exists(formats_root() + "/" + (sub)))                                \
      GTEST_SKIP() << "SKIPPED: raw recording not found at " << formats_root() << "/" << (sub) \
                   << " (the shared data's formats/ folder beside the corpus)";                \
  } while (0)

/// The offset (s) to add to `raw` times to get `corpus` times: the corpus's first accelerometer
/// samples found among the raw ones (values equal to the corpus's rounding).
double clock_offset(const std::vector<SensorSample>& raw, const std::vector<SensorSample>& corpus) {
  const auto close = [](const Vec3& a, const Vec3& b) { return (a - b).cwiseAbs().maxCoeff() <= 6e-5; };
  for (std::size_t k = 0; k + 20 <= raw.size(); ++k) {
    bool ok = true;
    for (std::size_t i = 0; i < 20 && ok; ++i) ok = close(raw[k + i].v, corpus[i].v);
    if (ok) return corpus.front().t - raw[k].t;
  }
  ADD_FAILURE() << "the corpus's first accelerometer samples are not in the raw recording";
  return 0.0;
}

/// `raw` on the corpus trace's clock and span (each stream cut to the corpus stream's first and
/// last time), with the corpus's truth and meta where `take_truth`.
Trace on_corpus_clock(Trace raw, const Trace& corpus, bool take_truth, double& offset) {
  offset = clock_offset(raw.accelerometer, corpus.accelerometer);
  const auto cut = [offset](std::vector<SensorSample>& v, const std::vector<SensorSample>& c) {
    for (auto& s : v) s.t += offset;
    if (c.empty()) return v.clear();
    const double lo = c.front().t - 1e-4, hi = c.back().t + 1e-4;
    std::erase_if(v, [&](const SensorSample& s) { return s.t < lo || s.t > hi; });
  };
  cut(raw.accelerometer, corpus.accelerometer);
  cut(raw.gyroscope, corpus.gyroscope);
  cut(raw.magnetometer, corpus.magnetometer);
  if (take_truth) {
    raw.truth = corpus.truth;
    raw.has_truth = corpus.has_truth;
  }
  raw.meta = corpus.meta;  // placement, site, date: what the raw format does not say
  return raw;
}

struct Scored {
  eval::TraceResult result;
  std::size_t steps = 0;
};

Scored score(const Trace& trace) {
  EstimatorSettings s;
  // North from the tracking loop, a linear filter, so that a difference between the readers
  // shows at its own size. The default robust window fit is not linear: its biweight scale, set
  // by the median of the window's residuals, amplifies the corpus's rounding (0.1 deg in the
  // levelled field) to up to 0.8 deg at single events (nju-pdr Pocket-Walk-09-001 at 71 s).
  s.global.source = NorthSource::tracking;
  s.global = settings_for_site(trace.meta, s.global);  // declination from the site and date
  const auto events = run_estimator(trace, s);
  return {eval::evaluate_trace(trace, events), events.size()};
}

std::string tables(const eval::TraceResult& r) {
  std::ostringstream out;
  eval::print_trace_table(out, {r});
  eval::print_heading_table(out, eval::aggregate_heading({r}));
  return out.str();
}

/// The evaluation of the raw recording equals the corpus trace's: the same heel strikes (times
/// within `tol_s`), the same scored events, every error within `tol_deg` (the corpus's rounding
/// moves them a little), the table's statistics within `tol_stat_deg`.
void expect_same_eval(const Trace& raw, const Trace& corpus, double tol_s, double tol_deg,
                      double tol_stat_deg) {
  const Scored a = score(raw), b = score(corpus);
  std::cout << "raw recording:\n" << tables(a.result) << "corpus trace:\n" << tables(b.result);
  EXPECT_EQ(a.steps, b.steps);
  const bool local = b.result.methods.count(eval::kMethodWalkCompass) > 0;
  EXPECT_EQ(a.result.methods.count(eval::kMethodWalkCompass) > 0, local);
  if (local && a.result.methods.count(eval::kMethodWalkCompass) > 0) {
    const auto& ma = a.result.methods.at(eval::kMethodWalkCompass);
    const auto& mb = b.result.methods.at(eval::kMethodWalkCompass);
    EXPECT_EQ(ma.n, mb.n);
    EXPECT_NEAR(ma.median, mb.median, tol_stat_deg);
    EXPECT_NEAR(ma.p75, mb.p75, tol_stat_deg);
    EXPECT_NEAR(ma.p90, mb.p90, tol_stat_deg);
    EXPECT_DOUBLE_EQ(ma.flip_share, mb.flip_share);
  }
  // Event by event: the same times, errors within tol_deg.
  double max_dt = 0.0, max_de = 0.0;
  ASSERT_EQ(a.result.scored.size(), b.result.scored.size());
  for (std::size_t i = 0; i < a.result.scored.size(); ++i) {
    max_dt = std::max(max_dt, std::abs(a.result.scored[i].t - b.result.scored[i].t));
    max_de = std::max(max_de, std::abs(a.result.scored[i].error_deg - b.result.scored[i].error_deg));
  }
  // The global heading, event by event and as a table.
  ASSERT_EQ(a.result.heading_scored.size(), b.result.heading_scored.size());
  std::vector<double> ha, hb;
  for (std::size_t i = 0; i < a.result.heading_scored.size(); ++i) {
    ha.push_back(a.result.heading_scored[i].error_deg);
    hb.push_back(b.result.heading_scored[i].error_deg);
    max_dt = std::max(max_dt, std::abs(a.result.heading_scored[i].t - b.result.heading_scored[i].t));
    max_de = std::max(max_de, std::abs(ha.back() - hb.back()));
  }
  std::cout << a.result.scored.size() << " local and " << ha.size()
            << " heading events scored; largest differences: " << max_dt << " s, " << max_de
            << " deg\n";
  EXPECT_LE(max_dt, tol_s);
  EXPECT_LE(max_de, tol_deg);
  const auto sa = eval::heading_stats(ha), sb = eval::heading_stats(hb);
  EXPECT_NEAR(sa.median, sb.median, tol_stat_deg);
  EXPECT_NEAR(sa.p75, sb.p75, tol_stat_deg);
  EXPECT_NEAR(sa.p90, sb.p90, tol_stat_deg);
  EXPECT_GT(a.result.scored.size() + ha.size(), 10u) << "too few events scored to compare";
}

TEST(RawReadersEqualNative, MsIlc) {
  WALKCOMPASS_REQUIRE_CORPUS("ms-ilc/site1_B1_5dda333c9191710006b5732a");
  REQUIRE_RAW("ms-ilc/5dda333c9191710006b5732a.txt");
  const Trace corpus = io::read_trace(testing::corpus_root() + "/ms-ilc/site1_B1_5dda333c9191710006b5732a");
  Trace raw = io::read_recording(formats_root() + "/ms-ilc/5dda333c9191710006b5732a.txt");
  // Same clock (t = 0 at the first sensor sample) and truth made by the reader from the
  // waypoints, as in the corpus: nothing moved, only the meta (site, date, placement) given.
  EXPECT_EQ(raw.truth.size(), corpus.truth.size());
  raw.meta = corpus.meta;
  expect_same_eval(raw, corpus, kTolS, kTolDeg, kTolStatDeg);
}

/// A raw recording whose truth is not in it: put on the corpus clock (the offset found must be
/// `expected_offset`, s, to 0.5 ms), given the corpus's truth, then scored like the corpus trace.
void expect_same_on_corpus_clock(const std::string& corpus_dir, const std::string& raw_path,
                                 double expected_offset) {
  const Trace corpus = io::read_trace(corpus_dir);
  double offset = 0.0;
  const Trace raw = on_corpus_clock(io::read_recording(raw_path), corpus, true, offset);
  EXPECT_NEAR(offset, expected_offset, 5e-4);
  expect_same_eval(raw, corpus, kTolS, kTolDeg, kTolStatDeg);
}

// The Inria readers keep the phone's clock (timeAlignment.txt reported, not applied); the
// corpus's is phone t + timeAlignment + a refinement against the motion capture + a shift to
// start at 0, per its meta.json notes.
TEST(RawReadersEqualNative, InriaAndroid) {
  const std::string id = "Guillaume_Nexus5_Dist_Texting";
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude/" + id);
  REQUIRE_RAW("inria-android/" + id);
  expect_same_on_corpus_clock(testing::corpus_root() + "/inria-attitude/" + id,
                              formats_root() + "/inria-android/" + id, -3.34 - 0.021 - 0.0012);
}

TEST(RawReadersEqualNative, InriaIos) {
  const std::string id = "Guillaume_iPhone5_Dist_Texting";
  WALKCOMPASS_REQUIRE_CORPUS("inria-attitude/" + id);
  REQUIRE_RAW("inria-ios/" + id);
  expect_same_on_corpus_clock(testing::corpus_root() + "/inria-attitude/" + id,
                              formats_root() + "/inria-ios/" + id, -0.48 - 0.010 - 0.0028);
}

// The same phyphox clock; the corpus keeps the first 180 s, its truth is the GPS course.
TEST(RawReadersEqualNative, PhyphoxNjuPdr) {
  const std::string id = "Pocket-Walk-09-001";
  WALKCOMPASS_REQUIRE_CORPUS("nju-pdr/" + id);
  REQUIRE_RAW("phyphox/" + id);
  expect_same_on_corpus_clock(testing::corpus_root() + "/nju-pdr/" + id,
                              formats_root() + "/phyphox/" + id, 0.0);
}

}  // namespace
}  // namespace walkcompass
