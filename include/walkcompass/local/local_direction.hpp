// walkcompass — the walking direction of one step from its window of levelled samples
// (paper section 4.2). Two rule sets, selectable:
//  - LdeMethod::paper: look back from the heel strike to the change of sign of the forward
//    acceleration, take the maximum deceleration t_x before the strike, average a short
//    low-passed window around t_x and reverse the sign (section 4.2 "Filtering"). The forward
//    axis needed to read a "sign" is the principal axis of the stride's horizontal acceleration,
//    oriented like the previous estimate.
//  - LdeMethod::hwa: correlate the stride's horizontal acceleration with the forward profile
//    measured by the human-walk analysis (a matched filter; docs/research/human-walk-analysis.md). Over one full stride a
//    step-periodic profile is orthogonal to the limb's stride-periodic swing and to the lateral
//    sway that alternates between the legs, which is how the two legs are combined.
#pragma once

#include <optional>

#include "walkcompass/local/forward_template.hpp"
#include "walkcompass/local/step_window.hpp"
#include "walkcompass/local/swing_sign.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass {

/// Which rules the local direction estimator follows.
enum class LdeMethod {
  /// The paper's rules as written (section 4.2): look back from each heel strike to the sign
  /// change, take the window around the maximum deceleration before the strike, reverse the sign.
  paper,
  /// Corrected from the human-walk analysis: a stride-long matched filter of the horizontal,
  /// de-rotated acceleration against the forward-acceleration profile measured by HWA.
  hwa,
};

/// The per-step rule of the HWA method, chosen per placement by the human-walk analysis.
enum class StepRule {
  template_match,       ///< matched filter against the placement's forward profile
  vertical_covariance,  ///< horizontal acceleration that co-varies with the lagged vertical
  axis_sign,            ///< principal horizontal axis, signed by the vertical covariance
  best_of_pocket_templates,  ///< front- and back-pocket profiles, the stronger match wins
};

/// How the HWA method reads and filters the steps of one placement. Values and what they were
/// fitted on: docs/research/constants-local.md.
struct PlacementRule {
  StepRule rule = StepRule::vertical_covariance;
  double lag = 0.1;  ///< step periods, lag of the vertical signal (covariance rules)
  /// steps, length of the median filter (paper: "passed through a median filter").
  int median_steps = 5;
  /// true: the median takes steps of both legs (the phone does not move with a limb: palm);
  /// false: only steps of the same leg, whose limb phase matches (pocket, swing, ear).
  bool both_legs = false;
  /// Weight each step of the trimmed mean by its rule's strength (the size of the forward
  /// component found): a weak stride's direction is mostly noise (docs/research/local-direction.md,
  /// "Strength-weighted mean").
  bool weight_by_strength = false;
  /// deg: a stride whose two steps, matched on their own against the step-periodic profile
  /// (template_match), point further apart than this gives no estimate of its own
  /// (kStepStepsDisagree). On the body's midline (ear) the two steps of a stride move the phone
  /// alike, so what differs between them is not gait but a change of speed or a jerk; not for a
  /// phone on one limb (pocket, swing). >= 180: no test (docs/research/local-direction.md, "Steps that
  /// disagree").
  double max_step_disagreement_deg = 180.0;
  /// 1, the 1-sigma's factor on the spread of the filtered steps for this placement;
  /// 0: LocalDirectionSettings::sigma_per_spread.
  double sigma_per_spread = 0.0;
  /// 0..1, axis_sign only: the weight of the step-frequency part of the vertical covariance in
  /// the sign, against 1 for its stride-frequency part ("the hand is higher when it is in front
  /// of the body", right for every walker). The step-frequency part is mostly the levelled
  /// frame's tilt error and the pendulum's own centripetal acceleration, of either sign, larger
  /// the more vigorous the swing (docs/research/local-direction.md, "Swing sign"). 1 = the whole
  /// covariance, 0 = the stride-frequency part alone.
  double step_part_weight = 1.0;
};

/// Local walking direction (paper section 4.2). Every value, whether physical or fitted, and
/// what it was fitted on: docs/research/constants-local.md.
struct LocalDirectionSettings {
  LdeMethod method = LdeMethod::hwa;
  PlacementRule palm{.rule = StepRule::vertical_covariance,
                     .lag = 0.15,
                     .median_steps = 21,
                     .both_legs = true,
                     .weight_by_strength = true,
                     .sigma_per_spread = 0.73};
  PlacementRule pocket{.rule = StepRule::best_of_pocket_templates, .lag = 0.0};
  PlacementRule swing{.rule = StepRule::axis_sign, .lag = -0.1};
  PlacementRule ear{.rule = StepRule::template_match, .lag = 0.0, .max_step_disagreement_deg = 90.0};
  PlacementRule unknown{};  ///< the defaults of PlacementRule
  [[nodiscard]] const PlacementRule& rule_for(Placement p) const noexcept {
    switch (p) {
      case Placement::palm: return palm;
      case Placement::pocket: return pocket;
      case Placement::swing: return swing;
      case Placement::ear: return ear;
      case Placement::unknown: break;
    }
    return unknown;
  }
  double segment_lowpass_hz = 5.0;   ///< Hz, low-pass of the extracted segment (paper method)
  double paper_half_window = 0.05;   ///< s, half-width of the window around t_x (paper method)
  int warmup_steps = 2;              ///< steps before the first estimate is output
  double trim_deg = 30.0;  ///< deg, steps further than this from the median are left out of the mean
  /// steps (either leg) whose majority sets the sign (odd): 5 follows walking backward within 3
  /// steps (docs/research/local-direction.md, "Sign vote").
  int sign_steps = 5;
  /// In the swinging hand the sign is one decision per walk (per grip) instead, from the
  /// evidence of every stride summed in the device frame: the arm swings about an axis fixed in
  /// the phone while the grip holds, each stride's sign evidence is weak
  /// (docs/research/local-direction.md, "Swing sign").
  SwingSignSettings swing_sign{};
  /// rad/s: a stride turning faster than this about the vertical gives no estimate of its own
  /// (its output is the median of the previous ones); 45 deg/s, the corpus' validity rule.
  double max_turn_rate = 0.785;
  /// Re-level each stride window by its mean acceleration: over a stride the body returns to the
  /// same state, so a horizontal mean is the attitude filter's tilt error (docs/research/local-direction.md,
  /// "Stride re-levelling").
  bool relevel_stride = true;
  /// 0..1, pull of a palm estimate onto the phone's own levelled axis, the walk's screen pair
  /// (+-y portrait, +-x landscape): a phone held in front is looked at, so it points where its
  /// holder walks. 1 = the axis, 0 = the estimate. The pair comes from the phone's tilt
  /// (palm_min_tilt_deg), the sign from the edge ahead and the estimates (palm_reverse_steps);
  /// kStepOffPhoneAxis when the output is not near +y (docs/research/local-direction.md, "Palm:
  /// the phone's own axis").
  double palm_axis_prior = 1.0;
  /// s: in the palm the output is the phone's own direction of travel, which in a turn leads the
  /// filtered estimate toward the turn by atan(palm_turn_lead x yaw rate): the phone is held r
  /// ahead of the body's vertical axis, palm_turn_lead = r / walking speed. 0 = the estimate as
  /// filtered (docs/research/local-direction.md, "Turn lead in the palm").
  double palm_turn_lead = 0.5;
  /// steps (1..256): the palm prior's pair is the majority of the last this many steps' tilt.
  int palm_axis_hold_steps = 40;
  /// deg: tilted less than this from flat, a phone held in front says nothing by its tilt about
  /// which edge is ahead: an accelerometer bias of 1 m/s^2 tilts it 6 deg, and phones carried
  /// flat sit within 5 deg. Beyond it, the screen is turned toward the face, so the raised edge
  /// is ahead (landscape, or portrait upside down). Flatter: portrait, the top edge ahead.
  double palm_min_tilt_deg = 20.0;
  /// steps of evidence against the phone's edge ahead (the estimates' summed components along
  /// it, palm_sign_memory_steps) before the palm's output goes against it too (a phone held
  /// upside down, a walker stepping backward): ~10 steps of a fresh walk all against, ~5 s;
  /// a shorter run of the estimate's own sign errors after walking the right way is not enough.
  int palm_reverse_steps = 10;
  /// steps: the memory of the palm's evidence about the edge ahead (an exponential forgetting
  /// with this time constant): one decision per walk, as the swing's sign (design value, the
  /// same 40 steps; docs/research/local-direction.md, "Palm: the edge ahead").
  double palm_sign_memory_steps = 40.0;
  /// 1, 1-sigma of an estimate = sigma_per_spread x the median angle (deg) of the filtered steps
  /// from it, at least sigma_floor_deg (StepEvent::local_sigma_deg; docs/research/north.md, "Honest
  /// sigma").
  double sigma_per_spread = 1.56;
  double sigma_floor_deg = 5.0;  ///< deg
  /// 1: a stride whose forward signal (StepDirection::strength) is below this fraction of the
  /// median of the walk's last strength_steps (same placement) gives no direction of its own
  /// (kStepWeak): a walker slowing to a stop and starting again. 0 = off (docs/research/local-direction.md,
  /// "ms-ilc palm").
  double min_relative_strength = 0.25;
  /// steps (1..256) whose strengths form that median.
  int strength_steps = 40;
  /// steps of the walk (same placement) before any stride is judged weak.
  int min_strength_steps = 5;
};

struct StepDirection {
  Vec3 world = Vec3::Zero();  ///< unit horizontal direction in the levelled frame
  double strength = 0.0;      ///< m/s^2, size of the forward component found
  /// Cosine of the angle between the directions the stride's two steps give on their own
  /// (matched-filter rules, whose profile is step-periodic: both steps should agree); 1 where
  /// the rule does not measure it. Used by PlacementRule::max_step_disagreement_deg.
  double step_agreement = 1.0;
  /// rad per rad: how far the direction turns, at most, per radian of error in the levelled
  /// frame's vertical (vertical-covariance rule: |the vertical's lagged autocovariance| / |d|;
  /// 0 where the rule does not measure it). A tilt error lets the vertical bounce into the
  /// horizontal plane; where the bounce dwarfs the forward signal the direction cannot be
  /// resolved finer than this times the vertical's error (docs/research/local-direction.md, "ms-ilc palm").
  double tilt_sensitivity = 0.0;
  /// axis_sign with PlacementRule::step_part_weight below 1: whether the whole covariance signs
  /// the axis the same way as the weighted one (true where the rule does not weigh its parts).
  /// The swing's per-walk decision keeps both (SwingSign).
  bool whole_agrees = true;
  /// m^2/s^4, levelled frame: the weighted covariance that signed `world` (axis_sign with
  /// PlacementRule::step_part_weight below 1; zero elsewhere). The swing's per-walk decision adds
  /// two consecutive steps' (one per leg): a drift within the window that does not turn over with
  /// the leg cancels in the pair (docs/research/local-direction.md, "Swing sign").
  Vec3 sign_part = Vec3::Zero();
};

/// HWA rule: matched filter over [t - period, t + period).
[[nodiscard]] std::optional<StepDirection> hwa_step_direction(const StepWindow& w,
                                                              const ForwardTemplate& profile);

/// Vertical-covariance rule: d = sum over the stride of a_h(t) * a_up(t + lag * period). The
/// horizontal acceleration that goes with the vertical bounce points along the walking direction,
/// and its sign at the right lag is that of forward (HWA: docs/research/human-walk-analysis.md, "What the data show").
[[nodiscard]] std::optional<StepDirection> covariance_step_direction(const StepWindow& w,
                                                                     double lag);

/// Axis-and-sign rule (swing): the principal horizontal axis of the stride, oriented by the sign
/// of the vertical covariance at `lag`, its step-frequency part weighted by `step_part_weight`
/// (PlacementRule::step_part_weight; 1: the whole covariance).
[[nodiscard]] std::optional<StepDirection> axis_sign_step_direction(const StepWindow& w,
                                                                    double lag,
                                                                    double step_part_weight = 1.0);

/// The paper's rule. `previous` (levelled frame) orients the principal axis; may be empty.
[[nodiscard]] std::optional<StepDirection> paper_step_direction(
    const StepWindow& w, const LocalDirectionSettings& s, const std::optional<Vec3>& previous);

/// The HWA method's rule for `placement` (LocalDirectionSettings::rule_for), as the estimator
/// applies it to each step.
[[nodiscard]] std::optional<StepDirection> hwa_rule_step_direction(
    const StepWindow& w, Placement placement, const LocalDirectionSettings& s);

/// Principal axis of the horizontal acceleration over [t - period, t + period) (no sign).
[[nodiscard]] std::optional<Vec3> principal_axis(const StepWindow& w);

}  // namespace walkcompass
