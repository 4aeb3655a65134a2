// walkcompass — the global walking heading: the selected north source, composed with the
// compass average (every step's raw-compass heading) and, for the robust source, the palm's
// complementary north (see global_direction.hpp and docs/research/north.md).
#include "walkcompass/global/global_direction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "walkcompass/global/compass_north.hpp"
#include "walkcompass/global/complementary_north.hpp"
#include "walkcompass/global/field_window.hpp"
#include "walkcompass/global/fusion_north.hpp"
#include "walkcompass/global/imt_north.hpp"
#include "walkcompass/global/robust_window_north.hpp"
#include "walkcompass/global/tracking_north.hpp"

namespace walkcompass {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap_360(double d) {
  d = std::fmod(d, 360.0);
  return d < 0.0 ? d + 360.0 : d;
}
double azimuth(const Vec3& v) { return std::atan2(v.x(), v.y()); }

}  // namespace

struct GlobalDirection::Impl {
  GlobalDirectionSettings s;
  CompassNorth compass;                  // always: the raw-compass heading, IMT's seed
  std::unique_ptr<NorthFilter> owned;    // the selected source unless it is the compass
  NorthFilter* source = nullptr;         // the selected source
  const FusionNorth* fusion = nullptr;   // diagnostics (reference_field_ut)
  std::optional<ComplementaryNorth> palm;  // robust with palm_complementary: the palm's north
  // The ungated 1 s compass readings recorded for the smoother of the sources that record none
  // of their own, every fusion_interval s, variance compass_sigma^2.
  FieldWindow ungated;
  std::vector<NorthMeasurement>* sink = nullptr;

  explicit Impl(const GlobalDirectionSettings& st) : s(st), compass(st), ungated(st) {
    switch (s.source) {
      case NorthSource::compass: source = &compass; break;
      case NorthSource::complementary:
        owned = std::make_unique<ComplementaryNorth>(s, std::nullopt);  // one step per sample
        break;
      case NorthSource::tracking: owned = std::make_unique<TrackingNorth>(s); break;
      case NorthSource::robust: owned = std::make_unique<RobustWindowNorth>(s); break;
      case NorthSource::fusion: {
        auto f = std::make_unique<FusionNorth>(s);
        fusion = f.get();
        owned = std::move(f);
        break;
      }
      case NorthSource::imt: owned = std::make_unique<ImtNorth>(s, compass); break;
    }
    if (owned) source = owned.get();
    if (s.source == NorthSource::robust && s.palm_complementary) palm.emplace(s, s.north_block);
  }

  void reset() {
    compass.reset();
    if (owned) owned->reset();
    if (palm) palm->reset();
    ungated.reset();
  }

  void record_measurements(std::vector<NorthMeasurement>* to) {
    sink = to;
    source->record_to(to);
  }

  void magnetometer(double t, const Vec3& field, const Quat& q) {
    const Vec3 level = q * field;
    if (!level.allFinite()) return;
    compass.update(t, level);  // before the source: IMT seeds from it
    if (owned) owned->update(t, level);
    if (palm) palm->update(t, level);
    if (sink && !source->records_own_readings()) {
      if (const auto r = ungated.add(t, level))
        sink->push_back(NorthMeasurement{r->t, r->azimuth_rad, s.compass_sigma * s.compass_sigma, r->rms_ut});
    }
  }

  // Whether a step at this placement takes the palm's north (palm_complementary).
  [[nodiscard]] bool palm_north(double t, Placement placement) const {
    return palm && placement == Placement::palm && palm->north(t).has_value();
  }
};

GlobalDirection::GlobalDirection(const GlobalDirectionSettings& settings)
    : impl_(std::make_shared<Impl>(settings)) {}

void GlobalDirection::update_magnetometer(double t, const Vec3& field_ut, const Quat& device_to_level) {
  impl_->magnetometer(t, field_ut, device_to_level);
}

void GlobalDirection::record_measurements(std::vector<NorthMeasurement>* sink) {
  impl_->record_measurements(sink);
}

void GlobalDirection::update_step(double t, const Vec3& walk_level, const Quat& /*device_to_level*/) {
  impl_->source->update_step(t, walk_level);
}

std::optional<GlobalHeading> GlobalDirection::heading(double t, const Vec3& walk_level,
                                                      const Quat& device_to_level,
                                                      std::optional<double> local_sigma_deg,
                                                      Placement placement) const {
  const Impl& m = *impl_;
  const Vec3 w(walk_level.x(), walk_level.y(), 0.0);
  if (w.norm() < 1e-9) return std::nullopt;
  const bool palm_step = m.palm_north(t, placement);
  const auto n = palm_step ? m.palm->north(t) : m.source->north(t);
  if (!n) return std::nullopt;
  const double decl = m.s.have_declination ? m.s.declination_deg : 0.0;
  GlobalHeading h;
  h.source = palm_step ? NorthSource::complementary : m.s.source;
  h.heading_deg = wrap_360((azimuth(w) - n->azimuth_rad) / kDeg + decl);
  const double sn = n->sigma_rad / kDeg;
  const double sl = local_sigma_deg.value_or(m.s.local_sigma_deg);
  h.sigma_deg = std::sqrt(sn * sn + sl * sl);
  if (const auto ca = m.compass.azimuth()) {
    h.compass_heading_deg = wrap_360((azimuth(w) - *ca) / kDeg + decl);
  }
  const Vec3 north_level(std::sin(n->azimuth_rad), std::cos(n->azimuth_rad), 0.0);
  h.north_device = (device_to_level.conjugate() * north_level).normalized();
  h.fix_age_s = m.source->fix_age_s(t);
  return h;
}

void GlobalDirection::reset() { impl_->reset(); }
const GlobalDirectionSettings& GlobalDirection::settings() const noexcept { return impl_->s; }
std::optional<double> GlobalDirection::north_azimuth(double t) const {
  const auto n = impl_->source->north(t);
  if (!n) return std::nullopt;
  return n->azimuth_rad;
}
double GlobalDirection::reference_field_ut() const noexcept {
  const Impl& m = *impl_;
  return (m.fusion ? m.fusion->field_window() : m.ungated).reference_field_ut();
}
double GlobalDirection::reference_dip_deg() const noexcept {
  const Impl& m = *impl_;
  return (m.fusion ? m.fusion->field_window() : m.ungated).reference_dip_deg();
}

void apply_heading(StepEvent& e, const GlobalHeading& h) {
  e.heading_deg = h.heading_deg;
  e.heading_sigma_deg = h.sigma_deg;
  e.compass_heading_deg = h.compass_heading_deg;
  e.north_device = h.north_device;
  e.north_source = to_string(h.source);
  e.magnetic_fix_age_s = h.fix_age_s;
}

}  // namespace walkcompass
