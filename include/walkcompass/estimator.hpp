// walkcompass — the streaming core. Push samples one at a time in time order (each sensor at its
// own rate); poll for step events. No I/O, bounded memory, the same code in batch and on a phone.
#pragma once

#include <memory>
#include <vector>

#include "walkcompass/local/placement_classifier.hpp"
#include "walkcompass/sensor_health.hpp"
#include "walkcompass/settings.hpp"
#include "walkcompass/step_event.hpp"
#include "walkcompass/step_observer.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass {

class Estimator {
 public:
  explicit Estimator(const EstimatorSettings& settings = {});
  ~Estimator();
  Estimator(Estimator&&) noexcept;
  Estimator& operator=(Estimator&&) noexcept;

  /// One sample. Samples must come in non-decreasing time order across all sensors; a sample
  /// older than the previous one is ignored and counted (rejected_samples()).
  void push(const SensorSample& sample);
  /// Emits the remaining events at the end of a recording (steps still waiting for samples after
  /// their heel strike are estimated with what there is).
  void finish();
  /// Takes the next event, if any. Events come out in order of heel-strike time, each about 1.5
  /// step periods after its heel strike (the estimator needs the stride that follows it). At most
  /// 512 events wait to be polled (memory is fixed at construction): poll after every push, or at
  /// least every few minutes of walking; older unpolled events are dropped and counted.
  bool poll(StepEvent& event);
  void reset();

  /// Analysis hook (batch tools only; not part of the on-device API).
  void set_step_observer(StepObserver observer);

  /// The placement classifier's current features (diagnostics).
  [[nodiscard]] PlacementFeatures placement_features() const noexcept;

  [[nodiscard]] std::size_t rejected_samples() const noexcept;
  /// Times the state was reset because a sensor's samples stopped for longer than
  /// EstimatorSettings::gap_reset (attitude, step detection, windows, median history and north
  /// start again; the next step carries kStepGapReset).
  [[nodiscard]] std::size_t gap_resets() const noexcept;
  /// Time (s) of the first sample after the latest such gap, and the gap's length (s); 0 before
  /// any.
  [[nodiscard]] double last_gap_t() const noexcept;
  /// Accelerometer samples clipped at the sensor's range or beyond a body's acceleration (the
  /// latter, implausible_samples(), replaced by the last plausible sample); the steps around
  /// them carry kStepSaturated (HealthSettings).
  [[nodiscard]] std::size_t saturated_samples() const noexcept;
  [[nodiscard]] std::size_t implausible_samples() const noexcept;
  [[nodiscard]] double last_gap_length() const noexcept;
  /// What the stream health found so far (SensorStatus bits, sensor_health.hpp) and its state.
  [[nodiscard]] std::uint32_t sensor_status() const noexcept;
  [[nodiscard]] const StreamHealth& stream_health() const noexcept;
  /// Samples used although HealthSettings::late_s or more behind another sensor's newest; the
  /// steps around them carry kStepLateSamples.
  [[nodiscard]] std::size_t late_samples() const noexcept;
  /// Accelerometer samples that left the fixed history early (rate above 500 Hz).
  [[nodiscard]] std::size_t dropped_samples() const noexcept;
  /// Events dropped because more than 512 waited unpolled.
  [[nodiscard]] std::size_t dropped_events() const noexcept;
  [[nodiscard]] const EstimatorSettings& settings() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Batch helper: runs a fresh Estimator over every sample of `trace` and returns all events.
[[nodiscard]] std::vector<StepEvent> run_estimator(const Trace& trace,
                                                   const EstimatorSettings& settings = {});

}  // namespace walkcompass
