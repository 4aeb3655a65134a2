// walkcompass run TRACE [-o FILE]: the walking direction at every heel strike, as CSV.
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "options.hpp"
#include "run_trace.hpp"
#include "walkcompass/io/output_file.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/sensor_health.hpp"
#include "walkcompass/step_event.hpp"

namespace walkcompass::cli {

namespace {
// The step flag that marks the rows a stream-health finding affects.
std::uint32_t health_flag(std::uint32_t bit) {
  switch (bit) {
    case kSensorAccelInG:
    case kSensorGyroInDegrees:
    case kSensorMagRescaled: return kStepUnitsRescaled;
    case kSensorGyroStopped:
    case kSensorGyroStarved: return kStepStreamDegraded | kStepNoGyroscope;
    case kSensorAccelStopped:
    case kSensorAccelStarved: return kStepStreamDegraded;
    case kSensorMagImplausible: return kStepNoCompass;
    case kSensorLateSamples: return kStepLateSamples;
    default: return 0;
  }
}
}  // namespace

void register_run(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run",
      "Estimate the walking direction at every heel strike of a recording. Writes CSV, one row\n"
      "per heel strike (README, \"Output\"): t (s), step, leg, placement, local_x,_y,_z (unit\n"
      "vector, phone frame), heading_deg (deg clockwise from true north), heading_sigma_deg,\n"
      "compass_heading_deg, north_x,_y,_z, north_source, step_period (s), impact (m/s^2), flags,\n"
      "local_sigma_deg (deg). flags: 1 warming up, 2 no gyroscope, 4 gap reset, 16 turning,\n"
      "32 incomplete, 64 steps disagree, 128 weak stride (16, 64, 128: earlier steps' median),\n"
      "256 held in front off the phone's axis, 512 accelerometer clipped, 1024 low confidence (sigma above 45 deg),\n"
      "2048 a sensor stream stopped or below 20 Hz (degraded mode), 4096 samples late, 8192 units\n"
      "rescaled (decided from the data), 16384 magnetometer implausible: no compass (docs/bad-input.md).");
  struct Args {
    std::string trace;
    std::string output = "-";
    EstimatorOptions est;
    bool strict = false;
    std::string columns;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("TRACE", args->trace,
                  "a recording: walkcompass trace directory, phyphox or Sensor Logger export, MS ILC\n"
                  "or IPIN log, Inria benchmark folder (detected; docs/formats.md), or a CSV file\n"
                  "with --columns")
      ->required();
  cmd->add_option("-o,--output", args->output, "output CSV file ('-' = standard output)")
      ->capture_default_str();
  add_estimator_options(*cmd, args->est);
  add_strict_option(*cmd, args->strict);
  add_columns_option(*cmd, args->columns);
  cmd->footer(
      "Bad rows are skipped and counted on stderr (docs/bad-input.md). -o FILE is replaced only\n"
      "when the run completes. Exit codes: 0 done, 1 output not written, 2 bad input.");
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
    if (sum.saturated > 0)
      std::cerr << "walkcompass: warning: " << args->trace << ": " << sum.saturated
                << " accelerometer sample(s) clipped at the sensor's range or beyond a body's "
                   "acceleration ("
                << sum.implausible
                << " of them replaced by the last plausible sample): the steps around them carry "
                   "flag 512\n";
    // Stream health (docs/bad-input.md, "Sensor health"): one line per finding, the same
    // sentences as `info` and wc_sensor_status().
    for (int i = 0; i < kSensorStatusBits; ++i) {
      const std::uint32_t bit = 1u << i;
      if (!(sum.sensor_status & bit) || bit == kSensorAccelSaturated) continue;  // said above
      std::cerr << "walkcompass: warning: " << args->trace << ": " << sensor_status_message(bit);
      if (std::isfinite(sum.status_t[i])) std::cerr << " (from t = " << sum.status_t[i] << " s)";
      if (bit == kSensorLateSamples) std::cerr << "; " << sum.late << " late sample(s)";
      if (const std::uint32_t f = health_flag(bit)) std::cerr << "; flag " << f;
      std::cerr << "\n";
    }
    std::cerr << "walkcompass: " << steps << " heel strikes, " << with_estimate
              << " with a walking direction (" << sum.low_confidence
              << " of low confidence, flag 1024); placement:";
    for (auto [p, n] : sum.placements) std::cerr << ' ' << to_string(p) << '=' << n;
    std::cerr << '\n';
    if (steps == 0)
      std::cerr << "walkcompass: no steps found (the phone never walked? only the header was "
                   "written)\n";
  });
}

}  // namespace walkcompass::cli
