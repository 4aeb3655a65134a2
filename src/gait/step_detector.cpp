#include "walkcompass/gait/step_detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include "util/fast_math.hpp"

namespace walkcompass {

StepDetector::StepDetector(const StepDetectorSettings& settings) : s_(settings) {}

void StepDetector::reset() { *this = StepDetector(s_); }

double StepDetector::group_delay() {
  // Two cascaded one-pole low-passes at fc: phase delay 2*atan(f/fc)/(2*pi*f) at the step
  // frequency f (or 1.8 steps/s before the cadence is known).
  // The discrete stages (y += alpha * (x - y), current sample included) lag about half a sample
  // less each than their continuous counterparts.
  // Cached: the period changes once per step, this is asked once per sample.
  if (period_ != delay_period_) {
    const double f = period_ > 0.0 ? 1.0 / period_ : 1.8;
    delay_continuous_ = 2.0 * std::atan(f / s_.lowpass_hz) / (2.0 * std::numbers::pi * f);
    delay_period_ = period_;
  }
  return delay_continuous_ - last_dt_;
}

double StepDetector::reference_at(double t, double last) const {
  const double idle = t - last - s_.max_interval;
  if (!(idle > 0.0) || running_height_ <= floor_) return running_height_;
  // Down to twice the recent strikes' median height, not below: a pause keeps the walk's
  // reference, only a height no recent step had is forgotten.
  return std::max(floor_, running_height_ * std::exp(-idle / s_.reference_decay));
}

void StepDetector::accept(const HeelStrike& h) {
  running_height_ = reference_at(h.t, last_strike_t_);  // a pause's decay is kept
  const double interval = h.t - last_strike_t_;
  if (interval > 0.0 && interval < s_.max_interval) {
    // Keep the last five intervals; the period is their median.
    for (int i = 4; i > 0; --i) intervals_[i] = intervals_[i - 1];
    intervals_[0] = interval;
    n_intervals_ = std::min(n_intervals_ + 1, 5);
    // Median of at most five values by insertion sort.
    std::array<double, 5> sorted{};
    for (int i = 0; i < n_intervals_; ++i) {
      int j = i;
      while (j > 0 && sorted[static_cast<std::size_t>(j - 1)] > intervals_[i]) {
        sorted[static_cast<std::size_t>(j)] = sorted[static_cast<std::size_t>(j - 1)];
        --j;
      }
      sorted[static_cast<std::size_t>(j)] = intervals_[i];
    }
    period_ = sorted[static_cast<std::size_t>(n_intervals_ / 2)];
  }
  last_strike_t_ = h.t;
  // The last five heights; twice their median is the floor of the decay (no decay before three).
  for (int i = 4; i > 0; --i) heights_[i] = heights_[i - 1];
  heights_[0] = h.prominence;
  n_heights_ = std::min(n_heights_ + 1, 5);
  if (n_heights_ >= 3) {
    std::array<double, 5> sorted{};
    std::copy(heights_, heights_ + n_heights_, sorted.begin());
    std::sort(sorted.begin(), sorted.begin() + n_heights_);
    floor_ = 2.0 * sorted[static_cast<std::size_t>(n_heights_ / 2)];
  }
  // Running peak height with a time constant of peak_memory seconds.
  const double a = (running_height_ == 0.0) ? 1.0 : 1.0 - std::exp(-std::max(interval, 0.0) / s_.peak_memory);
  running_height_ += std::clamp(a, 0.0, 1.0) * (h.prominence - running_height_);
}

std::optional<HeelStrike> StepDetector::update(double t, double value) {
  std::optional<HeelStrike> out;
  if (!started_) {
    started_ = true;
    last_t_ = t;
    y1_ = y2_ = value;
    trough_ = max_y_ = value;
    max_t_ = t;
    return out;
  }
  const double dt = t - last_t_;
  last_t_ = t;
  if (dt > 0.0 && dt < 0.1) last_dt_ = dt;
  if (dt > 0.0) {
    const double alpha = detail::one_minus_exp_neg(2.0 * std::numbers::pi * s_.lowpass_hz * dt);
    y1_ += alpha * (value - y1_);
    y2_ += alpha * (y1_ - y2_);
  }
  const double y = y2_;

  // A pending strike is released once no larger one can replace it.
  // (after min_interval, plus the time a larger peak inside min_interval needs to be confirmed)
  if (pending_ && t - pending_->t > s_.min_interval + group_delay() + s_.confirm_delay) {
    out = pending_;
    accept(*pending_);
    pending_.reset();
  }

  // The last strike, accepted or pending: steps are still coming while one is pending.
  const double last = pending_ ? std::max(last_strike_t_, pending_->t) : last_strike_t_;
  const double threshold = std::max(s_.min_prominence, s_.relative_threshold * reference_at(t, last));
  if (rising_) {
    if (y > max_y_) {
      max_y_ = y;
      max_t_ = t;
    } else if (y < max_y_ - 0.5 * threshold) {
      // The maximum is confirmed: a peak if it stands high enough above the preceding trough.
      const double prominence = max_y_ - trough_;
      if (prominence >= threshold) {
        HeelStrike h{max_t_ - group_delay(), prominence};
        if (pending_) {
          if (h.t - pending_->t < s_.min_interval) {
            if (h.prominence > pending_->prominence) pending_ = h;  // the larger one wins
          } else {
            out = pending_;  // cannot happen often: released above
            accept(*pending_);
            pending_ = h;
          }
        } else if (h.t - last_strike_t_ >= s_.min_interval) {
          pending_ = h;
        }
      }
      rising_ = false;
      trough_ = y;
    }
  } else {
    if (y < trough_) {
      trough_ = y;
    } else if (y > trough_ + 0.5 * threshold) {
      rising_ = true;
      max_y_ = y;
      max_t_ = t;
    }
  }
  return out;
}

}  // namespace walkcompass
