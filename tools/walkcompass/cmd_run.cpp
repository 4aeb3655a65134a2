// walkcompass run TRACE [-o FILE]: the walking direction at every heel strike, as CSV.
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "options.hpp"
#include "run_trace.hpp"
#include "walkcompass/io/output_file.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::cli {

void register_run(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run",
      "Estimate the walking direction at every heel strike of a recording.\n"
      "Writes CSV, one row per detected heel strike:\n"
      "  t                 s, heel-strike time on the trace's clock\n"
      "  step              0, 1, 2, ...\n"
      "  leg               primary (the leg on the phone's side: larger impact) | secondary\n"
      "  placement         palm | pocket | swing | ear | unknown (classified, or --placement)\n"
      "  local_x,_y,_z     walking direction, unit vector in the phone's frame at t, perpendicular\n"
      "                    to gravity (x right of the screen, y top edge, z out of the screen);\n"
      "                    empty for the first steps, until an estimate exists\n"
      "  heading_deg       walking heading, degrees clockwise from true north, [0, 360)\n"
      "                    (from magnetic north when no location/date is known)\n"
      "  heading_sigma_deg its 1-sigma, degrees (local and north sigmas in quadrature)\n"
      "  compass_heading_deg  the same walking direction with the raw compass as north\n"
      "  north_x,_y,_z     estimated magnetic north, unit vector, phone frame at t\n"
      "  north_source      robust | tracking | complementary | fusion | imt | compass (see --north)\n"
      "  step_period       s, current time between heel strikes\n"
      "  impact            m/s^2, heel-strike peak height\n"
      "  flags             bit set: 1 warming up, 2 no gyroscope, 4 reset by a sensor gap,\n"
      "                    16 turning too fast (median of earlier steps), 32 stride incomplete,\n"
      "                    64 the stride's two steps disagree (median of earlier steps),\n"
      "                    128 the stride's forward signal is weak (median of earlier steps)\n"
      "  local_sigma_deg   deg, 1-sigma of local_* (spread of the steps it combines, >= 5)");
  struct Args {
    std::string trace;
    std::string output = "-";
    EstimatorOptions est;
    bool strict = false;
    std::string columns;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("TRACE", args->trace,
                  "a recording: walkcompass trace directory (format v1), phyphox export, Sensor\n"
                  "Logger export, MS indoor-location log, IPIN logfile or Inria benchmark\n"
                  "folder (detected from the path; see docs/formats.md), or any CSV file with\n"
                  "--columns")
      ->required();
  cmd->add_option("-o,--output", args->output, "output CSV file ('-' = standard output)")
      ->capture_default_str();
  add_estimator_options(*cmd, args->est);
  add_strict_option(*cmd, args->strict);
  add_columns_option(*cmd, args->columns);
  cmd->footer(
      "Bad input (docs/bad-input.md): rows that cannot be used are skipped and counted; the run\n"
      "ends with a summary on stderr (rows read, used, rejected per sensor, with the reasons and\n"
      "the first line numbers; gaps, rate changes, clock jumps, saturation). A gap longer than 1 s\n"
      "resets the estimator (said on stderr with its time; flag 4 on the next step). Without a\n"
      "gyroscope the estimate is degraded (flag 2); without a magnetometer heading_deg is empty.\n"
      "A phone that never walks gives the header only and 'no steps found' on stderr (exit 0).\n"
      "-o FILE is written beside FILE and renamed over it when complete: a failed, rejected\n"
      "(--strict) or interrupted run leaves an earlier FILE as it was. An output that is one of\n"
      "the recording's files is refused before anything is read.\n"
      "Exit codes: 0 done, 1 the output could not be written (named), 2 bad input (missing or\n"
      "empty file, bad header, --strict rejection, an output that is an input).");
  cmd->callback([args] {
    // Refused before anything is read: an output that would replace one of the inputs.
    io::check_output_not_input(args->output, {args->trace}, io::kStepCsvHeader);
    std::optional<io::OutputFile> file;  // -o FILE: renamed over FILE once complete
    auto open_output = [&]() -> std::ostream& {
      if (args->output == "-") return std::cout;
      file.emplace(args->output);
      return file->stream();
    };
    io::InputSummary summary;
    const auto columns = column_map(args->columns);
    const RunSummary sum = run_trace(args->trace, args->est, open_output, &std::cerr, args->strict,
                                     &summary, columns ? &*columns : nullptr);
    if (file) {
      file->commit();
    } else {
      std::cout.flush();
      if (!std::cout) throw io::OutputError("standard output", "write failed");
    }
    const std::size_t* counts = sum.samples;
    const std::size_t steps = sum.steps, with_estimate = sum.with_estimate;
    print_input_summary("walkcompass: ", args->trace, summary);
    if (counts[1] == 0)
      std::cerr << "walkcompass: warning: " << args->trace
                << " has no gyroscope: degraded mode, gravity from the accelerometer alone and "
                   "samples not de-rotated (flag 2; accuracy cost in docs/bad-input.md)\n";
    if (counts[2] == 0)
      std::cerr << "walkcompass: " << args->trace
                << " has no magnetometer: local walking direction only (heading_deg empty)\n";
    std::cerr << "walkcompass: " << args->trace << ": estimator used " << counts[0]
              << " accelerometer, " << counts[1] << " gyroscope, " << counts[2]
              << " magnetometer samples; ignored " << sum.rejected
              << " (out of time order or not finite); " << sum.gap_resets
              << " reset(s) by a sensor gap\n";
    std::cerr << "walkcompass: " << steps << " heel strikes, " << with_estimate
              << " with a walking direction; placement:";
    for (auto [p, n] : sum.placements) std::cerr << ' ' << to_string(p) << '=' << n;
    std::cerr << '\n';
    if (steps == 0)
      std::cerr << "walkcompass: no steps found (the phone never walked? only the header was "
                   "written)\n";
  });
}

}  // namespace walkcompass::cli
