// walkcompass — heel-strike detection (paper section 4.1, "Heel Strike is an Anchor Point").
//
// The anchor signal (acceleration along gravity, or the sum of the three axes in a pocket) is
// low-passed and its peaks are picked with a prominence test against a running peak height and a
// minimum interval. The peak time of the filtered signal lags the impact by the filter's group
// delay at the current cadence; that delay is subtracted, so `t` is the time of the impact.
#pragma once

#include <optional>

#include "walkcompass/settings.hpp"

namespace walkcompass {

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
  int n_intervals_ = 0;
  double period_ = 0.0;
  double delay_period_ = -1.0;     // period_ for which delay_continuous_ was computed
  double delay_continuous_ = 0.0;  // s, the two low-passes' phase delay at that period
};

}  // namespace walkcompass
