// walkcompass — reading recordings of other apps and datasets (docs/formats.md).
#include "walkcompass/io/recording.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "readers/common.hpp"
#include "readers/generic_csv.hpp"
#include "sensor_check.hpp"
#include "zip_export.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace walkcompass::io {

namespace fs = std::filesystem;
using readers::first_line;
using readers::is_dir;
using readers::is_file;
using readers::join;

std::string_view to_string(RecordingFormat f) noexcept {
  switch (f) {
    case RecordingFormat::walkcompass: return "walkcompass";
    case RecordingFormat::phyphox: return "phyphox";
    case RecordingFormat::phyphox_raw: return "phyphox-raw";
    case RecordingFormat::sensor_logger: return "sensor-logger";
    case RecordingFormat::ms_ilc: return "ms-ilc";
    case RecordingFormat::ipin: return "ipin";
    case RecordingFormat::inria_android: return "inria-android";
    case RecordingFormat::inria_ios: return "inria-ios";
    case RecordingFormat::csv: return "csv";
    case RecordingFormat::unknown: break;
  }
  return "unknown";
}

std::vector<RecordingFormat> recording_formats() {
  return {RecordingFormat::walkcompass,   RecordingFormat::phyphox,
          RecordingFormat::phyphox_raw,   RecordingFormat::sensor_logger,
          RecordingFormat::ms_ilc,        RecordingFormat::ipin,
          RecordingFormat::inria_android, RecordingFormat::inria_ios,
          RecordingFormat::csv};
}

std::optional<RecordingFormat> recording_format_from_string(std::string_view s) noexcept {
  std::string n(s);
  for (char& c : n) {
    if (c == '_') c = '-';
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  for (const RecordingFormat f : recording_formats()) {
    if (n == to_string(f)) return f;
  }
  return std::nullopt;
}

namespace {

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

/// The format of a single file, from its name and its first lines.
RecordingFormat detect_file(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  const std::string head = first_line(path);
  if (name == "Raw Data.csv" || starts_with(head, "\"Time (s)\"")) return RecordingFormat::phyphox_raw;
  std::ifstream f(path, std::ios::binary);
  std::string line;
  for (int i = 0; i < 60 && std::getline(f, line); ++i) {
    if (starts_with(line, "#\tstartTime") || line.find("\tTYPE_") != std::string::npos)
      return RecordingFormat::ms_ilc;
    if (line.find("GetSensorData") != std::string::npos || starts_with(line, "ACCE;") ||
        starts_with(line, "GYRO;") || starts_with(line, "MAGN;") || starts_with(line, "POSI;"))
      return RecordingFormat::ipin;
  }
  return RecordingFormat::unknown;
}

bool sensor_logger_header(const std::string& path) {
  return starts_with(first_line(path), "time,seconds_elapsed");
}

bool phyphox_header(const std::string& path) {
  return starts_with(first_line(path), "\"Time (s)\"");
}

/// Every field `from` sets replaces `into`'s.
void merge_meta(TraceMeta& into, const TraceMeta& from) {
  for (auto [dst, src] : {std::pair{&into.dataset, &from.dataset}, {&into.trace, &from.trace},
                          {&into.device, &from.device}, {&into.os, &from.os},
                          {&into.placement_detail, &from.placement_detail},
                          {&into.environment, &from.environment},
                          {&into.truth_kind, &from.truth_kind}, {&into.licence, &from.licence},
                          {&into.notes, &from.notes}})
    if (!src->empty()) *dst = *src;
  if (!from.placement_label.empty()) {
    into.placement_label = from.placement_label;
    into.placement = from.placement;
  }
  if (from.magnetic_disturbance) into.magnetic_disturbance = from.magnetic_disturbance;
  if (from.date_year) into.date_year = from.date_year;
  if (from.location) into.location = from.location;
}

}  // namespace

std::string sidecar_meta_path(const std::string& path) {
  return is_dir(path) ? join(path, "meta.json") : path + ".meta.json";
}

RecordingFormat detect_format(const std::string& path) {
  if (detail::is_zip_file(path)) {
    try {
      const detail::ExtractedZip zip(path);
      return detect_format(zip.root());
    } catch (const std::exception&) {
      return RecordingFormat::unknown;  // read_recording says why
    }
  }
  if (is_file(path)) return detect_file(path);
  if (!is_dir(path)) return RecordingFormat::unknown;
  if (is_trace_dir(path)) return RecordingFormat::walkcompass;
  if (is_file(join(path, "TotalAcceleration.csv")) ||
      (is_file(join(path, "Metadata.csv")) && is_file(join(path, "Accelerometer.csv"))) ||
      (is_file(join(path, "Accelerometer.csv")) && sensor_logger_header(join(path, "Accelerometer.csv"))))
    return RecordingFormat::sensor_logger;
  for (const char* n : {"Accelerometer.csv", "Gyroscope.csv", "Magnetometer.csv", "Linear Acceleration.csv"}) {
    if (is_file(join(path, n)) && phyphox_header(join(path, n))) return RecordingFormat::phyphox;
  }
  if (is_file(join(path, "Raw Data.csv"))) return RecordingFormat::phyphox_raw;
  if (is_file(join(path, "accelerometer.txt"))) {
    if (is_file(join(path, "description.txt"))) return RecordingFormat::inria_ios;
    if (is_file(join(path, "record.properties")) || is_file(join(path, "gyroscope-calibrated.txt")) ||
        is_file(join(path, "magnetometer-calibrated.txt")) || is_file(join(path, "timeAlignment.txt")))
      return RecordingFormat::inria_android;
  }
  return RecordingFormat::unknown;
}

namespace {

// For a file that may be a CSV of another layout: how to read it with --columns, with an
// example built from its own header when it has one.
std::string columns_hint(const std::string& path) {
  if (!is_file(path)) return "";
  const std::string head = readers::first_line(path);
  const char delim = head.find(';') != std::string::npos    ? ';'
                     : head.find('\t') != std::string::npos ? '\t'
                                                            : ',';
  std::vector<std::string_view> cols;
  readers::split(head, delim, cols);
  std::string hint =
      "; a CSV file of another layout is read with --columns, which names the column of time and "
      "of each axis with its unit, e.g. --columns t=time:ms,ax=acc_x:g,ay=acc_y,az=acc_z";
  double number = 0.0;
  if (cols.size() >= 4 && !detail::parse_double(cols[0], number)) {
    hint += "; this file's columns: ";
    std::string names;
    for (std::size_t i = 0; i < cols.size() && i < 12; ++i)
      names += (i ? "," : "") + std::string(readers::unquote(cols[i]));
    if (cols.size() > 12) names += ",...";
    hint += detail::printable(names, 200);
  }
  return hint + " (docs/formats.md, \"Any CSV file\")";
}

// A zipped export: extracted to a temporary directory and read there; every path in the report,
// the summary and the errors names the archive ("ZIP!/Accelerometer.csv").
Trace read_zip(const std::string& path, const ReadOptions& options) {
  const detail::ExtractedZip zip(path);
  ReadReport local;
  ReadOptions inner = options;
  if (!inner.report) inner.report = &local;
  Trace trace;
  try {
    trace = read_recording(zip.root(), inner);
  } catch (const InputError& e) {
    throw InputError(zip.rename_paths(e.file()), e.line(), zip.rename_paths(e.message()));
  }
  ReadReport& report = *inner.report;
  for (auto* list : {&report.files, &report.notes, &report.ignored, &report.units})
    for (auto& s : *list) s = zip.rename_paths(s);
  report.clock = zip.rename_paths(report.clock);
  report.notes.insert(report.notes.begin(),
                      "zip: " + std::to_string(zip.files()) + " files extracted from " + path +
                          " and read as the export folder inside");
  if (inner.summary) {
    for (auto& st : inner.summary->streams) {
      st.file = zip.rename_paths(st.file);
      for (auto& r : st.reasons) r.example = zip.rename_paths(r.example);
    }
    for (auto& w : inner.summary->warnings) w = zip.rename_paths(w);
  }
  trace.path = path;
  if (const std::string side = sidecar_meta_path(path); is_file(side)) {
    merge_meta(trace.meta, read_meta_file(side));
    report.files.push_back(side);
    report.notes.push_back("meta: " + side + " (walkcompass meta.json beside the recording) "
                           "replaces the fields it sets");
  }
  return trace;
}

}  // namespace

Trace read_recording(const std::string& path, const ReadOptions& options) {
  if (!options.columns && detail::is_zip_file(path)) return read_zip(path, options);
  ReadReport local;
  ReadReport& report = options.report != nullptr ? *options.report : local;
  report = ReadReport{};
  InputSummary local_summary;
  InputSummary& summary = options.summary != nullptr ? *options.summary : local_summary;
  summary.clear();
  const readers::RowPolicy rows{summary, options.strict};
  if (!is_file(path) && !is_dir(path)) throw InputError(path, 0, "no such file or directory");
  const RecordingFormat format = options.columns ? RecordingFormat::csv
                                 : options.format ? *options.format
                                                  : detect_format(path);
  report.format = format;
  if (format == RecordingFormat::csv && !options.columns)
    throw InputError(path, 0, "the csv format needs a column map (--columns t=COLUMN,ax=COLUMN,...; "
                              "docs/formats.md)");
  const bool file_format = format == RecordingFormat::ms_ilc || format == RecordingFormat::ipin ||
                           format == RecordingFormat::csv;
  if (file_format && !is_file(path))
    throw InputError(path, 0, std::string("a ") + std::string(to_string(format)) + " recording is one file, not a directory");
  const bool dir_format = format != RecordingFormat::phyphox_raw && !file_format;
  if (dir_format && format != RecordingFormat::unknown && !is_dir(path))
    throw InputError(path, 0, std::string("a ") + std::string(to_string(format)) + " recording is a directory, not a file");
  Trace trace;
  switch (format) {
    case RecordingFormat::walkcompass:
      trace = read_trace(path, options);
      report.files.push_back(join(path, "accelerometer.csv"));
      for (const char* n : {"gyroscope.csv", "magnetometer.csv", "truth.csv", "steps.csv", "meta.json"})
        if (is_file(join(path, n))) report.files.push_back(join(path, n));
      report.clock = "walkcompass trace clock (s), unchanged";
      report.units.push_back("walkcompass trace format v1: m/s^2 with gravity, rad/s, uT, Android axes");
      report.notes.push_back("none: native format");
      return trace;
    case RecordingFormat::phyphox: trace = readers::read_phyphox(path, report, rows); break;
    case RecordingFormat::phyphox_raw: trace = readers::read_phyphox_raw(path, report, rows); break;
    case RecordingFormat::sensor_logger: trace = readers::read_sensor_logger(path, report, rows); break;
    case RecordingFormat::ms_ilc: trace = readers::read_ms_ilc(path, report, rows); break;
    case RecordingFormat::ipin: trace = readers::read_ipin(path, report, rows); break;
    case RecordingFormat::inria_android: trace = readers::read_inria_android(path, report, rows); break;
    case RecordingFormat::inria_ios: trace = readers::read_inria_ios(path, report, rows); break;
    case RecordingFormat::csv: trace = readers::read_generic_csv(path, *options.columns, report, rows); break;
    case RecordingFormat::unknown:
      throw InputError(path, 0,
                       "not a recording walkcompass can read (a walkcompass trace directory, a "
                       "phyphox or Sensor Logger export folder or zip, an Inria benchmark "
                       "folder, or a Microsoft ILC or IPIN log file; see docs/formats.md)" +
                           columns_hint(path));
  }
  if (trace.accelerometer.empty()) throw InputError(path, 0, "no accelerometer samples");
  if (const std::string side = sidecar_meta_path(path); is_file(side)) {
    merge_meta(trace.meta, read_meta_file(side));
    report.files.push_back(side);
    report.notes.push_back("meta: " + side + " (walkcompass meta.json beside the recording) "
                           "replaces the fields it sets");
  }
  detail::check_trace(trace, summary);
  return trace;
}

}  // namespace walkcompass::io
