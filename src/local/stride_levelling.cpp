#include "local/stride_levelling.hpp"

#include <algorithm>

namespace walkcompass {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2, standard gravity

}  // namespace

StrideLevelling::StrideLevelling(std::size_t capacity) { scratch_.reserve(capacity); }

std::optional<StrideLevelling::Result> StrideLevelling::apply(
    std::span<const LevelledSample> window, const Quat& orientation_at_t, double t, double period,
    bool copy) {
  // The stride [t - period, t + period): a contiguous run of the time-sorted window.
  const auto before = [](const LevelledSample& s, double x) { return s.t < x; };
  const auto s0 = std::lower_bound(window.begin(), window.end(), t - period, before);
  const auto s1 = std::lower_bound(s0, window.end(), t + period, before);
  if (s0 == s1) return std::nullopt;
  Vec3 mean = Vec3::Zero();
  for (auto it = s0; it != s1; ++it) mean += it->accel;
  const double n = static_cast<double>(s1 - s0);
  const Vec3 up(0.0, 0.0, kGravity);
  const Quat r = Quat::FromTwoVectors(mean / n + up, Vec3::UnitZ());
  // r (a + up) - up = R a + (R up - up): one matrix-vector product per sample (the same up to
  // rounding as rotating by the quaternion, at half the instructions).
  levelling_.rotation = r.toRotationMatrix();
  levelling_.offset = levelling_.rotation.col(2) * kGravity - up;
  Result out{r, window, r * orientation_at_t, &levelling_};
  if (!copy) return out;
  scratch_.resize(window.size());  // capacity reserved at construction: no allocation
  const StepWindow rotated{t, period, 0, 0.0, out.orientation_at_t, window, &levelling_};
  for (std::size_t i = 0; i < window.size(); ++i) {
    LevelledSample& o = scratch_[i];
    o.t = window[i].t;
    o.accel = rotated.accel(i);
    o.orientation = r * window[i].orientation;
  }
  out.samples = scratch_;
  out.levelling = nullptr;
  return out;
}

}  // namespace walkcompass
