// walkcompass — what the streaming estimator emits: one event per detected heel strike.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "walkcompass/types.hpp"

namespace walkcompass {

/// Diagnostic flags of a step event (bit set).
enum StepFlags : std::uint32_t {
  kStepNone = 0,
  kStepWarmingUp = 1u << 0,       ///< fewer steps than needed for a first estimate
  kStepNoGyroscope = 1u << 1,     ///< no gyroscope samples: no de-rotation (degraded)
  kStepGapReset = 1u << 2,        ///< state was reset by a sensor gap just before this step
  // 1u << 3: reserved (never set; kept free so that the C API's bit values stay stable)
  kStepTurning = 1u << 4,         ///< turning faster than max_turn_rate: not used in the median
  kStepIncomplete = 1u << 5,      ///< the stride around the strike is incomplete (end, gap)
  /// the stride's two steps point apart (PlacementRule::max_step_disagreement_deg):
  /// not used in the median
  kStepStepsDisagree = 1u << 6,
  /// the stride's forward signal is weak against the walk's (LocalDirectionSettings::
  /// min_relative_strength): not used in the median, no sign vote
  kStepWeak = 1u << 7,
  /// held in front, the output is not the phone's levelled +y (portrait) axis: its tilt puts
  /// it landscape, or the walker goes against its top edge
  /// (LocalDirectionSettings::palm_axis_prior)
  kStepOffPhoneAxis = 1u << 8,
  /// the accelerometer clipped at its range, or read beyond a body's acceleration (those samples
  /// replaced by the last plausible one), within the stride (docs/bad-input.md, "Sensor health")
  kStepSaturated = 1u << 9,
  /// heading sigma (or local sigma without a heading) above
  /// HealthSettings::low_confidence_sigma_deg: a direction a user should not trust
  kStepLowConfidence = 1u << 10,
  /// a sensor stream stopped or ran below HealthSettings::min_rate_hz within the stride: the
  /// degraded mode that fits (a gyroscope's: kStepNoGyroscope too) (docs/bad-input.md,
  /// "Sensor health")
  kStepStreamDegraded = 1u << 11,
  /// samples arrived HealthSettings::late_s or more behind another sensor's within the stride:
  /// the estimator used the others without them
  kStepLateSamples = 1u << 12,
  /// a sensor's readings were in other units (accelerometer in g, gyroscope in deg/s,
  /// magnetometer in nT or gauss), decided
  /// from the data and rescaled; the state restarted at the decision
  kStepUnitsRescaled = 1u << 13,
  /// the magnetometer is implausible (zero, stuck, or a field magnitude not the Earth's): no
  /// compass or heading from it
  kStepNoCompass = 1u << 14,
  // 1u << 15: reserved for sensor health
};

/// One detected heel strike and the walking direction estimated for it.
struct StepEvent {
  double t = 0.0;             ///< heel-strike time, s, on the trace's clock
  std::uint64_t step = 0;     ///< 0, 1, 2, ... in order of emission
  Leg leg = Leg::primary;
  Placement placement = Placement::unknown;  ///< the placement used for this step
  /// Walking direction, device frame at time t, unit, perpendicular to gravity. Empty until the
  /// first estimate exists.
  std::optional<Vec3> local;
  Vec3 gravity_dir = Vec3::UnitZ();  ///< unit "up" (opposite of gravity) in the device frame at t
  /// deg, 1-sigma of `local`: from the spread of the steps the median filter combined (their
  /// median angle from the result, scaled; docs/research/north.md "Honest sigma"). Empty without `local`.
  std::optional<double> local_sigma_deg;
  double step_period = 0.0;          ///< s, current cadence estimate (time between heel strikes)
  double impact = 0.0;               ///< m/s^2, height of the heel-strike peak
  std::uint32_t flags = kStepNone;
  // Filled by the global direction estimator (paper section 4.3); empty without a magnetometer.
  std::optional<double> heading_deg;
  std::optional<double> heading_sigma_deg;
  std::optional<double> compass_heading_deg;
  /// Magnetic north as the heading used it: horizontal unit vector, device frame at t.
  std::optional<Vec3> north_device;
  std::string_view north_source;  ///< "compass", "complementary", "fusion", "imt"; empty: none
  /// s since the north source last accepted a magnetic update (0 for the compass baselines).
  std::optional<double> magnetic_fix_age_s;
};

}  // namespace walkcompass
