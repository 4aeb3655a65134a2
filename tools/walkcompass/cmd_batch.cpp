// walkcompass batch DIR... -o OUTDIR [--jobs N]: `walkcompass run` on every recording found,
// in parallel, one CSV per recording, a summary table at the end.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "parallel.hpp"
#include "run_trace.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/output_file.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::cli {
namespace {

namespace fs = std::filesystem;

struct BatchOptions {
  std::vector<std::string> inputs;
  std::string output_dir;
  unsigned jobs = 0;
  bool quiet = false;
  bool strict = false;
  std::string columns;  // --columns: CSV files of that layout
  std::string json;     // --json: the summary as JSON to this file ("-" = stdout, no table)
  EstimatorOptions est;
};

struct Job {
  std::string path;    // the recording
  std::string output;  // OUTDIR/<relative path>.csv ("" when the input itself failed)
  std::string label;   // the relative path, as shown
  std::string error;   // set before running when the input could not be listed
  RunSummary summary;
  std::size_t rejected_rows = 0;  // input rows skipped on reading (counted, docs/bad-input.md)
  double seconds = 0.0;
  bool ok = false;
};

// The jobs for one command-line input: a recording in another format (one job), a trace
// directory (one job) or a directory holding trace directories (one job per trace; the output
// keeps their relative paths).
void collect(const std::string& input, const std::string& outdir, bool with_columns,
             std::vector<Job>& jobs) {
  std::error_code ec;
  const fs::path root(input);
  auto name_of = [](const fs::path& p) {
    fs::path n = p.lexically_normal();
    if (!n.has_filename()) n = n.parent_path();
    return n.filename().string();
  };
  auto add = [&](const std::string& path, const std::string& label) {
    Job j;
    j.path = path;
    j.label = label;
    j.output = (fs::path(outdir) / (label + ".csv")).string();
    jobs.push_back(std::move(j));
  };
  if (!fs::exists(root, ec)) {
    Job j;
    j.path = j.label = input;
    j.error = "no such file or directory";
    jobs.push_back(std::move(j));
    return;
  }
  const io::RecordingFormat format = io::detect_format(input);
  // With --columns every file named on the command line is a CSV of that layout.
  // A zipped export is a file whatever its format.
  if ((with_columns && fs::is_regular_file(root, ec)) ||
      (format != io::RecordingFormat::unknown &&
       (format != io::RecordingFormat::walkcompass || fs::is_regular_file(root, ec)))) {
    // A file's output is named after its stem (walk.txt -> walk.csv).
    add(input, fs::is_regular_file(root, ec) ? root.stem().string() : name_of(root));
    return;
  }
  std::vector<std::string> traces;
  try {
    traces = fs::is_directory(root, ec) ? io::find_traces(input) : std::vector<std::string>{};
  } catch (const std::exception& e) {
    Job j;
    j.path = j.label = input;
    j.error = e.what();
    jobs.push_back(std::move(j));
    return;
  }
  if (traces.empty()) {
    Job j;
    j.path = j.label = input;
    j.error = "no recording found (no walkcompass trace directory under it, and not a "
              "recording in another supported format)";
    jobs.push_back(std::move(j));
    return;
  }
  for (const auto& t : traces) {
    const fs::path rel = fs::path(t).lexically_relative(root.lexically_normal());
    const std::string label = (rel.empty() || rel == ".") ? name_of(t) : rel.generic_string();
    add(t, label);
  }
}

// Progress on stderr: one bar redrawn in place on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool tty, bool quiet) : total_(total), tty_(tty), quiet_(quiet) {}

  void done(const Job& j) {
    std::lock_guard lock(mutex_);
    ++finished_;
    if (!j.ok) ++failed_;
    if (quiet_) return;
    if (tty_) {
      // Failures stay visible above the bar.
      if (!j.ok) std::cerr << "\r\033[K" << j.label << ": FAILED: " << j.error << '\n';
      constexpr int kWidth = 30;
      const int fill = static_cast<int>(kWidth * finished_ / std::max<std::size_t>(total_, 1));
      std::cerr << "\r\033[K[" << std::string(static_cast<std::size_t>(fill), '#')
                << std::string(static_cast<std::size_t>(kWidth - fill), '.') << "] " << finished_
                << '/' << total_;
      if (failed_ > 0) std::cerr << ", " << failed_ << " failed";
      std::cerr << "  " << j.label << std::flush;
      if (finished_ == total_) std::cerr << "\r\033[K" << std::flush;
    } else {
      std::ostringstream line;
      line << '[' << finished_ << '/' << total_ << "] " << j.label << " ... ";
      if (j.ok)
        line << "ok (" << j.summary.steps << " steps, " << j.rejected_rows << " rows rejected, "
             << std::fixed << std::setprecision(2) << j.seconds << " s)";
      else
        line << "FAILED: " << j.error;
      std::cerr << line.str() << '\n';
    }
  }

 private:
  std::mutex mutex_;
  std::size_t total_, finished_ = 0, failed_ = 0;
  bool tty_, quiet_;
};

void run_job(Job& j, const EstimatorOptions& est, bool strict, const io::ColumnMap* columns) {
  const auto start = std::chrono::steady_clock::now();
  // Written next to its final name and renamed when complete: a failed trace leaves an earlier
  // output as it was.
  try {
    std::error_code ec;
    fs::create_directories(fs::path(j.output).parent_path(), ec);
    std::optional<io::OutputFile> file;
    auto open_output = [&]() -> std::ostream& {
      file.emplace(j.output);
      return file->stream();
    };
    io::InputSummary input;
    j.summary = run_trace(j.path, est, open_output, nullptr, strict, &input,
                          fs::is_regular_file(j.path) ? columns : nullptr);
    j.rejected_rows = input.rejected();
    if (file) file->commit();
    j.ok = true;
  } catch (const std::exception& e) {
    j.error = e.what();
  }
  j.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void print_summary(std::ostream& out, const std::vector<Job>& jobs, double wall, unsigned threads) {
  std::size_t width = 5;
  for (const auto& j : jobs) width = std::max(width, j.label.size());
  out << std::left << std::setw(static_cast<int>(width)) << "trace" << std::right << ' '
      << std::setw(7) << "steps" << ' ' << std::setw(11) << "duration_s" << ' ' << std::setw(8)
      << "time_s" << ' ' << std::setw(8) << "rejected" << "  status\n";
  std::size_t ok = 0, steps = 0;
  double recorded = 0.0;
  for (const auto& j : jobs) {
    out << std::left << std::setw(static_cast<int>(width)) << j.label << std::right << ' ';
    if (j.ok) {
      ++ok;
      steps += j.summary.steps;
      recorded += j.summary.duration_s;
      out << std::setw(7) << j.summary.steps << ' ' << std::setw(11) << std::fixed
          << std::setprecision(1) << j.summary.duration_s << ' ' << std::setw(8)
          << std::setprecision(2) << j.seconds << ' ' << std::setw(8) << j.rejected_rows
          << "  ok\n";
    } else {
      out << std::setw(7) << '-' << ' ' << std::setw(11) << '-' << ' ' << std::setw(8) << '-'
          << ' ' << std::setw(8) << '-' << "  FAILED: " << j.error << '\n';
    }
  }
  out << '\n'
      << jobs.size() << " recordings: " << ok << " ok, " << jobs.size() - ok << " failed; "
      << steps << " heel strikes in " << std::fixed << std::setprecision(1) << recorded
      << " s of recording; " << std::setprecision(2) << wall << " s wall with " << threads
      << (threads == 1 ? " job\n" : " jobs\n");
}

// The summary table as JSON: one object per recording (its row), then the totals line.
void write_summary_json(std::ostream& out, const std::vector<Job>& jobs, double wall,
                        unsigned threads) {
  using Json = nlohmann::ordered_json;
  Json rows = Json::array();
  std::size_t ok = 0, steps = 0;
  double recorded = 0.0;
  for (const auto& j : jobs) {
    Json r;
    r["trace"] = j.label;
    r["path"] = j.path;
    r["status"] = j.ok ? "ok" : "failed";
    r["output"] = j.ok ? Json(j.output) : Json(nullptr);
    r["error"] = j.ok ? Json(nullptr) : Json(j.error);
    r["steps"] = j.ok ? Json(j.summary.steps) : Json(nullptr);
    r["duration_s"] = j.ok ? Json(j.summary.duration_s) : Json(nullptr);
    r["time_s"] = j.ok ? Json(j.seconds) : Json(nullptr);
    r["rejected"] = j.ok ? Json(j.rejected_rows) : Json(nullptr);
    rows.push_back(std::move(r));
    if (j.ok) {
      ++ok;
      steps += j.summary.steps;
      recorded += j.summary.duration_s;
    }
  }
  Json top;
  top["recordings"] = std::move(rows);
  top["total"] = {{"recordings", jobs.size()}, {"ok", ok}, {"failed", jobs.size() - ok},
                  {"steps", steps},           {"duration_s", recorded},
                  {"wall_s", wall},           {"jobs", threads}};
  out << top.dump(2) << '\n';
}

void run_batch(const BatchOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Job> jobs;
  const auto columns = column_map(o.columns);  // a bad map: InputError before any job
  for (const auto& in : o.inputs) collect(in, o.output_dir, columns.has_value(), jobs);
  // An output that would replace one of the inputs: refused before anything is read.
  for (const auto& j : jobs)
    if (j.error.empty()) io::check_output_not_input(j.output, o.inputs, io::kStepCsvHeader);
  // Two recordings must not write the same file.
  std::set<std::string> outputs;
  for (auto& j : jobs)
    if (j.error.empty() && !outputs.insert(j.output).second)
      j.error = "its output " + j.output + " would overwrite another recording's";

  std::vector<std::size_t> runnable;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].error.empty()) runnable.push_back(i);
  const unsigned threads = job_count(o.jobs, runnable.size());
  Progress progress(jobs.size(), isatty(STDERR_FILENO) == 1, o.quiet);
  for (auto& j : jobs)
    if (!j.error.empty()) progress.done(j);
  parallel_for(runnable.size(), threads, [&](std::size_t k) {
    Job& j = jobs[runnable[k]];
    run_job(j, o.est, o.strict, columns ? &*columns : nullptr);
    progress.done(j);
  });

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.json != "-") print_summary(std::cout, jobs, wall, threads);
  std::cout.flush();
  if (o.json == "-") {
    write_summary_json(std::cout, jobs, wall, threads);
    std::cout.flush();
  } else if (!o.json.empty()) {
    std::ofstream f(o.json);
    if (!f) throw InputError(o.json, 0, "cannot open for writing");
    write_summary_json(f, jobs, wall, threads);
    f.close();
    if (!f) throw InputError(o.json, 0, "write failed");
  }
  for (const auto& j : jobs)
    if (!j.ok) throw CLI::RuntimeError(1);
}

}  // namespace

void register_batch(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  auto* cmd = app.add_subcommand(
      "batch",
      "Run `walkcompass run` on many recordings in parallel: every recording found under each\n"
      "DIR gives OUTDIR/<its path relative to DIR>.csv with the columns of `run`. Progress on\n"
      "stderr, a summary table on stdout (trace, steps, duration_s recorded, time_s processing,\n"
      "rejected rows, status). A recording that fails is reported and the others go on (exit 1).");
  cmd->add_option("DIR", o->inputs, "directories holding recordings, or recordings")->required();
  cmd->add_option("-o,--output-dir", o->output_dir, "directory for the CSV files (created)")
      ->required();
  cmd->add_option("-j,--jobs", o->jobs, "recordings processed at once (0 = one per hardware thread)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "no progress output (the summary table is still printed)");
  cmd->add_option("--json", o->json,
                  "also write the summary as JSON to this file ('-' = stdout instead of the\n"
                  "table): {recordings: [{trace, path, status (ok | failed), output, error,\n"
                  "steps, duration_s, time_s, rejected}], total: {recordings, ok, failed, steps,\n"
                  "duration_s, wall_s, jobs}}; values a failed recording lacks are null");
  add_estimator_options(*cmd, o->est);
  add_strict_option(*cmd, o->strict);
  add_columns_option(*cmd, o->columns);
  cmd->callback([o] { run_batch(*o); });
}

}  // namespace walkcompass::cli
