// What `walkcompass run` does to one recording, shared by `run` and `batch`: read (a native
// trace directory is streamed), estimate, write the step CSV.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <ostream>
#include <string>

#include "options.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::cli {

struct RunSummary {
  std::size_t steps = 0;
  std::size_t with_estimate = 0;
  std::size_t samples[3] = {0, 0, 0};  ///< accelerometer, gyroscope, magnetometer
  std::size_t rejected = 0;
  double duration_s = 0.0;  ///< first to last sample time of the recording
  std::map<Placement, std::size_t> placements;
};

/// Runs the estimator over the recording at `path` (any supported format) and writes the step
/// CSV (header and one row per heel strike) to the stream `open_output` returns (called once the
/// recording was found and read or opened, so that bad input creates no output). `log`: where the diagnostics of `run` go
/// (format, conversions, counts, the magnetic-north notice); nullptr = silent. Throws
/// InputError on bad input.
RunSummary run_trace(const std::string& path, const EstimatorOptions& options,
                     const std::function<std::ostream&()>& open_output, std::ostream* log);

}  // namespace walkcompass::cli
