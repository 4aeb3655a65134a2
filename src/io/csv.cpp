// walkcompass — private CSV machinery of the trace reader.
#include "csv.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <istream>
#include <system_error>
#include <utility>

namespace walkcompass::io::detail {

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::size_t n = std::min(text.size(), max_bytes);
  out.reserve(n + 16);
  static constexpr char kHex[] = "0123456789abcdef";
  std::size_t i = 0;
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence (a degree sign in a header) is kept as it is.
    const std::size_t len = c >= 0xc2 && c <= 0xdf   ? 2
                            : c >= 0xe0 && c <= 0xef ? 3
                            : c >= 0xf0 && c <= 0xf4 ? 4
                                                     : 0;
    bool utf8 = len > 0 && i + len <= n;
    for (std::size_t k = 1; utf8 && k < len; ++k)
      utf8 = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (utf8 && len == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0)
      utf8 = false;  // U+0080..U+009F: C1 control characters
    if (utf8 && len == 3 && c == 0xe2) {
      // Bidirectional overrides and isolates (U+202A..U+202E, U+2066..U+2069) reorder a line.
      const auto b1 = static_cast<unsigned char>(text[i + 1]);
      const auto b2 = static_cast<unsigned char>(text[i + 2]);
      if ((b1 == 0x80 && b2 >= 0xaa && b2 <= 0xae) || (b1 == 0x81 && b2 >= 0xa6 && b2 <= 0xa9))
        utf8 = false;
    }
    if (utf8) {
      out.append(text.substr(i, len));
      i += len;
      continue;
    }
    if (c == '\t') {
      out += "\\t";
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
    ++i;
  }
  if (text.size() > max_bytes) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

namespace {

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string quote(std::string_view s) { return "'" + printable(s, 40) + "'"; }

std::string join(const std::vector<std::string_view>& cols, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n && i < cols.size(); ++i) {
    if (i > 0) s += ',';
    s.append(cols[i]);
  }
  return s;
}

std::string join(const std::vector<std::string>& cols) {
  std::string s;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i > 0) s += ',';
    s += cols[i];
  }
  return s;
}

/// "t,walk_heading_deg,valid[,local_x,local_y,local_z[,device_heading_deg]]" from the accepted
/// column counts (sorted ascending).
std::string describe_header(const std::vector<std::string_view>& columns,
                            std::vector<std::size_t> counts) {
  std::string s = join(columns, counts.front());
  for (std::size_t k = 1; k < counts.size(); ++k) {
    s += '[';
    for (std::size_t i = counts[k - 1]; i < counts[k] && i < columns.size(); ++i) {
      s += ',';
      s.append(columns[i]);
    }
  }
  s.append(counts.size() - 1, ']');
  return s;
}

}  // namespace

namespace {

/// 10^k, exact as doubles up to 10^22; parse_plain_decimal needs k <= 19.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,
                             1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19};
/// The same as integers.
constexpr std::uint64_t kPow10Int[] = {
    1,           10,           100,           1000,           10000,           100000,
    1000000,     10000000,     100000000,     1000000000,     10000000000,     100000000000,
    1000000000000, 10000000000000, 100000000000000, 1000000000000000, 10000000000000000,
    100000000000000000, 1000000000000000000, 10000000000000000000U};
/// Clinger's rule needs double arithmetic rounded to double (SSE2, not the x87's extended
/// precision); elsewhere every number goes to std::from_chars.
constexpr bool kDoubleArithmetic = FLT_EVAL_METHOD == 0;
/// At most this many digits: their integer fits a uint64_t (10^19 - 1 < 2^64).
constexpr int kMaxPlainDigits = 19;
/// Integers up to 2^53 are exact doubles.
constexpr std::uint64_t kMaxExactInteger = std::uint64_t{1} << 53;

/// The decimal with digits m (<= 2^53) and k (<= 19) of them after the point. m and 10^k are
/// exact doubles, so the quotient, one IEEE division, is the decimal's value correctly rounded
/// (to nearest, ties to even, as std::from_chars); the sign is exact too.
double plain_value(std::uint64_t m, std::ptrdiff_t k, bool negative) noexcept {
  const double v = static_cast<double>(m) / kPow10[k];
  return negative ? -v : v;
}

constexpr bool is_digit(char c) noexcept { return static_cast<unsigned char>(c - '0') < 10; }

// ---- eight digits at a time (in a 64-bit word as loaded from memory, the first character in
// the lowest byte: little-endian only) ----

constexpr std::uint64_t kEveryByte = 0x0101010101010101;  // times a byte: that byte 8 times

std::uint64_t load8(const char* p) noexcept {
  std::uint64_t w = 0;
  std::memcpy(&w, p, 8);
  return w;
}

/// The integer of the 8 ASCII digits of `w`: three multiplications instead of eight
/// (fast_float's parse_eight_digits_unrolled).
constexpr std::uint64_t eight_digits(std::uint64_t w) noexcept {
  constexpr std::uint64_t kMask = 0x000000FF000000FF;
  constexpr std::uint64_t kMul1 = 100 + (std::uint64_t{1000000} << 32);
  constexpr std::uint64_t kMul2 = 1 + (std::uint64_t{10000} << 32);
  w -= '0' * kEveryByte;
  w = w * 10 + (w >> 8);  // pairs of digits
  return (((w & kMask) * kMul1) + (((w >> 16) & kMask) * kMul2)) >> 32;
}

/// How many bytes of `w` are digits before the first other byte: 0..8.
int leading_digit_count(std::uint64_t w) noexcept {
  const std::uint64_t x = w ^ ('0' * kEveryByte);  // digits -> 0..9, other bytes -> other values
  // Bit 7 of each byte that is >= 10 (no carries between the bytes).
  const std::uint64_t other =
      (((x & (0x7F * kEveryByte)) + (0x76 * kEveryByte)) | x) & (0x80 * kEveryByte);
  return std::countr_zero(other) / 8;  // 64 / 8 when all are digits
}

/// The integer of the first n (1..8) digits of `w`: they are moved to the top of the word with
/// '0's below them ("000dddd"), then eight_digits().
std::uint64_t leading_digits(std::uint64_t w, int n) noexcept {
  const int shift = 8 * (8 - n);                              // 0..56
  const std::uint64_t below = ~(~std::uint64_t{0} << shift);  // the bytes shifted in
  return eight_digits((w << shift) | (('0' * kEveryByte) & below));
}

/// The usual form, 1-7 digits '.' 1-15 digits (p after the sign, 24 bytes readable from it),
/// in three 8-byte loads, the digit counts from masks and no branch on them: they change from
/// one number to the next, and mispredicted branches on them cost more than the arithmetic.
/// The end of the number, or nullptr for any other form.
const char* eight_at_a_time(const char* p, bool negative, double& out) noexcept {
  const std::uint64_t w0 = load8(p);
  const int n0 = leading_digit_count(w0);  // digits before the point
  if (n0 < 1 || n0 > 7 || p[n0] != '.') return nullptr;
  const char* const fraction = p + n0 + 1;
  const std::uint64_t w1 = load8(fraction);
  const std::uint64_t w2 = load8(fraction + 8);
  const int n1 = leading_digit_count(w1);
  const int n2 = n1 == 8 ? leading_digit_count(w2) : 0;  // digits after the first 8
  const int k = n1 + n2;                                 // digits after the point
  if (n1 < 1 || n2 > 7 || n0 + k > kMaxPlainDigits) return nullptr;
  // w2's digits, or 0 when there are none (a mask, not a branch; leading_digits needs n >= 1).
  const std::uint64_t none = std::uint64_t{n2 > 0} - 1;  // all ones when n2 == 0
  const std::uint64_t tail = leading_digits(w2, n2 > 0 ? n2 : 1) & ~none;
  const std::uint64_t m =
      leading_digits(w0, n0) * kPow10Int[k] + leading_digits(w1, n1) * kPow10Int[n2] + tail;
  if (m > kMaxExactInteger) return nullptr;
  out = plain_value(m, k, negative);
  return fraction + k;
}

}  // namespace

const char* parse_plain_decimal(const char* first, const char* last, double& out) noexcept {
  if constexpr (!kDoubleArithmetic) return nullptr;
  const char* p = first;
  const bool negative = p != last && *p == '-';
  if (negative) ++p;
  if constexpr (std::endian::native == std::endian::little) {
    if (last - p >= 24) {
      if (const char* end = eight_at_a_time(p, negative, out)) return end;
    }
  }
  // Any other plain decimal, or near the end of the text: a digit at a time.
  std::uint64_t m = 0;  // all the digits, the point left out (wraps past 19 digits: rejected)
  const char* const digits = p;
  while (p != last && is_digit(*p)) m = 10 * m + static_cast<std::uint64_t>(*p++ - '0');
  const std::ptrdiff_t whole = p - digits;
  if (whole == 0) return nullptr;  // ".5", "-", "inf", "nan", ...: for std::from_chars
  std::ptrdiff_t k = 0;            // digits after the point
  if (p != last && *p == '.') {
    const char* const fraction = ++p;
    while (p != last && is_digit(*p)) m = 10 * m + static_cast<std::uint64_t>(*p++ - '0');
    k = p - fraction;
    if (k == 0) return nullptr;  // "5.": for std::from_chars
  }
  if (whole + k > kMaxPlainDigits || m > kMaxExactInteger) return nullptr;
  out = plain_value(m, k, negative);
  return p;
}

bool parse_finite(const char* first, const char* last, double& out) noexcept {
  if (parse_plain_decimal(first, last, out) == last) return true;  // finite by construction
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc{} || ptr != last || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_double(std::string_view text, double& out) noexcept {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  return parse_finite(text.data(), text.data() + text.size(), out);
}

void append_fixed(std::string& out, double v, int decimals) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (res.ec != std::errc{}) {  // absurdly large value: fall back to the shortest form
    append_shortest(out, v);
    return;
  }
  // Avoid "-0.0000" for tiny negative values.
  std::string_view s(buf, static_cast<std::size_t>(res.ptr - buf));
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string_view::npos) s.remove_prefix(1);
  out.append(s);
}

void append_general(std::string& out, double v, int significant) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, significant);
  out.append(buf, static_cast<std::size_t>(res.ptr - buf));
}

void append_shortest(std::string& out, double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(res.ptr - buf));
}

// ---- RowLog ---------------------------------------------------------------------------------

RowLog::RowLog(InputSummary& summary, std::vector<std::string> streams, std::string file,
               bool strict)
    : summary_(&summary), streams_(std::move(streams)), file_(std::move(file)), strict_(strict) {
  for (const auto& s : streams_) summary_->stream(s, file_);
}

RowLog::RowLog(InputSummary& summary, std::string stream, std::string file, bool strict)
    : RowLog(summary, std::vector<std::string>{std::move(stream)}, std::move(file), strict) {}

void RowLog::used() {
  for (const auto& s : streams_) {
    StreamSummary& st = summary_->stream(s);
    ++st.read;
    ++st.used;
  }
}

void RowLog::reject(const RowError& e, bool unterminated) {
  if (strict_) throw e;
  const std::string reason = unterminated ? std::string("truncated last line") : e.reason();
  const std::string message =
      unterminated ? e.message() + " (last line, no line end: truncated?)" : e.message();
  for (const auto& s : streams_) summary_->reject(s, reason, e.line(), message);
}

void classify_bad_number(std::string_view text, std::string_view what, std::string& reason,
                         std::string& message) {
  text = trim(text);
  const std::string in = " in " + std::string(what);
  if (text.empty()) {
    reason = "empty field";
    message = "empty field" + in;
    return;
  }
  std::string_view t = text;
  if (t.front() == '+' || t.front() == '-') t.remove_prefix(1);
  double probe = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), probe);
  const bool whole = ptr == t.data() + t.size();
  if (whole && ec == std::errc{} && !std::isfinite(probe)) {
    reason = "non-finite value";
    message = "non-finite value " + quote(text) + in;
    return;
  }
  if (whole && ec == std::errc::result_out_of_range) {
    reason = "number out of range";
    message = "number out of range " + quote(text) + in;
    return;
  }
  if (std::count(text.begin(), text.end(), ',') == 1) {
    std::string dotted(text);
    dotted[dotted.find(',')] = '.';
    double v = 0.0;
    if (parse_double(dotted, v)) {
      reason = "decimal comma";
      message = "decimal comma in " + quote(text) + in + " (a decimal point is needed)";
      return;
    }
  }
  reason = "malformed number";
  message = "malformed number " + quote(text) + in;
}

// ---- CsvReader ------------------------------------------------------------------------------

namespace {
constexpr std::size_t kBlock = std::size_t{1} << 18;  // 256 KiB read at a time
}  // namespace

CsvReader CsvReader::from_file(const std::string& path) {
  CsvReader r;
  r.name_ = path;
  errno = 0;
  r.file_.reset(std::fopen(path.c_str(), "rb"));
  if (!r.file_) {
    const int err = errno;
    throw InputError(path, 0,
                     "cannot open file" +
                         (err != 0 ? ": " + std::generic_category().message(err) : std::string()));
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  r.file_size_ = ec ? 0 : size;
  r.cap_ = kBlock;
  r.buf_ = std::make_unique_for_overwrite<char[]>(r.cap_);
  return r;
}

CsvReader CsvReader::from_string(std::string name, std::string text) {
  CsvReader r;
  r.name_ = std::move(name);
  r.cap_ = text.size();
  r.end_ = text.size();
  if (!text.empty()) {
    r.buf_ = std::make_unique_for_overwrite<char[]>(text.size());
    std::memcpy(r.buf_.get(), text.data(), text.size());
  }
  return r;
}

CsvReader CsvReader::from_stream(std::string name, std::istream& in) {
  CsvReader r;
  r.name_ = std::move(name);
  r.in_ = &in;
  return r;
}

bool CsvReader::refill() {
  if (!file_) return false;
  const std::size_t keep = end_ - pos_;
  if (keep > 0 && pos_ > 0) std::memmove(buf_.get(), buf_.get() + pos_, keep);
  buf_offset_ += pos_;
  pos_ = 0;
  end_ = keep;
  if (cap_ - end_ < kBlock / 2) {  // a very long line: grow
    const std::size_t cap = std::max(cap_ * 2, end_ + kBlock);
    auto bigger = std::make_unique_for_overwrite<char[]>(cap);
    std::memcpy(bigger.get(), buf_.get(), end_);
    buf_ = std::move(bigger);
    cap_ = cap;
  }
  const std::size_t got = std::fread(buf_.get() + end_, 1, cap_ - end_, file_.get());
  if (got == 0) {
    if (std::ferror(file_.get()) != 0) throw InputError(name_, 0, "cannot read file");
    file_.reset();
    return false;
  }
  end_ += got;
  return true;
}

std::size_t CsvReader::remaining_rows_hint() const noexcept {
  if (in_ != nullptr || pos_ >= end_) return 0;
  std::size_t lines = 0;
  const char* p = buf_.get() + pos_;
  const char* const end = buf_.get() + end_;
  while (const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p))) {
    ++lines;
    p = static_cast<const char*>(nl) + 1;
  }
  const std::size_t buffered = end_ - pos_;
  if (!file_ || file_size_ <= buf_offset_ + end_) return lines + 1;  // all of it is buffered
  const std::uintmax_t rest = file_size_ - (buf_offset_ + pos_);
  const double per_line = static_cast<double>(buffered) / static_cast<double>(std::max<std::size_t>(lines, 1));
  return static_cast<std::size_t>(1.05 * static_cast<double>(rest) / per_line) + 16;
}

void CsvReader::fail(const std::string& message) const { throw InputError(name_, line_no_, message); }

void CsvReader::fail_row(const std::string& reason, const std::string& message) const {
  throw RowError(name_, line_no_, reason, message);
}

bool CsvReader::next_line(std::string_view& line) {
  if (in_ != nullptr) {
    if (!std::getline(*in_, line_buf_)) return false;
    line = line_buf_;
    unterminated_ = in_->eof();
  } else {
    while (true) {
      const char* begin = buf_.get() + pos_;
      const std::size_t left = end_ - pos_;
      const void* nl = left > 0 ? std::memchr(begin, '\n', left) : nullptr;
      if (nl != nullptr) {
        const auto len = static_cast<std::size_t>(static_cast<const char*>(nl) - begin);
        line = std::string_view(begin, len);
        pos_ += len + 1;
        unterminated_ = false;
        break;
      }
      if (refill()) continue;
      if (left == 0) return false;
      line = std::string_view(buf_.get() + pos_, left);  // last line, no final newline
      pos_ = end_;
      unterminated_ = true;
      break;
    }
  }
  ++line_no_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line_no_ == 1 && line.size() >= 3 && line.substr(0, 3) == "\xEF\xBB\xBF") {
    line.remove_prefix(3);
  }
  return true;
}

void CsvReader::split(std::string_view line) {
  fields_.clear();
  // Once the header is known, a row with more fields than it is wrong whatever they hold: the
  // rest are counted, not kept (a 10 MB line of commas costs no memory beyond the line).
  const std::size_t keep = header_.empty() ? kMaxColumns + 1 : header_.size() + 1;
  std::size_t start = 0;
  field_count_ = 0;
  while (true) {
    if (fields_.size() == keep) {
      field_count_ += 1 + static_cast<std::size_t>(std::count(
                              line.begin() + static_cast<std::ptrdiff_t>(start), line.end(), delim_));
      break;
    }
    ++field_count_;
    const std::size_t comma = line.find(delim_, start);
    if (comma == std::string_view::npos) {
      fields_.push_back(trim(line.substr(start)));
      break;
    }
    fields_.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

CsvReader::Row CsvReader::next_numbers(double* out) {
  if (scan_numbers(out)) return Row::numbers;
  return next_row() ? Row::fields : Row::end;
}

bool CsvReader::scan_numbers(double* out) noexcept {
  // Only file and string mode (the row must be in buf_), after the header (no BOM to strip),
  // and not after a blank line (next_row reports it).
  const std::size_t n = header_.size();
  if (in_ != nullptr || n == 0 || line_no_ == 0 || pending_blank_ != 0) return false;
  const char* const end = buf_.get() + end_;
  const char* p = buf_.get() + pos_;
  for (std::size_t i = 0; i < n; ++i) {
    const bool last_field = i + 1 == n;
    const char want = last_field ? '\n' : delim_;  // what must follow field i
    // number(i): one leading '+' skipped, then the number (std::from_chars accepts a '-').
    const char* const first = p != end && *p == '+' ? p + 1 : p;
    const char* q = parse_plain_decimal(first, end, out[i]);
    if (q != nullptr && q != end && last_field && *q == '\r' && q + 1 != end && q[1] == '\n')
      ++q;  // "\r\n" line end: next_line() drops the '\r'
    if (q == nullptr || q == end || *q != want) {
      // Not a plain decimal ("1e-05", 20 digits, "nan", blanks, an empty field...) or not
      // followed by the separator: std::from_chars over the whole field, as number() does.
      // Blanks around a number or a decimal comma make it fail here; next_row() then trims
      // them or reports the row, the usual way.
      q = p;
      while (q != end && *q != delim_ && *q != '\n') ++q;
      if (q == end) return false;                       // the line is not all in buf_
      if ((*q == '\n') != last_field) return false;     // too few or too many fields
      const char* field_end = q;
      if (last_field && field_end != p && field_end[-1] == '\r') --field_end;
      if (p == field_end || !parse_finite(first, field_end, out[i])) return false;
    }
    p = q + 1;
  }
  pos_ = static_cast<std::size_t>(p - buf_.get());
  ++line_no_;
  ++rows_;
  unterminated_ = false;
  fields_.clear();  // field(i) and number(i) are not valid for this row
  return true;
}

std::size_t CsvReader::read_header(const std::vector<std::string_view>& columns,
                                   std::initializer_list<std::size_t> allowed_counts) {
  std::vector<std::size_t> counts(allowed_counts);
  const std::string expected = describe_header(columns, counts);
  std::string_view line;
  bool got = false;
  while (next_line(line)) {
    if (!trim(line).empty()) {
      got = true;
      break;
    }
  }
  if (!got) {
    throw InputError(name_, 0, "empty file: expected the header line '" + expected + "'");
  }
  split(line);
  if (field_count_ > kMaxColumns)
    fail("header: " + std::to_string(field_count_) + " columns (more than " +
         std::to_string(kMaxColumns) + "): not a CSV recording");
  std::vector<std::string> found;
  found.reserve(fields_.size());
  for (const auto f : fields_) found.emplace_back(f);
  const std::string found_text = printable(join(found), 200);
  std::string both = " (expected header '" + expected + "', found '" + found_text + "')";
  if (delim_ == ',' && found.size() == 1 &&
      (found[0].find(';') != std::string::npos || found[0].find('\t') != std::string::npos))
    both += "; the file is separated by ';' or tabs: this format is comma-separated, with a "
            "decimal point";
  for (std::size_t i = 0; i < found.size() && i < columns.size(); ++i) {
    if (found[i] != columns[i]) {
      fail("header column " + std::to_string(i + 1) + ": expected '" + std::string(columns[i]) +
           "', found " + quote(found[i]) + both);
    }
  }
  const std::size_t n = found.size();
  if (n > counts.back()) {
    fail("header column " + std::to_string(counts.back() + 1) + ": unexpected column " +
         quote(found[counts.back()]) + both);
  }
  bool ok = false;
  for (const std::size_t c : counts) ok = ok || c == n;
  if (!ok) {
    std::size_t want = counts.back();
    for (const std::size_t c : counts) {
      if (c > n) {
        want = c;
        break;
      }
    }
    std::string missing;
    for (std::size_t i = n; i < want; ++i) {
      if (!missing.empty()) missing += ',';
      missing.append(columns[i]);
    }
    fail("header: missing column" + std::string(want - n > 1 ? "s '" : " '") + missing + "'" +
         both);
  }
  header_ = std::move(found);
  return n;
}

bool CsvReader::next_row() {
  std::string_view line;
  while (next_line(line)) {
    if (trim(line).empty()) {
      if (pending_blank_ == 0) pending_blank_ = line_no_;
      continue;
    }
    if (pending_blank_ != 0) {
      const RowError e(name_, pending_blank_, "blank line", "empty line in the middle of the data");
      pending_blank_ = 0;
      if (log_ == nullptr) throw e;
      log_->reject(e);
    }
    split(line);
    if (field_count_ != header_.size()) {
      std::string msg = "expected " + std::to_string(header_.size()) + " fields (" +
                        printable(join(header_), 200) + "), found " + std::to_string(field_count_);
      if (delim_ == ',' && field_count_ > header_.size())
        msg += " (decimal commas? numbers need a decimal point)";
      const RowError e(name_, line_no_, "wrong field count", msg);
      if (log_ == nullptr) throw e;
      log_->reject(e, unterminated_);
      continue;
    }
    ++rows_;
    return true;
  }
  return false;
}

double CsvReader::number(std::size_t i) const {
  const std::string_view text = fields_[i];  // already trimmed by split()
  if (!text.empty()) {
    const char* first = text.data();
    const char* const last = first + text.size();
    if (*first == '+') ++first;
    double v = 0.0;
    if (decimal_comma_ && std::find(first, last, ',') != last) {
      std::string dotted(first, last);
      std::replace(dotted.begin(), dotted.end(), ',', '.');
      if (parse_finite(dotted.data(), dotted.data() + dotted.size(), v)) return v;
    } else if (parse_finite(first, last, v)) {
      return v;
    }
  }
  std::string reason, message;
  classify_bad_number(text, "column '" + header_[i] + "'", reason, message);
  fail_row(reason, message);
}

// ---- SampleReader ---------------------------------------------------------------------------

std::string fmt_seconds(double s) {
  std::string out;
  append_general(out, s, 6);
  return out + " s";
}

void time_order_error(const CsvReader& r, double t, double last_t) {
  char prev[64];
  char cur[64];
  const auto p = std::to_chars(prev, prev + sizeof prev, last_t);
  const auto c = std::to_chars(cur, cur + sizeof cur, t);
  const std::string times = "t = " + std::string(cur, c.ptr) + " after t = " + std::string(prev, p.ptr);
  if (t == last_t) r.fail_row("duplicated timestamp", "duplicated timestamp: " + times + " (the first is kept)");
  r.fail_row("time goes backwards", "time goes backwards: " + times);
}

SampleReader::SampleReader(CsvReader reader, SensorKind kind, InputSummary& summary, bool strict)
    : csv_(std::move(reader)),
      log_(summary, std::string(to_string(kind)), csv_.name(), strict),
      kind_(kind) {
  csv_.set_log(&log_);
  csv_.read_header({"t", "x", "y", "z"}, {4});
}

bool SampleReader::next(SensorSample& s) {
  double parsed[4];  // t, x, y, z of a row next_numbers() parsed
  for (;;) {
    const CsvReader::Row row = csv_.next_numbers(parsed);
    if (row == CsvReader::Row::end) break;
    const bool fast = row == CsvReader::Row::numbers;
    try {
      s.kind = kind_;
      s.t = fast ? parsed[0] : csv_.number(0);
      if (have_last_ && s.t < last_t_ - log_.summary().gap_s && !backwards_) {
        backwards_ = true;  // warned once per jump
        log_.summary().warnings.push_back(
            std::string(to_string(kind_)) + ": clock jumps back by " + fmt_seconds(last_t_ - s.t) +
            " at " + csv_.name() + ":" + std::to_string(csv_.line()) +
            " (t = " + fmt_seconds(s.t) + " after " + fmt_seconds(last_t_) +
            "): the rows until it passes the last good time are rejected");
      }
      check_time_order(csv_, s.t, last_t_, have_last_, /*allow_equal=*/false);
      // (Which bad field of a row is reported: the compiler's order of evaluating these
      // arguments, as it has always been.)
      s.v = fast ? Vec3(parsed[1], parsed[2], parsed[3])
                 : Vec3(csv_.number(1), csv_.number(2), csv_.number(3));
    } catch (const RowError& e) {
      log_.reject(e, csv_.unterminated());
      continue;
    }
    backwards_ = false;
    last_t_ = s.t;
    have_last_ = true;
    log_.used();
    return true;
  }
  return false;
}

}  // namespace walkcompass::io::detail
