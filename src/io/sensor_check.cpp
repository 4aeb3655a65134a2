// walkcompass — private: gaps, rate changes and saturation of a sensor stream.
#include "sensor_check.hpp"

#include <cmath>

#include "csv.hpp"

namespace walkcompass::io::detail {

namespace {
constexpr std::size_t kKept = 5;  // gap times and rate changes listed (the count goes on)
constexpr double kGravity = 9.80665;

std::string hz(double dt) {
  std::string s;
  append_general(s, 1.0 / dt, 4);
  return s + " Hz";
}
}  // namespace

SensorCheck::SensorCheck(SensorKind kind, double gap_s) : kind_(kind), gap_s_(gap_s) {
  // Accelerometers clip at +-2, 4, 8 or 16 g, gyroscopes at +-250..2000 deg/s (4.4..35 rad/s);
  // a plateau below these is a phone at rest, not saturation. Magnetometers are not checked
  // (some repeat their last value at a faster rate).
  saturation_min_ = kind == SensorKind::accelerometer ? 1.9 * kGravity
                    : kind == SensorKind::gyroscope   ? 4.0
                                                      : INFINITY;
}

// A template, defined here before its one caller: add() runs it six times per sample, inlined.
template <bool kMax>
void SensorCheck::extreme(Extreme& e, double x) noexcept {
  if (!e.set || (kMax ? x > e.value : x < e.value)) {
    e = Extreme{x, 1, 1, 1, 1, true};
    return;
  }
  if (x == e.value) {
    ++e.samples;
    if (e.run == 0) ++e.runs;
    ++e.run;
    if (e.run > e.longest) e.longest = e.run;
  } else {
    e.run = 0;
  }
}

void SensorCheck::add(double t, const Vec3& v) {
  if (have_last_) {
    const double dt = t - last_t_;
    if (dt > gap_s_) {
      ++gaps_;
      if (dt > largest_gap_) largest_gap_ = dt;
      if (gap_times_.size() < kKept) gap_times_.push_back(last_t_);
      block_sum_ = 0.0;  // a gap starts a new block
      block_n_ = 0;
    } else if (dt > 0.0) {
      block_sum_ += dt;
      if (++block_n_ == kRateBlock) {
        // The reference rate follows blocks within 10% of it (drift); a block off by more than
        // kRateFactor is a change; one in between straddles a change and is left out.
        const double mean = block_sum_ / static_cast<double>(block_n_);
        const double ratio = rate_dt_ > 0.0 ? mean / rate_dt_ : 1.0;
        if (ratio > kRateFactor || ratio * kRateFactor < 1.0) {
          ++rate_changes_;
          if (rate_notes_.size() < kKept)
            rate_notes_.push_back(hz(rate_dt_) + " -> " + hz(mean) + " after t = " +
                                  fmt_seconds(rate_end_t_));
          rate_dt_ = mean;
        } else if (rate_dt_ == 0.0 || std::abs(ratio - 1.0) < 0.1) {
          rate_dt_ = mean;
        }
        if (rate_dt_ == mean) rate_end_t_ = t;
        block_sum_ = 0.0;
        block_n_ = 0;
      }
    }
  }
  last_t_ = t;
  have_last_ = true;
  if (std::isfinite(saturation_min_)) {
    for (int k = 0; k < 3; ++k) {
      extreme<true>(hi_[k], v[k]);
      extreme<false>(lo_[k], v[k]);
    }
  }
}

void SensorCheck::finish(InputSummary& summary) const {
  const std::string name(to_string(kind_));
  if (gaps_ > 0) {
    std::string w = name + ": " + std::to_string(gaps_) + " gap" + (gaps_ > 1 ? "s" : "") +
                    " longer than " + fmt_seconds(gap_s_) + " (largest " +
                    fmt_seconds(largest_gap_) + "), after t =";
    for (std::size_t i = 0; i < gap_times_.size(); ++i)
      w += (i == 0 ? " " : ", ") + fmt_seconds(gap_times_[i]);
    if (gaps_ > gap_times_.size()) w += ", ...";
    summary.warnings.push_back(w + ": the estimator resets its state there");
  }
  if (rate_changes_ > 0) {
    std::string w = name + ": sampling rate changes " + std::to_string(rate_changes_) + " time" +
                    (rate_changes_ > 1 ? "s" : "") + " (mean interval over " +
                    std::to_string(kRateBlock) + " samples changes by more than x" + "1.4):";
    for (std::size_t i = 0; i < rate_notes_.size(); ++i) w += (i == 0 ? " " : "; ") + rate_notes_[i];
    if (rate_changes_ > rate_notes_.size()) w += "; ...";
    summary.warnings.push_back(w);
  }
  const char* axes = "xyz";
  for (int k = 0; k < 3; ++k) {
    for (const Extreme* e : {&hi_[k], &lo_[k]}) {
      // A real signal touches its extreme once; a saturated one sits there again and again.
      if (!e->set || std::abs(e->value) < saturation_min_) continue;
      if (e->samples < 3 || e->longest < 2 || e->runs < 2) continue;
      std::string v;
      append_general(v, e->value, 6);
      summary.warnings.push_back(name + " " + axes[k] + " saturated: " +
                                 std::to_string(e->samples) + " samples at " + v +
                                 (kind_ == SensorKind::accelerometer ? " m/s^2" : " rad/s") +
                                 " in " + std::to_string(e->runs) + " runs (longest " +
                                 std::to_string(e->longest) + "): the sensor clips there");
    }
  }
}

void check_trace(const Trace& trace, InputSummary& summary) {
  for (const auto* v : {&trace.accelerometer, &trace.gyroscope, &trace.magnetometer}) {
    if (v->empty()) continue;
    SensorCheck c(v->front().kind, summary.gap_s);
    for (const auto& s : *v) c.add(s.t, s.v);
    c.finish(summary);
  }
}

}  // namespace walkcompass::io::detail
