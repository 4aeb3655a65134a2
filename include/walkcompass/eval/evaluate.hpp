// walkcompass — scoring the estimator's step events against a trace's ground truth, and pooling
// the scores per (dataset, placement): the numbers behind `walkcompass eval`.
//
// Local direction error: the angle in the horizontal plane between an event's `local` and
// truth.csv's local_* interpolated at the event time, on events where the truth is valid there.
// Two baselines are scored at the very same events (so their n matches): "PCA, oracle sign"
// (principal axis of the levelled horizontal acceleration over one stride, sign from the truth)
// and, for traces whose meta placement is palm, "device y" (the phone points where one walks).
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "walkcompass/attitude/attitude_filter.hpp"
#include "walkcompass/eval/metrics.hpp"
#include "walkcompass/step_event.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass::eval {

inline constexpr const char* kMethodWalkCompass = "walkcompass";
inline constexpr const char* kMethodPca = "PCA, oracle sign";
inline constexpr const char* kMethodDeviceY = "device y";

struct EvalSettings {
  double flip_threshold_deg = 90.0;      ///< degrees; an error above this counts as a sign flip
  double straight_half_window = 1.0;     ///< s; straight = heading change over t +- this ...
  double straight_max_change_deg = 20.0; ///< degrees; ... below this
  double truth_max_gap = 0.5;            ///< s; truth rows further apart do not interpolate
  double coverage_max_age = 1.5;         ///< s; an estimate at most this old covers a truth time
  int coverage_warmup_steps = 3;         ///< steps at the start of each walk not counted
  double walk_gap = 2.0;                 ///< s between steps that starts a new walk (coverage)
  double step_tolerance = 0.25;          ///< s; detected vs true step matching window
  double default_stride = 1.1;           ///< s; PCA window when the event has no step period
  double min_stride = 0.5;               ///< s; PCA window lower bound
  double max_stride = 2.5;               ///< s; PCA window upper bound
  bool baselines = true;                 ///< score "PCA, oracle sign" and "device y"
  AttitudeSettings attitude;             ///< filter used to level the PCA baseline
  /// s; a heading whose north source accepted a magnetic update at most this long ago counts as
  /// "with a magnetic fix" (StepEvent::magnetic_fix_age_s)
  double heading_fix_max_age = 2.0;
};

/// One event at which the local direction was scored (event has `local`, truth valid at t).
struct ScoredEvent {
  double t = 0.0;
  std::uint64_t step = 0;
  Leg leg = Leg::primary;
  Placement placement = Placement::unknown;  ///< the placement the estimator used
  std::uint32_t flags = 0;
  bool straight = false;
  double error_deg = 0.0;                  ///< walkcompass, [0, 180]
  std::optional<double> pca_error_deg;     ///< PCA, oracle sign, [0, 90]; empty if not computable
  std::optional<double> device_y_error_deg;///< device y axis; palm traces only
  std::optional<double> sigma_deg;         ///< the event's local_sigma_deg (its stated 1-sigma)
};

/// Share of `scored` whose walkcompass error is at most the event's stated 1-sigma, over the
/// events that state one; NaN when none does.
[[nodiscard]] double sigma_coverage(const std::vector<ScoredEvent>& scored);

/// Error statistics of one method over a set of scored events. Percentiles in degrees, shares
/// in [0, 1]; NaN when n (or n_straight) is 0.
struct ErrorStats {
  std::size_t n = 0;
  double median = 0.0, p75 = 0.0, p90 = 0.0;
  double flip_share = 0.0;  ///< share of errors > flip_threshold_deg
  std::size_t n_straight = 0;
  double median_straight = 0.0, p75_straight = 0.0, p90_straight = 0.0;
  double flip_share_straight = 0.0;
};

/// Computes ErrorStats from errors and their straight flags (same length).
[[nodiscard]] ErrorStats error_stats(const std::vector<double>& errors,
                                     const std::vector<char>& straight, double flip_threshold_deg);

/// Valid walking time covered by an estimate (see EvalSettings::coverage_*).
struct Coverage {
  std::size_t valid_rows = 0;    ///< valid truth rows counted (after each walk's warm-up)
  std::size_t covered_rows = 0;  ///< of those, with an estimate at most coverage_max_age old
  [[nodiscard]] double share() const noexcept;  ///< covered / valid; NaN when valid_rows == 0
};

/// Coverage of the truth rows by the events. Walks: a walk starts at the first event and at
/// every event more than `walk_gap` s after the previous one. A valid truth row at time r is
/// counted unless it falls in a walk's warm-up: from the walk's first event to its N-th event
/// (N = coverage_warmup_steps; the last event when the walk is shorter), and for the first walk
/// also everything before it. It is covered when an event with `local` lies in
/// [r - coverage_max_age, r]. No events at all: every valid row counts, none covered.
[[nodiscard]] Coverage compute_coverage(const std::vector<TruthRow>& truth,
                                        const std::vector<StepEvent>& events,
                                        const EvalSettings& settings);

/// Global heading scored at one event (event has heading_deg, truth valid at t). Errors are
/// |wrapped difference| to truth walk_heading_deg, degrees in [0, 180].
struct HeadingScored {
  double t = 0.0;
  double error_deg = 0.0;                       ///< heading_deg
  std::optional<double> compass_error_deg;      ///< compass_heading_deg
  /// The naive phone compass: the azimuth of the device y axis projected on the horizontal,
  /// from the tilt-compensated compass and the declination (compass_heading_deg turned from
  /// the event's local direction to device y about gravity_dir): "the phone points where I
  /// walk", what every compass app shows. Empty when y is (nearly) vertical.
  std::optional<double> phone_compass_error_deg;
  /// "North only": the TRUE local direction (truth local_*) given the event's north: heading of
  /// truth local = clockwise angle from north_device to it about gravity_dir + declination (the
  /// declination the event used: heading_deg - angle(north_device, local)). Needs local truth.
  std::optional<double> north_only_error_deg;
  /// The same, signed: truth-local heading given the event's north minus truth's walking
  /// heading, degrees in (-180, 180] (positive = the estimated north is rotated
  /// counter-clockwise from the true one, seen from above).
  std::optional<double> north_only_signed_deg;
  std::optional<double> compass_north_only_error_deg;  ///< the same with the compass's north
  /// The event's local direction against truth local_* (degrees, horizontal): what the heading
  /// owes to the local direction, for issue 3's "no worse than the local error + 3 deg".
  std::optional<double> local_error_deg;
  std::optional<double> sigma_deg;              ///< heading_sigma_deg
  bool magnetic_fix = false;  ///< magnetic_fix_age_s <= heading_fix_max_age
  /// The same two errors (heading, north only) with the gyro + compass complementary baseline
  /// as north at the same event, when merge_baseline() was given its run (issue 3's control).
  std::optional<double> baseline_error_deg;
  std::optional<double> baseline_north_only_error_deg;
};

/// Median / p75 / p90 of absolute heading errors, degrees (NaN when n == 0).
struct HeadingStats {
  std::size_t n = 0;
  double median = 0.0, p75 = 0.0, p90 = 0.0;
};
[[nodiscard]] HeadingStats heading_stats(const std::vector<double>& errors);

/// Everything measured on one trace.
struct TraceResult {
  std::string path;
  std::string dataset;          ///< meta.dataset, or the parent folder's name
  std::string trace;            ///< meta.trace, or the folder's name
  std::string placement_label;  ///< meta.json's placement verbatim ("unknown" when empty)
  Placement meta_placement = Placement::unknown;
  std::string os;
  std::string walker;            ///< walker_of(dataset, trace)
  bool has_local_truth = false;  ///< truth.csv has local_* on some row
  bool has_truth = false;
  bool has_steps = false;
  std::size_t events = 0;           ///< step events emitted
  std::size_t events_with_local = 0;
  std::vector<ScoredEvent> scored;  ///< per-event errors (breakdowns by placement, leg, flags...)
  std::map<std::string, ErrorStats> methods;  ///< per method name (kMethod*)
  Coverage coverage;
  std::optional<StepMatch> step_match;  ///< when the trace has steps.csv
  /// Events per estimator placement, indexed by static_cast<int>(Placement).
  std::array<std::size_t, 5> placement_counts{};
  Placement majority_placement = Placement::unknown;  ///< most frequent over the events
  // Global heading (events with heading_deg and valid truth at their time):
  std::vector<HeadingScored> heading_scored;
  std::string north_source;                 ///< the events' north_source (first non-empty)
  std::optional<bool> magnetic_disturbance; ///< meta.magnetic_disturbance
};

/// True when something of the trace was scored: a local direction, a heading, a valid truth
/// row for coverage, or a reference step. False e.g. when every truth row was rejected.
[[nodiscard]] bool anything_scored(const TraceResult& r);
/// Why nothing of the trace was scored, in words (for anything_scored() == false).
[[nodiscard]] std::string why_nothing_scored(const TraceResult& r);

/// Scores one trace. `events` are the estimator's output for `trace` (in time order).
[[nodiscard]] TraceResult evaluate_trace(const Trace& trace, const std::vector<StepEvent>& events,
                                         const EvalSettings& settings = {});

/// The "PCA, oracle sign" baseline alone: for each time in `times` (sorted), the principal axis
/// of the levelled horizontal acceleration over `windows[i]` s centred on it, in the device frame
/// at that time, with the sign that agrees with `sign_reference[i]` (device frame; when empty the
/// sign is arbitrary). Empty entries where it cannot be computed (no gyroscope, too few samples,
/// attitude not initialised). Also returns the filter's up vector (device frame) at each time.
struct PcaBaseline {
  std::vector<std::optional<Vec3>> direction;
  std::vector<std::optional<Vec3>> up;
};
[[nodiscard]] PcaBaseline pca_baseline(const Trace& trace, const std::vector<double>& times,
                                       const std::vector<double>& windows,
                                       const std::vector<std::optional<Vec3>>& sign_reference,
                                       const AttitudeSettings& attitude = {});

/// How traces are grouped.
struct GroupOptions {
  bool split_by_os = false;  ///< also split by meta os (android / ios)
  bool by_walker = false;    ///< also split by walker (TraceResult::walker)
};

/// Pooled results of a group of traces.
struct GroupResult {
  std::string dataset;
  std::string placement_label;
  std::string os;  ///< empty unless split by os
  std::string walker;  ///< empty unless split by walker
  std::size_t traces = 0;
  std::size_t traces_with_local_truth = 0;
  std::vector<std::string> method_order;      ///< methods present, in display order
  std::map<std::string, ErrorStats> methods;  ///< pooled over events of all traces
  Coverage coverage;
  std::size_t step_traces = 0;
  std::optional<StepMatch> step_match;  ///< pooled over traces with steps.csv
  std::size_t true_steps = 0;
  std::size_t detected_steps = 0;
  double local_sigma_coverage = 0.0;  ///< sigma_coverage of the pooled events (NaN: none)
};

/// Groups per (dataset, placement label[, os][, walker]), sorted by dataset then placement label.
[[nodiscard]] std::vector<GroupResult> aggregate(const std::vector<TraceResult>& traces,
                                                 const EvalSettings& settings = {},
                                                 const GroupOptions& options = {});

/// Placement classifier vs meta.json: rows = meta placement label, columns = Placement values.
struct ConfusionMatrix {
  std::vector<std::string> labels;                      ///< row labels, sorted
  std::vector<std::array<std::size_t, 5>> per_trace;    ///< majority placement of each trace
  std::vector<std::array<std::size_t, 5>> per_event;    ///< every event
};
[[nodiscard]] ConfusionMatrix confusion_matrix(const std::vector<TraceResult>& traces);

/// Pooled global-heading results of a group: (dataset, placement label, disturbance), the
/// disturbance being "dist", "nodist" or "-" (meta.magnetic_disturbance absent).
struct HeadingGroup {
  std::string dataset;
  std::string placement_label;
  std::string disturbance;
  std::string walker;  ///< empty unless split by walker
  std::string north_source;
  std::size_t traces = 0;   ///< traces with at least one scored heading
  HeadingStats heading, compass, north_only, compass_north_only;
  HeadingStats baseline, baseline_north_only;  ///< the complementary baseline (merge_baseline)
  HeadingStats phone_compass;  ///< the naive phone compass (HeadingScored::phone_compass_error_deg)
  HeadingStats local;  ///< the local direction's error at the same events (local_error_deg)
  double fix_share = 0.0;       ///< share of scored events with a magnetic fix (NaN: none)
  double sigma_coverage = 0.0;  ///< share of scored events with error <= sigma (NaN: none)
};
/// Copies the heading errors of `baseline` (the same trace and events, north from the
/// complementary baseline) into `r`'s HeadingScored entries at the same event times.
void merge_baseline(TraceResult& r, const TraceResult& baseline);

/// Groups traces that have scored headings, sorted by dataset, placement, disturbance[, walker].
[[nodiscard]] std::vector<HeadingGroup> aggregate_heading(const std::vector<TraceResult>& traces,
                                                          bool by_walker = false);

// ---- output --------------------------------------------------------------------------------

/// Markdown table of the local direction error per group and method (degrees, shares in %).
void print_local_table(std::ostream& out, const std::vector<GroupResult>& groups,
                       const EvalSettings& settings = {});
/// Same columns, one row per trace and method (traces with local truth, or with coverage).
void print_trace_table(std::ostream& out, const std::vector<TraceResult>& traces,
                       const EvalSettings& settings = {});
/// Markdown table of step detection per group (groups with steps.csv only).
void print_step_table(std::ostream& out, const std::vector<GroupResult>& groups,
                      const EvalSettings& settings = {});
/// Markdown table of the global heading error per group (degrees; shares in %).
void print_heading_table(std::ostream& out, const std::vector<HeadingGroup>& groups);
/// Markdown tables of the confusion matrix (per trace, per event).
void print_confusion(std::ostream& out, const ConfusionMatrix& m);

// ---- generalisation: walkers, re-mounting ---------------------------------------------------

/// The walker of a trace, from the corpus's naming (data/real/README.md): inria-attitude, the
/// trace name up to its first '_'; nju-pdr, "member NN" from the number after "Walk-";
/// oxford-steps, the trace name's second '_'-separated field; otherwise empty (one walker).
[[nodiscard]] std::string walker_of(const std::string& dataset, const std::string& trace);

/// One scoring of a trace for `eval --remount`: how the placement was decided ("classifier"
/// or "meta") and the mount (0 = as recorded, 1..N the drawn rotations, remount.hpp).
struct RemountRun {
  std::string mode;
  std::size_t mount = 0;
  TraceResult result;
};

/// Local direction error of a (dataset, placement label, mode) group over the mounts. The
/// per-mount numbers pool the events of every trace of the group under that mount.
struct RemountGroup {
  std::string dataset;
  std::string placement_label;
  std::string mode;
  std::size_t traces = 0;
  std::size_t mounts = 0;       ///< rotations drawn (the recorded mount not counted)
  ErrorStats recorded;          ///< mount 0
  ErrorStats remounted;         ///< pooled over mounts 1..N
  double median_min = 0.0;      ///< degrees, least per-mount median over mounts 1..N (NaN: none)
  double median_max = 0.0;      ///< degrees, greatest
  /// Share of the step events the estimator placed as meta.json says (NaN when meta.json's
  /// placement is not one the classifier knows): as recorded, and least / greatest per mount.
  double agree_recorded = 0.0, agree_min = 0.0, agree_max = 0.0;
};

/// Groups the runs by (dataset, placement label, mode), sorted so.
[[nodiscard]] std::vector<RemountGroup> aggregate_remount(const std::vector<RemountRun>& runs,
                                                          const EvalSettings& settings = {});
/// Markdown table of the groups (degrees; shares in %).
void print_remount_table(std::ostream& out, const std::vector<RemountGroup>& groups);

/// A whole evaluation run, for JSON output.
struct EvalReport {
  EvalSettings settings;
  std::vector<TraceResult> traces;
  std::vector<GroupResult> groups;
  ConfusionMatrix confusion;
  std::vector<std::pair<std::string, std::string>> failed;   ///< (path, error) of unreadable traces
  std::vector<std::pair<std::string, std::string>> skipped;  ///< (path, reason)
  std::string method;      ///< LDE method used ("paper" or "hwa")
  bool placement_forced = false;  ///< placement taken from meta.json (confusion is then moot)
  bool by_walker = false;         ///< groups split by walker (heading groups too)
  std::vector<RemountGroup> remount;  ///< with eval --remount
};

/// Writes the report as one JSON object: settings, groups (with per-method stats, coverage,
/// step detection), traces (the same per trace; with `with_events` the per-event errors too),
/// the confusion matrix, failed and skipped traces, and the global heading ("heading" per trace,
/// "heading_groups"). NaN values are written as null.
void write_json(std::ostream& out, const EvalReport& report, bool with_events = true);

}  // namespace walkcompass::eval
