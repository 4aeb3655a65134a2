// walkcompass — batch global headings for a trace's events (see global/batch.hpp).
#include "walkcompass/global/batch.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>

#include "walkcompass/geomag/wmm2025.hpp"
#include "walkcompass/global/smoother.hpp"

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

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double wrap_360(double d) {
  d = std::fmod(d, 360.0);
  return d < 0.0 ? d + 360.0 : d;
}

// What the forward run saw at one event: its levelled walking vector and attitude.
struct EventFrame {
  std::size_t index = 0;
  Vec3 walk_level = Vec3::UnitY();
  Quat q = Quat::Identity();
};

// The causal run shared by headings_for and smoothed_headings_for: attitude filter and
// GlobalDirection fed in time order, each event's heading queried at its time. `frames` (when
// given) receives what each scored event saw; `sink` the north readings the source accepted.
std::vector<std::optional<GlobalHeading>> forward_run(const Trace& trace,
                                                      const std::vector<StepEvent>& events,
                                                      const GlobalDirectionSettings& settings,
                                                      const AttitudeSettings& attitude,
                                                      std::vector<EventFrame>* frames,
                                                      std::vector<NorthMeasurement>* sink) {
  std::vector<std::optional<GlobalHeading>> out(events.size());
  if (trace.magnetometer.empty() || events.empty()) return out;
  std::vector<std::size_t> order(events.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return events[a].t < events[b].t; });
  AttitudeFilter filter(attitude);
  GlobalDirection gd(settings);
  gd.record_measurements(sink);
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
          out[order[k]] = gd.heading(e.t, w, q, e.local_sigma_deg, e.placement);
          if (frames && out[order[k]]) frames->push_back(EventFrame{order[k], w, q});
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

}  // namespace

std::vector<std::optional<GlobalHeading>> headings_for(const Trace& trace,
                                                       const std::vector<StepEvent>& events,
                                                       const GlobalDirectionSettings& settings,
                                                       const AttitudeSettings& attitude) {
  return forward_run(trace, events, settings, attitude, nullptr, nullptr);
}

std::vector<std::optional<GlobalHeading>> smoothed_headings_for(
    const Trace& trace, const std::vector<StepEvent>& events,
    const GlobalDirectionSettings& settings, const AttitudeSettings& attitude) {
  std::vector<EventFrame> frames;
  std::vector<NorthMeasurement> readings;
  auto out = forward_run(trace, events, settings, attitude, &frames, &readings);
  const double decl = settings.have_declination ? settings.declination_deg : 0.0;
  // North at each frame: the robust source's fit centred on the event (the better of the two
  // on the corpus: docs/research/north.md, "Smoothing"); every other source's readings through the
  // Rauch-Tung-Striebel smoother.
  // Frames come in event-time order (the forward run handles events so).
  std::vector<std::optional<std::pair<double, double>>> norths(frames.size());
  if (settings.source == NorthSource::robust) {
    std::vector<double> times(frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) times[i] = events[frames[i].index].t;
    norths = centred_robust_north(readings, times, settings.robust);
  } else {
    const SmoothedNorth north(readings, NorthSmootherSettings::from(settings));
    for (std::size_t i = 0; i < frames.size(); ++i) norths[i] = north.at(events[frames[i].index].t);
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    auto& h = out[f.index];
    const auto& n = norths[i];
    if (!h || !n) continue;
    h->source = settings.source;  // the causal run's palm north (palm_complementary) is not used
    h->heading_deg = wrap_360((std::atan2(f.walk_level.x(), f.walk_level.y()) - n->first) / kDeg + decl);
    const double sn = n->second / kDeg;
    const double sl = events[f.index].local_sigma_deg.value_or(settings.local_sigma_deg);
    h->sigma_deg = std::sqrt(sn * sn + sl * sl);
    h->north_device =
        (f.q.conjugate() * Vec3(std::sin(n->first), std::cos(n->first), 0.0)).normalized();
    // Age of the nearest reading, before or after (the smoother uses both sides).
    const double t = events[f.index].t;
    const auto it = std::lower_bound(readings.begin(), readings.end(), t,
                                     [](const NorthMeasurement& m, double v) { return m.t < v; });
    double age = 1e300;
    if (it != readings.end()) age = std::min(age, it->t - t);
    if (it != readings.begin()) age = std::min(age, t - std::prev(it)->t);
    if (age < 1e300) h->fix_age_s = age;
  }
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
