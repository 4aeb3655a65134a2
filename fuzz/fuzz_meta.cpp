// libFuzzer target: meta.json of a trace directory (read_meta). Input: the whole meta.json.
#include "fuzz_files.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/trace_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkcompass;
  static fuzz::FuzzDir dir({"meta.json"});
  dir.write_single(data, size);
  try {
    (void)io::read_meta(dir.dir());
  } catch (const InputError&) {
  }
  return 0;
}
