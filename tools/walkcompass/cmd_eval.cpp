// walkcompass eval CORPUS... — accuracy of the local walking direction (and of step detection)
// against the corpus's ground truth, per dataset and placement, with two baselines.
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "parallel.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/eval/remount.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/output_file.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::cli {
namespace {

struct EvalOptions {
  std::vector<std::string> corpus;
  std::string json;
  EstimatorOptions est;
  bool placement_from_meta = false;
  std::string filter;
  bool per_trace = false;
  bool by_os = false;
  bool no_events_in_json = false;
  bool strict = false;
  std::vector<std::string> drop_sensors;  ///< "gyroscope", "magnetometer": ignored when read
  unsigned jobs = 0;
  bool by_walker = false;          ///< also split the groups by walker (eval::walker_of)
  std::size_t remount = 0;         ///< rotations of the phone's frame to score each walk under
  std::uint64_t remount_seed = 1;  ///< their seed
};

/// The rotations of `eval --remount`: one list for palm traces, one for the others.
struct Mounts {
  std::vector<Quat> palm, any;
  [[nodiscard]] const std::vector<Quat>& of(Placement p) const {
    return eval::mount_kind_of(p) == eval::MountKind::palm ? palm : any;
  }
};

/// One recording to evaluate: a walkcompass trace directory (native) or any other recording
/// read_recording detects (raw: converted on reading, truth from the format's waypoints).
struct EvalInput {
  std::string path;
  bool native = true;
};

/// Every recording at or below `root`: trace directories, and raw recordings (directories or
/// .txt/.csv files that detect_format recognises; not looked into further).
void find_recordings(const std::string& root, std::map<std::string, bool>& out) {
  namespace fs = std::filesystem;
  const io::RecordingFormat top = io::detect_format(root);
  if (top != io::RecordingFormat::unknown && top != io::RecordingFormat::walkcompass) {
    out[root] = false;
    return;
  }
  if (!fs::is_directory(root)) throw InputError(root, 0, "not a recording walkcompass can read");
  for (auto& d : io::find_traces(root)) out[d] = true;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  for (const fs::recursive_directory_iterator end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    const std::string p = it->path().string();
    if (it->is_directory(ec2)) {
      const io::RecordingFormat f = io::detect_format(p);
      if (f == io::RecordingFormat::unknown) continue;
      it.disable_recursion_pending();  // a recording: its files are its own
      if (f != io::RecordingFormat::walkcompass) out[p] = false;
    } else if (const auto ext = it->path().extension(); ext == ".txt" || ext == ".csv") {
      const io::RecordingFormat f = io::detect_format(p);
      if (f == io::RecordingFormat::ms_ilc || f == io::RecordingFormat::ipin ||
          f == io::RecordingFormat::phyphox_raw)
        out[p] = false;
    }
  }
}

/// Reads one recording for the evaluation (the sensors in `o.drop_sensors` removed).
Trace load_trace(const EvalInput& in, const EvalOptions& o, io::InputSummary& summary) {
  io::ReadOptions ro;
  ro.strict = o.strict;
  ro.summary = &summary;
  Trace trace = in.native ? io::read_trace(in.path, ro) : io::read_recording(in.path, ro);
  for (const auto& d : o.drop_sensors) {
    if (d == "gyroscope") trace.gyroscope.clear();
    if (d == "magnetometer") trace.magnetometer.clear();
  }
  return trace;
}

struct TraceOutcome {
  enum class Kind { scored, no_truth, failed } kind = Kind::failed;
  eval::TraceResult result;
  std::vector<eval::RemountRun> remount;  ///< with --remount
  io::InputSummary summary;
  std::string error;    // for report.failed / report.skipped
  std::string message;  // for stderr
};

// The recording scored under every mount, the placement from the classifier and from meta.json
// (baselines off: they are frame-free and cost a second attitude filter).
std::vector<eval::RemountRun> remount_runs(const Trace& trace, const EvalOptions& o,
                                           const eval::EvalSettings& eval_settings,
                                           const Mounts& mounts) {
  std::vector<eval::RemountRun> runs;
  eval::EvalSettings es = eval_settings;
  es.baselines = false;
  const std::vector<Quat>& qs = mounts.of(trace.meta.placement);
  for (const char* mode : {"classifier", "meta"}) {
    EstimatorOptions eo = o.est;
    eo.placement = std::string(mode) == "meta" ? "meta" : "auto";
    const EstimatorSettings settings = make_settings(eo, trace.meta);
    for (std::size_t m = 0; m <= qs.size(); ++m) {
      const Trace moved = m == 0 ? trace : eval::remount(trace, qs[m - 1]);
      runs.push_back({mode, m, eval::evaluate_trace(moved, run_estimator(moved, settings), es)});
      runs.back().result.heading_scored.clear();
    }
  }
  return runs;
}

// Everything done for one recording (reads it, runs the estimator, scores it); no shared state,
// so that recordings can be evaluated in parallel.
TraceOutcome evaluate_one(const EvalInput& in, const EvalOptions& o,
                          const eval::EvalSettings& eval_settings, const Mounts& mounts) {
  TraceOutcome r;
  try {
    const Trace trace = load_trace(in, o, r.summary);
    if (!trace.has_truth && !trace.has_steps) {
      r.kind = TraceOutcome::Kind::no_truth;
      r.error = "no truth or reference steps in the recording";
      return r;
    }
    EstimatorOptions eo = o.est;
    if (o.placement_from_meta) eo.placement = "meta";
    const EstimatorSettings settings = make_settings(eo, trace.meta);
    std::vector<StepEvent> events = run_estimator(trace, settings);
    if (eo.smooth)
      attach_headings(events, smoothed_headings_for(trace, events, settings.global, settings.attitude));
    r.result = eval::evaluate_trace(trace, events, eval_settings);
    if (trace.has_truth) {
      // Issue 3's control: the same estimator with the complementary baseline as north, causal
      // (the local direction does not depend on north, so the events are the same).
      EstimatorSettings control = settings;
      control.global.source = NorthSource::complementary;
      eval::merge_baseline(r.result,
                           eval::evaluate_trace(trace, run_estimator(trace, control), eval_settings));
    }
    if (o.remount > 0 && r.result.has_local_truth) r.remount = remount_runs(trace, o, eval_settings, mounts);
    r.kind = TraceOutcome::Kind::scored;
  } catch (const InputError& e) {
    r.error = e.what();
    r.message = std::string("walkcompass eval: cannot read trace: ") + e.what();
  } catch (const std::exception& e) {
    r.error = e.what();
    r.message = "walkcompass eval: " + in.path + ": " + e.what();
  }
  return r;
}

// What the evaluation counts besides the report, for its summary on stderr.
struct EvalCounts {
  std::size_t found = 0;         // recordings found
  std::size_t filtered_out = 0;  // not matching --filter
  std::size_t no_truth = 0;
  std::size_t nothing_scored = 0;
  io::InputSummary totals;
  std::size_t with_rejections = 0, warnings = 0, truth_rejected = 0;
  bool bad_argument = false;  // an argument that does not exist or cannot be read
};

// The recordings under the arguments (each may be a corpus, a dataset, one trace or one raw
// recording, or a folder of raw recordings), in sorted order.
std::vector<EvalInput> collect_inputs(const EvalOptions& o, EvalCounts& n) {
  namespace fs = std::filesystem;
  std::map<std::string, bool> found;  // path -> native
  for (const auto& root : o.corpus) {
    std::error_code ec;
    if (!fs::exists(root, ec)) {
      std::cerr << "walkcompass eval: error: " << root << ": no such file or directory\n";
      n.bad_argument = true;
      continue;
    }
    try {
      find_recordings(root, found);
    } catch (const std::exception& e) {
      std::cerr << "walkcompass eval: error: " << root << ": " << e.what() << '\n';
      n.bad_argument = true;
    }
  }
  std::vector<EvalInput> inputs;
  for (const auto& [path, native] : found) inputs.push_back({path, native});
  n.found = inputs.size();
  return inputs;
}

// Which recordings to evaluate: those matching --filter, and (trace directories) with a truth.
std::vector<EvalInput> select_inputs(const std::vector<EvalInput>& inputs, const EvalOptions& o,
                                     eval::EvalReport& report, EvalCounts& n) {
  namespace fs = std::filesystem;
  std::vector<EvalInput> todo;
  for (const auto& in : inputs) {
    const std::string& dir = in.path;
    if (!o.filter.empty() && dir.find(o.filter) == std::string::npos) {
      ++n.filtered_out;
      continue;
    }
    const fs::path p(dir);
    std::error_code ec;
    if (in.native && !fs::exists(p / "truth.csv", ec) && !fs::exists(p / "steps.csv", ec)) {
      ++n.no_truth;
      report.skipped.emplace_back(dir, "no truth.csv or steps.csv");
      continue;
    }
    todo.push_back(in);
  }
  return todo;
}

Mounts draw_eval_mounts(const EvalOptions& o) {
  Mounts mounts;
  if (o.remount > 0) {
    // Two streams of one seed: the palm's mounts and everyone else's.
    mounts.any = eval::draw_mounts(o.remount, o.remount_seed, eval::MountKind::any);
    mounts.palm = eval::draw_mounts(o.remount, eval::palm_mount_seed(o.remount_seed),
                                    eval::MountKind::palm);
  }
  return mounts;
}

// The outcomes, in the order of `todo`, into the report (and their messages onto stderr);
// returns the re-mounted runs.
std::vector<eval::RemountRun> gather_outcomes(const std::vector<EvalInput>& todo,
                                              std::vector<TraceOutcome>& outcomes,
                                              eval::EvalReport& report, EvalCounts& n) {
  std::vector<eval::RemountRun> remount_runs_all;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    auto& r = outcomes[i];
    const std::string& dir = todo[i].path;
    n.totals.add_counts(r.summary);
    if (r.summary.rejected() > 0) {
      ++n.with_rejections;
      print_input_summary("walkcompass eval: ", dir, r.summary);
    }
    n.warnings += r.summary.warnings.size();
    if (const io::StreamSummary* ts = r.summary.find("truth")) n.truth_rejected += ts->rejected;
    if (r.kind == TraceOutcome::Kind::scored) {
      if (!eval::anything_scored(r.result)) {
        // Every truth row rejected or invalid, or no event where the truth is valid: said here,
        // counted below, and the run fails when no recording had anything scored.
        ++n.nothing_scored;
        std::cerr << "walkcompass eval: warning: " << dir << ": nothing could be scored ("
                  << eval::why_nothing_scored(r.result) << ")\n";
      }
      for (auto& run : r.remount) remount_runs_all.push_back(std::move(run));
      report.traces.push_back(std::move(r.result));
    } else if (r.kind == TraceOutcome::Kind::no_truth) {
      ++n.no_truth;
      report.skipped.emplace_back(dir, std::move(r.error));
    } else {
      std::cerr << r.message << '\n';
      report.failed.emplace_back(dir, std::move(r.error));
    }
  }
  return remount_runs_all;
}

// The global heading per trace: each trace its own group (placement column: "placement: trace").
void print_heading_per_trace(std::ostream& out, const EvalOptions& o,
                             const eval::EvalReport& report) {
  std::vector<eval::HeadingGroup> rows;
  for (const auto& t : report.traces) {
    if (t.heading_scored.empty()) continue;
    for (auto g : eval::aggregate_heading({t})) {
      g.placement_label += ": " + t.trace;
      rows.push_back(std::move(g));
    }
  }
  out << "\n## Global heading per trace (north source: " << o.est.north
      << (o.est.smooth ? ", smoothed forward and backward (offline)" : "") << ")\n\n";
  eval::print_heading_table(out, rows);
}

// The report's tables (Markdown) on `out`.
void print_report(std::ostream& out, const EvalOptions& o, const eval::EvalReport& report) {
  out << "# walkcompass eval (local direction method: " << o.est.method
      << (o.placement_from_meta ? "; placement forced from meta.json" : "");
  for (const auto& d : o.drop_sensors) out << "; " << d << " dropped";
  out << ")\n\n";
  out << "## Local walking direction\n\n";
  eval::print_local_table(out, report.groups, report.settings);
  out << "\n## Step detection\n\n";
  eval::print_step_table(out, report.groups, report.settings);
  out << "\n## Global heading (north source: " << o.est.north
      << (o.est.smooth ? ", smoothed forward and backward (offline)" : "") << ")\n\n";
  eval::print_heading_table(out, eval::aggregate_heading(report.traces, o.by_walker));
  out << "\n## Placement\n\n";
  if (o.placement_from_meta) {
    out << "(placement forced from meta.json: the classifier did not run where meta.json names "
           "palm, pocket, swing or ear)\n\n";
  }
  eval::print_confusion(out, report.confusion);
  if (o.remount > 0) {
    out << "\n## Re-mounting (" << o.remount << " rotations, seed " << o.remount_seed << ")\n\n";
    eval::print_remount_table(out, report.remount);
  }
  if (o.per_trace) {
    out << "\n## Per trace\n\n";
    eval::print_trace_table(out, report.traces, report.settings);
    print_heading_per_trace(out, o, report);
  }
  out.flush();
}

// What was read, evaluated, skipped and failed, and the time taken (s), on stderr.
void print_eval_summary(const EvalOptions& o, const eval::EvalReport& report,
                        const EvalCounts& n, double secs) {
  io::print_summary(std::cerr, n.totals, "walkcompass eval: input, all recordings: ");
  std::cerr << "walkcompass eval: input: " << n.with_rejections
            << " recording(s) with rejected rows (listed above), " << n.warnings
            << " warning(s) (gaps, rate changes, clock jumps, saturation: walkcompass info or run "
               "lists them)\n";
  std::cerr << "walkcompass eval: " << n.found << " recordings found; "
            << report.traces.size() << " evaluated";
  if (n.nothing_scored > 0) std::cerr << " (" << n.nothing_scored << " with nothing scored)";
  std::cerr << ", " << report.failed.size() << " failed to read";
  if (n.no_truth > 0) std::cerr << ", " << n.no_truth << " skipped (no truth.csv or steps.csv)";
  if (n.filtered_out > 0) std::cerr << ", " << n.filtered_out << " not matching --filter";
  if (n.truth_rejected > 0) std::cerr << "; " << n.truth_rejected << " truth row(s) rejected";
  std::cerr << "; " << std::fixed;
  std::cerr.precision(1);
  std::cerr << secs << " s\n";
  if (!o.json.empty()) std::cerr << "walkcompass eval: wrote " << o.json << '\n';
}

void run_eval(const EvalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  // Refused before anything is read: a --json output that would replace one of the inputs.
  if (!o.json.empty()) io::check_output_not_input(o.json, o.corpus, "{");

  eval::EvalReport report;
  report.method = o.est.method;
  report.placement_forced = o.placement_from_meta || o.est.placement == "meta";
  EvalCounts n;
  const std::vector<EvalInput> inputs = collect_inputs(o, n);

  // Which traces to evaluate (in sorted order), then the per-trace work in parallel, each
  // result in its own slot; the report is assembled in that order whatever --jobs is, so the
  // output does not depend on it.
  const std::vector<EvalInput> todo = select_inputs(inputs, o, report, n);
  const Mounts mounts = draw_eval_mounts(o);
  std::vector<TraceOutcome> outcomes(todo.size());
  parallel_for(todo.size(), job_count(o.jobs, todo.size()), [&](std::size_t i) {
    outcomes[i] = evaluate_one(todo[i], o, report.settings, mounts);
  });
  const std::vector<eval::RemountRun> remount_runs_all = gather_outcomes(todo, outcomes, report, n);

  eval::GroupOptions gopt;
  gopt.split_by_os = o.by_os;
  gopt.by_walker = o.by_walker;
  report.groups = eval::aggregate(report.traces, report.settings, gopt);
  report.by_walker = o.by_walker;
  if (o.remount > 0) report.remount = eval::aggregate_remount(remount_runs_all, report.settings);
  report.confusion = eval::confusion_matrix(report.traces);

  print_report(std::cout, o, report);
  if (!o.json.empty()) {
    io::OutputFile f(o.json);  // renamed over o.json once complete (OutputError naming it)
    eval::write_json(f.stream(), report, !o.no_events_in_json);
    f.commit();
  }

  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_eval_summary(o, report, n, secs);
  if (report.traces.size() == n.nothing_scored) {
    std::cerr << "walkcompass eval: error: nothing could be scored (no recording with a truth row "
                 "or reference step to score an estimate against)\n";
    throw CLI::RuntimeError(1);
  }
  if (!report.failed.empty() || n.bad_argument) throw CLI::RuntimeError(1);
}

}  // namespace

void register_eval(CLI::App& app) {
  auto opts = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand(
      "eval",
      "Accuracy against ground truth of every recording under CORPUS with a truth, per dataset\n"
      "and placement: the local direction, the heading (beside the compass, complementary and\n"
      "phone-compass baselines), step detection and placement (docs/accuracy-summary.md).");
  sub->add_option("CORPUS", opts->corpus,
                  "recordings (any format 'run' reads) or folders of them")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--json", opts->json, "also write every number to this JSON file");
  add_estimator_options(*sub, opts->est);
  sub->add_flag("--placement-from-meta", opts->placement_from_meta,
                "same as --placement meta");
  sub->add_option("--filter", opts->filter, "only traces whose path contains SUBSTRING");
  sub->add_flag("--per-trace", opts->per_trace, "also print one row per trace (local direction and global heading)");
  sub->add_flag("--by-os", opts->by_os, "also split the groups by meta.json's os");
  sub->add_flag("--by-walker", opts->by_walker,
                "also split the groups by walker (from the trace names: docs/research/generalisation.md)");
  sub->add_option("--remount", opts->remount,
                  "also score every walk with the phone re-mounted by N fixed rotations (palm:\n"
                  "about the screen normal, +-20 deg tilt); a table of the spread over mounts")
      ->check(CLI::Range(0, 1000));
  sub->add_option("--remount-seed", opts->remount_seed, "seed of the --remount rotations")
      ->capture_default_str();
  sub->add_flag("--json-no-events", opts->no_events_in_json,
                "leave the per-event error lists out of the JSON file");
  sub->add_option("--drop-sensor", opts->drop_sensors,
                  "ignore this sensor of every recording (repeatable)")
      ->check(CLI::IsMember({"gyroscope", "magnetometer"}));
  add_strict_option(*sub, opts->strict);
  sub->add_option("-j,--jobs", opts->jobs,
                  "traces evaluated at once (0 = one per hardware thread); the output is the "
                  "same for any value")
      ->capture_default_str();
  sub->callback([opts] { run_eval(*opts); });
}

}  // namespace walkcompass::cli
