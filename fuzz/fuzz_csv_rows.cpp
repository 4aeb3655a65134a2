// libFuzzer target: the one-pass row scan of the sensor files (CsvReader::next_numbers, the fast
// number path parse_plain_decimal) against the line-by-line path it must agree with. Input: one
// t,x,y,z sensor file. It is read by a SampleReader from memory (the scan) and from a stream
// (std::getline, split, std::from_chars: the path the scan replaces), tolerant and strict: the
// samples must be the same bit for bit, and the summaries (counts, reasons, first lines,
// messages, warnings) and the strict error the same text. Every field of the input (split at
// ',' and line ends) must also parse by parse_finite exactly as by std::from_chars.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/csv.hpp"
#include "walkcompass/io/input_summary.hpp"

namespace {

using namespace walkcompass;

struct Read {
  std::vector<std::uint64_t> bits;  // t, x, y, z of every sample
  std::string text;                 // the summary and the error
};

Read read_all(io::detail::CsvReader reader, bool strict) {
  Read out;
  io::InputSummary summary;
  try {
    io::detail::SampleReader r(std::move(reader), SensorKind::accelerometer, summary, strict);
    SensorSample s;
    while (r.next(s)) {
      out.bits.push_back(std::bit_cast<std::uint64_t>(s.t));
      for (int k = 0; k < 3; ++k) out.bits.push_back(std::bit_cast<std::uint64_t>(s.v[k]));
    }
    out.text = "rows " + std::to_string(r.csv().rows()) + "\n";
  } catch (const InputError& e) {
    out.text = std::string("error ") + e.what() + "\n";
  }
  std::ostringstream os;
  io::print_summary(os, summary, "");
  out.text += os.str();
  return out;
}

void check_field(std::string_view f) {
  double want = 0.0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), want);
  const bool ok = ec == std::errc{} && ptr == f.data() + f.size() && std::isfinite(want);
  double got = 0.0;
  if (io::detail::parse_finite(f.data(), f.data() + f.size(), got) != ok) __builtin_trap();
  if (ok && std::bit_cast<std::uint64_t>(got) != std::bit_cast<std::uint64_t>(want)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool strict : {false, true}) {
    std::istringstream in(text);
    const Read slow = read_all(io::detail::CsvReader::from_stream("f.csv", in), strict);
    const Read fast = read_all(io::detail::CsvReader::from_string("f.csv", text), strict);
    if (slow.bits != fast.bits || slow.text != fast.text) __builtin_trap();
  }
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ',' || text[i] == '\n') {
      check_field(std::string_view(text).substr(start, i - start));
      start = i + 1;
    }
  }
  return 0;
}
