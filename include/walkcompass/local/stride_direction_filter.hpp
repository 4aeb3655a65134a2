// walkcompass — the walking direction of each stride, filtered over the walk (paper section 4.2,
// "Filtering"): the per-step rule of the chosen method, the quality checks that keep a stride out
// of the filter (turning, steps that disagree, weak forward signal), the median / trimmed mean of
// the recent steps, the sign vote, the palm's screen-axis prior and turn lead, and the 1-sigma.
//
// Fixed memory: every buffer is allocated at construction; update() and reset() never allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "walkcompass/local/local_direction.hpp"
#include "walkcompass/local/step_window.hpp"
#include "walkcompass/local/swing_sign.hpp"
#include "walkcompass/ring_buffer.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass {

/// The filtered direction of one stride.
struct StrideEstimate {
  /// Walking direction, device frame at the heel strike, unit, perpendicular to gravity; empty
  /// while warming up.
  std::optional<Vec3> local;
  std::optional<double> sigma_deg;  ///< deg, 1-sigma of `local` (StepEvent::local_sigma_deg)
  std::uint32_t flags = 0;          ///< StepFlags: kStepTurning, kStepIncomplete, kStepWeak, ...
};

class StrideDirectionFilter {
 public:
  explicit StrideDirectionFilter(const LocalDirectionSettings& settings = {});

  /// One stride: its window (StepWindow::orientation_at_t gives the vertical), the placement of
  /// its step and its turn rate about the vertical (rad/s, counter-clockwise seen from above;
  /// empty when the stride is incomplete). Strides come in heel-strike order.
  StrideEstimate update(const StepWindow& window, Placement placement,
                        std::optional<double> yaw_rate);
  /// A new walk (after a sensor gap): every step seen so far is forgotten.
  void reset() { state_ = fresh_; }

  /// Steps kept for the median filter.
  static constexpr std::size_t kMaxHistorySteps = 64;

 private:
  struct DoneStep {
    std::uint64_t index = 0;
    Vec3 local = Vec3::Zero();  // raw per-step direction, device frame at its heel strike
    double strength = 0.0;      // StepDirection::strength (weight in the trimmed mean)
    bool valid = false;
  };
  // Everything a walk accumulates; a reset re-assigns it.
  struct WalkState {
    explicit WalkState(const LocalDirectionSettings& s);
    RingBuffer<DoneStep> done;  // the last kMaxHistorySteps steps' raw directions
    RingBuffer<int> axis_pairs;  // palm: which screen pair each step's tilt named (0: y, 1: x)
    // The last strength_steps steps' StepDirection::strength (their rule's units) and their
    // placement: the walk's typical forward signal (min_relative_strength).
    RingBuffer<double> strengths;
    Placement strengths_placement = Placement::unknown;
    double yaw_rate = 0.0;  // rad/s, of the last complete stride (counter-clockwise from above)
    std::optional<Vec3> previous_world;  // last raw direction, levelled frame (paper method)
    int estimates = 0;                   // valid steps so far
    double palm_against = 0.0;  // palm: the estimates' summed evidence against the edge ahead (steps)
    SwingSign swing_sign;                // the swinging hand's per-walk sign evidence
    // m^2/s^4, levelled frame: the last swing step's StepDirection::sign_part (zero: none yet)
    Vec3 previous_sign_part = Vec3::Zero();
  };

  bool turning(double yaw_rate);
  std::optional<StepDirection> step_direction(const StepWindow& w, Placement placement);
  void screen(std::optional<StepDirection>& dir, const PlacementRule& rule, Placement placement,
              std::uint32_t& flags);
  void remember(const std::optional<StepDirection>& dir, const StepWindow& w, Placement placement);
  bool gather(const PlacementRule& rule, std::uint64_t index);
  Vec3 filtered_axis(const PlacementRule& rule, const Vec3& up);
  Vec3 signed_by_vote(Vec3 axis, Placement placement) const;
  bool weak_stride(const StepDirection& dir, Placement where);
  Vec3 apply_axis_prior(const Vec3& axis, const Vec3& gravity_dir, std::uint32_t& flags);
  Vec3 apply_turn_lead(const Vec3& axis, const Vec3& gravity_dir) const;
  double local_sigma(const Vec3& axis, const PlacementRule& rule);
  double median_of(const RingBuffer<double>& values);

  LocalDirectionSettings s_;
  WalkState fresh_;  // a new walk's state: reset() copies it (no allocation)
  WalkState state_;
  // Scratch space, capacities reserved at construction.
  std::vector<Vec3> same;            // the steps the median filter combines
  std::vector<double> same_w;        // their strengths
  std::vector<double> median_scratch;
  std::vector<double> spread_scratch;
  std::vector<double> offset_scratch;
};

}  // namespace walkcompass
