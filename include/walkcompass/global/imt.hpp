// walkcompass — Iterative Magnetic Triangulation (IMT, paper section 4.3 and Algorithm 1): the
// core that turns one triplet of low-passed magnetometer vectors, with the phone's positions when
// they were read, into an estimate of the azimuth of magnetic north.
//
// Model (the paper's heuristic): a reading R_k is the Earth's field G plus an interference vector
// I_k = R_k - G that points along the line between the phone (at p_k) and one far interferer, so
// the three lines {p_k + s I_k} meet at the interferer. G has a known dip and (roughly) known
// magnitude but an unknown azimuth theta; for each candidate theta the lines are intersected
// pairwise (closest points of skew lines), and the candidate whose three intersections are the
// tightest cluster wins.
//
// Frame: the levelled frame of the attitude filter (z up); azimuths are atan2(x, y), i.e.
// clockwise from +y seen from above, in radians. Positions in metres, fields in microtesla.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::imt {

struct ImtSettings {
  /// deg, candidate azimuth spacing (1 deg or finer); the IMT source's imt_step_deg
  double step_deg = GlobalDirectionSettings{}.imt_step_deg;
  int refine_divisions = 20;      ///< each local minimum is refined to step_deg / this
  double field_ut = 48.0;         ///< µT, starting magnitude of G (WMM total intensity)
  double dip_deg = 60.0;          ///< deg, inclination of G (positive down), from the WMM
  // Vector selection (step 1):
  double min_pair_angle_deg = 0.2;    ///< deg, every pair of the triplet at least this far apart
  double max_sway_spread_ut = 1.5;    ///< µT, spread (max - min) of R_k . sway axis
  double max_magnitude_spread_ut = 1.5;  ///< µT, spread of |R_k|
  double min_baseline_m = 0.2;        ///< m, the positions must span at least this
  // Magnitude refinement (step 3):
  /// The locus of the intersections (their centroid as theta sweeps 0..360 deg) is IRREGULAR
  /// when a pair of lines is (near) parallel at some theta (no intersection: |d1 x d2| below
  /// `parallel_sine` times |d1||d2|), or when more than `max_jump_share` of the steps of the
  /// locus between consecutive candidates are longer than `jump_factor` times the median step
  /// (the curve jumps about instead of tracing a closed ellipse-like loop). A far interferer
  /// makes the locus move fast near the true azimuth even at the right magnitude (a few jumps):
  /// hence a share, not a single jump.
  double parallel_sine = 1e-4;
  double jump_factor = 12.0;
  double max_jump_share = 0.05;
  double shrink = 0.9;            ///< factor applied to the magnitude when the locus is irregular
  double min_field_fraction = 0.5;  ///< stop (no fix) below this fraction of field_ut
  // Picking (step 4): candidates within this relative margin of the tightest are ties, and the
  // one nearest the compass wins.
  double tie_margin = 0.05;
};

/// One reading of a triplet.
struct ImtSample {
  double t = 0.0;          ///< s
  Vec3 field = Vec3::Zero();     ///< µT, low-passed, levelled frame
  Vec3 position = Vec3::Zero();  ///< m, levelled frame
};

struct ImtFix {
  double azimuth = 0.0;        ///< rad, azimuth of magnetic north (levelled frame)
  double tightness = 0.0;      ///< m, sum of pairwise distances of the intersections there
  double field_ut = 0.0;       ///< µT, magnitude of G used (after refinement)
  int refinements = 0;         ///< how often the magnitude was reduced
  /// [0, 1]: 1 - tightness at the minimum / median tightness over theta, times 1/(1 + number of
  /// other local minima within 2x of the best that lie more than 20 deg away).
  double confidence = 0.0;
};

/// Step 1: may the triplet be used? `sway_axis`: horizontal unit perpendicular to walking.
[[nodiscard]] bool triplet_qualifies(const std::array<ImtSample, 3>& s, const Vec3& sway_axis,
                                     const ImtSettings& settings);

/// The three pairwise intersections (midpoints of the closest-approach segments) of the lines
/// p_k + s d_k; empty when a pair is (near) parallel.
[[nodiscard]] std::optional<std::array<Vec3, 3>> pairwise_intersections(
    const std::array<Vec3, 3>& p, const std::array<Vec3, 3>& d, double parallel_sine = 1e-4);

/// Sum of the three pairwise distances of the points.
[[nodiscard]] double tightness(const std::array<Vec3, 3>& points);

/// The irregularity rule of ImtSettings, on a locus sampled at consecutive candidates (closed
/// curve: the last point connects to the first); `defined[i]` false = no intersection there.
[[nodiscard]] bool locus_irregular(const std::vector<Vec3>& locus, const std::vector<char>& defined,
                                   double jump_factor, double max_jump_share = 0.0);

/// The Earth-field candidate: magnitude, dip, azimuth (rad) in the levelled frame (z up).
[[nodiscard]] Vec3 earth_vector(double field_ut, double dip_deg, double azimuth);

/// Steps 2-4 on one qualifying triplet. `compass_azimuth` (rad) breaks ties. Empty when the
/// magnitude fell below min_field_fraction without a regular locus.
[[nodiscard]] std::optional<ImtFix> solve(const std::array<ImtSample, 3>& s, double compass_azimuth,
                                          const ImtSettings& settings);

}  // namespace walkcompass::imt
