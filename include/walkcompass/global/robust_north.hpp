// walkcompass — north as the mode of the last minute of compass readings: a robust (Tukey
// biweight) fit of north's azimuth and drift in the levelled frame over a sliding window
// (beyond the paper; docs/research/north.md, "Robust window").
//
// Why: in the levelled frame north is a constant, or a slow ramp at the gyroscope's residual yaw
// bias. Indoors the compass is bent, by tens of degrees, wherever the walker passes steel (on the
// corpus's disturbed walks, by more than 15 deg much of the time). A recursive filter
// (complementary, tracking) averages those readings in, and its drift estimate carries the error
// on after the disturbance. A fit over a window instead finds where most readings agree, and a
// redescending loss gives the readings far from that agreement no weight at all. The loss's
// scale comes from the window itself (k x the MAD of the residuals), so that where the field is
// clean it rejects at ~10 deg, and where the disturbance is everywhere and oscillates with the
// walker's laps (the readings then have no clean mode, their mean is right) it widens toward a
// least-squares line, i.e. the mean.
//
// The streaming part: samples of the levelled field go in one at a time; every `bucket` seconds
// (on a fixed time grid) their mean becomes one reading; each reading refits by a few
// iteratively reweighted least-squares steps from the previous fit; every `search_interval`
// seconds a global search over azimuth and drift candidates looks for the mode anew (a
// histogram of residuals convolved with the biweight kernel), so that the fit cannot stay locked
// on a disturbance. Memory: a fixed ring of window / bucket readings.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "walkcompass/ring_buffer.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass {

struct RobustNorthSettings {
  double bucket = 1.0;            ///< s, levelled field averaged into one reading (fixed grid)
  double window = 60.0;           ///< s, readings the fit uses (fitted)
  // The search and the refits cost ~5% of the pipeline's instructions (docs/research/speed.md):
  // the next four were set for cost among settings that score alike.
  double search_interval = 20.0;  ///< s between global searches for the mode (0: every reading)
  double search_step_deg = 3.0;   ///< deg, azimuth grid (histogram bin) of the search
  double drift_step = 0.003;      ///< rad/s, spacing of the drift candidates of the search
  int drift_candidates = 1;       ///< candidates on each side of each centre (fit's, hint's, 0)
  double search_scale_deg = 30.0; ///< deg, biweight scale of the search (and of the first fit)
  /// The fit's biweight scale = tukey_k x 1.4826 x MAD of the residuals (4.685: 95% efficiency
  /// for Gaussian noise), clamped to [min_scale_deg, max_scale_deg].
  double tukey_k = 4.685;
  double min_scale_deg = 10.0;    ///< deg
  double max_scale_deg = 90.0;    ///< deg
  int iterations = 1;             ///< reweighted least-squares steps per reading (warm start)
  int search_iterations = 3;      ///< the same after a search (from the histogram's bin)
  /// Fewer readings than this: only the azimuth is fitted, the drift stays at its candidate
  /// (a line through a few seconds of readings is all slope noise).
  int min_drift_readings = 10;
  double max_drift = 0.2;         ///< rad/s, clamp of the fitted drift (iOS gyroscopes: 0.1)
  /// readings: when this many newest readings in a row all lie beyond the fit's biweight scale,
  /// the line has lost the present (a slope bent by a disturbance at the window's end), and the
  /// search runs anew, out of turn: longer than a pass by a disturbance (seconds), shorter than
  /// the search interval (fitted). 0 = only the scheduled searches.
  int lost_readings = 12;
  /// µT: a reading counts by 1 / (1 + (spread / spread_scale_ut)^2), spread = the RMS deviation
  /// of its bucket's samples from their mean: a clean field is steady in the levelled frame,
  /// walking through a disturbance's gradient it changes within the second (the fusion
  /// source's quasi-static test, as a weight; fitted). 0 = every reading alike.
  double spread_scale_ut = 8.0;
  double sigma_floor_deg = 3.0;   ///< deg, least 1-sigma reported
};

class RobustNorth {
 public:
  explicit RobustNorth(const RobustNorthSettings& settings = {});

  /// One magnetometer sample's field in the levelled frame (µT; only its direction about z
  /// counts) at time t (s, non-decreasing). `drift_hint` (rad/s): another estimate of north's
  /// drift in the frame (the tracking loop's), offered to the search as a candidate centre.
  /// Returns true when the sample closed a reading and the fit moved.
  bool update(double t, const Vec3& level, double drift_hint);

  [[nodiscard]] bool ready() const noexcept { return have_fit_; }
  /// North's azimuth (rad, atan2(x, y) in the levelled frame) at t, the fit extrapolated along
  /// its drift; empty before the first reading.
  [[nodiscard]] std::optional<double> azimuth(double t) const;
  [[nodiscard]] double drift() const noexcept { return b_; }  ///< rad/s
  /// rad: 1.4826 x MAD of the window's readings about the fit (their robust scatter), at least
  /// sigma_floor_deg: the stated 1-sigma of north.
  [[nodiscard]] double sigma() const noexcept;
  [[nodiscard]] double scale() const noexcept { return scale_; }  ///< rad, biweight scale
  [[nodiscard]] std::size_t readings() const noexcept { return readings_.size(); }
  [[nodiscard]] const RobustNorthSettings& settings() const noexcept { return s_; }
  void reset();

  /// One reading (azimuth, rad) at time t, as update() forms them, with the spread (µT) of the
  /// levelled field it was averaged from (RobustNorthSettings::spread_scale_ut; 0: full
  /// weight): for tests and offline use.
  void add_reading(double t, double azimuth_rad, double drift_hint, double spread_ut = 0.0);
  /// The weight a reading of that spread (µT) gets, in (0, 1].
  [[nodiscard]] double spread_weight(double spread_ut) const noexcept;

 private:
  struct Reading {
    double t = 0.0;
    double azimuth = 0.0;  // rad
    double weight = 1.0;   // spread_weight of the bucket it came from
  };
  void search(double t, double drift_hint);
  void refit(double t, int iterations);
  [[nodiscard]] bool lost_the_present(double t) const;
  double median_abs(std::size_t n);
  static constexpr double kMedianBinDeg = 0.25;  // deg, bins of the residuals' median
  static constexpr int kMedianBins = 160;        // up to 40 deg (then a selection)

  RobustNorthSettings s_;
  RingBuffer<Reading> readings_;
  // Scratch of the refit, reserved once (no allocation per reading): times from the fit's
  // reference (s), residuals (rad) and their absolute values (reordered by the median), the
  // readings' weights.
  std::vector<double> dt_, r_, abs_r_, weight_;
  std::array<std::uint16_t, kMedianBins + 1> median_counts_{};
  std::vector<double> kernel_;     // biweight kernel of the search, at bin offsets -m..m
  std::vector<double> scores_;     // scratch: the search's score per bin, m bins of margin
  int bins_ = 0;                   // azimuth bins of the search
  Vec3 sum_ = Vec3::Zero();        // µT, levelled field summed over the open bucket
  double sum_sq_ = 0.0;            // µT^2, its squared norms summed (the bucket's spread)
  double t_sum_ = 0.0;             // s, sample times summed over it
  int count_ = 0;
  double bucket_end_ = 0.0;        // s
  bool have_fit_ = false;
  double a_ = 0.0;                 // rad, azimuth at t_fit_
  double b_ = 0.0;                 // rad/s
  double t_fit_ = 0.0;             // s
  double scale_ = 0.0;             // rad
  double sigma_ = 0.0;             // rad
  double last_search_ = 0.0;       // s
};

}  // namespace walkcompass
