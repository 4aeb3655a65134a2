// libFuzzer target: the phyphox reader (docs/fuzzing.md). Input: mask byte + '\0'-separated files
// (fuzz_files.hpp), in this order (scripts/fuzz_seeds.sh packs the seeds the same way).
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using walkcompass::io::RecordingFormat;
  return walkcompass::fuzz::fuzz_dir_format({"Accelerometer.csv", "Gyroscope.csv", "Magnetometer.csv", "Linear Acceleration.csv", "Location.csv", "meta/device.csv", "meta/time.csv"}, RecordingFormat::phyphox, data, size);
}
