// walkcompass — the IMT north source (paper section 4.3, Algorithm 1): every imt_spacing
// seconds while walking, a triplet of low-passed levelled field vectors at the phone's
// positions (one imt_step_length per step along the walking direction) is triangulated
// (imt.hpp); each fix updates the heading Kalman filter (heading_kalman.hpp), the gyroscope's
// frame carrying north between fixes. Beyond the paper: the clean-field rule
// (GlobalDirectionSettings::imt_clean_field_ut).
#pragma once

#include <cstddef>
#include <optional>

#include "walkcompass/global/compass_north.hpp"
#include "walkcompass/global/global_direction_settings.hpp"
#include "walkcompass/global/heading_kalman.hpp"
#include "walkcompass/global/imt.hpp"
#include "walkcompass/global/north_source.hpp"
#include "walkcompass/ring_buffer.hpp"

namespace walkcompass {

class ImtNorth final : public KalmanNorth {
 public:
  /// `compass`: the compass average whose azimuth seeds each triangulation; it must outlive
  /// this source and be updated before it with each sample.
  ImtNorth(const GlobalDirectionSettings& settings, const CompassNorth& compass);
  void update(double t, const Vec3& level_ut) override;
  void update_step(double t, const Vec3& walk_level) override;
  void reset() override;
  [[nodiscard]] std::size_t fixes() const noexcept { return fixes_; }
  [[nodiscard]] std::size_t triplets() const noexcept { return triplets_; }

 private:
  void sample(double t, const Vec3& level);
  [[nodiscard]] bool clean_fix(double t);
  void triangulate(double t);
  void accept_fix(double t, double z, double R);
  [[nodiscard]] Vec3 position_at(double t) const;

  GlobalDirectionSettings s_;
  const CompassNorth* compass_;
  bool have_sample_ = false;
  double last_sample_t_ = 0.0;  // s
  Vec3 lp_ = Vec3::Zero();      // µT, low-passed levelled field
  bool have_lp_ = false;
  double last_triplet_t_ = -1e300;  // s
  RingBuffer<imt::ImtSample> recent_{4};
  Vec3 pos_step_ = Vec3::Zero();    // m, the phone's position at the last step
  Vec3 vel_ = Vec3::Zero();         // m/s, its velocity since
  Vec3 walk_dir_ = Vec3::UnitY();   // levelled frame, unit
  double t_step_ = 0.0;             // s
  bool have_step_ = false;
  std::size_t fixes_ = 0, triplets_ = 0;
};

}  // namespace walkcompass
