#include "walkcompass/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "walkcompass/attitude/attitude_filter.hpp"
#include "walkcompass/gait/step_detector.hpp"
#include "walkcompass/global/global_direction.hpp"
#include "walkcompass/local/local_direction.hpp"
#include "walkcompass/local/placement_classifier.hpp"
#include "walkcompass/ring_buffer.hpp"

namespace walkcompass {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2
constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxHistorySteps = 64;  // steps kept for the median filter (bounded)
// The window of a step is one stride centred on its heel strike plus this margin on each side
// (in step periods), so that lagged samples of the covariance rules stay inside it.
constexpr double kWindowMargin = 0.5;
constexpr double kPlacementDecisionInterval = 0.1;  // s between placement decisions

// Fixed memory: every buffer of the estimator is allocated once, in the constructor, and push()
// and poll() never allocate (docs/performance.md, "Fixed memory").
//
// The accelerometer history holds `settings.history` seconds at up to this rate (Hz): 2,502
// samples of 64 B for the default 5 s (phones typically deliver 50-200 Hz; the fastest modes
// of some reach a few hundred). A faster stream does not make the buffer grow: the oldest are
// dropped before they are `history` old, counted (Impl::dropped_samples), and a step whose
// window lost samples that way is flagged kStepIncomplete.
constexpr double kMaxAccelerometerRate = 500.0;
// Heel strikes waiting for the samples that follow them (at most ~1.5 periods + the detector's
// confirmation, i.e. 2-4 in practice; min_interval 0.28 s bounds it near 10). If it were full,
// the oldest is completed early with the samples there are.
constexpr std::size_t kMaxPendingSteps = 32;
// Events not yet polled (216 B each: 110 KB). Polled after every push there are at most a few
// (finish() adds the pending ones); this leaves ~4 minutes of walking for a caller that polls
// late. Beyond it the oldest are overwritten (counted, Impl::dropped_events).
constexpr std::size_t kMaxQueuedEvents = 512;
// The window is a view into the history: when it wraps around the ring's end it is copied into
// a scratch vector reserved at construction (true: keep the history contiguous by storing every
// sample twice instead; measured in docs/performance.md).
constexpr bool kMirrorHistory = false;

std::size_t history_capacity(double history_s) {
  if (!(history_s > 0.0)) return 2;
  return static_cast<std::size_t>(std::ceil(kMaxAccelerometerRate * history_s)) + 2;
}

struct PendingStep {
  HeelStrike strike;
  std::uint64_t index = 0;
  double period = 0.0;
  Placement placement = Placement::unknown;
  bool gap_reset = false;
};

const LevelledSample& nearest(std::span<const LevelledSample> v, double t) {
  auto it = std::lower_bound(v.begin(), v.end(), t,
                             [](const LevelledSample& s, double x) { return s.t < x; });
  if (it == v.end()) return v.back();
  if (it != v.begin() && (t - std::prev(it)->t) < (it->t - t)) return *std::prev(it);
  return *it;
}

struct DoneStep {
  std::uint64_t index = 0;
  Vec3 local = Vec3::Zero();  // raw per-step direction, device frame at its heel strike
  double strength = 0.0;      // StepDirection::strength (weight in the trimmed mean)
  bool valid = false;
};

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

struct Estimator::Impl {
  explicit Impl(const EstimatorSettings& s)
      : settings(s),
        attitude(s.attitude),
        detector(s.steps),
        classifier(s.placement),
        global(s.global),
        buffer(history_capacity(s.history)),
        pending(kMaxPendingSteps),
        done(kMaxHistorySteps),
        out(kMaxQueuedEvents),
        axis_offsets_y(static_cast<std::size_t>(std::clamp(s.local.palm_axis_hold_steps, 1, 256))),
        axis_offsets_x(axis_offsets_y.capacity()),
        axis_pairs(axis_offsets_y.capacity()),
        tilt_sensitivities(axis_offsets_y.capacity()),
        strengths(static_cast<std::size_t>(std::clamp(s.local.strength_steps, 1, 256))) {
    offset_scratch.reserve(std::max(axis_offsets_y.capacity(), strengths.capacity()));
    if constexpr (!kMirrorHistory) window_scratch.reserve(buffer.capacity());
    same.reserve(kMaxHistorySteps);
    same_w.reserve(kMaxHistorySteps);
    median_scratch.reserve(kMaxHistorySteps);
    relevel_scratch.reserve(buffer.capacity());
    spread_scratch.reserve(kMaxHistorySteps);
  }

  EstimatorSettings settings;
  AttitudeFilter attitude;
  StepDetector detector;
  PlacementClassifier classifier;
  GlobalDirection global;
  bool have_mag = false;
  StepObserver observer;

  // The last `history` seconds of accelerometer samples, time-sorted.
  RingBuffer<LevelledSample, kMirrorHistory> buffer;
  std::vector<LevelledSample> window_scratch;  // a window that wraps (capacity fixed)
  std::vector<LevelledSample> relevel_scratch;
  AccelLevelling stride_levelling;  // the current step's re-levelling (relevel())
  double last_turn_rate = 0.0;       // rad/s, of the last complete stride about the vertical
  double last_yaw_rate = 0.0;        // rad/s, the same signed (counter-clockwise seen from above)
  std::vector<double> spread_scratch;
  RingBuffer<PendingStep> pending;  // heel strikes waiting for the samples that follow them
  RingBuffer<DoneStep> done;        // the last kMaxHistorySteps steps' raw directions
  RingBuffer<StepEvent> out;        // events not yet polled
  // deg, palm estimates from the phone's levelled +-y and +-x axes; which pair was nearer (0: y)
  RingBuffer<double> axis_offsets_y, axis_offsets_x;
  RingBuffer<int> axis_pairs;
  std::vector<double> offset_scratch;  // their median (capacity reserved)
  RingBuffer<double> tilt_sensitivities;  // rad/rad, the last palm steps' (StepDirection)
  // The last strength_steps steps' StepDirection::strength (their rule's units) and their
  // placement: the walk's typical forward signal (min_relative_strength).
  RingBuffer<double> strengths;
  Placement strengths_placement = Placement::unknown;
  std::vector<Vec3> same;              // median filter scratch (capacity kMaxHistorySteps)
  std::vector<double> same_w;         // their strengths (capacity kMaxHistorySteps)
  std::vector<double> median_scratch;  // median_direction scratch (capacity kMaxHistorySteps)
  std::size_t dropped_samples = 0;  // history samples dropped early (accelerometer too fast)
  double last_dropped_t = -1e300;   // time of the newest of them (since the last gap reset)
  std::size_t dropped_events = 0;   // events overwritten before they were polled
  std::optional<Vec3> previous_world;  // last raw direction, levelled frame (paper mode)

  double last_t = -1e300;
  double last_sensor_t[3] = {-1e300, -1e300, -1e300};
  bool have_gyro = false;
  bool gap_flag = false;
  std::uint64_t strikes = 0;  // heel strikes since the last reset
  std::uint64_t emitted = 0;
  std::size_t rejected = 0;
  std::size_t gap_resets = 0;
  double last_gap_t = 0.0;
  double last_gap_length = 0.0;
  std::uint64_t primary_parity = 0;
  double parity_height[2] = {0.0, 0.0};
  int estimates = 0;
  int turn_holdoff = 0;  // steps still to skip after a sharp turn
  Placement placement = Placement::unknown;  // the classifier's latest decision
  double placement_decided_t = -1e300;

  void soft_reset(double t, double gap) {
    ++gap_resets;
    last_gap_t = t;
    last_gap_length = gap;
    // Without samples the attitude was not followed either: level it again from the next
    // accelerometer sample (the gyroscope's own timing restarts with it).
    attitude.reset();
    detector.reset();
    global.reset();  // the gyroscope did not integrate across the gap: north must be re-found
    buffer.clear();
    pending.clear();
    done.clear();
    axis_offsets_y.clear();
    axis_offsets_x.clear();
    axis_pairs.clear();
    tilt_sensitivities.clear();
    strengths.clear();
    last_turn_rate = 0.0;
    last_yaw_rate = 0.0;
    last_dropped_t = -1e300;
    previous_world.reset();
    strikes = 0;
    estimates = 0;
    parity_height[0] = parity_height[1] = 0.0;
    gap_flag = true;
  }

  Placement current_placement() const {
    const auto d = classifier.decide();
    return d.confidence >= settings.placement.min_confidence ? d.placement : Placement::unknown;
  }

  double anchor_value(const Vec3& a, const Vec3& up, Placement p) const {
    // The paper anchors pocket steps on the sum of the axes (kept for LdeMethod::paper); on
    // oxford-steps the acceleration along gravity finds them better (F1 0.98 against 0.87), so
    // the HWA method uses it everywhere.
    const bool sum = settings.steps.force_anchor
                         ? settings.steps.sum_of_axes
                         : (settings.local.method == LdeMethod::paper && p == Placement::pocket);
    if (sum) return a.x() + a.y() + a.z() - kGravity * (up.x() + up.y() + up.z());
    return a.dot(up) - kGravity;
  }

  void push(const SensorSample& s) {
    const int k = static_cast<int>(s.kind);
    // All four numbers finite in one test: x - x is 0 for a finite x and NaN otherwise.
    const Vec3 v_zero = s.v - s.v;
    const double finite_zero = (s.t - s.t) + v_zero.x() + v_zero.y() + v_zero.z();
    if (s.t < last_sensor_t[k] || !(finite_zero == 0.0)) {
      ++rejected;
      return;
    }
    // A gap resets once: the other sensors' samples after the same hole find the state already
    // reset while they were silent.
    if (last_sensor_t[k] > -1e299 && s.t - last_sensor_t[k] > settings.gap_reset &&
        !(gap_resets > 0 && last_sensor_t[k] < last_gap_t))
      soft_reset(s.t, s.t - last_sensor_t[k]);
    last_sensor_t[k] = s.t;
    last_t = std::max(last_t, s.t);
    switch (s.kind) {
      case SensorKind::gyroscope:
        have_gyro = true;
        attitude.update_gyroscope(s.t, s.v);
        classifier.update_gyroscope(s.t, s.v);
        break;
      case SensorKind::magnetometer:
        // North in the levelled frame (global direction, paper section 4.3).
        if (attitude.initialised()) {
          global.update_magnetometer(s.t, s.v, attitude.orientation());
          have_mag = true;
        }
        break;
      case SensorKind::accelerometer:
        on_accelerometer(s.t, s.v);
        break;
    }
  }

  void on_accelerometer(double t, const Vec3& a) {
    const Vec3 up = attitude.update_accelerometer(t, a);
    const Quat& q = attitude.orientation();
    classifier.update_accelerometer(t, a, up);
    LevelledSample ls{t, q * a - Vec3(0.0, 0.0, kGravity), q};
    while (!buffer.empty() && buffer.front().t < t - settings.history) buffer.pop_front();
    if (buffer.full() && buffer.capacity() > 0) {  // faster than kMaxAccelerometerRate
      last_dropped_t = buffer.front().t;
      ++dropped_samples;
    }
    buffer.push_back(ls);

    // The classifier's features change slowly (4 s averages): deciding a few times a second
    // instead of at every sample saves ~16% of the per-sample cost (docs/performance.md).
    if (t - placement_decided_t >= kPlacementDecisionInterval || t < placement_decided_t) {
      placement = current_placement();
      placement_decided_t = t;
    }
    if (auto strike = detector.update(t, anchor_value(a, up, placement))) {
      classifier.update_heel_strike(strike->prominence);
      PendingStep p{*strike, strikes++, detector.step_period(), placement, gap_flag};
      gap_flag = false;
      // Primary leg = the parity whose impacts are larger on average (paper section 4.1).
      double& h = parity_height[p.index % 2];
      h = h == 0.0 ? strike->prominence : 0.8 * h + 0.2 * strike->prominence;
      if (pending.full()) {  // not reached at walking cadences (kMaxPendingSteps)
        complete(pending.front());
        pending.pop_front();
      }
      pending.push_back(p);
    }
    while (!pending.empty()) {
      const PendingStep& p = pending.front();
      const double period = p.period > 0.0 ? p.period : 0.55;
      if (t < p.strike.t + (1.0 + kWindowMargin) * period) break;
      complete(p);
      pending.pop_front();
    }
  }

  void complete(const PendingStep& p) {
    const double period = p.period > 0.0 ? p.period : detector.step_period();
    StepEvent e;
    e.t = p.strike.t;
    e.step = emitted++;
    e.impact = p.strike.prominence;
    e.step_period = period;
    e.placement = settings.placement.forced != Placement::unknown ? settings.placement.forced
                                                                  : p.placement;
    const std::uint64_t primary = parity_height[1] > parity_height[0] ? 1 : 0;
    e.leg = (p.index % 2 == primary) ? Leg::primary : Leg::secondary;
    if (!have_gyro) e.flags |= kStepNoGyroscope;
    if (p.gap_reset) e.flags |= kStepGapReset;

    // Window [t - 1.5 period, t + 1.5 period) and the orientation at the heel strike, both found
    // by binary search in the time-sorted history.
    const double lo = e.t - (1.0 + kWindowMargin) * period;
    const double hi = e.t + (1.0 + kWindowMargin) * period;
    const auto before = [](const LevelledSample& s, double x) { return s.t < x; };
    const auto b0 = buffer.cbegin(), b1 = buffer.cend();
    // The sample nearest to the strike (of equally near ones, the oldest).
    Quat q_at_t = attitude.orientation();
    if (!buffer.empty()) {
      auto it = std::lower_bound(b0, b1, e.t, before);
      if (it != b0 && (it == b1 || e.t - std::prev(it)->t <= it->t - e.t))
        it = std::lower_bound(b0, it, std::prev(it)->t, before);
      q_at_t = it->orientation;
    }
    const auto w0 = std::lower_bound(b0, b1, lo, before);
    const auto w1 = std::lower_bound(w0, b1, hi, before);
    // One piece unless it wraps around the ring's end (never with kMirrorHistory).
    const auto [part0, part1] = buffer.segments(w0.index(), static_cast<std::size_t>(w1 - w0));
    std::span<const LevelledSample> window = part0;
    if (!part1.empty()) {  // wraps: linearise, within the capacity reserved at construction
      window_scratch.assign(part0.begin(), part0.end());
      window_scratch.insert(window_scratch.end(), part1.begin(), part1.end());
      window = window_scratch;
    }
    if (last_dropped_t >= lo) e.flags |= kStepIncomplete;  // samples lost to a too-fast stream
    std::optional<Quat> stride_rotation;  // the re-levelling of the window's accelerations
    const AccelLevelling* levelling = nullptr;  // or null: relevel() rotated them into a copy
    if (settings.local.relevel_stride && period > 0.0)
      stride_rotation = relevel(window, q_at_t, e.t, period, levelling);
    // relevel() leaves the samples' orientations unrotated unless an observer looks at the
    // window (the direction rules read only t and accel): rotate the two needed here.
    const auto levelled_orientation = [&](const LevelledSample& s) -> Quat {
      if (stride_rotation && !observer) return *stride_rotation * s.orientation;
      return s.orientation;
    };
    e.gravity_dir = q_at_t.conjugate() * Vec3::UnitZ();
    StepWindow w{e.t, period, p.index, p.strike.prominence, q_at_t, window, levelling};

    // The stride must be complete (not so at the end of a recording) and the walker must not be
    // turning fast: over a stride the limb returns to the same phase, so the rotation between
    // its ends, about the vertical, is the body's turn.
    bool usable = !window.empty() && window.back().t >= e.t + 0.95 * period &&
                  window.front().t <= e.t - 0.95 * period;
    if (usable) {
      const Quat q0 = levelled_orientation(nearest(window, e.t - period));
      const Quat q1 = levelled_orientation(nearest(window, e.t + period));
      const Quat rel = q1 * q0.conjugate();  // levelled frame
      const double yaw = 2.0 * std::atan2(rel.z(), rel.w());
      last_yaw_rate = std::remainder(yaw, 2.0 * 3.14159265358979) / (2.0 * period);
      const double rate = std::abs(last_yaw_rate);
      last_turn_rate = rate;
      if (rate > settings.local.max_turn_rate) {
        usable = false;
        e.flags |= kStepTurning;
        turn_holdoff = settings.local.turn_holdoff_steps;
      } else if (turn_holdoff > 0) {
        // The strides just after a sharp turn still carry it (speed and heading changing).
        --turn_holdoff;
        usable = false;
        e.flags |= kStepTurning;
      }
    } else {
      e.flags |= kStepIncomplete;
    }

    std::optional<StepDirection> dir;
    if (period > 0.0 && usable) {
      if (settings.local.method == LdeMethod::paper) {
        dir = paper_step_direction(w, settings.local, previous_world);
        if (dir && previous_world) {
          // Paper: the resultant of the primary and secondary legs' vectors cancels the sway.
          const Vec3 sum = dir->world + *previous_world;
          previous_world = dir->world;
          if (sum.norm() > 1e-9) dir->world = sum.normalized();
        } else if (dir) {
          previous_world = dir->world;
        }
      } else {
        dir = hwa_rule_step_direction(w, e.placement, settings.local);
      }
    }
    // A stride whose two steps disagree carries something other than the gait (a change of
    // speed into or out of a turn: docs/accuracy.md, "Steps that disagree"); like a turning
    // stride it neither votes nor enters the median.
    const PlacementRule& rule = settings.local.rule_for(e.placement);
    if (dir && rule.max_step_disagreement_deg < 180.0 &&
        dir->step_agreement < std::cos(rule.max_step_disagreement_deg * kPi / 180.0)) {
      dir.reset();
      e.flags |= kStepStepsDisagree;
    }
    if (dir && settings.local.method != LdeMethod::paper && weak_stride(*dir, e.placement)) {
      dir.reset();
      e.flags |= kStepWeak;
    }
    DoneStep d;
    d.index = p.index;
    if (dir && e.placement == Placement::palm) tilt_sensitivities.push_back(dir->tilt_sensitivity);
    if (dir) {
      d.local = (q_at_t.conjugate() * dir->world).normalized();
      d.strength = dir->strength;
      d.valid = true;
    }
    done.push_back(d);  // full: the oldest step leaves

    // Median filter (paper: "to remove random jerks"), with the axis and the sign filtered
    // apart. The axis: median over the recent steps of the same leg (the phone sits on the same
    // limb at the same phase, so their device-frame directions agree, through turns too) or of
    // both legs (palm). The sign: majority of the last few steps of either leg, so that a real
    // reversal (walking backward) is followed within three steps while up to two flips in a row
    // are voted out.
    same.clear();
    same_w.clear();
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      if (it->valid && (rule.both_legs || (it->index % 2) == (p.index % 2))) {
        same.push_back(it->local);
        same_w.push_back(it->strength);
      }
      if (static_cast<int>(same.size()) >= rule.median_steps) break;
    }
    if (d.valid) ++estimates;
    if (!same.empty() && estimates >= settings.local.warmup_steps) {
      // Align every vector with the newest one before the median: the median gives the axis.
      for (auto& v : same)
        if (v.dot(same.front()) < 0.0) v = -v;
      Vec3 axis = median_direction(same, e.gravity_dir, median_scratch);
      // Then the mean of the steps within trim_deg of that median: the median rejects the jerks,
      // the mean of the rest is the more efficient estimate of what remains.
      if (settings.local.trim_deg > 0.0) {
        const double cos_trim = std::cos(settings.local.trim_deg * 3.14159265358979 / 180.0);
        Vec3 sum = Vec3::Zero();
        // Each step weighted by the size of the forward component its rule found
        // (StepDirection::strength): a weak stride's direction is mostly noise.
        for (std::size_t i = 0; i < same.size(); ++i) {
          const double weight = rule.weight_by_strength ? same_w[i] : 1.0;
          if (same[i].dot(axis) >= cos_trim) sum += weight * same[i];
        }
        sum -= sum.dot(e.gravity_dir) * e.gravity_dir;
        if (sum.norm() > 1e-9) axis = sum.normalized();
      }
      // Sign vote of the last sign_steps valid steps (device frames differ between the legs by
      // the limb's rotation, far less than 90 degrees).
      int vote = 0, voters = 0;
      for (auto it = done.rbegin(); it != done.rend() && voters < settings.local.sign_steps; ++it) {
        if (!it->valid) continue;
        vote += it->local.dot(axis) >= 0.0 ? 1 : -1;
        ++voters;
      }
      if (vote < 0) axis = -axis;
      // The palm's screen-axis prior and turn lead are ours, not the paper's: its rules as
      // written (LdeMethod::paper) go without them.
      if (e.placement == Placement::palm && settings.local.method != LdeMethod::paper) {
        axis = apply_axis_prior(axis, e.gravity_dir);
        axis = apply_turn_lead(axis, e.gravity_dir);
      }
      e.local = axis;
      e.local_sigma_deg = local_sigma(axis, rule);
    } else {
      e.flags |= kStepWarmingUp;
    }
    if (e.local && have_mag) attach_heading(e, q_at_t);
    if (observer) observer(w, e);
    if (out.push_back(e)) ++dropped_events;
  }

  // Over one stride the body returns to the same state, so the stride's mean acceleration is
  // zero: a mean left in the levelled frame is the attitude filter's tilt error (a linear
  // acceleration it took for gravity). Rotate the window (and the heel-strike orientation) so
  // that the mean points along gravity. Small, consistent gains on both Inria users
  // (docs/accuracy.md, "Stride re-levelling"). Returns the rotation, if any.
  //
  // The window's samples are rotated (into relevel_scratch) only when an observer will see it.
  // Otherwise the rotation goes to the direction rules with the window (StepWindow::levelling),
  // which apply it to the samples they read: copying and rotating ~170 samples per step was ~10%
  // of the pipeline's instructions (docs/performance.md); complete() rotates the two
  // orientations it needs.
  std::optional<Quat> relevel(std::span<const LevelledSample>& window, Quat& q_at_t, double t,
                              double period, const AccelLevelling*& levelling) {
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
    stride_levelling.rotation = r.toRotationMatrix();
    stride_levelling.offset = stride_levelling.rotation.col(2) * kGravity - up;
    q_at_t = r * q_at_t;
    if (!observer) {
      levelling = &stride_levelling;
      return r;
    }
    relevel_scratch.resize(window.size());  // capacity reserved at construction: no allocation
    const StepWindow rotated{t, period, 0, 0.0, q_at_t, window, &stride_levelling};
    for (std::size_t i = 0; i < window.size(); ++i) {
      LevelledSample& o = relevel_scratch[i];
      o.t = window[i].t;
      o.accel = rotated.accel(i);
      o.orientation = r * window[i].orientation;
    }
    window = relevel_scratch;
    return r;
  }

  // 1-sigma of the local direction: the median angle of the filtered steps from the result,
  // scaled so that on the fit user's traces ~68% of the errors fall within it (docs/global.md,
  // "Honest sigma"): the filter's output errs mostly by what its steps disagree on.
  double local_sigma(const Vec3& axis, const PlacementRule& rule) {
    spread_scratch.clear();
    for (const auto& v : same)
      spread_scratch.push_back(std::acos(std::clamp(std::abs(v.dot(axis)), 0.0, 1.0)) / kPi * 180.0);
    if (spread_scratch.empty()) return settings.local.sigma_floor_deg;
    auto mid = spread_scratch.begin() + static_cast<std::ptrdiff_t>(spread_scratch.size() / 2);
    std::nth_element(spread_scratch.begin(), mid, spread_scratch.end());
    const double k = rule.sigma_per_spread > 0.0 ? rule.sigma_per_spread : settings.local.sigma_per_spread;
    return std::max(settings.local.sigma_floor_deg, k * *mid);
  }

  // Palm prior: a phone held in the palm is looked at, so it is mostly held square to the walk,
  // one of its screen axes (+-y portrait, +-x landscape; on the corpus +y) near the walking
  // direction. Pull the estimate toward the walk's levelled screen axis when it lies within the
  // gate, but only
  //  - while this walk's estimates sit near that axis: the median signed angle of the last
  //    palm_axis_hold_steps estimates from it is within palm_axis_hold_deg (a phone held 15 deg
  //    or more off square gives estimates that far off, and keeps them), or within what an
  //    unseen error of the vertical could turn them by (palm_axis_tilt_deg x their median
  //    tilt sensitivity: a phone that bounces with the body, ms-ilc);
  //  - by less in turns (the axis leads the walk there; the device-y baseline's error on Inria
  //    is ~1.8 times its straight-walking error): the weight fades to 0 at palm_axis_turn_rate.
  // The sign stays the estimate's (walking backward still reverses it). docs/accuracy.md,
  // "Palm screen-axis prior".
  Vec3 apply_axis_prior(const Vec3& axis, const Vec3& gravity_dir) {
    const LocalDirectionSettings& ls = settings.local;
    if (ls.palm_axis_prior <= 0.0) return axis;
    // Per screen-axis pair (y: portrait, x: landscape), its levelled axis on the estimate's side
    // and the estimate's signed angle from it (deg).
    struct Pair {
      Vec3 axis = Vec3::Zero();
      double dot = -2.0;
      double off_deg = 0.0;
      bool level = false;
    };
    Pair pairs[2];
    for (int k = 0; k < 2; ++k) {
      const Vec3 a = k == 0 ? Vec3::UnitY() : Vec3::UnitX();
      Vec3 h = a - a.dot(gravity_dir) * gravity_dir;
      if (h.norm() < 0.3) continue;  // this axis points mostly up or down
      h.normalize();
      if (h.dot(axis) < 0.0) h = -h;
      pairs[k] = {h, h.dot(axis), std::atan2(h.cross(axis).dot(gravity_dir), h.dot(axis)) * 180.0 / kPi, true};
    }
    if (!pairs[0].level && !pairs[1].level) return axis;  // the phone lies on its side
    // The walk's pair: portrait (y), unless the last palm_axis_hold_steps estimates were
    // mostly nearer the x pair (a phone held landscape). Not this estimate's nearest pair: an
    // estimate that wanders past 45 deg would be pulled onto the other pair, 90 deg off.
    axis_pairs.push_back(!pairs[1].level || (pairs[0].level && pairs[0].dot >= pairs[1].dot) ? 0 : 1);
    int landscape = 0;
    for (const int v : axis_pairs) landscape += v;
    // What the estimates cannot resolve: an error of the vertical turns them by up to
    // palm_axis_tilt_deg x their sensitivity to it (docs/accuracy.md, "ms-ilc palm").
    // (A non-finite or negative palm_axis_tilt_deg counts as 0: the evidence test alone.)
    const double tilt_deg = std::isfinite(ls.palm_axis_tilt_deg) ? std::max(ls.palm_axis_tilt_deg, 0.0) : 0.0;
    const double blur_deg = tilt_deg * median_of(tilt_sensitivities);
    const bool unresolved = blur_deg >= ls.palm_axis_gate_deg;
    // Where the blur spans the gate the estimates cannot tell the pairs apart either (an
    // estimate 50 deg off +y is nearer +-x): portrait, how a phone is held to walk with it.
    const bool held_landscape =
        !pairs[0].level || (!unresolved && pairs[1].level && axis_pairs.full() &&
                            2 * landscape > static_cast<int>(axis_pairs.size()));
    const Pair& best = pairs[held_landscape ? 1 : 0];
    if (ls.palm_axis_hold_deg < ls.palm_axis_gate_deg) {
      axis_offsets_y.push_back(pairs[0].off_deg);
      axis_offsets_x.push_back(pairs[1].off_deg);
      // An offset within the blur is no evidence of a phone held off square; where the blur
      // spans the gate, no evidence can come.
      if (!unresolved) {
        // Until the ring is full the evidence is too little (and the walk's first estimates are
        // still converging: waiting for half of it let a phone held 15 deg off through).
        const RingBuffer<double>& offsets = held_landscape ? axis_offsets_x : axis_offsets_y;
        if (!offsets.full()) return axis;
        if (std::abs(median_of(offsets)) > std::max(ls.palm_axis_hold_deg, blur_deg)) return axis;
      }
    }
    // Beyond the gate an estimate is not taken for the axis's, unless the blur spans the gate
    // too: then an estimate 40-60 deg off is what a square phone's estimates look like (ms-ilc:
    // a fifth of the events, heading 30 deg off with them), and the walk's pair axis on the
    // estimate's side takes it (session 10, docs/accuracy.md "ms-ilc palm").
    if (!unresolved && best.dot < std::cos(ls.palm_axis_gate_deg * kPi / 180.0)) return axis;
    double w = ls.palm_axis_prior;
    if (ls.palm_axis_turn_rate > 0.0)
      w *= std::clamp(1.0 - last_turn_rate / ls.palm_axis_turn_rate, 0.0, 1.0);
    if (w <= 0.0) return axis;
    const Vec3 m = (1.0 - w) * axis + w * best.axis;
    return m.norm() > 1e-9 ? Vec3(m.normalized()) : axis;
  }

  // A stride whose forward signal is a small fraction of the walk's recent median (same
  // placement: the rules' strengths have different units) carries no direction: the walker is
  // slowing, stopping or starting. Every stride's strength enters the median, weak ones too, so
  // that a walk that goes on more softly is followed after a while.
  bool weak_stride(const StepDirection& dir, Placement where) {
    const double f = settings.local.min_relative_strength;
    if (!(f > 0.0)) return false;
    if (where != strengths_placement) {
      strengths.clear();
      strengths_placement = where;
    }
    const auto enough = static_cast<std::size_t>(std::max(settings.local.min_strength_steps, 1));
    const bool weak = strengths.size() >= enough && dir.strength < f * median_of(strengths);
    strengths.push_back(dir.strength);
    return weak;
  }

  // The median of a ring's values (0 when empty), in offset_scratch (capacity reserved).
  double median_of(const RingBuffer<double>& values) {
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
  // the step (the stride [t - period, t + period] is in before the step is emitted). On Inria
  // the phone's travel direction against its y axis grows by 26-64 deg per rad/s of turn on
  // every palm walk (docs/accuracy.md, "Turn lead in the palm").
  Vec3 apply_turn_lead(const Vec3& axis, const Vec3& gravity_dir) const {
    const double k = settings.local.palm_turn_lead;
    if (k == 0.0) return axis;
    return Eigen::AngleAxisd(std::atan(k * last_yaw_rate), gravity_dir) * axis;
  }

  void attach_heading(StepEvent& e, const Quat& q_at_t) {
    Vec3 walk = q_at_t * *e.local;
    walk.z() = 0.0;
    if (walk.norm() < 1e-9) return;
    walk.normalize();
    global.update_step(e.t, walk, q_at_t);
    auto h = global.heading(e.t, walk, q_at_t, e.local_sigma_deg, e.placement);
    if (!h) return;
    if (!have_gyro) without_gyroscope(*h, walk, q_at_t, e.local_sigma_deg);
    apply_heading(e, *h);
  }

  // Degraded mode (no gyroscope): the levelled frame's yaw then turns with the phone instead of
  // staying put, so a north carried over seconds in it (complementary, fusion, imt) is
  // meaningless (~85 deg median error on inria: docs/bad-input.md), while the compass, averaged
  // over 1 s, still holds. The heading falls back to the compass, said by north_source.
  void without_gyroscope(GlobalHeading& h, const Vec3& walk_level, const Quat& q_at_t,
                         std::optional<double> local_sigma_deg) const {
    if (!h.compass_heading_deg) return;
    const GlobalDirectionSettings& g = settings.global;
    h.heading_deg = *h.compass_heading_deg;
    const double sl = local_sigma_deg.value_or(g.local_sigma_deg);
    h.sigma_deg = std::sqrt(g.compass_sigma_deg * g.compass_sigma_deg + sl * sl);
    h.source = NorthSource::compass;
    h.fix_age_s = 0.0;
    // North at the compass's azimuth: heading = azimuth(walk) - north + declination.
    const double decl = g.have_declination ? g.declination_deg : 0.0;
    const double north =
        std::atan2(walk_level.x(), walk_level.y()) - (h.heading_deg - decl) * kPi / 180.0;
    h.north_device =
        (q_at_t.conjugate() * Vec3(std::sin(north), std::cos(north), 0.0)).normalized();
  }

  void finish() {
    while (!pending.empty()) {
      complete(pending.front());
      pending.pop_front();
    }
  }
};

Estimator::Estimator(const EstimatorSettings& settings) : impl_(std::make_unique<Impl>(settings)) {}
Estimator::~Estimator() = default;
Estimator::Estimator(Estimator&&) noexcept = default;
Estimator& Estimator::operator=(Estimator&&) noexcept = default;

void Estimator::push(const SensorSample& sample) { impl_->push(sample); }
void Estimator::finish() { impl_->finish(); }
bool Estimator::poll(StepEvent& event) {
  if (impl_->out.empty()) return false;
  event = impl_->out.front();
  impl_->out.pop_front();
  return true;
}
void Estimator::reset() {
  auto observer = std::move(impl_->observer);
  impl_ = std::make_unique<Impl>(impl_->settings);
  impl_->observer = std::move(observer);
}
void Estimator::set_step_observer(StepObserver observer) { impl_->observer = std::move(observer); }
PlacementFeatures Estimator::placement_features() const noexcept {
  return impl_->classifier.features();
}
std::size_t Estimator::dropped_samples() const noexcept { return impl_->dropped_samples; }
std::size_t Estimator::dropped_events() const noexcept { return impl_->dropped_events; }
std::size_t Estimator::rejected_samples() const noexcept { return impl_->rejected; }
std::size_t Estimator::gap_resets() const noexcept { return impl_->gap_resets; }
double Estimator::last_gap_t() const noexcept { return impl_->last_gap_t; }
double Estimator::last_gap_length() const noexcept { return impl_->last_gap_length; }
const EstimatorSettings& Estimator::settings() const noexcept { return impl_->settings; }

std::vector<StepEvent> run_estimator(const Trace& trace, const EstimatorSettings& settings) {
  Estimator est(settings);
  std::vector<StepEvent> events;
  StepEvent e;
  for_each_merged(trace, [&](const SensorSample& s) {
    est.push(s);
    while (est.poll(e)) events.push_back(e);
  });
  est.finish();
  while (est.poll(e)) events.push_back(e);
  return events;
}

}  // namespace walkcompass
