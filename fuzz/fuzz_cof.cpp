// libFuzzer target: the World Magnetic Model .COF reader (parse_cof, from memory), then the field
// of whatever model it accepted at a few valid places and times (must neither throw nor crash).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "walkcompass/geomag/cof_reader.hpp"
#include "walkcompass/io/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkcompass;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const geomag::MagneticModel m = geomag::parse_cof(in, "fuzz.COF");
    const double places[][3] = {{0.0, 0.0, 0.0}, {48.85, 2.35, 0.1}, {-90.0, 17.0, 850.0},
                                {90.0, -180.0, -1.0}};
    for (const auto& p : places) {
      for (const double year : {m.valid_from_year(), m.valid_until_year(), 2025.5}) {
        if (std::isfinite(year)) (void)m.field(p[0], p[1], p[2], year);
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}
