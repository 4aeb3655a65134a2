#include "set_option.hpp"

#include <charconv>
#include <string>

#include "options.hpp"

namespace walkcompass::cli {

namespace {

using Setter = void (*)(EstimatorSettings&, double);

struct Settable {
  std::string_view path;
  Setter set;
};

// WC_SET(member path): the path is both the accessor and the name; bools take 0 / 1, ints are
// rounded toward zero.
#define WC_SET(path)                                                                   \
  Settable {                                                                           \
    #path, [](EstimatorSettings& s, double v) {                                        \
      s.path = static_cast<std::remove_reference_t<decltype(s.path)>>(v);              \
    }                                                                                  \
  }
#define WC_SET_RULE(p)                                                               \
  WC_SET(local.p.lag), WC_SET(local.p.median_steps), WC_SET(local.p.both_legs),      \
      WC_SET(local.p.weight_by_strength), WC_SET(local.p.max_step_disagreement_deg), \
      WC_SET(local.p.sigma_per_spread), WC_SET(local.p.step_part_weight)

// The constants of the step detector, the stride filter, the swing sign and the placement
// classifier (constants-local.md); the others have options of their own or are not fitted.
const Settable kSettables[] = {
    WC_SET(steps.min_prominence),
    WC_SET(steps.relative_threshold),
    WC_SET(steps.lowpass_hz),
    WC_SET(steps.min_interval),
    WC_SET(steps.confirm_delay),
    WC_SET(steps.peak_memory),
    WC_SET_RULE(palm),
    WC_SET_RULE(pocket),
    WC_SET_RULE(swing),
    WC_SET_RULE(ear),
    WC_SET_RULE(unknown),
    WC_SET(local.trim_deg),
    WC_SET(local.sign_steps),
    WC_SET(local.relevel_stride),
    WC_SET(local.max_turn_rate),
    WC_SET(local.palm_axis_prior),
    WC_SET(local.palm_turn_lead),
    WC_SET(local.palm_axis_hold_steps),
    WC_SET(local.palm_min_tilt_deg),
    WC_SET(local.palm_reverse_steps),
    WC_SET(local.palm_sign_memory_steps),
    WC_SET(local.swing_sign.memory_steps),
    WC_SET(local.swing_sign.min_majority_steps),
    WC_SET(local.sigma_per_spread),
    WC_SET(local.sigma_floor_deg),
    WC_SET(local.min_relative_strength),
    WC_SET(local.strength_steps),
    WC_SET(local.min_strength_steps),
    WC_SET(placement.window),
    WC_SET(placement.min_confidence),
    WC_SET(placement.swing_max_up_y),
    WC_SET(placement.frame_free),
    WC_SET(placement.limb_min_rotation),
    WC_SET(placement.limb_min_swing_deg),
    WC_SET(placement.limb_min_step_chord),
    WC_SET(placement.screen_up_limb_min_hv),
    WC_SET(placement.swing_min_score),
    WC_SET(placement.palm_min_up_z),
    WC_SET(placement.posture_window),
    WC_SET(placement.posture_change_deg),
};

#undef WC_SET_RULE
#undef WC_SET

}  // namespace

void apply_set(EstimatorSettings& s, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw UsageError("--set '" + std::string(assignment) + "': expected PATH=VALUE");
  const std::string_view path = assignment.substr(0, eq);
  const std::string_view text = assignment.substr(eq + 1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size())
    throw UsageError("--set " + std::string(path) + ": '" + std::string(text) +
                     "' is not a number");
  for (const Settable& e : kSettables)
    if (e.path == path) {
      e.set(s, v);
      return;
    }
  std::string paths;
  for (const Settable& e : kSettables) (paths += paths.empty() ? "" : ", ") += e.path;
  throw UsageError("--set: no setting '" + std::string(path) + "'; the paths: " + paths);
}

std::vector<std::string_view> settable_paths() {
  std::vector<std::string_view> out;
  for (const Settable& e : kSettables) out.push_back(e.path);
  return out;
}

}  // namespace walkcompass::cli
