// walkcompass — the settings of the global walking heading (paper section 4.3): the north
// source, the site's reference field and each source's tunables (north_source.hpp). Every
// constant, with what it was fitted on and its history: docs/research/constants-north.md.
#pragma once

#include "walkcompass/global/north_source.hpp"
#include "walkcompass/global/robust_north.hpp"

namespace walkcompass {

struct GlobalDirectionSettings {
  /// The north source (the one default: robust, the most accurate on the corpus; docs/research/north.md)
  NorthSource source = NorthSource::robust;

  // The site (global/batch.hpp settings_for_site: from the WMM at the recording's place and date).
  double declination_deg = 0.0;     ///< deg east, added to magnetic headings
  bool have_declination = false;    ///< false: headings are relative to MAGNETIC north
  double reference_field_ut = 0.0;  ///< µT, WMM total intensity at the site (0: unknown)
  double reference_dip_deg = 0.0;   ///< deg, WMM inclination at the site (positive down)

  /// deg, 1-sigma of the local walking direction, combined in quadrature into a heading's sigma
  /// when the step brings none of its own (StepEvent::local_sigma_deg)
  double local_sigma_deg = 10.0;

  // Compass (compass_north.hpp; its average is also every step's raw-compass heading).
  double compass_average = 1.0;      ///< s, averaging of the levelled field
  double compass_sigma_deg = 15.0;   ///< deg, stated 1-sigma of its north

  // Complementary (complementary_north.hpp): one step per sample.
  double complementary_tau = 10.0;        ///< s, time constant
  double complementary_sigma_deg = 10.0;  ///< deg, stated 1-sigma of its north

  // Tracking (tracking_north.hpp), also the robust source's drift candidate and first north.
  double tracking_time = 15.0;       ///< s, 1 / natural frequency (critically damped; fitted)
  double tracking_max_drift = 0.2;   ///< rad/s, clamp of its drift (iOS gyroscopes: up to 0.1)
  double tracking_sigma_deg = 10.0;  ///< deg, stated 1-sigma of its north
  /// s: the tracking loop (and the palm's complementary) step once per block this long on the
  /// azimuth of the block's mean levelled field (azimuth_blocks.hpp: one atan2 per block, far
  /// below tracking_time); 0 = every sample
  double north_block = 0.1;

  // Robust (robust_window_north.hpp).
  RobustNorthSettings robust{};  ///< the window fit (robust_north.hpp)
  /// With the robust source, causal only: a step in the palm (heading()'s placement) takes the
  /// complementary's north (complementary_tau, one step per north_block) instead of the fit's:
  /// held level and steady, the plain mean was the better there, where the fit's slope carries
  /// a disturbance on to the window's end (fitted; docs/research/north.md "North in the palm").
  /// Offline (--smooth) the centred fit has no such end and is kept.
  bool palm_complementary = true;

  // Fusion (fusion_north.hpp; its Kalman filter, heading_kalman.hpp, also IMT's).
  double yaw_bias_noise = 1e-4;      ///< rad/s/sqrt(s), random walk of the frame's yaw drift
  double north_noise = 1e-3;         ///< rad/sqrt(s), random walk of north in the frame
  double compass_sigma = 0.35;       ///< rad, 1-sigma of one quasi-static compass reading
  double initial_north_sigma = 0.5;  ///< rad, 1-sigma of the first (ungated) reading
  double initial_bias_sigma = 0.01;  ///< rad/s, 1-sigma of the yaw drift at start
  double huber_k = 1.5;              ///< normalised innovation beyond which Huber down-weights
  double max_yaw_drift = 0.02;       ///< rad/s, clamp of the learnt drift of north in the frame
  double fusion_window = 1.0;        ///< s, window of the quasi-static field test (field_window.hpp)
  double fusion_interval = 0.25;     ///< s, one compass reading per this
  /// µT RMS: deviation of the levelled field from its window mean that halves a reading's
  /// weight (noise and tilt errors give ~0.5-1)
  double static_scale = 3.0;
  double static_max = 18.0;          ///< µT RMS, readings beyond are rejected
  double magnitude_scale = 3.0;      ///< µT, |field| - reference that halves the weight
  double magnitude_max = 15.0;       ///< µT, rejected beyond
  double dip_scale = 3.0;            ///< deg, dip - reference that halves the weight
  double dip_max = 15.0;             ///< deg, rejected beyond
  // The adaptive reference (field_window.hpp): median magnitude and dip of the quasi-static
  // readings, clamped about the WMM's.
  double reference_static_max = 2.0;       ///< µT RMS, readings steadier than this count
  double reference_memory = 60.0;          ///< s, readings kept
  int reference_min_count = 8;             ///< readings needed before the median is used
  double reference_max_offset_ut = 15.0;   ///< µT, clamp of the magnitude about the WMM's
  double reference_max_offset_deg = 15.0;  ///< deg, clamp of the dip about the WMM's

  // IMT (imt_north.hpp; imt.hpp has the triangulation's own settings).
  double imt_lowpass_hz = 1.0;       ///< Hz, first-order low-pass of the levelled magnetometer
  double imt_spacing = 0.3;          ///< s between the vectors of a triplet
  double imt_step_length = 0.7;      ///< m per step, for the phone's positions
  double imt_step_deg = 1.0;         ///< deg, candidate spacing
  double imt_fix_sigma = 0.25;       ///< rad, 1-sigma of a fix of confidence 1 (grows 1/sqrt(c))
  double imt_min_confidence = 0.2;   ///< fixes below this confidence (0..1) are dropped
  /// µT, beyond the paper: where the low-passed field matches the reference (magnitude within
  /// this, dip within imt_clean_dip_deg) there is no interference to triangulate (every
  /// candidate fits: the pick is arbitrary), so the compass azimuth is the fix, confidence 1.
  /// 0 = the paper's IMT alone (docs/research/north.md "IMT's clean-field rule").
  double imt_clean_field_ut = 2.0;
  double imt_clean_dip_deg = 2.0;    ///< deg, the same rule's dip tolerance
};

}  // namespace walkcompass
