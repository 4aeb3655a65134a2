// walkcompass — private CSV machinery of the trace reader (not installed).
//
// CsvReader hands out one row at a time: from a file read in large blocks into one reused
// buffer (fast batch path: no per-line or per-field stream I/O, numbers by std::from_chars), from
// a string, or from a std::istream read line by line (streaming input, e.g. a pipe). Every problem is an
// InputError naming the file and the 1-based line. SampleReader layers the t,x,y,z sensor files
// on top of it (header check, time order), also one sample at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/input_summary.hpp"
#include "walkcompass/types.hpp"

namespace walkcompass::io::detail {

/// A bad row (not a bad file): an InputError with the short reason it is counted under in the
/// InputSummary ("malformed number", "wrong field count", ...; docs/bad-input.md).
class RowError : public InputError {
 public:
  RowError(std::string file, std::size_t line, std::string reason, std::string message)
      : InputError(std::move(file), line, std::move(message)), reason_(std::move(reason)) {}
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string reason_;
};

/// Where the rows of one file are counted, under one or more streams of an InputSummary (a
/// phyphox row holds a sample of several sensors). A bad row is counted and skipped, or, when
/// strict, thrown.
class RowLog {
 public:
  RowLog(InputSummary& summary, std::vector<std::string> streams, std::string file, bool strict);
  RowLog(InputSummary& summary, std::string stream, std::string file, bool strict);
  /// One row went into the trace.
  void used();
  /// Counts a bad row, or (strict) throws it. `unterminated`: the row is the file's last line
  /// and has no line end: counted as "truncated last line".
  void reject(const RowError& e, bool unterminated = false);
  [[nodiscard]] bool strict() const noexcept { return strict_; }
  [[nodiscard]] InputSummary& summary() noexcept { return *summary_; }
  [[nodiscard]] const std::string& file() const noexcept { return file_; }

 private:
  InputSummary* summary_;
  std::vector<std::string> streams_;
  std::string file_;
  bool strict_;
};

/// `text` fit for a terminal and a log: at most `max_bytes` of it, control and other
/// non-printable bytes (not well-formed UTF-8) written as \xNN, a tab as \t, and when cut,
/// "... (N bytes)" after it.
[[nodiscard]] std::string printable(std::string_view text, std::size_t max_bytes);

/// The reason a field that is not a finite number is rejected for: "non-finite value" (NaN,
/// Inf), "number out of range", "decimal comma" ("0,5": a decimal point is needed),
/// "empty field" or "malformed number"; and the message (quoting the text, naming `what`).
void classify_bad_number(std::string_view text, std::string_view what, std::string& reason,
                         std::string& message);

/// Parses a decimal number (std::from_chars, general format; surrounding blanks and one leading
/// '+' accepted). False when the text is not exactly one finite number.
[[nodiscard]] bool parse_double(std::string_view text, double& out) noexcept;

/// std::from_chars (general format) over exactly [first, last): true when it reads all of it and
/// the value is finite (then `out` is set). Bit for bit the same result, but plain decimals take
/// parse_plain_decimal (several times faster).
[[nodiscard]] bool parse_finite(const char* first, const char* last, double& out) noexcept;

/// The fast path of the number parsing (Clinger's, 1990): a plain decimal at the start of
/// [first, last) -- an optional '-', one or more digits, optionally a '.' and one or more
/// digits, no exponent -- of at most 19 digits (leading zeros included) whose digits form an
/// integer m <= 2^53. Then m and 10^k (k = digits after the point, <= 19 < 22) are exact doubles
/// and m / 10^k, one correctly rounded IEEE division, is the correctly rounded value of the
/// text: bit for bit what std::from_chars returns (also -0.0 for "-0.0"). Returns the end of the
/// number (the caller checks what follows it: "1.5e3" stops at the 'e'), or nullptr when the
/// text does not start with such a number (the caller then asks std::from_chars).
[[nodiscard]] const char* parse_plain_decimal(const char* first, const char* last,
                                              double& out) noexcept;

/// Appends a number, locale-independent: fixed with `decimals` decimals; like printf "%.Ng" with
/// N = `significant`; or the shortest text that reads back to the same double.
void append_fixed(std::string& out, double v, int decimals);
void append_general(std::string& out, double v, int significant);
void append_shortest(std::string& out, double v);

class CsvReader {
 public:
  /// A header with more columns than this is refused (no recording has as many; memory stays
  /// bounded by the line).
  static constexpr std::size_t kMaxColumns = 10000;
  /// Opens a file (read in blocks as rows are asked for). Throws InputError(path, 0, ...) when it
  /// cannot be opened.
  [[nodiscard]] static CsvReader from_file(const std::string& path);
  /// Parses text already in memory; `name` is what error messages call the file.
  [[nodiscard]] static CsvReader from_string(std::string name, std::string text);
  /// Streaming: reads `in` one line at a time as rows are asked for (`in` must outlive the
  /// reader).
  [[nodiscard]] static CsvReader from_stream(std::string name, std::istream& in);

  /// Reads and checks the header line. `columns` lists every column the file may have, in
  /// order; `allowed_counts` the accepted numbers of columns (the header must be exactly a
  /// prefix of `columns` of one of those lengths). Throws for an empty file or a wrong header
  /// (naming the expected and the found column). Returns the number of columns.
  std::size_t read_header(const std::vector<std::string_view>& columns,
                          std::initializer_list<std::size_t> allowed_counts);

  /// Advances to the next data row. False at the end of the input (blank lines at the very end
  /// are ignored; a blank line followed by more data is a bad row). A row without exactly as
  /// many fields as the header is a bad row: with a log attached (set_log) bad rows are counted
  /// there and skipped (or thrown when it is strict); without one they throw RowError.
  bool next_row();
  /// What next_numbers() found.
  enum class Row { end, numbers, fields };
  /// next_row() for files of numbers (the t,x,y,z sensor files), without splitting the line:
  /// when every field of the next row is a number that number(i) accepts, they are stored in
  /// out[0..columns()) and Row::numbers is returned (field() and number() are not valid for
  /// that row). Otherwise it is next_row(): Row::fields (read the row with field(), number(),
  /// which give the same errors as always) or Row::end.
  Row next_numbers(double* out);
  /// Counts the bad rows next_row() meets in `log` (nullptr: throw them).
  void set_log(RowLog* log) noexcept { log_ = log; }
  /// Fields are separated by `delim` (default ','); `decimal_comma`: numbers are written with a
  /// decimal comma ("0,5"; phyphox's semicolon and tab exports). Call before read_header.
  void set_separator(char delim, bool decimal_comma) noexcept {
    delim_ = delim;
    decimal_comma_ = decimal_comma;
  }
  /// The current line is the last of the file and has no line end (a truncated write?).
  [[nodiscard]] bool unterminated() const noexcept { return unterminated_; }

  [[nodiscard]] std::size_t columns() const noexcept { return header_.size(); }
  [[nodiscard]] std::string_view field(std::size_t i) const noexcept { return fields_[i]; }
  [[nodiscard]] bool field_empty(std::size_t i) const noexcept { return fields_[i].empty(); }
  /// Field i of the current row as a finite number; throws RowError (quoting the text) otherwise.
  [[nodiscard]] double number(std::size_t i) const;
  /// 1-based line number of the current row (or of the header after read_header).
  [[nodiscard]] std::size_t line() const noexcept { return line_no_; }
  /// Number of data rows returned so far.
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::vector<std::string>& header() const noexcept { return header_; }
  /// Estimate of the data rows still to come (from the file size and the lines buffered so far;
  /// 0 when streaming), for reserving memory.
  [[nodiscard]] std::size_t remaining_rows_hint() const noexcept;

  /// Throws InputError(name, line(), message): the file as a whole is wrong (header...).
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws RowError(name, line(), reason, message): this row is wrong.
  [[noreturn]] void fail_row(const std::string& reason, const std::string& message) const;

 private:
  CsvReader() = default;
  /// Next raw line without its terminator ('\n', "\r\n") and, on line 1, without a UTF-8 BOM.
  bool next_line(std::string_view& line);
  void split(std::string_view line);
  /// next_numbers()'s one pass over a row in the buffer: true (the row consumed) when the row
  /// is complete in the buffer and every field is a number number(i) would accept; false
  /// (nothing consumed) for anything else, which next_row() then reads the usual way.
  bool scan_numbers(double* out) noexcept;

  std::string name_;
  /// Refills buf_ from file_ keeping the unread bytes [pos_, end_). False at end of file.
  bool refill();

  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> file_;  // file mode
  std::uintmax_t file_size_ = 0;     // file mode
  std::uintmax_t buf_offset_ = 0;    // file mode: file offset of buf_[0]
  std::unique_ptr<char[]> buf_;      // file / string mode: bytes read, not yet all consumed
  std::size_t cap_ = 0;              // capacity of buf_
  std::size_t pos_ = 0;              // offset of the next line in buf_
  std::size_t end_ = 0;              // bytes valid in buf_
  std::istream* in_ = nullptr;       // stream mode
  std::string line_buf_;             // streaming mode: the current line
  std::size_t line_no_ = 0;
  std::size_t rows_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string_view> fields_;  // at most the header's count + 1 (see split)
  std::size_t field_count_ = 0;            // fields of the current line, all counted
  std::size_t pending_blank_ = 0;    // line number of a blank line not yet known to be trailing
  RowLog* log_ = nullptr;            // where bad rows are counted (nullptr: thrown)
  char delim_ = ',';
  bool decimal_comma_ = false;
  bool unterminated_ = false;        // the current line had no line end
};

/// One sensor file (t,x,y,z), one sample at a time. Bad rows (malformed, non-finite, wrong field
/// count, time going backwards, a time equal to the previous one: the first is kept) are
/// counted in the summary under the sensor's name and skipped, or thrown when `strict`.
class SampleReader {
 public:
  SampleReader(CsvReader reader, SensorKind kind, InputSummary& summary, bool strict);
  SampleReader(SampleReader&&) = delete;  // the reader points at log_
  /// Reads the next good sample; false at the end.
  bool next(SensorSample& s);
  [[nodiscard]] const CsvReader& csv() const noexcept { return csv_; }

 private:
  CsvReader csv_;
  RowLog log_;
  SensorKind kind_;
  double last_t_ = 0.0;
  bool have_last_ = false;
  bool backwards_ = false;  // inside a run of rows before a backward clock jump was caught up
};

/// Throws the RowError of check_time_order (t <= last_t).
[[noreturn]] void time_order_error(const CsvReader& r, double t, double last_t);
/// Throws RowError (at the reader's current line) when t < previous t ("time goes backwards")
/// or t == previous t and `allow_equal` is false ("duplicated timestamp"). Leaves last_t alone:
/// the caller sets it when the row is used. (Inline: once per row.)
inline void check_time_order(const CsvReader& r, double t, double last_t, bool have_last,
                             bool allow_equal) {
  if (!have_last || t > last_t || (allow_equal && t == last_t)) return;
  time_order_error(r, t, last_t);
}
/// "1.5 s" (6 significant digits), for messages.
[[nodiscard]] std::string fmt_seconds(double s);

}  // namespace walkcompass::io::detail
