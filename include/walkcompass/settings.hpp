// walkcompass — the estimator's settings: one member per stage, each stage's settings defined
// in its own header (units and defaults there).
#pragma once

#include "walkcompass/attitude/attitude_filter.hpp"
#include "walkcompass/gait/step_detector.hpp"
#include "walkcompass/global/global_direction.hpp"
#include "walkcompass/local/local_direction.hpp"
#include "walkcompass/local/placement_classifier.hpp"
#include "walkcompass/sensor_health.hpp"

namespace walkcompass {

struct EstimatorSettings {
  AttitudeSettings attitude;
  StepDetectorSettings steps;
  LocalDirectionSettings local;
  PlacementSettings placement;
  /// Global heading (paper section 4.3). The default north source is the robust window fit:
  /// on the corpus its north was the most accurate (docs/research/north.md, "Robust window").
  GlobalDirectionSettings global;
  double history = 5.0;      ///< s, samples kept for the step windows (bounds the memory)
  double gap_reset = 1.0;    ///< s, a gap longer than this in any sensor resets the state
  HealthSettings health;     ///< sensor health and the low-confidence flag (sensor_health.hpp)
};

}  // namespace walkcompass
