// libFuzzer target: the sensor_logger reader (docs/fuzzing.md). Input: mask byte + '\0'-separated files
// (fuzz_files.hpp), in this order (scripts/fuzz_seeds.sh packs the seeds the same way).
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using walkcompass::io::RecordingFormat;
  return walkcompass::fuzz::fuzz_dir_format({"Metadata.csv", "TotalAcceleration.csv", "Accelerometer.csv", "Gravity.csv", "Gyroscope.csv", "Magnetometer.csv", "Location.csv", "meta.json"}, RecordingFormat::sensor_logger, data, size);
}
