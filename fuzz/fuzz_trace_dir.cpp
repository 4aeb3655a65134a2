// libFuzzer target: the native trace directory (read_trace, stream_samples, read_meta and the
// format detection). Input: mask byte + '\0'-separated files (fuzz_files.hpp) in the order
// accelerometer.csv, gyroscope.csv, magnetometer.csv, truth.csv, steps.csv, meta.json.
#include <cmath>

#include "fuzz_recording.hpp"
#include "walkcompass/io/trace_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkcompass;
  static fuzz::FuzzDir dir({"accelerometer.csv", "gyroscope.csv", "magnetometer.csv", "truth.csv",
                            "steps.csv", "meta.json"});
  dir.write(data, size);
  std::size_t read_samples = 0;
  bool read_ok = false;
  io::InputSummary read_summary;
  try {
    io::ReadOptions o;
    o.summary = &read_summary;
    const Trace t = io::read_trace(dir.dir(), o);
    fuzz::check_trace(t);
    fuzz::check_summary(read_summary);
    read_samples = t.accelerometer.size() + t.gyroscope.size() + t.magnetometer.size();
    read_ok = true;
  } catch (const InputError&) {
  }
  try {
    std::size_t n = 0;
    double last_t = -INFINITY;
    io::InputSummary summary;
    io::ReadOptions o;
    o.summary = &summary;
    const io::StreamCounts c = io::stream_samples(
        dir.dir(),
        [&](const SensorSample& s) {
          // merged time order, finite values: what read_trace promises too
          if (!(s.t >= last_t) || !std::isfinite(s.t) || !s.v.allFinite()) __builtin_trap();
          last_t = s.t;
          ++n;
        },
        o);
    fuzz::check_summary(summary);
    if (n != c.samples[0] + c.samples[1] + c.samples[2]) __builtin_trap();
    // stream_samples checks the sensor files only, skipping the same bad rows: when read_trace
    // accepted them it must agree.
    if (read_ok && n != read_samples) __builtin_trap();
  } catch (const InputError&) {
  }
  try {
    (void)io::read_meta(dir.dir());
  } catch (const InputError&) {
  }
  (void)io::is_trace_dir(dir.dir());
  fuzz::read_as(dir.dir(), io::RecordingFormat::walkcompass);
  return 0;
}
