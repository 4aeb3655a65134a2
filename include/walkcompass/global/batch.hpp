// walkcompass — the global heading of a whole trace's step events, in batch (tests, evaluation,
// until the streaming estimator carries a GlobalDirection itself).
#pragma once

#include <optional>
#include <vector>

#include "walkcompass/attitude/attitude_filter.hpp"
#include "walkcompass/global/global_direction.hpp"
#include "walkcompass/step_event.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass {

/// `base` with declination, reference field and dip from the WMM2025 at meta.location /
/// meta.date_year (when both are present; otherwise `base` unchanged).
[[nodiscard]] GlobalDirectionSettings settings_for_site(const TraceMeta& meta,
                                                        GlobalDirectionSettings base = {});

/// Re-runs an AttitudeFilter over the trace, feeds a GlobalDirection in time order (magnetometer
/// samples up to each event's time, then the event's step) and queries each event's heading with
/// the event's `local` rotated to the levelled frame by the filter's orientation then. One entry
/// per event (empty without `local`, before north is known, or without magnetometer). Causal.
[[nodiscard]] std::vector<std::optional<GlobalHeading>> headings_for(
    const Trace& trace, const std::vector<StepEvent>& events,
    const GlobalDirectionSettings& settings, const AttitudeSettings& attitude = {});

/// The same with north smoothed over the whole recording (global/smoother.hpp): the forward run
/// of headings_for records every north reading the source accepts, a Rauch-Tung-Striebel pass
/// smooths them, and each event's heading takes north at its time from the smoothed track;
/// sigma from the smoothed covariance and the event's local sigma. compass_heading_deg stays
/// the causal raw compass. Not causal: offline only (`walkcompass run --smooth`).
[[nodiscard]] std::vector<std::optional<GlobalHeading>> smoothed_headings_for(
    const Trace& trace, const std::vector<StepEvent>& events,
    const GlobalDirectionSettings& settings, const AttitudeSettings& attitude = {});

/// Writes the headings into the events' heading_deg, heading_sigma_deg, compass_heading_deg,
/// north_device, north_source and magnetic_fix_age_s.
void attach_headings(std::vector<StepEvent>& events,
                     const std::vector<std::optional<GlobalHeading>>& headings);

}  // namespace walkcompass
