#include "run_trace.hpp"

#include <algorithm>
#include <vector>

#include "walkcompass/estimator.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::cli {

RunSummary run_trace(const std::string& path, const EstimatorOptions& options,
                     const std::function<std::ostream&()>& open_output, std::ostream* log,
                     bool strict, io::InputSummary* input, const io::ColumnMap* columns) {
  // A native trace directory is streamed (memory independent of its length); other formats
  // are read whole by their reader, converted, then run the same way. --smooth needs the whole
  // recording (north is smoothed backward too): read whole, events collected, then written.
  const bool native = !options.smooth && !columns &&
                      io::detect_format(path) == io::RecordingFormat::walkcompass;
  io::ReadReport report;
  io::InputSummary local_summary;
  io::ReadOptions ropts;
  ropts.strict = strict;
  ropts.summary = input ? input : &local_summary;
  if (columns) ropts.columns = *columns;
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
  const EstimatorSettings settings = make_settings(options, trace.meta, /*quiet=*/log == nullptr);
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
      if (log)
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
  if (options.smooth) {
    attach_headings(kept, smoothed_headings_for(trace, kept, settings.global, settings.attitude));
    for (const auto& k : kept) io::write_step_row(out, k);
    if (log)
      *log << "walkcompass: " << path << ": north smoothed forward and backward (--smooth, "
           << to_string(settings.global.source) << " readings): offline headings\n";
  }
  sum.rejected = est.rejected_samples();
  sum.gap_resets = est.gap_resets();
  sum.duration_s = any ? t_last - t_first : 0.0;
  return sum;
}

}  // namespace walkcompass::cli
