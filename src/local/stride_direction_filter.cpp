#include "walkcompass/local/stride_direction_filter.hpp"

#include <algorithm>
#include <cmath>

#include "walkcompass/step_event.hpp"

namespace walkcompass {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Capacity of a ring sized by a setting (steps, clamped to 1..256).
std::size_t steps_capacity(int steps) { return static_cast<std::size_t>(std::clamp(steps, 1, 256)); }

// Component-wise median of unit vectors, re-projected perpendicular to `up` and normalised.
// `c` is scratch space (its capacity is reserved by the caller).
Vec3 median_direction(const std::vector<Vec3>& v, const Vec3& up, std::vector<double>& c) {
  Vec3 m;
  c.resize(v.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < v.size(); ++i) c[i] = v[i][k];
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
    m[k] = c[c.size() / 2];
  }
  m -= m.dot(up) * up;
  if (m.norm() < 1e-9) return v.back();
  return m.normalized();
}

}  // namespace

StrideDirectionFilter::WalkState::WalkState(const LocalDirectionSettings& s)
    : done(kMaxHistorySteps),
      axis_pairs(steps_capacity(s.palm_axis_hold_steps)),
      strengths(steps_capacity(s.strength_steps)),
      swing_sign(s.swing_sign) {}

StrideDirectionFilter::StrideDirectionFilter(const LocalDirectionSettings& settings)
    : s_(settings), fresh_(settings), state_(settings) {
  same.reserve(kMaxHistorySteps);
  same_w.reserve(kMaxHistorySteps);
  median_scratch.reserve(kMaxHistorySteps);
  spread_scratch.reserve(kMaxHistorySteps);
  offset_scratch.reserve(state_.strengths.capacity());
}

StrideEstimate StrideDirectionFilter::update(const StepWindow& w, Placement placement,
                                             std::optional<double> yaw_rate) {
  StrideEstimate out;
  const Vec3 up = w.orientation_at_t.conjugate() * Vec3::UnitZ();
  const PlacementRule& rule = s_.rule_for(placement);
  std::optional<StepDirection> dir;
  if (!yaw_rate)
    out.flags |= kStepIncomplete;
  else if (turning(*yaw_rate))
    out.flags |= kStepTurning;
  else if (w.period > 0.0)
    dir = step_direction(w, placement);
  screen(dir, rule, placement, out.flags);
  remember(dir, w, placement);
  // The swinging hand's sign evidence, per walk (the swing's strides only; a stride the
  // classifier calls otherwise does not move the phone in the hand, so it does not reset it).
  if (placement == Placement::swing && state_.done.back().valid && dir) {
    DoneStep& d = state_.done.back();
    // The weighted part's sign, read from this step's and the previous one's sum (the two
    // legs' windows): what keeps its sign from one heel strike to the next while the stride's
    // own part turns over with the leg cancels (docs/research/local-direction.md, "Swing sign").
    const Vec3 pair = dir->sign_part + state_.previous_sign_part;
    const bool pair_flips = dir->sign_part.norm() > 0.0 && pair.dot(dir->world) < 0.0;
    state_.previous_sign_part = dir->sign_part;
    state_.swing_sign.add(pair_flips ? Vec3(-d.local) : d.local, dir->whole_agrees != pair_flips);
    // The other placements' sign vote reads the recent steps' signs: it keeps reading the
    // whole covariance's, whatever PlacementRule::step_part_weight the swing's own decision uses.
    if (!dir->whole_agrees) d.local = -d.local;
  }
  if (!gather(rule, w.index)) {
    out.flags |= kStepWarmingUp;
    return out;
  }
  Vec3 axis = signed_by_vote(filtered_axis(rule, up), placement);
  // The palm's screen-axis prior and turn lead are ours, not the paper's: its rules as written
  // (LdeMethod::paper) go without them.
  if (placement == Placement::palm && s_.method != LdeMethod::paper) {
    axis = apply_axis_prior(axis, up, out.flags);
    axis = apply_turn_lead(axis, up);
  }
  out.local = axis;
  out.sigma_deg = local_sigma(axis, rule);
  return out;
}

// A stride turning fast about the vertical gives no estimate of its own: over a stride the limb
// returns to the same phase, so the rotation between its ends is the body's turn.
bool StrideDirectionFilter::turning(double yaw_rate) {
  state_.yaw_rate = yaw_rate;
  return std::abs(yaw_rate) > s_.max_turn_rate;
}

// The raw direction of one stride by the method's per-step rule (levelled frame).
std::optional<StepDirection> StrideDirectionFilter::step_direction(const StepWindow& w,
                                                                   Placement placement) {
  if (s_.method != LdeMethod::paper) return hwa_rule_step_direction(w, placement, s_);
  std::optional<StepDirection> dir = paper_step_direction(w, s_, state_.previous_world);
  if (dir && state_.previous_world) {
    // Paper: the resultant of the primary and secondary legs' vectors cancels the sway.
    const Vec3 sum = dir->world + *state_.previous_world;
    state_.previous_world = dir->world;
    if (sum.norm() > 1e-9) dir->world = sum.normalized();
  } else if (dir) {
    state_.previous_world = dir->world;
  }
  return dir;
}

// Strides that carry something other than the gait neither vote nor enter the median.
void StrideDirectionFilter::screen(std::optional<StepDirection>& dir, const PlacementRule& rule,
                                   Placement placement, std::uint32_t& flags) {
  // Two steps that disagree: a change of speed into or out of a turn (docs/research/local-direction.md, "Steps
  // that disagree").
  if (dir && rule.max_step_disagreement_deg < 180.0 &&
      dir->step_agreement < std::cos(rule.max_step_disagreement_deg * kPi / 180.0)) {
    dir.reset();
    flags |= kStepStepsDisagree;
  }
  if (dir && s_.method != LdeMethod::paper && weak_stride(*dir, placement)) {
    dir.reset();
    flags |= kStepWeak;
  }
}

// Keeps the stride's raw direction (device frame at its heel strike) for the filter.
void StrideDirectionFilter::remember(const std::optional<StepDirection>& dir, const StepWindow& w,
                                     Placement /*placement*/) {
  DoneStep d;
  d.index = w.index;
  if (dir) {
    d.local = (w.orientation_at_t.conjugate() * dir->world).normalized();
    d.strength = dir->strength;
    d.valid = true;
    ++state_.estimates;
  }
  state_.done.push_back(d);  // full: the oldest step leaves
}

// The steps the median filter combines, newest first, into `same`: the recent valid steps of the
// same leg (the phone sits on the same limb at the same phase, so their device-frame directions
// agree, through turns too) or of both legs (palm). False while warming up.
bool StrideDirectionFilter::gather(const PlacementRule& rule, std::uint64_t index) {
  same.clear();
  same_w.clear();
  for (auto it = state_.done.rbegin(); it != state_.done.rend(); ++it) {
    if (it->valid && (rule.both_legs || (it->index % 2) == (index % 2))) {
      same.push_back(it->local);
      same_w.push_back(it->strength);
    }
    if (static_cast<int>(same.size()) >= rule.median_steps) break;
  }
  return !same.empty() && state_.estimates >= s_.warmup_steps;
}

// Median filter (paper: "to remove random jerks") of the axis, then the mean of the steps within
// trim_deg of that median: the median rejects the jerks, the mean of the rest is the more
// efficient estimate of what remains.
Vec3 StrideDirectionFilter::filtered_axis(const PlacementRule& rule, const Vec3& up) {
  // Align every vector with the newest one before the median: the median gives the axis.
  for (auto& v : same)
    if (v.dot(same.front()) < 0.0) v = -v;
  Vec3 axis = median_direction(same, up, median_scratch);
  if (s_.trim_deg > 0.0) {
    const double cos_trim = std::cos(s_.trim_deg * 3.14159265358979 / 180.0);
    Vec3 sum = Vec3::Zero();
    // Each step weighted by the size of the forward component its rule found
    // (StepDirection::strength): a weak stride's direction is mostly noise.
    for (std::size_t i = 0; i < same.size(); ++i) {
      const double weight = rule.weight_by_strength ? same_w[i] : 1.0;
      if (same[i].dot(axis) >= cos_trim) sum += weight * same[i];
    }
    sum -= sum.dot(up) * up;
    if (sum.norm() > 1e-9) axis = sum.normalized();
  }
  return axis;
}

// The sign: majority of the last sign_steps valid steps of either leg (device frames differ
// between the legs by the limb's rotation, far less than 90 deg), so that a real reversal
// (walking backward) is followed within three steps while up to two flips in a row are voted out.
// In the swinging hand: the walk's evidence instead (SwingSign), unless its memory is 0.
Vec3 StrideDirectionFilter::signed_by_vote(Vec3 axis, Placement placement) const {
  if (placement == Placement::swing && s_.swing_sign.memory_steps > 0.0)
    return state_.swing_sign.orient(axis);
  int vote = 0, voters = 0;
  for (auto it = state_.done.rbegin(); it != state_.done.rend() && voters < s_.sign_steps; ++it) {
    if (!it->valid) continue;
    vote += it->local.dot(axis) >= 0.0 ? 1 : -1;
    ++voters;
  }
  return vote < 0 ? Vec3(-axis) : axis;
}

// 1-sigma of the local direction: the median angle of the filtered steps from the result,
// scaled so that ~68% of the errors fall within it (docs/research/north.md, "Honest sigma"): the
// filter's output errs mostly by what its steps disagree on.
double StrideDirectionFilter::local_sigma(const Vec3& axis, const PlacementRule& rule) {
  spread_scratch.clear();
  for (const auto& v : same)
    spread_scratch.push_back(std::acos(std::clamp(std::abs(v.dot(axis)), 0.0, 1.0)) / kPi * 180.0);
  if (spread_scratch.empty()) return s_.sigma_floor_deg;
  auto mid = spread_scratch.begin() + static_cast<std::ptrdiff_t>(spread_scratch.size() / 2);
  std::nth_element(spread_scratch.begin(), mid, spread_scratch.end());
  const double k = rule.sigma_per_spread > 0.0 ? rule.sigma_per_spread : s_.sigma_per_spread;
  return std::max(s_.sigma_floor_deg, k * *mid);
}

// Palm prior: a phone held in front is looked at, so it points where its holder walks: the
// output is the walk's levelled screen axis (+-y portrait, +-x landscape). The estimates'
// offset from that axis is no evidence of a phone held off square: on every held-in-front set
// the phone's axis is nearer the walk than the estimate, and a fifth of the estimates stray
// 20-60 deg (docs/research/local-direction.md, "Palm: the phone's own axis").
Vec3 StrideDirectionFilter::apply_axis_prior(const Vec3& axis, const Vec3& gravity_dir,
                                             std::uint32_t& flags) {
  const LocalDirectionSettings& ls = s_;
  if (ls.palm_axis_prior <= 0.0) return axis;
  // Per screen-axis pair (y: portrait, x: landscape), its levelled axis on the estimate's side.
  struct Pair {
    Vec3 axis = Vec3::Zero();
    double dot = -2.0;
    bool level = false;
  };
  Pair pairs[2];
  for (int k = 0; k < 2; ++k) {
    const Vec3 a = k == 0 ? Vec3::UnitY() : Vec3::UnitX();
    Vec3 h = a - a.dot(gravity_dir) * gravity_dir;
    if (h.norm() < 0.3) continue;  // this axis points mostly up or down
    h.normalize();
    if (h.dot(axis) < 0.0) h = -h;
    pairs[k] = {h, h.dot(axis), true};
  }
  if (!pairs[0].level && !pairs[1].level) return axis;  // the phone lies on its side
  // The walk's pair, from how the phone is tilted, not from the estimates (on real walks they
  // stray past 45 deg for long stretches): a phone looked at while walking has its screen
  // turned toward the face, so its far edge, the one ahead, is the uphill one. The uphill
  // direction in the screen plane is gravity's "up" there; its larger component names the pair.
  // Held flatter than palm_min_tilt_deg the tilt says nothing: portrait.
  const Vec3 uphill(gravity_dir.x(), gravity_dir.y(), 0.0);
  const bool tilted = uphill.norm() > std::sin(ls.palm_min_tilt_deg * kPi / 180.0);
  // Landscape only where the uphill edge is clearly a long one (x at least twice y: within
  // 27 deg of the x axis); a phone rolled toward a corner is read as portrait.
  state_.axis_pairs.push_back(tilted && pairs[1].level && std::abs(uphill.x()) > 2.0 * std::abs(uphill.y()) ? 1 : 0);
  int landscape = 0;
  for (const int v : state_.axis_pairs) landscape += v;
  const bool held_landscape =
      !pairs[0].level || (pairs[1].level && 2 * landscape > static_cast<int>(state_.axis_pairs.size()));
  Pair best = pairs[held_landscape ? 1 : 0];
  // Ahead: portrait, the top edge (+y), whatever the tilt: phones held in front are tipped
  // either way (looked at, the top edge up; carried flat, often tipped forward by 20 deg and
  // more); landscape, the uphill end. The output goes against it only when the walk's
  // estimates do by palm_reverse_steps steps of evidence (each step adds its estimate's
  // component along the edge ahead, forgotten over palm_sign_memory_steps): a phone held upside
  // down, or a walker stepping backward; a run of the estimate's own sign errors after a long
  // walk the right way does not.
  const Vec3 ahead_device = held_landscape ? Vec3(uphill.x() >= 0.0 ? 1.0 : -1.0, 0.0, 0.0) : Vec3(Vec3::UnitY());
  const bool against = best.axis.dot(ahead_device) < 0.0;
  const Vec3 toward_ahead = against ? Vec3(-best.axis) : best.axis;
  const double keep = 1.0 - 1.0 / std::max(ls.palm_sign_memory_steps, 1.0);
  state_.palm_against = keep * state_.palm_against - axis.dot(toward_ahead);
  const bool reversed = state_.palm_against > static_cast<double>(ls.palm_reverse_steps);
  if (against != reversed) best.axis = -best.axis;
  const double w = ls.palm_axis_prior;
  const Vec3 m = (1.0 - w) * axis + w * best.axis;
  const Vec3 out = m.norm() > 1e-9 ? Vec3(m.normalized()) : axis;
  // Off the phone's own axis: landscape or pointed against the walk (more than 45 deg from +y).
  Vec3 y = Vec3::UnitY() - Vec3::UnitY().dot(gravity_dir) * gravity_dir;
  if (y.norm() < 0.3 || y.normalized().dot(out) < std::cos(45.0 * kPi / 180.0)) flags |= kStepOffPhoneAxis;
  return out;
}

// A stride whose forward signal is a small fraction of the walk's recent median (same
// placement: the rules' strengths have different units) carries no direction: the walker is
// slowing, stopping or starting. Every stride's strength enters the median, weak ones too, so
// that a walk that goes on more softly is followed after a while.
bool StrideDirectionFilter::weak_stride(const StepDirection& dir, Placement where) {
  const double f = s_.min_relative_strength;
  if (!(f > 0.0)) return false;
  if (where != state_.strengths_placement) {
    state_.strengths.clear();
    state_.strengths_placement = where;
  }
  const auto enough = static_cast<std::size_t>(std::max(s_.min_strength_steps, 1));
  const bool weak = state_.strengths.size() >= enough && dir.strength < f * median_of(state_.strengths);
  state_.strengths.push_back(dir.strength);
  return weak;
}

// The median of a ring's values (0 when empty), in offset_scratch (capacity reserved).
double StrideDirectionFilter::median_of(const RingBuffer<double>& values) {
  if (values.empty()) return 0.0;
  offset_scratch.assign(values.begin(), values.end());
  const auto mid = offset_scratch.begin() + static_cast<std::ptrdiff_t>(offset_scratch.size() / 2);
  std::nth_element(offset_scratch.begin(), mid, offset_scratch.end());
  return *mid;
}

// Turn lead in the palm: the phone is held ahead of the body's vertical axis (by r), so while
// the walker turns at w it also moves sideways, at w r against the walking speed v: its own
// direction of travel is the filtered (stride-long, turn-blind) estimate turned toward the
// turn by atan(w r / v). r / v = palm_turn_lead (s); w = the stride's yaw rate, centred on
// the step (docs/research/local-direction.md, "Turn lead in the palm").
Vec3 StrideDirectionFilter::apply_turn_lead(const Vec3& axis, const Vec3& gravity_dir) const {
  const double k = s_.palm_turn_lead;
  if (k == 0.0) return axis;
  return Eigen::AngleAxisd(std::atan(k * state_.yaw_rate), gravity_dir) * axis;
}

}  // namespace walkcompass
