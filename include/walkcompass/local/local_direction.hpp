// walkcompass — the walking direction of one step from its window of levelled samples
// (paper section 4.2). Two rule sets, selectable:
//  - LdeMethod::paper: look back from the heel strike to the change of sign of the forward
//    acceleration, take the maximum deceleration t_x before the strike, average a short
//    low-passed window around t_x and reverse the sign (section 4.2 "Filtering"). The forward
//    axis needed to read a "sign" is the principal axis of the stride's horizontal acceleration,
//    oriented like the previous estimate.
//  - LdeMethod::hwa: correlate the stride's horizontal acceleration with the forward profile
//    measured by the human-walk analysis (a matched filter; docs/hwa.md). Over one full stride a
//    step-periodic profile is orthogonal to the limb's stride-periodic swing and to the lateral
//    sway that alternates between the legs, which is how the two legs are combined.
#pragma once

#include <optional>

#include "walkcompass/local/forward_template.hpp"
#include "walkcompass/local/step_window.hpp"
#include "walkcompass/settings.hpp"

namespace walkcompass {

struct StepDirection {
  Vec3 world = Vec3::Zero();  ///< unit horizontal direction in the levelled frame
  double strength = 0.0;      ///< m/s^2, size of the forward component found
  double lateral = 0.0;       ///< m/s^2, size of the orthogonal component (quality)
  /// Cosine of the angle between the directions the stride's two steps give on their own
  /// (matched-filter rules, whose profile is step-periodic: both steps should agree); 1 where
  /// the rule does not measure it. Used by PlacementRule::max_step_disagreement_deg.
  double step_agreement = 1.0;
  /// rad per rad: how far the direction turns, at most, per radian of error in the levelled
  /// frame's vertical (vertical-covariance rule: |the vertical's lagged autocovariance| / |d|;
  /// 0 where the rule does not measure it). A tilt error lets the vertical bounce into the
  /// horizontal plane; where the bounce dwarfs the forward signal the direction cannot be
  /// resolved finer than this times the vertical's error (docs/accuracy.md, "ms-ilc palm").
  double tilt_sensitivity = 0.0;
};

/// HWA rule: matched filter over [t - period, t + period).
[[nodiscard]] std::optional<StepDirection> hwa_step_direction(const StepWindow& w,
                                                              const ForwardTemplate& profile);

/// Vertical-covariance rule: d = sum over the stride of a_h(t) * a_up(t + lag * period). The
/// horizontal acceleration that goes with the vertical bounce points along the walking direction,
/// and its sign at the right lag is that of forward (HWA: docs/hwa.md, "Sign rule").
[[nodiscard]] std::optional<StepDirection> covariance_step_direction(const StepWindow& w,
                                                                     double lag);

/// Axis-and-sign rule (swing): the principal horizontal axis of the stride, oriented by the sign
/// of the vertical covariance at `lag`.
[[nodiscard]] std::optional<StepDirection> axis_sign_step_direction(const StepWindow& w,
                                                                    double lag);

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
