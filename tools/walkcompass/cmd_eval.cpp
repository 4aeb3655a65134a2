// walkcompass eval CORPUS... — accuracy of the local walking direction (and of step detection)
// against the corpus's ground truth, per dataset and placement, with two baselines.
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "parallel.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/io/input_error.hpp"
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
  unsigned jobs = 0;
};

struct TraceOutcome {
  bool ok = false;
  eval::TraceResult result;
  std::string error;    // for report.failed
  std::string message;  // for stderr
};

// Everything done for one trace (reads it, runs the estimator, scores it); no shared state.
TraceOutcome evaluate_one(const std::string& dir, const EvalOptions& o,
                          const eval::EvalSettings& eval_settings) {
  TraceOutcome r;
  try {
    const Trace trace = io::read_trace(dir);
    EstimatorOptions eo = o.est;
    if (o.placement_from_meta) eo.placement = "meta";
    const EstimatorSettings settings = make_settings(eo, trace.meta);
    const std::vector<StepEvent> events = run_estimator(trace, settings);
    r.result = eval::evaluate_trace(trace, events, eval_settings);
    r.ok = true;
  } catch (const InputError& e) {
    r.error = e.what();
    r.message = std::string("walkcompass eval: cannot read trace: ") + e.what();
  } catch (const std::exception& e) {
    r.error = e.what();
    r.message = "walkcompass eval: " + dir + ": " + e.what();
  }
  return r;
}

void run_eval(const EvalOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();

  eval::EvalReport report;
  report.method = o.est.method;
  report.placement_forced = o.placement_from_meta || o.est.placement == "meta";

  // Collect trace directories (each corpus argument may be a corpus, a dataset or one trace).
  std::set<std::string> dirs;
  bool bad_argument = false;
  for (const auto& root : o.corpus) {
    std::error_code ec;
    if (!fs::exists(root, ec)) {
      std::cerr << "walkcompass eval: error: " << root << ": no such file or directory\n";
      bad_argument = true;
      continue;
    }
    try {
      for (auto& d : io::find_traces(root)) dirs.insert(std::move(d));
    } catch (const std::exception& e) {
      std::cerr << "walkcompass eval: error: " << root << ": " << e.what() << '\n';
      bad_argument = true;
    }
  }

  // Which traces to evaluate (in sorted order), then the per-trace work in parallel, each
  // result in its own slot; the report is assembled in that order whatever --jobs is, so the
  // output does not depend on it.
  std::size_t filtered_out = 0;
  std::size_t no_truth = 0;
  std::vector<std::string> todo;
  for (const auto& dir : dirs) {
    if (!o.filter.empty() && dir.find(o.filter) == std::string::npos) {
      ++filtered_out;
      continue;
    }
    const fs::path p(dir);
    std::error_code ec;
    if (!fs::exists(p / "truth.csv", ec) && !fs::exists(p / "steps.csv", ec)) {
      ++no_truth;
      report.skipped.emplace_back(dir, "no truth.csv or steps.csv");
      continue;
    }
    todo.push_back(dir);
  }
  std::vector<TraceOutcome> outcomes(todo.size());
  parallel_for(todo.size(), job_count(o.jobs, todo.size()), [&](std::size_t i) {
    outcomes[i] = evaluate_one(todo[i], o, report.settings);
  });
  for (std::size_t i = 0; i < todo.size(); ++i) {
    auto& r = outcomes[i];
    if (r.ok) {
      report.traces.push_back(std::move(r.result));
    } else {
      std::cerr << r.message << '\n';
      report.failed.emplace_back(todo[i], std::move(r.error));
    }
  }

  eval::GroupOptions gopt;
  gopt.split_by_os = o.by_os;
  report.groups = eval::aggregate(report.traces, report.settings, gopt);
  report.confusion = eval::confusion_matrix(report.traces);

  std::ostream& out = std::cout;
  out << "# walkcompass eval (local direction method: " << o.est.method
      << (o.placement_from_meta ? "; placement forced from meta.json" : "") << ")\n\n";
  out << "## Local walking direction\n\n";
  eval::print_local_table(out, report.groups, report.settings);
  out << "\n## Step detection\n\n";
  eval::print_step_table(out, report.groups, report.settings);
  out << "\n## Global heading (north source: " << o.est.north << ")\n\n";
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
  }
  out.flush();

  if (!o.json.empty()) {
    std::ofstream f(o.json);
    if (!f) throw InputError(o.json, 0, "cannot open for writing");
    eval::write_json(f, report, !o.no_events_in_json);
    if (!f) throw InputError(o.json, 0, "write failed");
  }

  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "walkcompass eval: " << dirs.size() << " trace directories found; "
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
      "step detection against steps.csv (precision, recall, F1, timing) and the placement "
      "classifier's confusion matrix against meta.json.");
  sub->add_option("CORPUS", opts->corpus, "corpus, dataset or trace directories")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--json", opts->json, "also write every number (per group, per trace, per "
                                        "scored event) to this JSON file");
  add_estimator_options(*sub, opts->est);
  sub->add_flag("--placement-from-meta", opts->placement_from_meta,
                "same as --placement meta: use meta.json's placement instead of the classifier (where it is palm, pocket, "
                "swing or ear)");
  sub->add_option("--filter", opts->filter, "only traces whose path contains SUBSTRING");
  sub->add_flag("--per-trace", opts->per_trace, "also print one row per trace");
  sub->add_flag("--by-os", opts->by_os, "also split the groups by meta.json's os");
  sub->add_flag("--json-no-events", opts->no_events_in_json,
                "leave the per-event error lists out of the JSON file");
  sub->add_option("-j,--jobs", opts->jobs,
                  "traces evaluated at once (0 = one per hardware thread); the output is the "
                  "same for any value")
      ->capture_default_str();
  sub->callback([opts] { run_eval(*opts); });
}

}  // namespace walkcompass::cli
