// walkcompass — the quasi-static field window (see global/field_window.hpp).
#include "walkcompass/global/field_window.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace walkcompass {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Median of v, reordering v (no copy).
double median_in_place(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

FieldWindow::FieldWindow(const GlobalDirectionSettings& settings)
    : s_(settings),
      window_(magnetometer_capacity(settings.fusion_window)),
      ref_buf_(static_cast<std::size_t>(std::ceil(settings.reference_memory /
                                                  std::max(settings.fusion_interval, 0.01))) + 8) {
  ref_f_.reserve(ref_buf_.capacity());
  ref_d_.reserve(ref_buf_.capacity());
  reset();
}

void FieldWindow::reset() {
  window_.clear();
  next_read_ = -1e300;
  ref_buf_.clear();
  have_ref_ = s_.reference_field_ut > 0.0;
  ref_field_ = s_.reference_field_ut;
  ref_dip_ = s_.reference_dip_deg;
}

std::optional<FieldReading> FieldWindow::add(double t, const Vec3& level) {
  if (window_.full()) window_.pop_front();
  window_.push_back(LevelSample{t, level});
  while (!window_.empty() && window_.front().t < t - s_.fusion_window) window_.pop_front();
  if (t < next_read_) return std::nullopt;
  next_read_ = t + s_.fusion_interval;
  const auto r = read(t);
  if (r && r->rms_ut <= s_.reference_static_max) update_reference(*r);
  return r;
}

std::optional<FieldReading> FieldWindow::read(double t) const {
  if (window_.size() < 3 || window_.back().t - window_.front().t < 0.7 * s_.fusion_window)
    return std::nullopt;
  Vec3 mean = Vec3::Zero();
  double mag = 0.0;
  for (const auto& m : window_) {
    mean += m.level;
    mag += m.level.norm();
  }
  const double n = static_cast<double>(window_.size());
  mean /= n;
  mag /= n;
  double var = 0.0;
  for (const auto& m : window_) var += (m.level - mean).squaredNorm();
  const double rms = std::sqrt(var / n);  // quasi-static test: the levelled field is constant
  const double hnorm = std::hypot(mean.x(), mean.y());
  if (hnorm < 1e-6) return std::nullopt;
  const double dip = std::atan2(-mean.z(), hnorm) / kDeg;
  return FieldReading{t, std::atan2(mean.x(), mean.y()), rms, mag, dip};
}

// The adaptive reference: the median magnitude and dip of the quasi-static readings over the
// last reference_memory s, clamped about the WMM's.
void FieldWindow::update_reference(const FieldReading& r) {
  if (ref_buf_.full()) ref_buf_.pop_front();
  ref_buf_.push_back(RefEntry{r.t, r.field_ut, r.dip_deg});
  while (!ref_buf_.empty() && ref_buf_.front().t < r.t - s_.reference_memory) ref_buf_.pop_front();
  if (static_cast<int>(ref_buf_.size()) < s_.reference_min_count) return;
  ref_f_.clear();
  ref_d_.clear();
  for (const auto& e : ref_buf_) {
    ref_f_.push_back(e.field);
    ref_d_.push_back(e.dip);
  }
  double mf = median_in_place(ref_f_), md = median_in_place(ref_d_);
  if (s_.reference_field_ut > 0.0) {
    mf = std::clamp(mf, s_.reference_field_ut - s_.reference_max_offset_ut,
                    s_.reference_field_ut + s_.reference_max_offset_ut);
    md = std::clamp(md, s_.reference_dip_deg - s_.reference_max_offset_deg,
                    s_.reference_dip_deg + s_.reference_max_offset_deg);
  }
  ref_field_ = mf;
  ref_dip_ = md;
  have_ref_ = true;
}

}  // namespace walkcompass
