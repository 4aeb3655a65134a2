// walkcompass — spherical-harmonic evaluation of a main-field model (WMM technical report:
// geodetic conversion, Legendre functions, field sums and rotation).
#include "walkcompass/geomag/magnetic_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

namespace walkcompass::geomag {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

std::size_t index_of(int n, int m) {
  return static_cast<std::size_t>(n * (n + 1) / 2 + m);
}

std::string term_name(int n, int m) {
  return "(n=" + std::to_string(n) + ", m=" + std::to_string(m) + ")";
}

// Geodetic (WGS-84) -> geocentric spherical coordinates.
struct Geocentric {
  double sin_phi, cos_phi;  // geodetic latitude phi
  double r;                 // km, geocentric radius
  // Geocentric latitude phi': x = sin(phi') = cos(theta), s = cos(phi') = sin(theta), with
  // theta the geocentric colatitude.
  double x, s;
};

Geocentric geocentric(double latitude_deg, double altitude_km, double a_km, double f) {
  const double phi = latitude_deg * deg;
  const double sin_phi = std::sin(phi);
  // cos(pi/2) is 6e-17, not 0: make the poles exact so that the pole limit below applies.
  const double cos_phi = std::abs(latitude_deg) == 90.0 ? 0.0 : std::cos(phi);
  const double e2 = f * (2.0 - f);
  const double rc = a_km / std::sqrt(1.0 - e2 * sin_phi * sin_phi);
  const double p = (rc + altitude_km) * cos_phi;
  const double z = (rc * (1.0 - e2) + altitude_km) * sin_phi;
  const double r = std::hypot(p, z);
  return {sin_phi, cos_phi, r, z / r, p / r};
}

// Schmidt semi-normalised associated Legendre functions P(n,m)(cos theta), their derivative
// dP/dtheta and, for m >= 1, Q(n,m) = P(n,m) / sin(theta). P(n,m) carries a factor
// sin(theta)^m, so Q is a polynomial: the same recursion gives it without dividing, which is
// finite at the poles (where only Q(n,1) is non-zero). That is the WMM's pole treatment
// (MAG_SummationSpecial in the WMM software), here valid at every latitude.
struct Legendre {
  std::vector<double> pnm, dpnm, qnm;  // at index_of(n, m)
};

Legendre legendre(int big_n, double x, double s) {
  const std::size_t count = index_of(big_n, big_n) + 1;
  Legendre l{std::vector<double>(count, 0.0), std::vector<double>(count, 0.0),
             std::vector<double>(count, 0.0)};
  auto& pnm = l.pnm;
  auto& dpnm = l.dpnm;
  auto& qnm = l.qnm;
  pnm[0] = 1.0;
  for (int n = 1; n <= big_n; ++n) {
    const std::size_t nn = index_of(n, n);
    if (n == 1) {
      pnm[nn] = s;
      dpnm[nn] = x;
      qnm[nn] = 1.0;
    } else {
      const std::size_t pp = index_of(n - 1, n - 1);
      const double k = std::sqrt((2.0 * n - 1.0) / (2.0 * n));
      pnm[nn] = k * s * pnm[pp];
      dpnm[nn] = k * (x * pnm[pp] + s * dpnm[pp]);
      qnm[nn] = k * s * qnm[pp];
    }
    for (int m = 0; m < n; ++m) {
      const double root = std::sqrt(static_cast<double>(n * n - m * m));
      const double a = (2.0 * n - 1.0) / root;
      const std::size_t i = index_of(n, m);
      const std::size_t i1 = index_of(n - 1, m);
      pnm[i] = a * x * pnm[i1];
      dpnm[i] = a * (x * dpnm[i1] - s * pnm[i1]);
      qnm[i] = a * x * qnm[i1];
      if (n - 2 >= m) {
        const double b = std::sqrt(static_cast<double>((n - 1) * (n - 1) - m * m)) / root;
        const std::size_t i2 = index_of(n - 2, m);
        pnm[i] -= b * pnm[i2];
        dpnm[i] -= b * dpnm[i2];
        qnm[i] -= b * qnm[i2];
      }
    }
  }
  return l;
}

// Field in geocentric spherical components (nT): X' north, Y' east, Z' toward the centre; the
// same sums with g_dot, h_dot give the secular variation (nT/year).
struct SphericalField {
  double xs = 0.0, ys = 0.0, zs = 0.0;
  double xs_dot = 0.0, ys_dot = 0.0, zs_dot = 0.0;
};

// `t`: years since the epoch; `lambda`: rad, longitude; `ratio`: reference radius / r.
SphericalField spherical_field(const std::vector<GaussTerm>& terms, const Legendre& l, int big_n,
                               double t, double lambda, double ratio) {
  SphericalField f;
  double radial = ratio * ratio;  // (a/r)^(n+2)
  for (int n = 1; n <= big_n; ++n) {
    radial *= ratio;
    for (int m = 0; m <= n; ++m) {
      const std::size_t i = index_of(n, m);
      const GaussTerm& c = terms[i - 1];
      const double cm = std::cos(m * lambda);
      const double sm = std::sin(m * lambda);
      const double g = c.g_nt + t * c.g_dot_nt_per_year;
      const double h = c.h_nt + t * c.h_dot_nt_per_year;
      const double in_phase = g * cm + h * sm;
      const double quadrature = g * sm - h * cm;
      const double in_phase_dot = c.g_dot_nt_per_year * cm + c.h_dot_nt_per_year * sm;
      const double quadrature_dot = c.g_dot_nt_per_year * sm - c.h_dot_nt_per_year * cm;
      // X' = -sum (a/r)^(n+2) (g cos + h sin) dP/dphi' and dP/dphi' = -dP/dtheta.
      f.xs += radial * in_phase * l.dpnm[i];
      f.xs_dot += radial * in_phase_dot * l.dpnm[i];
      if (m > 0) {
        f.ys += radial * m * quadrature * l.qnm[i];
        f.ys_dot += radial * m * quadrature_dot * l.qnm[i];
      }
      f.zs -= (n + 1) * radial * in_phase * l.pnm[i];
      f.zs_dot -= (n + 1) * radial * in_phase_dot * l.pnm[i];
    }
  }
  return f;
}

// Rotates to the geodetic frame by psi = phi' - phi.
MagneticField to_geodetic(const SphericalField& sf, const Geocentric& g) {
  const double sin_psi = g.x * g.cos_phi - g.s * g.sin_phi;
  const double cos_psi = g.s * g.cos_phi + g.x * g.sin_phi;
  MagneticField f;
  f.north_nt = sf.xs * cos_psi - sf.zs * sin_psi;
  f.east_nt = sf.ys;
  f.down_nt = sf.xs * sin_psi + sf.zs * cos_psi;
  f.north_nt_per_year = sf.xs_dot * cos_psi - sf.zs_dot * sin_psi;
  f.east_nt_per_year = sf.ys_dot;
  f.down_nt_per_year = sf.xs_dot * sin_psi + sf.zs_dot * cos_psi;
  f.horizontal_nt = std::hypot(f.north_nt, f.east_nt);
  f.total_nt = std::hypot(f.horizontal_nt, f.down_nt);
  f.inclination_deg = std::atan2(f.down_nt, f.horizontal_nt) / deg;
  f.declination_deg = std::atan2(f.east_nt, f.north_nt) / deg;
  return f;
}

}  // namespace

MagneticModel::MagneticModel(std::string name, double epoch_year, std::string release_date,
                             std::span<const GaussTerm> terms, double valid_years)
    : name_(std::move(name)),
      release_date_(std::move(release_date)),
      epoch_year_(epoch_year),
      valid_years_(valid_years) {
  if (!std::isfinite(epoch_year) || !std::isfinite(valid_years) || valid_years < 0.0) {
    throw std::invalid_argument("magnetic model: epoch and validity must be finite");
  }
  if (terms.empty()) throw std::invalid_argument("magnetic model: no Gauss coefficients");
  for (const GaussTerm& t : terms) {
    if (t.n < 1 || t.m < 0 || t.m > t.n) {
      throw std::invalid_argument("magnetic model: term " + term_name(t.n, t.m) +
                                  " out of range (1 <= n, 0 <= m <= n)");
    }
    if (!std::isfinite(t.g_nt) || !std::isfinite(t.h_nt) || !std::isfinite(t.g_dot_nt_per_year) ||
        !std::isfinite(t.h_dot_nt_per_year)) {
      throw std::invalid_argument("magnetic model: term " + term_name(t.n, t.m) + " not finite");
    }
    max_degree_ = std::max(max_degree_, t.n);
  }
  // Index 0 (n=0, m=0: the monopole) is unused; term (n, m) sits at n(n+1)/2 + m.
  const std::size_t count = index_of(max_degree_, max_degree_) + 1;
  std::vector<GaussTerm> slots(count);
  std::vector<bool> seen(count, false);
  for (const GaussTerm& t : terms) {
    const std::size_t i = index_of(t.n, t.m);
    if (seen[i]) {
      throw std::invalid_argument("magnetic model: term " + term_name(t.n, t.m) + " given twice");
    }
    seen[i] = true;
    slots[i] = t;
  }
  for (int n = 1; n <= max_degree_; ++n) {
    for (int m = 0; m <= n; ++m) {
      if (!seen[index_of(n, m)]) {
        throw std::invalid_argument("magnetic model: term " + term_name(n, m) + " missing (degree " +
                                    std::to_string(max_degree_) + " needs every n, m)");
      }
    }
  }
  terms_.assign(slots.begin() + 1, slots.end());
}

MagneticField MagneticModel::field(double latitude_deg, double longitude_deg, double altitude_km,
                                   double year) const {
  if (!std::isfinite(latitude_deg) || !std::isfinite(longitude_deg) ||
      !std::isfinite(altitude_km) || !std::isfinite(year)) {
    throw std::invalid_argument("magnetic model: latitude, longitude, altitude and year must be finite");
  }
  if (latitude_deg < -90.0 || latitude_deg > 90.0) {
    throw std::invalid_argument("magnetic model: latitude " + std::to_string(latitude_deg) +
                                " deg outside -90..90");
  }
  const Geocentric g = geocentric(latitude_deg, altitude_km, wgs84_a_km, wgs84_f);
  const Legendre l = legendre(max_degree_, g.x, g.s);
  const SphericalField f = spherical_field(terms_, l, max_degree_, year - epoch_year_,
                                           longitude_deg * deg, reference_radius_km / g.r);
  return to_geodetic(f, g);
}

}  // namespace walkcompass::geomag
