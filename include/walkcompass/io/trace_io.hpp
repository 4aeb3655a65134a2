// walkcompass — reading and writing the walkcompass trace directory, format v1
// (docs/trace-format.md).
#pragma once

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/step_event.hpp"
#include "walkcompass/trace.hpp"
#include "walkcompass/validate.hpp"

namespace walkcompass::io {

/// Reads a trace directory: accelerometer.csv (required), gyroscope.csv, magnetometer.csv,
/// truth.csv, steps.csv, meta.json (all optional). Throws InputError naming file and line for a
/// missing file or column, an empty or header-only accelerometer.csv, malformed meta.json and,
/// with options.strict, the first bad row. Without strict a bad row (malformed number, NaN/Inf,
/// wrong field count, truncated last line, time going backwards, a sensor time equal to the
/// previous one) is skipped and counted in options.summary, with the warnings (gaps, rate
/// changes, clock jumps, saturation). Nothing is dropped silently. options.format and
/// options.report are not used.
[[nodiscard]] Trace read_trace(const std::string& dir, const ReadOptions& options = {});

/// What stream_samples read.
struct StreamCounts {
  std::size_t samples[3] = {0, 0, 0};  ///< per SensorKind (accelerometer, gyroscope, magnetometer)
  bool has_gyroscope = false;
  bool has_magnetometer = false;
};

/// Streams the sensor samples of a trace directory in merged time order (the order of
/// merged_samples), one at a time, without holding the trace: memory stays the same whatever its
/// length. Same checks, counts, warnings and errors as read_trace (sensor files only; meta.json
/// with read_meta); options.summary is complete when it returns.
StreamCounts stream_samples(const std::string& dir,
                            const std::function<void(const SensorSample&)>& on_sample,
                            const ReadOptions& options = {});

/// Reads only meta.json of a trace directory (empty TraceMeta when there is none).
[[nodiscard]] TraceMeta read_meta(const std::string& dir);
/// Reads a meta.json file (any name; format of trace-format.md). Throws InputError when it
/// cannot be read or is malformed.
[[nodiscard]] TraceMeta read_meta_file(const std::string& path);

/// The site policy (docs/bad-input.md, "Site"), for meta.json, the readers and the CLI: a date
/// is a decimal year in kSiteYearMin..kSiteYearMax, an altitude in kSiteAltMinM..kSiteAltMaxM
/// (the World Magnetic Model's range, -1 km to 850 km); anything else (or not finite) is
/// refused naming the field and the file.
using walkcompass::kSiteAltMaxM;  // (validate.hpp: one site policy for every input)
using walkcompass::kSiteAltMinM;
using walkcompass::kSiteYearMax;
using walkcompass::kSiteYearMin;
/// A date in that span but outside the magnetic model's (WMM2025: 2025.0 to 2030.0) is used with
/// one warning: its text, or nullopt when the model covers `year`.
[[nodiscard]] std::optional<std::string> site_date_warning(double year);

/// True when `dir` looks like a trace directory (has accelerometer.csv).
[[nodiscard]] bool is_trace_dir(const std::string& dir);

/// Every trace directory at or below `root`, sorted by path.
[[nodiscard]] std::vector<std::string> find_traces(const std::string& root);

/// Writes a trace directory in format v1 (creates `dir`; overwrites its files). Writes truth.csv
/// only when trace.has_truth, steps.csv only when trace.has_steps.
void write_trace(const Trace& trace, const std::string& dir);

/// The leading columns of `walkcompass run` output (exactly these, in this order).
inline constexpr const char* kStepCsvHeader =
    "t,step,leg,placement,local_x,local_y,local_z,heading_deg,heading_sigma_deg,"
    "compass_heading_deg";

/// Writes the header line of the run output (kStepCsvHeader plus the extra columns
/// "north_x,north_y,north_z,north_source,step_period,impact,flags,local_sigma_deg").
void write_step_header(std::ostream& out);
/// Writes one row of the run output; empty optionals become empty fields.
void write_step_row(std::ostream& out, const StepEvent& e);

}  // namespace walkcompass::io
