#include "walkcompass/local/local_direction.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include "util/fast_math.hpp"

namespace walkcompass {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Sample weights: the time each sample stands for (robust to jitter and uneven rates).
double sample_weight(std::span<const LevelledSample> s, std::size_t i) {
  const double prev = i > 0 ? s[i].t - s[i - 1].t : 0.0;
  const double next = i + 1 < s.size() ? s[i + 1].t - s[i].t : prev;
  const double w = 0.5 * ((i > 0 ? prev : next) + next);
  return std::min(w, 0.1);  // a gap inside the window must not dominate
}

}  // namespace

std::optional<Vec3> principal_axis(const StepWindow& w) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < w.samples.size(); ++i) {
    const double dw = sample_weight(w.samples, i);
    mean += dw * w.accel(i).head<2>();
    total += dw;
  }
  if (total <= 0.0) return std::nullopt;
  mean /= total;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < w.samples.size(); ++i) {
    const Eigen::Vector2d h = w.accel(i).head<2>() - mean;
    cov += sample_weight(w.samples, i) * h * h.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  if (es.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector2d axis = es.eigenvectors().col(1);  // largest eigenvalue last
  return Vec3(axis.x(), axis.y(), 0.0);
}

namespace {

// The matched filter of hwa_step_direction for N profiles in one pass over the window: the phase,
// the sample weight and the interpolation position are shared (the pocket rule matches two
// profiles per step; per-step work is a large share of the pipeline, docs/research/speed.md).
template <std::size_t N>
std::array<std::optional<StepDirection>, N> hwa_step_directions(
    const StepWindow& w, const std::array<const ForwardTemplate*, N>& profiles) {
  std::array<std::optional<StepDirection>, N> out;
  if (w.period <= 0.0 || w.samples.size() < 8) return out;
  // The filter is linear in the acceleration: the window's pending levelling (a' = R a + o) is
  // applied to the sums, sum w f a' = R (sum w f a) + o sum w f, instead of to every sample.
  // Summed per step (phase [-1, 0) and [0, 1)): the stride's two steps are compared below.
  struct Sums {
    Vec3 wfa = Vec3::Zero();  // sum w f a
    double wf = 0.0;          // sum w f
  };
  std::array<std::array<Sums, 2>, N> sums{};
  std::array<double, N> norm{};
  const double per_period = 1.0 / w.period;
  const auto phase_of = [&](const LevelledSample& s) { return (s.t - w.t) * per_period; };
  // The stride, phase [-1, 1), and its two steps: contiguous runs of the time-sorted window
  // (phase is monotone in t).
  const auto before = [&](double phase) {
    return [&, phase](const LevelledSample& s) { return phase_of(s) < phase; };
  };
  const auto begin = w.samples.begin();
  const auto first = std::partition_point(begin, w.samples.end(), before(-1.0));
  const auto strike = std::partition_point(first, w.samples.end(), before(0.0));
  const auto last = std::partition_point(strike, w.samples.end(), before(1.0));
  const auto accumulate = [&](auto from, auto to, std::size_t step) {
    for (auto i = static_cast<std::size_t>(from - begin); i < static_cast<std::size_t>(to - begin);
         ++i) {
      const auto& s = w.samples[i];
      const ForwardTemplate::Position at = ForwardTemplate::locate(phase_of(s));
      const double dw = sample_weight(w.samples, i);
      for (std::size_t k = 0; k < N; ++k) {
        const double f = profiles[k]->at(at);
        const double wf = dw * f;
        sums[k][step].wfa += wf * s.accel;
        sums[k][step].wf += wf;
        norm[k] += wf * f;
      }
    }
  };
  accumulate(first, strike, 0);
  accumulate(strike, last, 1);
  // Per profile: the stride's first step, its second, the whole stride (horizontal).
  std::array<std::array<Eigen::Vector2d, 2>, N> steps;
  std::array<Eigen::Vector2d, N> d;
  for (std::size_t k = 0; k < N; ++k) {
    for (std::size_t h = 0; h < 2; ++h) {
      Vec3 v = sums[k][h].wfa;
      if (w.levelling != nullptr) v = w.levelling->rotation * v + sums[k][h].wf * w.levelling->offset;
      steps[k][h] = v.template head<2>();
    }
    d[k] = steps[k][0] + steps[k][1];
  }
  for (std::size_t k = 0; k < N; ++k) {
    if (norm[k] <= 0.0 || d[k].norm() <= 0.0) continue;
    // Least-squares amplitude of the profile along the found direction, m/s^2.
    StepDirection r;
    r.strength = d[k].norm() / norm[k];
    r.world = Vec3(d[k].x(), d[k].y(), 0.0).normalized();
    // The profile repeats at every step (each heel strike anchors one: paper section 4.1), so
    // the stride's two steps should point the same way.
    // (Compared with each other rather than with their sum, which lets more strides whose steps
    // pull apart pass: docs/research/constants-local.md.)
    const Eigen::Vector2d& a = steps[k][0];
    const Eigen::Vector2d& b = steps[k][1];
    if (a.norm() > 0.0 && b.norm() > 0.0) r.step_agreement = a.dot(b) / (a.norm() * b.norm());
    out[k] = r;
  }
  return out;
}

}  // namespace

std::optional<StepDirection> hwa_step_direction(const StepWindow& w,
                                                const ForwardTemplate& profile) {
  return hwa_step_directions<1>(w, {&profile})[0];
}

namespace {

// sum_i w_i a_h(t_i) a_up(t_i + lag): the vertical signal is read by linear interpolation.
struct VerticalCovariance {
  Eigen::Vector2d d;      // m^2/s^4, the horizontal acceleration's covariance with the lagged vertical
  double vertical = 0.0;  // m^2/s^4, the vertical's own covariance with itself lagged (the same lag)
  // m^2/s^4, the stride-frequency part of d (kStrideHarmonic only): both signals projected on
  // the stride's first harmonic (one cycle over phase [-1, 1)), the step-frequency and higher
  // parts left out.
  Eigen::Vector2d stride_part = Eigen::Vector2d::Zero();
};
template <bool kStrideHarmonic = false>
std::optional<VerticalCovariance> vertical_covariance(const StepWindow& w, double lag) {
  // Covariance (means removed) over exactly one stride of base samples, phase [-1, 1): the
  // lagged vertical samples may lie outside it, so the window carries margins (StepWindow).
  const auto& smp = w.samples;
  if (w.period <= 0.0 || smp.size() < 8) return std::nullopt;
  const double shift = lag * w.period;
  Eigen::Vector2d sum_hu = Eigen::Vector2d::Zero(), sum_h = Eigen::Vector2d::Zero();
  double sum_u = 0.0, sum_vu = 0.0, sum_v = 0.0, total = 0.0;
  // Stride harmonic: sum w x cos(pi phase), sum w x sin(pi phase), and of the basis alone.
  Eigen::Vector2d h_cos = Eigen::Vector2d::Zero(), h_sin = Eigen::Vector2d::Zero();
  double u_cos = 0.0, u_sin = 0.0, b_cos = 0.0, b_sin = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < smp.size(); ++i) {
    const double phase = (smp[i].t - w.t) / w.period;
    if (phase < -1.0 || phase >= 1.0) continue;
    const double tj = smp[i].t + shift;
    while (j + 1 < smp.size() && smp[j + 1].t <= tj) ++j;
    if (j + 1 >= smp.size() || smp[j].t > tj) continue;
    const double span = smp[j + 1].t - smp[j].t;
    const double a = span > 0.0 ? (tj - smp[j].t) / span : 0.0;
    // (The levelling is affine: level the interpolated sample once rather than both ends.)
    const double up = w.levelled((1.0 - a) * smp[j].accel + a * smp[j + 1].accel).z();
    const double dw = sample_weight(smp, i);
    const Vec3 here = w.accel(i);
    const Eigen::Vector2d h = here.head<2>();
    sum_hu += dw * up * h;
    sum_h += dw * h;
    sum_u += dw * up;
    sum_vu += dw * here.z() * up;
    sum_v += dw * here.z();
    total += dw;
    if constexpr (kStrideHarmonic) {
      const double c = std::cos(kPi * phase), s = std::sin(kPi * phase);
      h_cos += dw * c * h;
      h_sin += dw * s * h;
      u_cos += dw * c * up;
      u_sin += dw * s * up;
      b_cos += dw * c;
      b_sin += dw * s;
    }
  }
  if (total <= 0.0) return std::nullopt;
  VerticalCovariance c;
  c.d = sum_hu / total - (sum_h / total) * (sum_u / total);
  c.vertical = sum_vu / total - (sum_v / total) * (sum_u / total);
  if (c.d.norm() <= 0.0) return std::nullopt;
  if constexpr (kStrideHarmonic) {
    // Means removed; the product of two first-harmonic parts averages to (cos cos + sin sin) / 2
    // of their amplitudes, each amplitude 2 x the mean of x times the basis.
    const Eigen::Vector2d hm = sum_h / total;
    const double um = sum_u / total;
    const Eigen::Vector2d hc = 2.0 * (h_cos - b_cos * hm) / total, hs = 2.0 * (h_sin - b_sin * hm) / total;
    const double uc = 2.0 * (u_cos - b_cos * um) / total, us = 2.0 * (u_sin - b_sin * um) / total;
    c.stride_part = 0.5 * (uc * hc + us * hs);
  }
  return c;
}

// A tilt error e (rad) of the levelled frame's vertical lets e x the vertical signal into the
// horizontal plane, which moves d by e x the vertical's lagged covariance with itself: the
// direction turns by up to that over |d| per radian of tilt.
double tilt_sensitivity(const VerticalCovariance& c) { return std::abs(c.vertical) / c.d.norm(); }

}  // namespace

std::optional<StepDirection> covariance_step_direction(const StepWindow& w, double lag) {
  const auto c = vertical_covariance(w, lag);
  if (!c) return std::nullopt;
  StepDirection out;
  out.world = Vec3(c->d.x(), c->d.y(), 0.0).normalized();
  out.strength = c->d.norm();
  out.tilt_sensitivity = tilt_sensitivity(*c);
  return out;
}

std::optional<StepDirection> axis_sign_step_direction(const StepWindow& w, double lag,
                                                      double step_part_weight) {
  auto axis = principal_axis(w);
  const bool whole = step_part_weight >= 1.0;
  const auto cov = whole ? vertical_covariance(w, lag) : vertical_covariance<true>(w, lag);
  if (!axis || !cov) return std::nullopt;
  StepDirection out;
  // stride part + weight x (whole - stride part): the whole covariance at weight 1.
  const Eigen::Vector2d d =
      whole ? cov->d : Eigen::Vector2d(cov->stride_part + step_part_weight * (cov->d - cov->stride_part));
  const double c = d.dot(axis->head<2>());
  const double c_whole = cov->d.dot(axis->head<2>());
  out.world = c >= 0.0 ? *axis : -*axis;
  // The size of the forward signal is the whole covariance's at any weight: the weight chooses
  // the sign only (the weak-stride test compares this with the walk's recent strides).
  out.strength = std::abs(c_whole);
  out.whole_agrees = (c_whole >= 0.0) == (c >= 0.0);
  if (!whole) out.sign_part = Vec3(d.x(), d.y(), 0.0);
  return out;
}

std::optional<StepDirection> paper_step_direction(const StepWindow& w,
                                                  const LocalDirectionSettings& s,
                                                  const std::optional<Vec3>& previous) {
  auto axis = principal_axis(w);
  if (!axis) return std::nullopt;
  if (previous && axis->dot(*previous) < 0.0) *axis = -*axis;
  // Forward acceleration, low-passed (one-pole, forward in time) as the paper's segment filter.
  const auto& smp = w.samples;
  std::vector<double> fwd(smp.size());
  double y = 0.0;
  for (std::size_t i = 0; i < smp.size(); ++i) {
    const double x = w.accel(i).head<2>().dot(axis->head<2>());
    if (i == 0) {
      y = x;
    } else {
      const double dt = smp[i].t - smp[i - 1].t;
      const double a = detail::one_minus_exp_neg(2.0 * 3.14159265358979 * s.segment_lowpass_hz * dt);
      y += a * (x - y);
    }
    fwd[i] = y;
  }
  // Look back from the heel strike to the last change of sign from positive to negative: t_i.
  std::ptrdiff_t k = -1;
  for (std::size_t i = 0; i < smp.size(); ++i)
    if (smp[i].t <= w.t) k = static_cast<std::ptrdiff_t>(i);
  if (k < 1) return std::nullopt;
  std::ptrdiff_t start = -1;
  for (std::ptrdiff_t i = k; i >= 1; --i) {
    if (smp[static_cast<std::size_t>(i)].t < w.t - w.period) break;
    if (fwd[static_cast<std::size_t>(i - 1)] > 0.0 && fwd[static_cast<std::size_t>(i)] <= 0.0) {
      start = i;
      break;
    }
  }
  if (start < 0) return std::nullopt;
  // t_x: maximum deceleration in [t_i, t_j].
  std::size_t ix = static_cast<std::size_t>(start);
  for (auto i = static_cast<std::size_t>(start); i <= static_cast<std::size_t>(k); ++i)
    if (fwd[i] < fwd[ix]) ix = i;
  const double tx = smp[ix].t;
  // Average the horizontal acceleration over a short window around t_x, reverse the sign.
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < smp.size(); ++i) {
    if (std::abs(smp[i].t - tx) > s.paper_half_window) continue;
    const double dw = sample_weight(smp, i);
    sum += dw * w.accel(i).head<2>();
    total += dw;
  }
  if (total <= 0.0 || sum.norm() <= 0.0) return std::nullopt;
  StepDirection out;
  out.world = -Vec3(sum.x(), sum.y(), 0.0).normalized();
  out.strength = sum.norm() / total;
  return out;
}

std::optional<StepDirection> hwa_rule_step_direction(const StepWindow& w, Placement placement,
                                                     const LocalDirectionSettings& s) {
  const PlacementRule& rule = s.rule_for(placement);
  switch (rule.rule) {
    case StepRule::template_match:
      return hwa_step_direction(w, builtin_forward_template(placement));
    case StepRule::vertical_covariance:
      return covariance_step_direction(w, rule.lag);
    case StepRule::axis_sign:
      return axis_sign_step_direction(w, rule.lag, rule.step_part_weight);
    case StepRule::best_of_pocket_templates: {
      // Front or back pocket: the profile that explains more of the forward signal.
      const auto [front, back] = hwa_step_directions<2>(
          w, {&builtin_forward_template(Placement::pocket), &builtin_back_pocket_template()});
      return (back && (!front || back->strength > front->strength)) ? back : front;
    }
  }
  return std::nullopt;
}

}  // namespace walkcompass
