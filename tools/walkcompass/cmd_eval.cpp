// walkcompass eval CORPUS... — accuracy of the local walking direction (and of step detection)
// against the corpus's ground truth, per dataset and placement, with two baselines.
#include <chrono>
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
#include "parallel.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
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
  io::InputSummary summary;
  std::string error;    // for report.failed / report.skipped
  std::string message;  // for stderr
};

// Everything done for one recording (reads it, runs the estimator, scores it); no shared state,
// so that recordings can be evaluated in parallel.
TraceOutcome evaluate_one(const EvalInput& in, const EvalOptions& o,
                          const eval::EvalSettings& eval_settings) {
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

void run_eval(const EvalOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();

  eval::EvalReport report;
  report.method = o.est.method;
  report.placement_forced = o.placement_from_meta || o.est.placement == "meta";

  // Collect the recordings (each argument may be a corpus, a dataset, one trace or one raw
  // recording, or a folder of raw recordings).
  std::map<std::string, bool> found;  // path -> native
  bool bad_argument = false;
  for (const auto& root : o.corpus) {
    std::error_code ec;
    if (!fs::exists(root, ec)) {
      std::cerr << "walkcompass eval: error: " << root << ": no such file or directory\n";
      bad_argument = true;
      continue;
    }
    try {
      find_recordings(root, found);
    } catch (const std::exception& e) {
      std::cerr << "walkcompass eval: error: " << root << ": " << e.what() << '\n';
      bad_argument = true;
    }
  }
  std::vector<EvalInput> inputs;
  for (const auto& [path, native] : found) inputs.push_back({path, native});

  // Which traces to evaluate (in sorted order), then the per-trace work in parallel, each
  // result in its own slot; the report is assembled in that order whatever --jobs is, so the
  // output does not depend on it.
  std::size_t filtered_out = 0;
  std::size_t no_truth = 0;
  io::InputSummary totals;
  std::size_t with_rejections = 0, warnings = 0;
  std::vector<EvalInput> todo;
  for (const auto& in : inputs) {
    const std::string& dir = in.path;
    if (!o.filter.empty() && dir.find(o.filter) == std::string::npos) {
      ++filtered_out;
      continue;
    }
    const fs::path p(dir);
    std::error_code ec;
    if (in.native && !fs::exists(p / "truth.csv", ec) && !fs::exists(p / "steps.csv", ec)) {
      ++no_truth;
      report.skipped.emplace_back(dir, "no truth.csv or steps.csv");
      continue;
    }
    todo.push_back(in);
  }
  std::vector<TraceOutcome> outcomes(todo.size());
  parallel_for(todo.size(), job_count(o.jobs, todo.size()), [&](std::size_t i) {
    outcomes[i] = evaluate_one(todo[i], o, report.settings);
  });
  for (std::size_t i = 0; i < todo.size(); ++i) {
    auto& r = outcomes[i];
    const std::string& dir = todo[i].path;
    totals.add_counts(r.summary);
    if (r.summary.rejected() > 0) {
      ++with_rejections;
      print_input_summary("walkcompass eval: ", dir, r.summary);
    }
    warnings += r.summary.warnings.size();
    if (r.kind == TraceOutcome::Kind::scored) {
      report.traces.push_back(std::move(r.result));
    } else if (r.kind == TraceOutcome::Kind::no_truth) {
      ++no_truth;
      report.skipped.emplace_back(dir, std::move(r.error));
    } else {
      std::cerr << r.message << '\n';
      report.failed.emplace_back(dir, std::move(r.error));
    }
  }

  eval::GroupOptions gopt;
  gopt.split_by_os = o.by_os;
  report.groups = eval::aggregate(report.traces, report.settings, gopt);
  report.confusion = eval::confusion_matrix(report.traces);

  std::ostream& out = std::cout;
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
  eval::print_heading_table(out, eval::aggregate_heading(report.traces));
  out << "\n## Placement\n\n";
  if (o.placement_from_meta) {
    out << "(placement forced from meta.json: the classifier did not run where meta.json names "
           "palm, pocket, swing or ear)\n\n";
  }
  eval::print_confusion(out, report.confusion);
  if (o.per_trace) {
    out << "\n## Per trace\n\n";
    eval::print_trace_table(out, report.traces, report.settings);
    // The global heading per trace: each trace its own group (placement column: "placement:
    // trace").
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
  out.flush();

  if (!o.json.empty()) {
    io::OutputFile f(o.json);  // renamed over o.json once complete (OutputError naming it)
    eval::write_json(f.stream(), report, !o.no_events_in_json);
    f.commit();
  }

  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  io::print_summary(std::cerr, totals, "walkcompass eval: input, all recordings: ");
  std::cerr << "walkcompass eval: input: " << with_rejections
            << " recording(s) with rejected rows (listed above), " << warnings
            << " warning(s) (gaps, rate changes, clock jumps, saturation: walkcompass info or run "
               "lists them)\n";
  std::cerr << "walkcompass eval: " << inputs.size() << " recordings found; "
            << report.traces.size() << " evaluated, " << report.failed.size() << " failed to read";
  if (no_truth > 0) std::cerr << ", " << no_truth << " skipped (no truth.csv or steps.csv)";
  if (filtered_out > 0) std::cerr << ", " << filtered_out << " not matching --filter";
  std::cerr << "; " << std::fixed;
  std::cerr.precision(1);
  std::cerr << secs << " s\n";
  if (!o.json.empty()) std::cerr << "walkcompass eval: wrote " << o.json << '\n';

  if (!report.failed.empty() || bad_argument) throw CLI::RuntimeError(1);
}

}  // namespace

void register_eval(CLI::App& app) {
  auto opts = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand(
      "eval",
      "Accuracy against ground truth: runs the estimator on every trace under CORPUS with a "
      "truth.csv or steps.csv and prints, per dataset and placement, the local walking direction "
      "error (degrees: median, 75th, 90th percentile, share of sign flips > 90 deg, coverage; "
      "all valid rows and straight walking only) beside two baselines (PCA of the levelled "
      "horizontal acceleration with the sign from the truth; device y axis for the palm), "
      "the global walking heading (degrees: with the estimated local direction and with the "
      "true one, 'north only'; beside the raw compass and the gyro + compass complementary "
      "baseline, which a second run of the estimator supplies at the same events), step "
      "detection against steps.csv (precision, recall, F1, timing) and the placement "
      "classifier's confusion matrix against meta.json.");
  sub->add_option("CORPUS", opts->corpus,
                  "corpus, dataset or trace directories, raw recordings (any format 'run' reads;\n"
                  "truth from the format's waypoints where it has them), or folders of them")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--json", opts->json, "also write every number (per group, per trace, per "
                                        "scored event: local errors in scored_events, heading "
                                        "errors in heading_events, with north only signed) to "
                                        "this JSON file");
  add_estimator_options(*sub, opts->est);
  sub->add_flag("--placement-from-meta", opts->placement_from_meta,
                "same as --placement meta: use meta.json's placement instead of the classifier (where it is palm, pocket, "
                "swing or ear)");
  sub->add_option("--filter", opts->filter, "only traces whose path contains SUBSTRING");
  sub->add_flag("--per-trace", opts->per_trace, "also print one row per trace (local direction and global heading)");
  sub->add_flag("--by-os", opts->by_os, "also split the groups by meta.json's os");
  sub->add_flag("--json-no-events", opts->no_events_in_json,
                "leave the per-event error lists out of the JSON file");
  sub->add_option("--drop-sensor", opts->drop_sensors,
                  "ignore this sensor of every recording (gyroscope: degraded mode; magnetometer:\n"
                  "no heading), to measure what it costs; may be repeated")
      ->check(CLI::IsMember({"gyroscope", "magnetometer"}));
  add_strict_option(*sub, opts->strict);
  sub->add_option("-j,--jobs", opts->jobs,
                  "traces evaluated at once (0 = one per hardware thread); the output is the "
                  "same for any value")
      ->capture_default_str();
  sub->callback([opts] { run_eval(*opts); });
}

}  // namespace walkcompass::cli
