// walkcompass convert PATH -o DIR: any recording run reads, written as a walkcompass trace
// directory (format v1) with what its reader converted.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/output_file.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::cli {

void register_convert(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "convert",
      "Write a recording in any format walkcompass reads (docs/formats.md) as a walkcompass trace\n"
      "directory (format v1: m/s^2 with gravity, rad/s, uT, Android axes, s; truth.csv from the\n"
      "format's waypoints where it has them, meta.json). Bad rows are skipped and counted as in\n"
      "'run' (summary on stderr; --strict: the first one is an error, nothing is written).\n"
      "meta.json's notes gain what was converted (the source, its format, clock and\n"
      "conversions); a walkcompass meta.json beside the recording (FILE.meta.json,\n"
      "DIR/meta.json) gives what the format does not say (placement, site, date).\n"
      "Files of DIR that a trace has (accelerometer.csv, ..., meta.json) are replaced, each\n"
      "written beside its target and all renamed once every one is complete: a failed or\n"
      "interrupted convert leaves DIR as it was. DIR must not be the recording.");
  struct Args {
    std::string path;
    std::string output;
    bool strict = false;
    std::string columns;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("PATH", args->path,
                  "the recording (a directory or a file; any CSV file with --columns)")
      ->required();
  cmd->add_option("-o,--output", args->output, "the trace directory to write")->required();
  add_strict_option(*cmd, args->strict);
  add_columns_option(*cmd, args->columns);
  cmd->callback([args] {
    io::ReadReport report;
    io::InputSummary summary;
    io::ReadOptions opt;
    opt.report = &report;
    opt.summary = &summary;
    opt.strict = args->strict;
    opt.columns = column_map(args->columns);
    namespace fs = std::filesystem;
    // Refused before anything is read: a trace directory that is the recording, or a file of
    // it that the recording is (e.g. its meta.json).
    std::error_code ec;
    if (fs::exists(args->output, ec) && fs::equivalent(args->path, args->output, ec))
      throw InputError(args->output, 0, "is the recording itself: write the trace elsewhere");
    io::check_output_not_input(args->output, {args->path}, "");
    for (const char* name : {"accelerometer.csv", "gyroscope.csv", "magnetometer.csv", "truth.csv",
                             "steps.csv", "meta.json"})
      io::check_output_not_input((fs::path(args->output) / name).string(), {args->path}, "");
    Trace trace = io::read_recording(args->path, opt);
    // Provenance, kept with the trace.
    std::string from = "walkcompass convert from " + std::string(io::to_string(report.format)) +
                       " recording " + fs::path(args->path).filename().string() + "; clock: " +
                       report.clock;
    for (const auto& note : report.notes) from += "; " + note;
    trace.meta.notes = trace.meta.notes.empty() ? from : trace.meta.notes + " [" + from + "]";
    io::write_trace(trace, args->output);
    std::cerr << "walkcompass: " << args->path << ": " << io::to_string(report.format)
              << " recording written as " << args->output << " (walkcompass trace format v1)\n";
    for (const auto& note : report.notes) std::cerr << "walkcompass:   converted: " << note << '\n';
    for (const auto& ig : report.ignored) std::cerr << "walkcompass:   not used: " << ig << '\n';
    print_input_summary("walkcompass: ", args->path, summary);
  });
}

}  // namespace walkcompass::cli
