// walkcompass — private: what looks wrong in a sensor stream without being a bad row (gaps,
// rate changes, saturation), found one sample at a time in fixed memory, for the warnings of the
// InputSummary (docs/bad-input.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "walkcompass/io/input_summary.hpp"
#include "walkcompass/trace.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::io::detail {

class SensorCheck {
 public:
  /// `gap_s`: longer intervals are gaps (the Estimator resets there).
  SensorCheck(SensorKind kind, double gap_s);
  /// The next sample of the stream (time order, as used).
  void add(double t, const Vec3& v);
  /// Appends the warnings about this stream to `summary.warnings`.
  void finish(InputSummary& summary) const;

  /// Intervals averaged per block to find a rate change.
  static constexpr std::size_t kRateBlock = 128;
  /// A block whose mean interval differs from the previous rate by more than this factor is a
  /// rate change.
  static constexpr double kRateFactor = 1.4;

 private:
  struct Extreme {
    double value = 0.0;
    std::size_t samples = 0, runs = 0, run = 0, longest = 0;
    bool set = false;
  };
  /// Follows the largest (kMax) or the smallest value: how often, and in how many runs of
  /// consecutive samples, it recurs.
  template <bool kMax>
  static void extreme(Extreme& e, double x) noexcept;

  SensorKind kind_;
  double gap_s_;
  double saturation_min_;  // |value| from which a plateau counts as saturation
  double last_t_ = 0.0;
  bool have_last_ = false;
  std::size_t gaps_ = 0;
  double largest_gap_ = 0.0;
  std::vector<double> gap_times_;  // first few (s, the sample after the gap)
  double block_sum_ = 0.0;
  std::size_t block_n_ = 0;
  double rate_end_t_ = 0.0;  // end of the last block at the reference rate (s)
  double rate_dt_ = 0.0;  // mean interval of the current rate (0: none yet)
  std::size_t rate_changes_ = 0;
  std::vector<std::string> rate_notes_;  // first few
  Extreme hi_[3], lo_[3];
};

/// Runs SensorCheck over every sensor of a trace and appends the warnings to `summary`.
void check_trace(const Trace& trace, InputSummary& summary);

}  // namespace walkcompass::io::detail
