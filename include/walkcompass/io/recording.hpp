// walkcompass — reading what people actually record: recordings of other apps and datasets,
// converted on reading to the in-memory Trace (docs/formats.md describes every format: its
// units, axes and clock, and what is converted).
//
// Whatever the source, the Trace is in the walkcompass conventions (docs/trace-format.md):
// Android device frame (x right of the screen, y top edge, z out of the screen), accelerometer
// in m/s^2 WITH gravity, gyroscope in rad/s, magnetometer in microtesla, and every sensor and
// the truth on one clock in seconds that starts near 0.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/input_summary.hpp"
#include "walkcompass/trace.hpp"

namespace walkcompass::io {

/// The recording formats read_recording understands.
enum class RecordingFormat {
  unknown,        ///< not recognised
  walkcompass,    ///< walkcompass trace directory, format v1 (accelerometer.csv, ...)
  phyphox,        ///< phyphox export folder: Accelerometer.csv, Gyroscope.csv, Magnetometer.csv...
  phyphox_raw,    ///< phyphox single-sensor export: "Raw Data.csv" (the file or its folder)
  sensor_logger,  ///< Sensor Logger export folder (Android or iOS): TotalAcceleration.csv, ...
  ms_ilc,         ///< Microsoft Indoor Location Competition 2.0 log (one .txt file)
  ipin,           ///< IPIN competition smartphone logfile (GetSensorData app, one .txt file)
  inria_android,  ///< Inria attitude benchmark, Android logger folder
  inria_ios,      ///< Inria attitude benchmark, iOS logger folder
  csv,            ///< any CSV file, read with a column map (ReadOptions::columns); never detected
};

/// "walkcompass", "phyphox", "phyphox-raw", "sensor-logger", "ms-ilc", "ipin",
/// "inria-android", "inria-ios", "csv", "unknown".
[[nodiscard]] std::string_view to_string(RecordingFormat f) noexcept;
/// The inverse of to_string (also accepts '_' for '-'); nullopt for an unknown name.
[[nodiscard]] std::optional<RecordingFormat> recording_format_from_string(std::string_view s) noexcept;
/// Every readable format (not `unknown`), in the order above.
[[nodiscard]] std::vector<RecordingFormat> recording_formats();

/// What a reader found and did. Every entry is one human-readable line.
struct ReadReport {
  RecordingFormat format = RecordingFormat::unknown;
  std::vector<std::string> files;  ///< the files read (full paths)
  std::string clock;               ///< how the trace's t was made from the source's times
  std::vector<std::string> units;  ///< units and axes as found in the source, per sensor
  std::vector<std::string> notes;  ///< what was converted, e.g. "accelerometer: g -> m/s^2"
  std::vector<std::string> ignored;  ///< streams/files present but not used, and why
};

/// Which column of a CSV file of any layout holds what, in which unit (RecordingFormat::csv;
/// docs/formats.md, "Any CSV file"). Made by parse_column_map.
struct ColumnMap {
  struct Column {
    std::string name;        ///< the header's name (matched ignoring case, quotes and blanks)
    std::size_t number = 0;  ///< or the 1-based column number (0: by name)
    bool negate = false;     ///< written "-COLUMN": the value's sign is flipped
  };
  /// Index of each key in `columns`: t, then ax ay az, gx gy gz, mx my mz.
  static constexpr std::array<const char*, 10> kKeys = {"t",  "ax", "ay", "az", "gx",
                                                        "gy", "gz", "mx", "my", "mz"};
  std::array<std::optional<Column>, 10> columns;
  std::string time_unit = "s";      ///< s | ms | us | ns
  std::string acc_unit = "m/s^2";   ///< m/s^2 | g
  std::string gyro_unit = "rad/s";  ///< rad/s | deg/s
  std::string mag_unit = "uT";      ///< uT | nT | mT | G
  std::string text;                 ///< the map as written
};

/// Parses a column map "KEY=COLUMN[:UNIT],KEY=COLUMN[:UNIT],..." (blanks around items ignored).
/// KEY: t (time), ax ay az (accelerometer, with gravity), gx gy gz (gyroscope), mx my mz
/// (magnetometer); t and ax, ay, az are required, gx..gz and mx..mz all three or none. COLUMN: a
/// header name, or a column number (1 = first; then a first line that is not numbers is taken
/// as a header); "-COLUMN" flips the sign. UNIT, on t or on any axis of a sensor (then it is the
/// unit of its three axes): t s|ms|us|ns; accelerometer m/s^2|g; gyroscope rad/s|deg/s;
/// magnetometer uT|nT|mT|G. Defaults: s, m/s^2, rad/s, uT. Throws InputError("--columns", 0,
/// what is wrong) for a bad map.
[[nodiscard]] ColumnMap parse_column_map(std::string_view spec);

struct ReadOptions {
  /// Read as this format instead of detecting it.
  std::optional<RecordingFormat> format;
  /// Read the file as a CSV file with this column map (RecordingFormat::csv), whatever it looks
  /// like.
  std::optional<ColumnMap> columns;
  /// When set, filled with what was read and converted (cleared first).
  ReadReport* report = nullptr;
  /// Bad rows (malformed or non-finite number, wrong number of fields, truncated last line,
  /// time going backwards or repeated...) are counted in the summary and skipped; with `strict`
  /// the first one throws InputError(file, line, message) instead. Problems of a file as a
  /// whole (missing, empty, header only, wrong header, unknown format) always throw.
  bool strict = false;
  /// When set, filled with the rows read, used and rejected per stream, and the warnings (gaps
  /// longer than summary->gap_s, rate changes, clock jumps, saturation); cleared first (gap_s
  /// kept).
  InputSummary* summary = nullptr;
};

/// Which format `path` (a directory or a file) is in, from the names of its files and their
/// first lines; RecordingFormat::unknown when nothing fits (never throws for a missing path).
[[nodiscard]] RecordingFormat detect_format(const std::string& path);

/// Reads a recording in any supported format into a Trace (walkcompass conventions). Throws
/// InputError(file, line, message) for a missing path, an unrecognised format, a file that is
/// wrong as a whole (empty, header only, unexpected units...) and, with options.strict, for the
/// first bad row. Nothing is dropped silently: a bad row is counted in options.summary, and what
/// a reader drops, sorts or converts is listed in the report's notes.
///
/// A walkcompass meta.json beside a raw recording (FILE.meta.json for a one-file format,
/// DIR/meta.json for a folder) adds what the raw format does not say (placement, site, date,
/// dataset...): every field it sets replaces the reader's (noted in the report).
[[nodiscard]] Trace read_recording(const std::string& path, const ReadOptions& options = {});

/// The sidecar meta.json read_recording looks for beside a raw recording at `path`.
[[nodiscard]] std::string sidecar_meta_path(const std::string& path);

}  // namespace walkcompass::io
