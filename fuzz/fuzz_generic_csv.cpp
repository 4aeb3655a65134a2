// libFuzzer target: the CSV reader driven by a column map (RecordingFormat::csv, `--columns`;
// docs/fuzzing.md). Input: the first line is the column map, parsed by io::parse_column_map (the
// parser of the command's --columns); the rest of the input is the CSV file. A map the parser
// rejects (InputError) ends the input; an accepted map must have what the parser promises.
#include <string_view>

#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkcompass;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const std::size_t eol = in.find('\n');
  const std::string_view spec = in.substr(0, eol);
  const std::string_view csv = eol == std::string_view::npos ? std::string_view{} : in.substr(eol + 1);
  io::ColumnMap map;
  try {
    map = io::parse_column_map(spec);
  } catch (const InputError&) {
    return 0;
  }
  // The parser's promises: t and the accelerometer mapped, the gyroscope and the magnetometer
  // all three axes or none, columns numbered from 1 or named, the map kept as written.
  if (!map.columns[0] || !map.columns[1] || !map.columns[2] || !map.columns[3]) __builtin_trap();
  for (std::size_t s = 4; s < 10; s += 3)
    if (map.columns[s].has_value() != map.columns[s + 1].has_value() ||
        map.columns[s].has_value() != map.columns[s + 2].has_value())
      __builtin_trap();
  for (const auto& c : map.columns)
    if (c && c->number == 0 && c->name.empty()) __builtin_trap();
  if (map.text != spec) __builtin_trap();

  static fuzz::FuzzDir dir({"walk.csv"});
  dir.write_single(reinterpret_cast<const std::uint8_t*>(csv.data()), csv.size());
  fuzz::read_as(dir.path(0), io::RecordingFormat::csv, &map);
  return 0;
}
