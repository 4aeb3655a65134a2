// libFuzzer target: the ms_ilc reader (docs/fuzzing.md). Input: the whole file.
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using walkcompass::io::RecordingFormat;
  return walkcompass::fuzz::fuzz_file_format("log.txt", RecordingFormat::ms_ilc, data, size);
}
