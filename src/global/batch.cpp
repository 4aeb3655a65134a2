// walkcompass — batch global headings for a trace's events (see global/batch.hpp).
#include "walkcompass/global/batch.hpp"

#include <algorithm>
#include <numeric>

#include "walkcompass/geomag/wmm2025.hpp"

namespace walkcompass {

GlobalDirectionSettings settings_for_site(const TraceMeta& meta, GlobalDirectionSettings base) {
  if (!meta.location || !meta.date_year) return base;
  const auto f = geomag::wmm2025().field(meta.location->lat_deg, meta.location->lon_deg,
                                         meta.location->alt_m * 1e-3, *meta.date_year);
  base.declination_deg = f.declination_deg;
  base.have_declination = true;
  base.reference_field_ut = geomag::nt_to_ut(f.total_nt);
  base.reference_dip_deg = f.inclination_deg;
  return base;
}

std::vector<std::optional<GlobalHeading>> headings_for(const Trace& trace,
                                                       const std::vector<StepEvent>& events,
                                                       const GlobalDirectionSettings& settings,
                                                       const AttitudeSettings& attitude) {
  std::vector<std::optional<GlobalHeading>> out(events.size());
  if (trace.magnetometer.empty() || events.empty()) return out;
  std::vector<std::size_t> order(events.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return events[a].t < events[b].t; });
  AttitudeFilter filter(attitude);
  GlobalDirection gd(settings);
  const auto samples = merged_samples(trace);
  std::size_t k = 0;  // next event in `order`
  auto handle_events_until = [&](double t) {
    while (k < order.size() && events[order[k]].t <= t) {
      const StepEvent& e = events[order[k]];
      if (e.local && filter.initialised()) {
        const Quat& q = filter.orientation();
        Vec3 w = q * *e.local;
        w.z() = 0.0;
        if (w.norm() > 1e-9) {
          w.normalize();
          gd.update_step(e.t, w, q);
          out[order[k]] = gd.heading(e.t, w, q, e.local_sigma_deg);
        }
      }
      ++k;
    }
  };
  for (const auto& s : samples) {
    handle_events_until(s.t - 1e-12);
    switch (s.kind) {
      case SensorKind::accelerometer: filter.update_accelerometer(s.t, s.v); break;
      case SensorKind::gyroscope: filter.update_gyroscope(s.t, s.v); break;
      case SensorKind::magnetometer:
        if (filter.initialised()) gd.update_magnetometer(s.t, s.v, filter.orientation());
        break;
    }
  }
  handle_events_until(1e300);
  return out;
}

void attach_headings(std::vector<StepEvent>& events,
                     const std::vector<std::optional<GlobalHeading>>& headings) {
  for (std::size_t i = 0; i < events.size() && i < headings.size(); ++i) {
    StepEvent& e = events[i];
    const auto& h = headings[i];
    if (!h) {
      e.heading_deg.reset();
      e.heading_sigma_deg.reset();
      e.compass_heading_deg.reset();
      e.north_device.reset();
      e.north_source = {};
      e.magnetic_fix_age_s.reset();
      continue;
    }
    apply_heading(e, *h);
  }
}

}  // namespace walkcompass
