// walkcompass — private helpers shared by the recording readers (not installed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/trace.hpp"
#include "../csv.hpp"

namespace walkcompass::io::readers {

/// Standard gravity, m/s^2 (converts g).
inline constexpr double kStandardGravity = 9.80665;

/// A whole text file held in memory, handed out one line at a time (line end "\n" or "\r\n"
/// removed, UTF-8 BOM removed on line 1). For the formats that are not comma-separated.
class LineReader {
 public:
  /// Throws InputError(path, 0, "cannot open file") when it cannot be read.
  [[nodiscard]] static LineReader open(const std::string& path);
  [[nodiscard]] static LineReader from_string(std::string name, std::string text);
  bool next(std::string_view& line);
  [[nodiscard]] std::size_t line() const noexcept { return line_no_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// The current line is the file's last and has no line end.
  [[nodiscard]] bool unterminated() const noexcept { return unterminated_; }
  /// Throws detail::RowError(name, line, reason, message): the current line is bad.
  [[noreturn]] void fail(const std::string& reason, const std::string& message) const;
  /// `field` as a finite number; throws RowError naming `what` (e.g. "column 3 (x)") otherwise.
  [[nodiscard]] double number(std::string_view field, std::string_view what) const;
  /// `field` as an integer (e.g. nanoseconds since the epoch) exactly; throws RowError otherwise.
  [[nodiscard]] std::int64_t integer(std::string_view field, std::string_view what) const;

 private:
  std::string name_;
  std::string text_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
  bool unterminated_ = false;
};

/// How the readers treat bad rows (ReadOptions::strict, ReadOptions::summary).
struct RowPolicy {
  InputSummary& summary;
  bool strict = false;
};

/// Splits on `delim` (fields kept verbatim, blanks around them trimmed). Memory stays bounded:
/// beyond detail::CsvReader::kMaxColumns fields the rest of the line is one last field.
void split(std::string_view line, char delim, std::vector<std::string_view>& out);
/// Splits on runs of spaces and tabs (leading/trailing blanks ignored).
void split_blanks(std::string_view line, std::vector<std::string_view>& out);
[[nodiscard]] std::string_view trim(std::string_view s) noexcept;
/// Removes one pair of surrounding double quotes.
[[nodiscard]] std::string_view unquote(std::string_view s) noexcept;
[[nodiscard]] std::string lower(std::string_view s);

/// Opens a comma-separated file whose header is whatever its first line says (columns kept
/// verbatim for the CsvReader, and returned unquoted in `columns`), so that the caller can
/// check the header itself; rows then must have as many fields as the header.
/// `delim` other than ',' (phyphox's semicolon and tab exports) also accepts decimal commas.
[[nodiscard]] detail::CsvReader open_csv(const std::string& path, std::vector<std::string>& columns,
                                         char delim = ',');

/// The first line of a file (BOM and line end removed); empty when it cannot be read.
[[nodiscard]] std::string first_line(const std::string& path);
[[nodiscard]] bool is_file(const std::string& path);
[[nodiscard]] bool is_dir(const std::string& path);
[[nodiscard]] std::string join(const std::string& dir, std::string_view name);
/// "1.5 s", "12 ms": for notes.
[[nodiscard]] std::string fmt(double v, int significant = 6);

/// Sorts samples by time (stable); returns how many were out of order (0: already sorted).
std::size_t sort_by_time(std::vector<SensorSample>& v);
/// Sorts, and adds a note to the report when anything had to be sorted.
void sort_noting(std::vector<SensorSample>& v, std::string_view sensor, ReadReport& report);
/// Subtracts t0 from every time of the trace's sensors and truth. Throws InputError(file, 0) when
/// a sensor time is then out of the range of a double (sensors whose times lie ~1e308 apart: a
/// timestamp is wrong), so that every time of an accepted trace stays finite.
void shift_time(Trace& trace, double t0, const std::string& file);
/// a - b without the overflow of int64 subtraction (exact whenever the difference is below 2^53).
[[nodiscard]] double int_diff(std::int64_t a, std::int64_t b) noexcept;
/// Smallest time over accelerometer, gyroscope and magnetometer (0 when all are empty).
[[nodiscard]] double first_sensor_time(const Trace& trace);
/// Largest time over the three sensors.
[[nodiscard]] double last_sensor_time(const Trace& trace);
/// Linear interpolation of a sorted sample series at t (clamped at the ends); v non-empty.
[[nodiscard]] Vec3 interpolate(const std::vector<SensorSample>& v, double t, std::size_t& hint);
/// Unix times (s) of 1900-01-01 and 10000-01-01 (UTC): the dates decimal_year accepts.
inline constexpr double kMinDateUnixS = -2208988800.0;
inline constexpr double kMaxDateUnixS = 253402300800.0;
/// Decimal year of a Unix time in seconds (UTC); nullopt outside [kMinDateUnixS, kMaxDateUnixS)
/// or NaN (a wrong time: no date rather than a made-up one).
[[nodiscard]] std::optional<double> decimal_year(double unix_s);

/// A reference position of the walker on a local horizontal map.
struct Waypoint {
  double t = 0.0;      ///< s, trace clock
  double east_m = 0.0;
  double north_m = 0.0;
  bool breaks = false;  ///< the segment ending at this point is not walkable (floor change...)
};
/// When a truth row between two waypoints is trusted.
struct SegmentRule {
  double min_length_m = 5.0;   ///< shorter segments: valid = 0
  double min_speed_mps = 0.8;  ///< slower segments (length / duration): valid = 0
  double after_start_s = 2.0;  ///< valid only from this long after the segment's first point...
  double before_end_s = 1.0;   ///< ...to this long before its last (the walker turns there)
};
/// Longest recording (s, sensor times) truth_from_waypoints makes a grid for: a day, 864,000 rows.
inline constexpr double kMaxTruthSpan = 86400.0;
/// Throws InputError(file, 0, ...) when the sensor times run past kMaxTruthSpan (a wrong
/// timestamp: its 10 Hz truth grid would not fit in memory).
void check_truth_span(const std::string& file, double t_end);
/// truth.csv rows on a 10 Hz grid t = 0, 0.1, ... <= t_end: walk_heading_deg = bearing of the
/// segment between consecutive waypoints (sorted by time), valid by `rule`; before the first
/// and after the last waypoint the nearest segment's heading is a filler with valid = 0.
[[nodiscard]] std::vector<TruthRow> truth_from_waypoints(std::vector<Waypoint> points,
                                                         double t_end, const SegmentRule& rule);
/// Local east/north metres of (lat, lon) around (lat0, lon0) (equirectangular, fine for a site).
void latlon_to_en(double lat, double lon, double lat0, double lon0, double& east, double& north);

// ---- the readers (one .cpp each) ------------------------------------------------------------
[[nodiscard]] Trace read_phyphox(const std::string& path, ReadReport& report, const RowPolicy& rows);
[[nodiscard]] Trace read_phyphox_raw(const std::string& path, ReadReport& report, const RowPolicy& rows);
[[nodiscard]] Trace read_sensor_logger(const std::string& dir, ReadReport& report, const RowPolicy& rows);
[[nodiscard]] Trace read_ms_ilc(const std::string& file, ReadReport& report, const RowPolicy& rows);
[[nodiscard]] Trace read_ipin(const std::string& file, ReadReport& report, const RowPolicy& rows);
[[nodiscard]] Trace read_inria_android(const std::string& dir, ReadReport& report, const RowPolicy& rows);
[[nodiscard]] Trace read_inria_ios(const std::string& dir, ReadReport& report, const RowPolicy& rows);

}  // namespace walkcompass::io::readers
