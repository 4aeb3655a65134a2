// walkcompass — the quasi-static field test of the fusion north source (paper section 4.3: the
// compass is trusted where the levelled field is steady and matches the Earth's): a sliding
// window of levelled magnetometer samples, read every `fusion_interval` seconds, and the
// adaptive reference magnitude and dip of the building's quasi-static field.
#pragma once

#include <optional>
#include <vector>

#include "walkcompass/global/compass_north.hpp"
#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/ring_buffer.hpp"

namespace walkcompass {

/// One reading of the window.
struct FieldReading {
  double t;            ///< s
  double azimuth_rad;  ///< rad, azimuth of the window's mean levelled field
  double rms_ut;       ///< µT, RMS deviation of the samples from their mean (steadiness)
  double field_ut;     ///< µT, mean magnitude
  double dip_deg;      ///< deg, dip of the mean field (positive down)
};

class FieldWindow {
 public:
  explicit FieldWindow(const GlobalDirectionSettings& settings);
  /// One levelled sample (µT) at t (s); a reading every fusion_interval s when the window spans
  /// at least 70% of fusion_window with 3 samples and a horizontal field. Each reading with an
  /// RMS below reference_static_max also updates the reference.
  [[nodiscard]] std::optional<FieldReading> add(double t, const Vec3& level_ut);
  [[nodiscard]] bool have_reference() const noexcept { return have_ref_; }
  [[nodiscard]] double reference_field_ut() const noexcept { return ref_field_; }
  [[nodiscard]] double reference_dip_deg() const noexcept { return ref_dip_; }
  void reset();

 private:
  [[nodiscard]] std::optional<FieldReading> read(double t) const;
  void update_reference(const FieldReading& r);

  struct RefEntry {
    double t, field, dip;  // s, µT, deg
  };
  GlobalDirectionSettings s_;
  RingBuffer<LevelSample> window_;
  double next_read_ = -1e300;  // s
  RingBuffer<RefEntry> ref_buf_;
  std::vector<double> ref_f_, ref_d_;  // scratch for the reference medians, reserved once
  double ref_field_ = 0.0;  // µT
  double ref_dip_ = 0.0;    // deg
  bool have_ref_ = false;
};

}  // namespace walkcompass
