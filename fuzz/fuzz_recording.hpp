// walkcompass fuzzing — the shared body of the recording-reader targets: write the input as the
// format's files, detect the format, read it as that format, tolerant (bad rows counted in an
// InputSummary and skipped) and strict (the first bad row throws). InputError is the expected
// rejection of bad input; any other exception escapes and libFuzzer reports it as a crash.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_files.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/input_summary.hpp"
#include "walkcompass/io/recording.hpp"

namespace walkcompass::fuzz {

/// What every reader promises about a summary it filled: read = used + rejected per stream, and
/// the reasons' counts add up to the rejections.
inline void check_summary(const io::InputSummary& s) {
  for (const auto& st : s.streams) {
    if (st.read != st.used + st.rejected) __builtin_trap();
    std::size_t n = 0;
    for (const auto& r : st.reasons) n += r.count;
    if (n != st.rejected) __builtin_trap();
  }
}

/// What every accepted Trace promises: sensor times and values finite, each sensor sorted.
inline void check_trace(const Trace& t) {
  for (const auto* v : {&t.accelerometer, &t.gyroscope, &t.magnetometer}) {
    for (std::size_t i = 0; i < v->size(); ++i) {
      const SensorSample& s = (*v)[i];
      if (!std::isfinite(s.t) || !s.v.allFinite()) __builtin_trap();
      if (i > 0 && s.t < (*v)[i - 1].t) __builtin_trap();
    }
  }
}

/// Reads `path` as `format` (with `columns`, when given, as a CSV file of that column map),
/// tolerant then strict, and, detected, as whatever it looks like.
inline void read_as(const std::string& path, io::RecordingFormat format,
                    const io::ColumnMap* columns = nullptr) {
  for (const bool strict : {false, true}) {
    io::ReadReport report;
    io::InputSummary summary;
    io::ReadOptions options;
    options.format = format;
    if (columns != nullptr) options.columns = *columns;
    options.report = &report;
    options.summary = &summary;
    options.strict = strict;
    try {
      const Trace t = io::read_recording(path, options);
      check_trace(t);
      check_summary(summary);
      // strict accepts only what has no bad row
      if (strict && summary.rejected() != 0) __builtin_trap();
    } catch (const InputError&) {
    }
  }
  (void)io::detect_format(path);
  try {
    const Trace t = io::read_recording(path);
    check_trace(t);
  } catch (const InputError&) {
  }
}

inline int fuzz_dir_format(const std::vector<std::string>& names, io::RecordingFormat format,
                           const std::uint8_t* data, std::size_t size) {
  static FuzzDir dir(names);
  dir.write(data, size);
  read_as(dir.dir(), format);
  return 0;
}

inline int fuzz_file_format(const char* name, io::RecordingFormat format, const std::uint8_t* data,
                            std::size_t size) {
  static FuzzDir dir({name});
  dir.write_single(data, size);
  read_as(dir.path(0), format);
  return 0;
}

}  // namespace walkcompass::fuzz
