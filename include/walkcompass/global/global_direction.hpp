// walkcompass — the global walking heading (paper section 4.3): where magnetic north lies in the
// estimator's levelled reference frame, despite indoor magnetic interference, and the walking
// heading from true north that follows.
//
// The levelled frame (attitude/attitude_filter.hpp) has z up and a yaw that is the gyroscope's
// integral: it drifts slowly (unobserved yaw bias) but is blind to magnetic interference. North
// is therefore an azimuth alpha(t) in that frame, nearly constant; the north sources differ in
// how they estimate it from magnetometer readings rotated into the frame (north_source.hpp: one
// class per source behind one interface). Azimuths are atan2(x, y) in the levelled frame
// (clockwise from +y seen from above). The heading of a horizontal walking vector w is
// azimuth(w) - alpha + declination. docs/research/north.md has the details.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/north_source.hpp"
#include "walkcompass/step_event.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass {

/// What the estimator attaches to a step event.
struct GlobalHeading {
  double heading_deg = 0.0;        ///< walking heading, degrees clockwise from (true) north
  double sigma_deg = 0.0;          ///< 1-sigma (north and local direction)
  std::optional<double> compass_heading_deg;  ///< same walking direction, raw compass as north
  Vec3 north_device = Vec3::UnitY();          ///< magnetic north, device frame, unit, horizontal
  NorthSource source = NorthSource::robust;
  /// s since the last magnetic update the source accepted (compass / complementary: 0); empty
  /// before any.
  std::optional<double> fix_age_s;
};

/// Copies a heading into a step event's global fields.
void apply_heading(StepEvent& event, const GlobalHeading& heading);

class GlobalDirection {
 public:
  explicit GlobalDirection(const GlobalDirectionSettings& settings = {});
  /// One magnetometer sample (µT, device frame) with the attitude at its time (device -> levelled).
  /// Samples must come in non-decreasing time.
  void update_magnetometer(double t, const Vec3& field_ut, const Quat& device_to_level);
  /// A step's walking direction (levelled frame, horizontal unit) at heel-strike time t, with the
  /// attitude then (for IMT: the phone's positions advance one step length along it).
  void update_step(double t, const Vec3& walk_level, const Quat& device_to_level);
  /// The heading of `walk_level` at time t; empty until north is known. `local_sigma_deg`: the
  /// walking direction's own 1-sigma (deg, StepEvent::local_sigma_deg), combined in quadrature
  /// with north's; empty: settings().local_sigma_deg.
  /// `placement`: where the phone is at this step (the palm may take another north:
  /// GlobalDirectionSettings::palm_complementary).
  [[nodiscard]] std::optional<GlobalHeading> heading(
      double t, const Vec3& walk_level, const Quat& device_to_level,
      std::optional<double> local_sigma_deg = std::nullopt,
      Placement placement = Placement::unknown) const;
  void reset();
  [[nodiscard]] const GlobalDirectionSettings& settings() const noexcept;

  /// Offline only: every north reading the source accepts from now on is appended to `sink`
  /// (nullptr stops). fusion: its gated, weighted compass readings; imt: its fixes; compass and
  /// complementary: the same 1 s compass readings every fusion_interval s, ungated, variance
  /// compass_sigma^2. Allocates (the sink grows): not for a phone's streaming loop.
  void record_measurements(std::vector<NorthMeasurement>* sink);

  /// Diagnostics: north azimuth (rad, levelled frame) of the selected source at t (s); the
  /// current reference magnitude (µT) and dip (deg) of the fusion's gates.
  [[nodiscard]] std::optional<double> north_azimuth(double t) const;
  [[nodiscard]] double reference_field_ut() const noexcept;
  [[nodiscard]] double reference_dip_deg() const noexcept;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace walkcompass
