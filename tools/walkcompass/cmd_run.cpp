// walkcompass run TRACE [-o FILE]: the walking direction at every heel strike, as CSV.
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/io/recording.hpp"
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
      "  heading_sigma_deg its 1-sigma, degrees\n"
      "  compass_heading_deg  the same walking direction with the raw compass as north\n"
      "  north_x,_y,_z     estimated magnetic north, unit vector, phone frame at t\n"
      "  north_source      complementary | fusion | imt | compass (see --north)\n"
      "  step_period       s, current time between heel strikes\n"
      "  impact            m/s^2, heel-strike peak height\n"
      "  flags             bit set: 1 warming up, 2 no gyroscope, 4 reset by a sensor gap,\n"
      "                    16 turning too fast (median of earlier steps), 32 stride incomplete");
  struct Args {
    std::string trace;
    std::string output = "-";
    EstimatorOptions est;
    bool strict = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("TRACE", args->trace,
                  "a recording: walkcompass trace directory (format v1), phyphox export, Sensor\n"
                  "Logger export, MS indoor-location log, IPIN logfile or Inria benchmark\n"
                  "folder (detected from the path; see docs/formats.md)")
      ->required();
  cmd->add_option("-o,--output", args->output, "output CSV file ('-' = standard output)")
      ->capture_default_str();
  add_estimator_options(*cmd, args->est);
  add_strict_option(*cmd, args->strict);
  cmd->footer(
      "Bad input (docs/bad-input.md): rows that cannot be used are skipped and counted; the run\n"
      "ends with a summary on stderr (rows read, used, rejected per sensor, with the reasons and\n"
      "the first line numbers; gaps, rate changes, clock jumps, saturation). A gap longer than 1 s\n"
      "resets the estimator (said on stderr with its time; flag 4 on the next step). Without a\n"
      "gyroscope the estimate is degraded (flag 2); without a magnetometer heading_deg is empty.\n"
      "A phone that never walks gives the header only and 'no steps found' on stderr (exit 0).\n"
      "Exit codes: 0 done, 2 bad input (missing or empty file, bad header, --strict rejection).");
  cmd->callback([args] {
    // A native trace directory is streamed (memory independent of its length); other formats
    // are read whole by their reader, converted, then run the same way.
    const bool native = io::detect_format(args->trace) == io::RecordingFormat::walkcompass;
    io::ReadReport report;
    io::InputSummary summary;
    io::ReadOptions ropts;
    ropts.strict = args->strict;
    ropts.summary = &summary;
    Trace trace;
    if (native) {
      trace.meta = io::read_meta(args->trace);
      std::cerr << "walkcompass: " << args->trace << ": walkcompass trace (streamed)\n";
    } else {
      ropts.report = &report;
      trace = io::read_recording(args->trace, ropts);
      std::cerr << "walkcompass: " << args->trace << ": " << io::to_string(report.format)
                << " recording\n";
      for (const auto& note : report.notes)
        std::cerr << "walkcompass:   converted: " << note << '\n';
      for (const auto& ig : report.ignored) std::cerr << "walkcompass:   not used: " << ig << '\n';
    }
    EstimatorSettings settings = make_settings(args->est, trace.meta, /*quiet=*/false);
    Estimator est(settings);
    std::ofstream file;
    std::ostream* out = &std::cout;
    if (args->output != "-") {
      file.open(args->output);
      if (!file) throw std::runtime_error("cannot write " + args->output);
      out = &file;
    }
    io::write_step_header(*out);
    std::size_t steps = 0, with_estimate = 0;
    std::map<Placement, std::size_t> placements;
    StepEvent e;
    auto drain = [&] {
      while (est.poll(e)) {
        io::write_step_row(*out, e);
        ++steps;
        if (e.local) ++with_estimate;
        ++placements[e.placement];
      }
    };
    std::size_t gaps_said = 0;
    auto push = [&](const SensorSample& s) {
      est.push(s);
      if (est.gap_resets() != gaps_said) {
        gaps_said = est.gap_resets();
        std::cerr << "walkcompass: " << args->trace << ": " << to_string(s.kind) << " gap of "
                  << est.last_gap_length() << " s before t = " << est.last_gap_t()
                  << " s: estimator state reset\n";
      }
      drain();
    };
    std::size_t counts[3] = {trace.accelerometer.size(), trace.gyroscope.size(),
                             trace.magnetometer.size()};
    if (native) {
      const io::StreamCounts c = io::stream_samples(args->trace, push, ropts);
      for (int k = 0; k < 3; ++k) counts[k] = c.samples[k];
    } else {
      for_each_merged(trace, push);
    }
    est.finish();
    drain();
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
              << " magnetometer samples; ignored " << est.rejected_samples()
              << " (out of time order or not finite); " << est.gap_resets()
              << " reset(s) by a sensor gap\n";
    std::cerr << "walkcompass: " << steps << " heel strikes, " << with_estimate
              << " with a walking direction; placement:";
    for (auto [p, n] : placements) std::cerr << ' ' << to_string(p) << '=' << n;
    std::cerr << '\n';
    if (steps == 0)
      std::cerr << "walkcompass: no steps found (the phone never walked? only the header was "
                   "written)\n";
  });
}

}  // namespace walkcompass::cli
