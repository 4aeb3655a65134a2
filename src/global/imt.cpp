// walkcompass — Iterative Magnetic Triangulation core (see imt.hpp).
#include "walkcompass/global/imt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "util/fast_math.hpp"

namespace walkcompass::imt {
namespace {

using detail::wrap_pi;

constexpr double kDeg = std::numbers::pi / 180.0;

struct Sweep {
  std::vector<double> tight;
  std::vector<char> defined;
  std::vector<Vec3> locus;
};

// Tightness at one candidate azimuth (infinity when a pair of lines is parallel).
double tightness_at(const std::array<ImtSample, 3>& s, double field_ut, double theta,
                    const ImtSettings& st) {
  const std::array<Vec3, 3> p = {s[0].position, s[1].position, s[2].position};
  const Vec3 g = earth_vector(field_ut, st.dip_deg, theta);
  const std::array<Vec3, 3> d = {s[0].field - g, s[1].field - g, s[2].field - g};
  const auto pts = pairwise_intersections(p, d, st.parallel_sine);
  return pts ? tightness(*pts) : std::numeric_limits<double>::infinity();
}

Sweep sweep(const std::array<ImtSample, 3>& s, double field_ut, const ImtSettings& st) {
  const int n = std::max(4, static_cast<int>(std::lround(360.0 / std::max(st.step_deg, 1e-3))));
  Sweep w;
  w.tight.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  w.defined.assign(static_cast<std::size_t>(n), 0);
  w.locus.assign(static_cast<std::size_t>(n), Vec3::Zero());
  const std::array<Vec3, 3> p = {s[0].position, s[1].position, s[2].position};
  for (int i = 0; i < n; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / n;
    const Vec3 g = earth_vector(field_ut, st.dip_deg, theta);
    const std::array<Vec3, 3> d = {s[0].field - g, s[1].field - g, s[2].field - g};
    const auto pts = pairwise_intersections(p, d, st.parallel_sine);
    if (!pts) continue;
    const auto k = static_cast<std::size_t>(i);
    w.defined[k] = 1;
    w.tight[k] = tightness(*pts);
    w.locus[k] = ((*pts)[0] + (*pts)[1] + (*pts)[2]) / 3.0;
  }
  return w;
}

}  // namespace

Vec3 earth_vector(double field_ut, double dip_deg, double azimuth) {
  const double dip = dip_deg * kDeg;
  const double h = field_ut * std::cos(dip);
  return {h * std::sin(azimuth), h * std::cos(azimuth), -field_ut * std::sin(dip)};
}

bool triplet_qualifies(const std::array<ImtSample, 3>& s, const Vec3& sway_axis,
                       const ImtSettings& st) {
  const double min_cos = std::cos(st.min_pair_angle_deg * kDeg);
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const double na = s[a].field.norm(), nb = s[b].field.norm();
      if (na < 1e-6 || nb < 1e-6) return false;
      if (s[a].field.dot(s[b].field) / (na * nb) > min_cos) return false;  // parallel
    }
  }
  double lo = 1e300, hi = -1e300, mlo = 1e300, mhi = -1e300;
  for (const auto& x : s) {
    const double v = x.field.dot(sway_axis);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    mlo = std::min(mlo, x.field.norm());
    mhi = std::max(mhi, x.field.norm());
  }
  if (hi - lo > st.max_sway_spread_ut) return false;
  if (mhi - mlo > st.max_magnitude_spread_ut) return false;
  double span = 0.0;
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) span = std::max(span, (s[a].position - s[b].position).norm());
  }
  return span >= st.min_baseline_m;
}

std::optional<std::array<Vec3, 3>> pairwise_intersections(const std::array<Vec3, 3>& p,
                                                          const std::array<Vec3, 3>& d,
                                                          double parallel_sine) {
  std::array<Vec3, 3> out;
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int k = 0; k < 3; ++k) {
    const Vec3& p1 = p[pairs[k][0]];
    const Vec3& p2 = p[pairs[k][1]];
    const Vec3& d1 = d[pairs[k][0]];
    const Vec3& d2 = d[pairs[k][1]];
    const Vec3 c = d1.cross(d2);
    const double nn = d1.norm() * d2.norm();
    if (nn < 1e-12 || c.norm() < parallel_sine * nn) return std::nullopt;
    // Closest points p1 + s d1, p2 + u d2.
    const Vec3 r = p2 - p1;
    const double cc = c.squaredNorm();
    const double s1 = r.cross(d2).dot(c) / cc;
    const double u2 = r.cross(d1).dot(c) / cc;
    out[static_cast<std::size_t>(k)] = 0.5 * ((p1 + s1 * d1) + (p2 + u2 * d2));
  }
  return out;
}

double tightness(const std::array<Vec3, 3>& q) {
  return (q[0] - q[1]).norm() + (q[0] - q[2]).norm() + (q[1] - q[2]).norm();
}

bool locus_irregular(const std::vector<Vec3>& locus, const std::vector<char>& defined,
                     double jump_factor, double max_jump_share) {
  const std::size_t n = locus.size();
  if (n < 4) return true;
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= defined.size() || defined[i] == 0) return true;
  }
  std::vector<double> steps(n);
  for (std::size_t i = 0; i < n; ++i) steps[i] = (locus[(i + 1) % n] - locus[i]).norm();
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
  const double med = sorted[n / 2];
  const double mx = *std::max_element(steps.begin(), steps.end());
  if (!std::isfinite(mx)) return true;
  if (med <= 0.0) return mx > 0.0;
  std::size_t jumps = 0;
  for (double x : steps) jumps += x > jump_factor * med ? 1 : 0;
  return static_cast<double>(jumps) > max_jump_share * static_cast<double>(n);
}

std::optional<ImtFix> solve(const std::array<ImtSample, 3>& s, double compass_azimuth,
                            const ImtSettings& st) {
  double field = st.field_ut;
  int refinements = 0;
  while (field >= st.min_field_fraction * st.field_ut) {
    const Sweep w = sweep(s, field, st);
    if (locus_irregular(w.locus, w.defined, st.jump_factor, st.max_jump_share)) {
      field *= st.shrink;  // reduce r_G exponentially (Algorithm 1)
      ++refinements;
      continue;
    }
    const std::size_t n = w.tight.size();
    if (!std::isfinite(*std::min_element(w.tight.begin(), w.tight.end()))) return std::nullopt;
    // Finer than the grid: each local minimum of the sweep is refined over +-1 candidate step
    // with `refine_divisions` sub-steps (the true minimum is sharp when the interferer is far).
    std::vector<double> theta_of(n);
    for (std::size_t i = 0; i < n; ++i) {
      theta_of[i] = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    }
    std::vector<double> refined = w.tight;
    const double step = 2.0 * std::numbers::pi / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double a = w.tight[(i + n - 1) % n], b = w.tight[i], c = w.tight[(i + 1) % n];
      if (!(b <= a && b <= c)) continue;
      for (int k = -st.refine_divisions; k <= st.refine_divisions; ++k) {
        const double th = theta_of[i] + step * k / st.refine_divisions;
        const double v = tightness_at(s, field, th, st);
        if (v < refined[i]) {
          refined[i] = v;
          theta_of[i] = th;
        }
      }
    }
    const double best = *std::min_element(refined.begin(), refined.end());
    // Ties: the candidate nearest the compass among those within tie_margin of the best.
    std::size_t pick = 0;
    double pick_dist = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      if (refined[i] > best * (1.0 + st.tie_margin) + 1e-12) continue;
      const double theta = theta_of[i];
      const double dd = std::abs(wrap_pi(theta - compass_azimuth));
      if (dd < pick_dist) {
        pick_dist = dd;
        pick = i;
      }
    }
    std::vector<double> sorted = w.tight;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
    const double med = sorted[n / 2];
    // Competing local minima (within 2x of the best, > 20 deg away).
    const double pick_theta = wrap_pi(theta_of[pick]) < 0.0 ? wrap_pi(theta_of[pick]) + 2.0 * std::numbers::pi
                                                              : wrap_pi(theta_of[pick]);
    int rivals = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = w.tight[(i + n - 1) % n], b = w.tight[i], c = w.tight[(i + 1) % n];
      if (!(b <= a && b <= c) || refined[i] > 2.0 * best) continue;
      const double theta = theta_of[i];
      if (std::abs(wrap_pi(theta - pick_theta)) > 20.0 * kDeg) ++rivals;
    }
    ImtFix f;
    f.azimuth = pick_theta;
    f.tightness = refined[pick];
    f.field_ut = field;
    f.refinements = refinements;
    f.confidence = (med > 0.0 ? std::clamp(1.0 - refined[pick] / med, 0.0, 1.0) : 0.0) /
                   (1.0 + rivals);
    return f;
  }
  return std::nullopt;
}

}  // namespace walkcompass::imt
