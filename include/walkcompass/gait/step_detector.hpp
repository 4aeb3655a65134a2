// walkcompass — heel-strike detection (paper section 4.1, "Heel Strike is an Anchor Point").
//
// The anchor signal (acceleration along gravity, or the sum of the three axes in a pocket) is
// low-passed and its peaks are picked with a prominence test against a running peak height and a
// minimum interval. The peak time of the filtered signal lags the impact by the filter's group
// delay at the current cadence; that delay is subtracted, so `t` is the time of the impact.
#pragma once

#include <optional>

namespace walkcompass {

/// Heel-strike detection (paper section 4.1 "Heel Strike is an Anchor Point"). Values and what
/// they were fitted on: docs/research/constants-local.md.
struct StepDetectorSettings {
  double lowpass_hz = 3.0;        ///< Hz, low-pass of the anchor signal before peak picking
  double min_interval = 0.28;     ///< s, shortest time between two heel strikes
  /// s, a strike is held this long after min_interval, so that a larger peak that follows within
  /// min_interval can still replace it
  double confirm_delay = 0.15;
  double max_interval = 1.6;      ///< s, longer than this without a peak: walk interrupted
  double min_prominence = 0.6;    ///< m/s^2, smallest peak height above the preceding trough
  double relative_threshold = 0.35;  ///< 1, fraction of the running peak height a peak must reach
  double peak_memory = 4.0;       ///< s, time constant of the running peak height
  /// s, after max_interval without a heel strike the running peak height decays with this time
  /// constant, down to twice the median height of the last five strikes (not below: a pause
  /// keeps the walk's reference): a spike that no later step can reach must not keep the
  /// threshold up (about two step periods: a peak 10^4 times a step's is forgotten in ~10 s).
  double reference_decay = 1.0;
  /// The anchor signal: false = acceleration along gravity (palm, swing, ear: paper 4.2.1);
  /// true = sum of the three accelerometer axes (pocket, paper 4.1). Chosen by placement unless
  /// `force_anchor` is set.
  bool sum_of_axes = false;
  bool force_anchor = false;
};

struct HeelStrike {
  double t = 0.0;           ///< s, time of the impact
  double prominence = 0.0;  ///< m/s^2, peak height above the preceding trough
};

class StepDetector {
 public:
  explicit StepDetector(const StepDetectorSettings& settings = {});

  /// One sample of the anchor signal (m/s^2) at time t (s). Returns a heel strike once it is
  /// confirmed — up to `min_interval` plus a fraction of a step after it happened.
  std::optional<HeelStrike> update(double t, double value);
  void reset();

  /// s, median of the recent intervals between heel strikes (0 until two strikes are known).
  [[nodiscard]] double step_period() const noexcept { return period_; }

 private:
  void accept(const HeelStrike& h);
  /// m/s^2, the running peak height at time t when the last strike was at `last` (s): decayed
  /// after a pause longer than max_interval.
  [[nodiscard]] double reference_at(double t, double last) const;
  double group_delay();

  StepDetectorSettings s_;
  bool started_ = false;
  double last_t_ = 0.0;
  double last_dt_ = 0.0;
  double y1_ = 0.0, y2_ = 0.0;  // cascaded one-pole low-pass states
  // Peak search state.
  double trough_ = 0.0;
  double max_y_ = 0.0;
  double max_t_ = 0.0;
  bool rising_ = true;
  double running_height_ = 0.0;
  double last_strike_t_ = -1e9;
  std::optional<HeelStrike> pending_;
  double intervals_[5] = {0, 0, 0, 0, 0};
  double heights_[5] = {0, 0, 0, 0, 0};  // m/s^2, the last strikes' prominences, newest first
  int n_heights_ = 0;
  double floor_ = 1e300;  // m/s^2, twice their median (from three strikes on): the decay's floor
  int n_intervals_ = 0;
  double period_ = 0.0;
  double delay_period_ = -1.0;     // period_ for which delay_continuous_ was computed
  double delay_continuous_ = 0.0;  // s, the two low-passes' phase delay at that period
};

}  // namespace walkcompass
