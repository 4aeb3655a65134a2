#include "run_trace.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

#include "walkcompass/estimator.hpp"
#include "walkcompass/geomag/decimal_year.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::cli {

namespace {
/// Gap resets reported one by one on stderr; beyond, only counted (bounded output).
constexpr std::size_t kGapMessages = 10;

// The recording: a native trace's meta.json only (its samples are streamed), else the whole
// recording read and converted (what was converted said on `log`).
Trace open_recording(const std::string& path, bool native, io::ReadOptions& ropts,
                     io::ReadReport& report, std::ostream* log) {
  Trace trace;
  if (native) {
    trace.meta = io::read_meta(path);
    if (log) *log << "walkcompass: " << path << ": walkcompass trace (streamed)\n";
  } else {
    ropts.report = &report;
    trace = io::read_recording(path, ropts);
    if (log && report.format == io::RecordingFormat::walkcompass) {
      *log << "walkcompass: " << path << ": walkcompass trace (read whole for --smooth)\n";
    } else if (log) {
      *log << "walkcompass: " << path << ": " << io::to_string(report.format) << " recording\n";
      for (const auto& note : report.notes) *log << "walkcompass:   converted: " << note << '\n';
      for (const auto& ig : report.ignored) *log << "walkcompass:   not used: " << ig << '\n';
    }
  }
  return trace;
}

// The estimator's settings for the recording, after the site policy's checks and warnings.
EstimatorSettings site_settings(const std::string& path, const EstimatorOptions& options,
                                const Trace& trace, std::ostream* log) {
  // The site policy (docs/bad-input.md, "Site"): --date as meta.json's date; a date the
  // magnetic model does not cover is used with one warning.
  std::optional<double> year = trace.meta.date_year;
  if (!options.date.empty()) {
    year = geomag::parse_decimal_year(options.date);
    if (year && !(*year >= io::kSiteYearMin && *year <= io::kSiteYearMax))
      throw InputError("--date", 0, "'" + options.date + "' is not a date between 1900 and 2100");
  }
  if (options.alt_km && !(*options.alt_km * 1e3 >= io::kSiteAltMinM &&
                          *options.alt_km * 1e3 <= io::kSiteAltMaxM))
    throw InputError("--alt-km", 0, "height outside -1..850 km (the magnetic model's range)");
  const bool have_site = trace.meta.location || (options.lat_deg && options.lon_deg);
  if (log && year && have_site)
    if (const auto warning = io::site_date_warning(*year))
      *log << "walkcompass: warning: " << path << ": " << *warning << '\n';
  EstimatorSettings settings = make_settings(options, trace.meta, /*quiet=*/true);
  if (log && !settings.global.have_declination) {
    // Exactly what is missing, and what supplies it.
    const char* missing =
        !have_site && !year
            ? "no site location and no date of the recording (meta.json \"location\" and "
              "\"date\", or --lat --lon --date)"
        : !have_site
            ? "no site location (meta.json \"location\", --lat --lon, or the export's "
              "Location.csv: switch on the app's location sensor)"
            : "no date of the recording (meta.json \"date\" or --date)";
    *log << "walkcompass: " << path << ": " << missing
         << ": headings are relative to MAGNETIC north\n";
  }
  return settings;
}
}  // namespace

RunSummary run_trace(const std::string& path, const EstimatorOptions& options,
                     const std::function<std::ostream&()>& open_output, std::ostream* log,
                     bool strict, io::InputSummary* input, const io::ColumnMap* columns) {
  // A native trace directory is streamed (memory independent of its length); other formats
  // are read whole by their reader, converted, then run the same way. --smooth needs the whole
  // recording (north is smoothed backward too): read whole, events collected, then written.
  std::error_code ec;
  const bool native = !options.smooth && !columns && std::filesystem::is_directory(path, ec) &&
                      io::detect_format(path) == io::RecordingFormat::walkcompass;
  io::ReadReport report;
  io::InputSummary local_summary;
  io::ReadOptions ropts;
  ropts.strict = strict;
  ropts.summary = input ? input : &local_summary;
  if (columns) ropts.columns = *columns;
  const Trace trace = open_recording(path, native, ropts, report, log);
  const EstimatorSettings settings = site_settings(path, options, trace, log);
  Estimator est(settings);
  RunSummary sum;
  std::ostream& out = open_output();
  io::write_step_header(out);
  StepEvent e;
  std::vector<StepEvent> kept;  // --smooth: written at the end
  auto drain = [&] {
    while (est.poll(e)) {
      if (options.smooth)
        kept.push_back(e);
      else
        io::write_step_row(out, e);
      ++sum.steps;
      if (e.local) ++sum.with_estimate;
      if (e.flags & kStepLowConfidence) ++sum.low_confidence;
      ++sum.placements[e.placement];
    }
  };
  double t_first = 0.0, t_last = 0.0;
  bool any = false;
  auto push = [&](const SensorSample& s) {
    if (!any) t_first = s.t;
    any = true;
    t_last = std::max(t_last, s.t);
    est.push(s);
    if (est.gap_resets() != sum.gap_resets) {
      sum.gap_resets = est.gap_resets();
      // stderr stays bounded: the first kGapMessages resets, then only their count.
      if (log && sum.gap_resets <= kGapMessages)
        *log << "walkcompass: " << path << ": " << to_string(s.kind) << " gap of "
             << est.last_gap_length() << " s before t = " << est.last_gap_t()
             << " s: estimator state reset\n";
    }
    drain();
  };
  sum.samples[0] = trace.accelerometer.size();
  sum.samples[1] = trace.gyroscope.size();
  sum.samples[2] = trace.magnetometer.size();
  if (native) {
    const io::StreamCounts c = io::stream_samples(path, push, ropts);
    for (int k = 0; k < 3; ++k) sum.samples[k] = c.samples[k];
  } else {
    for_each_merged(trace, push);
  }
  est.finish();
  drain();
  if (log && est.gap_resets() > kGapMessages)
    *log << "walkcompass: " << path << ": " << est.gap_resets() - kGapMessages
         << " more estimator reset(s) by a sensor gap (not listed)\n";
  if (options.smooth) {
    attach_headings(kept, smoothed_headings_for(trace, kept, settings.global, settings.attitude));
    for (const auto& k : kept) io::write_step_row(out, k);
    if (log)
      *log << "walkcompass: " << path << ": north smoothed forward and backward (--smooth, "
           << to_string(settings.global.source) << " readings): offline headings\n";
  }
  sum.rejected = est.rejected_samples();
  sum.gap_resets = est.gap_resets();
  sum.saturated = est.saturated_samples();
  sum.implausible = est.implausible_samples();
  sum.sensor_status = est.sensor_status();
  for (int i = 0; i < kSensorStatusBits; ++i) sum.status_t[i] = est.stream_health().first_time(1u << i);
  sum.late = est.late_samples();
  sum.duration_s = any ? t_last - t_first : 0.0;
  return sum;
}

}  // namespace walkcompass::cli
