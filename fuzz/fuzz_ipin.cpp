// libFuzzer target: the ipin reader (docs/fuzzing.md). Input: the whole file.
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using walkcompass::io::RecordingFormat;
  return walkcompass::fuzz::fuzz_file_format("logfile.txt", RecordingFormat::ipin, data, size);
}
