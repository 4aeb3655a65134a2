#include "walkcompass/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "walkcompass/attitude/attitude_filter.hpp"
#include "walkcompass/gait/leg_assigner.hpp"
#include "walkcompass/gait/step_detector.hpp"
#include "walkcompass/global/global_direction.hpp"
#include "walkcompass/local/local_direction.hpp"
#include "walkcompass/local/placement_classifier.hpp"
#include "walkcompass/local/stride_direction_filter.hpp"
#include "walkcompass/ring_buffer.hpp"
#include "walkcompass/sensor_health.hpp"

#include "local/stride_levelling.hpp"

namespace walkcompass {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2
constexpr double kPi = 3.14159265358979323846;
// The window of a step is one stride centred on its heel strike plus this margin on each side
// (in step periods), so that lagged samples of the covariance rules stay inside it.
constexpr double kWindowMargin = 0.5;
constexpr double kPlacementDecisionInterval = 0.1;  // s between placement decisions

// Fixed memory: every buffer of the estimator is allocated once, in the constructor, and push()
// and poll() never allocate (docs/research/speed.md, "Fixed memory").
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
// sample twice instead; measured in docs/research/speed.md).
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

// rad/s, the stride's turn about the vertical (counter-clockwise seen from above): over a stride
// the limb returns to the same phase, so the rotation between the ends of [t - period,
// t + period] is the body's turn. Empty when the window does not cover the stride (the end of a
// recording, a gap). `orientation` gives a sample's device -> levelled rotation.
template <class Orientation>
std::optional<double> stride_yaw_rate(std::span<const LevelledSample> window, double t,
                                      double period, const Orientation& orientation) {
  if (window.empty() || window.back().t < t + 0.95 * period || window.front().t > t - 0.95 * period)
    return std::nullopt;
  const Quat q0 = orientation(nearest(window, t - period));
  const Quat q1 = orientation(nearest(window, t + period));
  const Quat rel = q1 * q0.conjugate();  // levelled frame
  const double yaw = 2.0 * std::atan2(rel.z(), rel.w());
  return std::remainder(yaw, 2.0 * 3.14159265358979) / (2.0 * period);
}

}  // namespace

struct Estimator::Impl {
  explicit Impl(const EstimatorSettings& s)
      : settings(s),
        attitude(s.attitude),
        detector(s.steps),
        classifier(s.placement),
        accel_health(s.health),
        stream_health(s.health, s.gap_reset, s.global.reference_field_ut,
                      s.global.reference_dip_deg),
        filter(s.local),
        global(s.global),
        buffer(history_capacity(s.history)),
        stride_levelling(buffer.capacity()),
        pending(kMaxPendingSteps),
        out(kMaxQueuedEvents) {
    if constexpr (!kMirrorHistory) window_scratch.reserve(buffer.capacity());
  }

  EstimatorSettings settings;
  AttitudeFilter attitude;
  StepDetector detector;
  PlacementClassifier classifier;
  AccelerometerHealth accel_health;  // saturation and implausible readings (sensor_health.hpp)
  StreamHealth stream_health;  // stopped, starved, late, units (sensor_health.hpp)
  bool gyro_degraded = false;  // the gyroscope stopped or starved: degraded mode until it is back
  Vec3 last_plausible_accel = Vec3(0.0, 0.0, kGravity);  // m/s^2, what replaces an implausible one
  LegAssigner legs;
  StrideDirectionFilter filter;
  GlobalDirection global;
  bool have_mag = false;
  StepObserver observer;

  // The last `history` seconds of accelerometer samples, time-sorted.
  RingBuffer<LevelledSample, kMirrorHistory> buffer;
  std::vector<LevelledSample> window_scratch;  // a window that wraps (capacity fixed)
  StrideLevelling stride_levelling;  // the current step's re-levelling (its copy reserved)
  RingBuffer<PendingStep> pending;  // heel strikes waiting for the samples that follow them
  RingBuffer<StepEvent> out;        // events not yet polled
  std::size_t dropped_samples = 0;  // history samples dropped early (accelerometer too fast)
  std::size_t dropped_events = 0;   // events overwritten before they were polled

  // What a gap reset forgets besides the stages' own state (each stage resets itself).
  struct WalkState {
    std::uint64_t strikes = 0;       // heel strikes since the last reset
    double last_dropped_t = -1e300;  // s, newest history sample dropped early
    double last_saturated_t = -1e300;  // s, newest clipped or implausible accelerometer sample
    // s, newest sample seen while the gyroscope / any stream was unusable, that a late sample
    // arrived behind, or that the magnetometer was implausible (StreamHealth)
    double last_gyro_degraded_t = -1e300, last_degraded_t = -1e300, last_late_t = -1e300,
           last_mag_bad_t = -1e300;
  };
  WalkState walk_state;

  double last_t = -1e300;
  double last_sensor_t[3] = {-1e300, -1e300, -1e300};
  bool have_gyro = false;
  bool gap_flag = false;
  std::uint64_t emitted = 0;
  std::size_t rejected = 0;
  std::size_t gap_resets = 0;
  double last_gap_t = 0.0;
  double last_gap_length = 0.0;
  Placement placement = Placement::unknown;  // the classifier's latest decision
  double placement_decided_t = -1e300;

  void soft_reset(double t, double gap) {
    ++gap_resets;
    last_gap_t = t;
    last_gap_length = gap;
    restart();
    gap_flag = true;
  }

  // Forgets the walk (each stage resets itself): after a gap, or when a unit was decided.
  void restart() {
    // Without samples the attitude was not followed either: level it again from the next
    // accelerometer sample (the gyroscope's own timing restarts with it).
    attitude.reset();
    detector.reset();
    legs.reset();
    filter.reset();
    global.reset();  // the gyroscope did not integrate across the gap: north must be re-found
    buffer.clear();
    pending.clear();
    walk_state = WalkState{};
  }

  Placement current_placement() const {
    const auto d = classifier.decide();
    return d.confidence >= settings.placement.min_confidence ? d.placement : Placement::unknown;
  }

  double anchor_value(const Vec3& a, const Vec3& up, Placement p) const {
    // The paper anchors pocket steps on the sum of the axes (kept for LdeMethod::paper); the
    // acceleration along gravity finds them better, so the HWA method uses it everywhere
    // (docs/research/constants-local.md, "Step detector").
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
    // Stream health (sensor_health.hpp, docs/bad-input.md): units decided from the data,
    // stopped and starved streams, late samples.
    const StreamHealth::Verdict hv = stream_health.update(s.kind, s.t, s.v);
    if (hv.late) walk_state.last_late_t = last_t;
    if (hv.units_decided) {  // what came before was read in the wrong unit
      restart();
      classifier.reset();
    }
    const Vec3 v = hv.scale == 1.0 ? s.v : Vec3(s.v * hv.scale);
    // A gap resets once: the other sensors' samples after the same hole find the state already
    // reset while they were silent.
    if (last_sensor_t[k] > -1e299 && s.t - last_sensor_t[k] > settings.gap_reset &&
        !(gap_resets > 0 && last_sensor_t[k] < last_gap_t))
      soft_reset(s.t, s.t - last_sensor_t[k]);
    last_sensor_t[k] = s.t;
    last_t = std::max(last_t, s.t);
    // Degraded mode while the gyroscope stopped or starves: the attitude follows the
    // accelerometer alone, and north is found again when the gyroscope is back.
    if (have_gyro && !gyro_degraded && !stream_health.gyro_usable()) {
      gyro_degraded = true;
      attitude.reset();
    } else if (gyro_degraded && stream_health.gyro_usable()) {
      gyro_degraded = false;
      global.reset();
    }
    if (gyro_degraded) walk_state.last_gyro_degraded_t = s.t;
    if (gyro_degraded || !stream_health.accel_usable()) walk_state.last_degraded_t = s.t;
    switch (s.kind) {
      case SensorKind::gyroscope:
        have_gyro = true;
        if (!gyro_degraded) attitude.update_gyroscope(s.t, v);
        classifier.update_gyroscope(s.t, v);
        break;
      case SensorKind::magnetometer:
        // North in the levelled frame (global direction, paper section 4.3); none from a field
        // that is not the Earth's.
        if (!stream_health.mag_usable()) {
          walk_state.last_mag_bad_t = s.t;
        } else if (attitude.initialised()) {
          global.update_magnetometer(s.t, v, attitude.orientation());
          have_mag = true;
        }
        break;
      case SensorKind::accelerometer:
        on_accelerometer(s.t, checked_accelerometer(s.t, v));
        break;
    }
  }

  // A sample beyond a body's acceleration (a spike, a saturated burst at a wide range) is
  // replaced by the last plausible one, so that it reaches neither the attitude nor the step
  // detector; a clipped one is kept. Both flag the step around them (kStepSaturated).
  Vec3 checked_accelerometer(double t, const Vec3& a) {
    const AccelVerdict v = accel_health.update(a);
    if (v != AccelVerdict::ok) walk_state.last_saturated_t = t;
    if (v == AccelVerdict::implausible) return last_plausible_accel;
    last_plausible_accel = a;
    return a;
  }

  void on_accelerometer(double t, const Vec3& a) {
    const Vec3 up = attitude.update_accelerometer(t, a);
    const Quat& q = attitude.orientation();
    classifier.update_accelerometer(t, a, up);
    LevelledSample ls{t, q * a - Vec3(0.0, 0.0, kGravity), q};
    while (!buffer.empty() && buffer.front().t < t - settings.history) buffer.pop_front();
    if (buffer.full() && buffer.capacity() > 0) {  // faster than kMaxAccelerometerRate
      walk_state.last_dropped_t = buffer.front().t;
      ++dropped_samples;
    }
    buffer.push_back(ls);

    // The classifier's features change slowly (4 s averages): deciding a few times a second
    // instead of at every sample saves ~16% of the per-sample cost (docs/research/speed.md).
    if (t - placement_decided_t >= kPlacementDecisionInterval || t < placement_decided_t) {
      placement = current_placement();
      placement_decided_t = t;
    }
    if (auto strike = detector.update(t, anchor_value(a, up, placement))) {
      classifier.update_heel_strike(strike->prominence);
      PendingStep p{*strike, walk_state.strikes++, detector.step_period(), placement, gap_flag};
      gap_flag = false;
      legs.update(p.index, strike->prominence);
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
    e.leg = legs.leg(p.index);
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
    if (walk_state.last_dropped_t >= lo) e.flags |= kStepIncomplete;  // samples lost to a too-fast stream
    if (walk_state.last_saturated_t >= lo) e.flags |= kStepSaturated;
    const bool gyro_degraded_here = walk_state.last_gyro_degraded_t >= lo;
    if (gyro_degraded_here) e.flags |= kStepNoGyroscope;
    if (walk_state.last_degraded_t >= lo) e.flags |= kStepStreamDegraded;
    if (walk_state.last_late_t >= lo) e.flags |= kStepLateSamples;
    if (stream_health.status() & (kSensorAccelInG | kSensorGyroInDegrees | kSensorMagRescaled))
      e.flags |= kStepUnitsRescaled;
    const bool no_compass = walk_state.last_mag_bad_t >= lo || !stream_health.mag_usable();
    if (no_compass) e.flags |= kStepNoCompass;
    std::optional<Quat> stride_rotation;  // the re-levelling of the window's accelerations
    const AccelLevelling* levelling = nullptr;  // or null: rotated into a copy (or none)
    if (settings.local.relevel_stride && period > 0.0) {
      // The samples are rotated into a copy only when an observer will see the window.
      if (const auto r = stride_levelling.apply(window, q_at_t, e.t, period, bool(observer))) {
        stride_rotation = r->rotation;
        window = r->samples;
        q_at_t = r->orientation_at_t;
        levelling = r->levelling;
      }
    }
    // Without a copy the samples' orientations stay unrotated (the direction rules read only t
    // and accel): rotate the two needed here.
    const auto levelled_orientation = [&](const LevelledSample& s) -> Quat {
      if (stride_rotation && !observer) return *stride_rotation * s.orientation;
      return s.orientation;
    };
    e.gravity_dir = q_at_t.conjugate() * Vec3::UnitZ();
    StepWindow w{e.t, period, p.index, p.strike.prominence, q_at_t, window, levelling};

    const StrideEstimate est =
        filter.update(w, e.placement, stride_yaw_rate(window, e.t, period, levelled_orientation));
    e.flags |= est.flags;
    e.local = est.local;
    e.local_sigma_deg = est.sigma_deg;
    if (e.local && have_mag && !no_compass) attach_heading(e, q_at_t, !have_gyro || gyro_degraded_here);
    if (const auto sigma = e.heading_sigma_deg ? e.heading_sigma_deg : e.local_sigma_deg;
        sigma && *sigma > settings.health.low_confidence_sigma_deg)
      e.flags |= kStepLowConfidence;
    if (observer) observer(w, e);
    if (out.push_back(e)) ++dropped_events;
  }

  void attach_heading(StepEvent& e, const Quat& q_at_t, bool no_gyroscope) {
    Vec3 walk = q_at_t * *e.local;
    walk.z() = 0.0;
    if (walk.norm() < 1e-9) return;
    walk.normalize();
    global.update_step(e.t, walk, q_at_t);
    auto h = global.heading(e.t, walk, q_at_t, e.local_sigma_deg, e.placement);
    if (!h) return;
    if (no_gyroscope) without_gyroscope(*h, walk, q_at_t, e.local_sigma_deg);
    apply_heading(e, *h);
  }

  // Degraded mode (no gyroscope): the levelled frame's yaw then turns with the phone instead of
  // staying put, so a north carried over seconds in it (complementary, fusion, imt) is
  // meaningless (docs/bad-input.md), while the compass, averaged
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
std::size_t Estimator::saturated_samples() const noexcept {
  return impl_->accel_health.saturated() + impl_->accel_health.implausible();
}
std::size_t Estimator::implausible_samples() const noexcept {
  return impl_->accel_health.implausible();
}
std::uint32_t Estimator::sensor_status() const noexcept {
  std::uint32_t s = impl_->stream_health.status();
  if (impl_->accel_health.saturated() + impl_->accel_health.implausible() > 0)
    s |= kSensorAccelSaturated;
  return s;
}
const StreamHealth& Estimator::stream_health() const noexcept { return impl_->stream_health; }
std::size_t Estimator::late_samples() const noexcept { return impl_->stream_health.late_samples(); }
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
