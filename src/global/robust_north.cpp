// walkcompass — robust window fit of north (see robust_north.hpp and docs/research/north.md).
#include "walkcompass/global/robust_north.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "util/fast_math.hpp"

namespace walkcompass {
namespace {

using detail::wrap_pi;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDeg = kPi / 180.0;

}  // namespace

RobustNorth::RobustNorth(const RobustNorthSettings& settings)
    : s_(settings),
      readings_(static_cast<std::size_t>(
                    std::ceil(std::max(settings.window, 0.0) / std::max(settings.bucket, 1e-3))) +
                2) {
  dt_.reserve(readings_.capacity());
  r_.reserve(readings_.capacity());
  abs_r_.reserve(readings_.capacity());
  weight_.reserve(readings_.capacity());
  const int bins = std::max(8, static_cast<int>(std::lround(360.0 / std::max(s_.search_step_deg, 0.1))));
  bins_ = bins;
  // Biweight kernel 1 - rho(u) = (1 - u^2)^3 at whole-bin offsets -m..m, |u| < 1.
  const double w = kTwoPi / bins, c = std::max(s_.search_scale_deg, 1e-3) * kDeg;
  const int m = std::max(0, std::min(static_cast<int>(std::ceil(c / w)) - 1, bins / 2 - 1));
  for (int d = -m; d <= m; ++d) {
    const double u = d * w / c;
    kernel_.push_back((1.0 - u * u) * (1.0 - u * u) * (1.0 - u * u));
  }
  // Scores by bin, with m bins of margin on each side (folded after the scatter).
  scores_.assign(static_cast<std::size_t>(bins + 2 * m), 0.0);
  reset();
}

void RobustNorth::reset() {
  readings_.clear();
  sum_.setZero();
  sum_sq_ = 0.0;
  t_sum_ = 0.0;
  count_ = 0;
  bucket_end_ = 0.0;
  have_fit_ = false;
  a_ = b_ = t_fit_ = 0.0;
  scale_ = s_.search_scale_deg * kDeg;
  sigma_ = s_.sigma_floor_deg * kDeg;
  last_search_ = 0.0;
}

bool RobustNorth::update(double t, const Vec3& level, double drift_hint) {
  if (count_ == 0 || !(s_.bucket > 0.0)) {
    // Buckets end on a fixed grid, so that which samples share one does not depend on where the
    // recording starts (as the tracking filter's blocks: docs/research/north.md).
    bucket_end_ = s_.bucket > 0.0 ? (std::floor(t / s_.bucket) + 1.0) * s_.bucket : t;
  }
  sum_ += level;
  sum_sq_ += level.squaredNorm();
  t_sum_ += t;
  ++count_;
  if (t < bucket_end_ && s_.bucket > 0.0) return false;
  const double tm = t_sum_ / count_;
  const bool finite = sum_.allFinite() && std::isfinite(tm) && sum_.head<2>().squaredNorm() > 0.0;
  const double az = finite ? detail::atan2_fast(sum_.x(), sum_.y()) : 0.0;
  // RMS deviation of the samples from their mean: mean squared norm - squared norm of the mean.
  const Vec3 mean = sum_ / count_;
  const double spread = std::sqrt(std::max(0.0, sum_sq_ / count_ - mean.squaredNorm()));
  sum_.setZero();
  sum_sq_ = 0.0;
  t_sum_ = 0.0;
  count_ = 0;
  if (!finite) return false;
  add_reading(tm, az, drift_hint, spread);
  return true;
}

double RobustNorth::spread_weight(double spread_ut) const noexcept {
  if (!(s_.spread_scale_ut > 0.0)) return 1.0;
  if (!(spread_ut > 0.0)) return 1.0;  // also NaN: no evidence either way
  const double u = spread_ut / s_.spread_scale_ut;
  return 1.0 / (1.0 + u * u);
}

void RobustNorth::add_reading(double t, double azimuth_rad, double drift_hint, double spread_ut) {
  if (!std::isfinite(t) || !std::isfinite(azimuth_rad)) return;
  if (!std::isfinite(drift_hint)) drift_hint = have_fit_ ? b_ : 0.0;
  if (readings_.full()) readings_.pop_front();
  readings_.push_back(Reading{t, azimuth_rad, spread_weight(spread_ut)});
  while (readings_.size() > 1 && readings_.front().t < t - s_.window) readings_.pop_front();
  int iterations = s_.iterations;
  if (!have_fit_ || t - last_search_ >= s_.search_interval) {
    search(t, drift_hint);
    last_search_ = t;
    iterations = s_.search_iterations;
  } else {
    // Warm start: the previous fit carried to t.
    a_ = wrap_pi(a_ + b_ * (t - t_fit_));
  }
  t_fit_ = t;
  refit(t, iterations);
  have_fit_ = true;
  if (lost_the_present(t)) {
    search(t, drift_hint);
    last_search_ = t;  // the next scheduled one search_interval from now
    refit(t, s_.search_iterations);
  }
}

// The newest lost_readings readings, all beyond the biweight scale of the line through them,
// and none of them before the last search.
bool RobustNorth::lost_the_present(double t) const {
  const std::size_t k = s_.lost_readings > 0 ? static_cast<std::size_t>(s_.lost_readings) : 0;
  if (k == 0 || readings_.size() < k) return false;
  const std::size_t n = readings_.size();
  if (readings_[n - k].t <= last_search_) return false;
  for (std::size_t i = n - k; i < n; ++i) {
    const Reading& r = readings_[i];
    if (std::abs(wrap_pi(r.azimuth - a_ - b_ * (r.t - t))) <= scale_) return false;
  }
  return true;
}

// The mode over azimuth for each drift candidate: residuals after removing the drift, binned,
// convolved with the biweight kernel (the discretised biweight loss, to be maximised), each
// reading by its spread weight.
void RobustNorth::search(double t, double drift_hint) {
  const int bins = bins_;
  const double w = kTwoPi / bins, inv_w = 1.0 / w;
  const int taps = static_cast<int>(kernel_.size());
  const int m = taps / 2;
  double* const sc = scores_.data();
  // Drift centres: the fit's, the hint's and none at all (a bias-corrected gyroscope's frame
  // hardly drifts; and when a run of disturbed readings has bent the fit's slope and the hint
  // is that slope too, as offline, no centre would be right), each once.
  double centres[3];
  int n_centres = 0;
  for (const double c : {have_fit_ ? b_ : drift_hint, drift_hint, 0.0}) {
    bool seen = false;
    for (int i = 0; i < n_centres; ++i) seen = seen || std::abs(centres[i] - c) < 0.5 * s_.drift_step;
    if (!seen) centres[n_centres++] = c;
  }
  // Too few readings to tell a slope: the centres alone.
  const int offsets = static_cast<int>(readings_.size()) >= s_.min_drift_readings ? s_.drift_candidates : 0;
  double best = -1.0;
  for (int ci = 0; ci < n_centres; ++ci) {
    for (int o = 0; o <= 2 * offsets; ++o) {
      // Offsets 0, -1, +1, -2, ...: on a tie the candidate nearest the centre wins.
      const int j = (o + 1) / 2 * (o % 2 == 1 ? -1 : 1);
      const double b = std::clamp(centres[ci] + j * s_.drift_step, -s_.max_drift, s_.max_drift);
      // Each reading adds the kernel around its bin (a reading's score is the same as the
      // kernel's at its distance from every candidate: the discretised biweight, summed).
      std::fill(scores_.begin(), scores_.end(), 0.0);
      const auto [first, second] = readings_.segments(0, readings_.size());
      for (const auto& part : {first, second})
        for (const Reading& r : part) {
          const double q = wrap_pi(r.azimuth - b * (r.t - t));
          const int bin = std::clamp(static_cast<int>((q + kPi) * inv_w), 0, bins - 1);
          double* at = sc + bin;  // the kernel's centre lands at bin + m
          for (int d = 0; d < taps; ++d) at[d] += r.weight * kernel_[static_cast<std::size_t>(d)];
        }
      // Fold the margins: index i + m holds bin i; below m and from bins + m they wrap around.
      for (int i = 0; i < m; ++i) {
        sc[i + bins] += sc[i];
        sc[i + m] += sc[i + bins + m];
      }
      for (int i = 0; i < bins; ++i) {
        if (sc[i + m] > best) {
          best = sc[i + m];
          a_ = -kPi + (i + 0.5) * w;
          b_ = b;
        }
      }
    }
  }
}

// Iteratively reweighted least squares of residual = a + b (t_k - t) about the current (a_, b_),
// biweight weights at the scale k x 1.4826 x MAD of the residuals, times each reading's spread
// weight (the MAD itself counts every reading alike: the scale is the scatter's, not a vote).
void RobustNorth::refit(double t, int iterations) {
  const std::size_t n = readings_.size();
  dt_.resize(n);
  r_.resize(n);
  abs_r_.resize(n);
  weight_.resize(n);
  {
    std::size_t k = 0;
    const auto [first, second] = readings_.segments(0, n);
    for (const auto& part : {first, second})
      for (const Reading& rd : part) {
        dt_[k] = rd.t - t;
        weight_[k] = rd.weight;
        r_[k] = wrap_pi(rd.azimuth - a_ - b_ * dt_[k]);
        abs_r_[k] = std::abs(r_[k]);
        ++k;
      }
  }
  const double robust_sd = 1.4826 * median_abs(n);
  sigma_ = std::max(robust_sd, s_.sigma_floor_deg * kDeg);
  scale_ = std::clamp(s_.tukey_k * robust_sd, s_.min_scale_deg * kDeg, s_.max_scale_deg * kDeg);
  const double inv_c2 = 1.0 / (scale_ * scale_);
  const bool fit_drift = static_cast<int>(n) >= s_.min_drift_readings;
  for (int it = 0; it < iterations; ++it) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, sr = 0.0, srt = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = r_[k], dt = dt_[k];
      const double v = std::max(0.0, 1.0 - r * r * inv_c2);  // biweight: (1 - u^2)^2, |u| < 1
      const double wt = v * v * weight_[k];
      s0 += wt;
      s1 += wt * dt;
      s2 += wt * dt * dt;
      sr += wt * r;
      srt += wt * r * dt;
    }
    if (!(s0 > 0.0)) break;
    double da = sr / s0, db = 0.0;
    const double det = s0 * s2 - s1 * s1;
    if (fit_drift && det > 1e-9 * s0 * s0) {
      da = (s2 * sr - s1 * srt) / det;
      db = std::clamp(b_ + (s0 * srt - s1 * sr) / det, -s_.max_drift, s_.max_drift) - b_;
    }
    a_ = wrap_pi(a_ + da);
    b_ += db;
    // The residuals move with the line (small steps: no wrapping).
    if (it + 1 < iterations)
      for (std::size_t k = 0; k < n; ++k) r_[k] -= da + db * dt_[k];
  }
}

// The median of abs_r_[0, n): counted in bins of kMedianBin up to kMedianBins bins and read
// within its bin (to a fraction of a bin: far below what the scale resolves), which costs a
// third of a selection (nth_element's data-dependent branches were a tenth of the pipeline's
// time spent here); beyond the bins, the selection.
double RobustNorth::median_abs(std::size_t n) {
  if (n == 0) return 0.0;
  constexpr double kBin = kMedianBinDeg * kDeg, kInvBin = 1.0 / kBin;
  median_counts_.fill(0);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = abs_r_[k] * kInvBin;
    const int bin = x < kMedianBins ? static_cast<int>(x) : kMedianBins;
    ++median_counts_[static_cast<std::size_t>(bin)];
  }
  // The lower median (element n / 2 of the sorted values, as nth_element picks it).
  const std::size_t want = n / 2;
  std::size_t below = 0;
  for (int b = 0; b < kMedianBins; ++b) {
    const std::size_t c = median_counts_[static_cast<std::size_t>(b)];
    if (below + c > want)
      return (b + (static_cast<double>(want - below) + 0.5) / static_cast<double>(c)) * kBin;
    below += c;
  }
  auto mid = abs_r_.begin() + static_cast<std::ptrdiff_t>(want);
  std::nth_element(abs_r_.begin(), mid, abs_r_.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

std::optional<double> RobustNorth::azimuth(double t) const {
  if (!have_fit_) return std::nullopt;
  return wrap_pi(a_ + b_ * (t - t_fit_));
}

double RobustNorth::sigma() const noexcept { return sigma_; }

}  // namespace walkcompass
