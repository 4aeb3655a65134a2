// walkcompass — what the readers did with every row of their input: read, used, rejected (with
// the reason and the first line numbers), and what looked wrong without being wrong (warnings:
// gaps, rate changes, clock jumps, saturation). Nothing is dropped without being counted here
// (docs/bad-input.md).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace walkcompass::io {

/// How many line numbers a reason keeps (the count goes on).
inline constexpr std::size_t kRejectLinesKept = 5;

/// One reason for rejecting rows, e.g. "malformed number".
struct RejectReason {
  std::string reason;               ///< short category (see docs/bad-input.md for the list)
  std::size_t count = 0;            ///< rows rejected for it
  std::vector<std::size_t> lines;   ///< 1-based line numbers of the first kRejectLinesKept
  std::string example;              ///< the full message of the first one
};

/// One stream of rows: a sensor ("accelerometer", "gyroscope", "magnetometer") or "truth",
/// "steps", "waypoints", or "other" (lines of a multi-sensor log whose sensor is unknown).
struct StreamSummary {
  std::string name;
  std::string file;          ///< the file its rows come from (the first, when several)
  std::size_t read = 0;      ///< data rows read (blank lines in the data included)
  std::size_t used = 0;      ///< rows that went into the trace
  std::size_t rejected = 0;  ///< rows rejected (read = used + rejected, for every stream)
  std::vector<RejectReason> reasons;  ///< in order of first occurrence
};

struct InputSummary {
  std::vector<StreamSummary> streams;  ///< in order of first mention
  std::vector<std::string> warnings;   ///< one line each, e.g. "accelerometer: gap of 2.5 s at t = 10.0 s"
  /// Gaps longer than this (s) in a sensor are warned about: the Estimator resets its state
  /// there (EstimatorSettings::gap_reset, same default).
  double gap_s = 1.0;

  /// The stream named `name`, created (with `file`) when new. The reference is valid until the
  /// next call that creates one.
  StreamSummary& stream(std::string_view name, std::string_view file = {});
  [[nodiscard]] const StreamSummary* find(std::string_view name) const;
  /// Counts one rejected row of `stream` (its `read` too).
  void reject(std::string_view stream, std::string_view reason, std::size_t line,
              std::string_view message);
  /// Adds the row counts of `other` to this one's, per stream name, and its reasons' counts
  /// (line numbers and files are per recording: not kept). For totals over many recordings.
  void add_counts(const InputSummary& other);
  /// Rows rejected over every stream.
  [[nodiscard]] std::size_t rejected() const;
  void clear();
};

/// print_summary lists at most this many warnings, then how many more there are.
inline constexpr std::size_t kWarningsShown = 20;
/// Writes the summary, every line starting with `prefix` (e.g. "walkcompass: "): one line per
/// stream with rows, "NAME: read R, used U, rejected X" and, for a stream with rejections, one line per
/// reason with its count, first line numbers and first message; then the warnings (the first
/// kWarningsShown, then their count).
void print_summary(std::ostream& out, const InputSummary& summary, std::string_view prefix);

}  // namespace walkcompass::io
