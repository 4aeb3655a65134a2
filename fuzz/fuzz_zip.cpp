// libFuzzer target: zipped exports (src/io/zip_export.cpp; docs/fuzzing.md). Input: the whole zip
// file, read as a Sensor Logger export (the archive's entries, names and sizes are the input).
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using walkcompass::io::RecordingFormat;
  return walkcompass::fuzz::fuzz_file_format("export.zip", RecordingFormat::sensor_logger, data, size);
}
