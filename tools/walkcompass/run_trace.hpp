// What `walkcompass run` does to one recording, shared by `run` and `batch`: read (a native
// trace directory is streamed), estimate, write the step CSV.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <ostream>
#include <string>

#include "options.hpp"
#include "walkcompass/io/input_summary.hpp"
#include "walkcompass/sensor_health.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::cli {

struct RunSummary {
  std::size_t steps = 0;
  std::size_t with_estimate = 0;
  std::size_t samples[3] = {0, 0, 0};  ///< accelerometer, gyroscope, magnetometer
  std::size_t rejected = 0;  ///< samples the estimator ignored (out of time order, not finite)
  std::size_t gap_resets = 0;  ///< estimator resets by a sensor gap
  std::size_t saturated = 0;    ///< accelerometer samples clipped or beyond a body's (flag 512)
  std::size_t implausible = 0;  ///< of which beyond a body's acceleration (replaced)
  std::size_t low_confidence = 0;  ///< steps flagged low confidence (flag 1024)
  std::uint32_t sensor_status = 0;  ///< SensorStatus bits (sensor_health.hpp)
  double status_t[kSensorStatusBits] = {};  ///< s, when each SensorStatus bit was first set
  std::size_t late = 0;      ///< samples late behind another sensor's (flag 4096)
  double duration_s = 0.0;  ///< first to last sample time of the recording
  std::map<Placement, std::size_t> placements;
};

/// Runs the estimator over the recording at `path` (any supported format) and writes the step
/// CSV (header and one row per heel strike) to the stream `open_output` returns (called once the
/// recording was found and read or opened, so that bad input creates no output). `log`: where the diagnostics of `run` go
/// (format, conversions, counts, the magnetic-north notice); nullptr = silent. Throws
/// InputError on bad input. `strict`: any rejected row is an error (InputError). `input`, when
/// given, receives the rows read, used and rejected per sensor (docs/bad-input.md). `columns`,
/// when given: `path` is a CSV file read with this column map (--columns).
RunSummary run_trace(const std::string& path, const EstimatorOptions& options,
                     const std::function<std::ostream&()>& open_output, std::ostream* log,
                     bool strict = false, io::InputSummary* input = nullptr,
                     const io::ColumnMap* columns = nullptr);

}  // namespace walkcompass::cli
