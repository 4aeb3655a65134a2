// walkcompass — counts of what the readers read, used and rejected.
#include "walkcompass/io/input_summary.hpp"

#include <algorithm>
#include <ostream>

namespace walkcompass::io {

StreamSummary& InputSummary::stream(std::string_view name, std::string_view file) {
  for (auto& s : streams)
    if (s.name == name) {
      if (s.file.empty()) s.file = std::string(file);
      return s;
    }
  StreamSummary s;
  s.name = std::string(name);
  s.file = std::string(file);
  streams.push_back(std::move(s));
  return streams.back();
}

const StreamSummary* InputSummary::find(std::string_view name) const {
  for (const auto& s : streams)
    if (s.name == name) return &s;
  return nullptr;
}

void InputSummary::reject(std::string_view name, std::string_view reason, std::size_t line,
                          std::string_view message) {
  StreamSummary& s = stream(name);
  ++s.read;
  ++s.rejected;
  auto it = std::find_if(s.reasons.begin(), s.reasons.end(),
                         [&](const RejectReason& r) { return r.reason == reason; });
  if (it == s.reasons.end()) {
    s.reasons.push_back({std::string(reason), 0, {}, std::string(message)});
    it = std::prev(s.reasons.end());
  }
  ++it->count;
  if (it->lines.size() < kRejectLinesKept) it->lines.push_back(line);
}

void InputSummary::add_counts(const InputSummary& other) {
  for (const auto& o : other.streams) {
    StreamSummary& t = stream(o.name);
    t.read += o.read;
    t.used += o.used;
    t.rejected += o.rejected;
    for (const auto& r : o.reasons) {
      auto it = std::find_if(t.reasons.begin(), t.reasons.end(),
                             [&](const RejectReason& x) { return x.reason == r.reason; });
      if (it == t.reasons.end()) {
        t.reasons.push_back({r.reason, 0, {}, r.example});
        it = std::prev(t.reasons.end());
      }
      it->count += r.count;
    }
  }
}

std::size_t InputSummary::rejected() const {
  std::size_t n = 0;
  for (const auto& s : streams) n += s.rejected;
  return n;
}

void InputSummary::clear() {
  const double gap = gap_s;
  *this = InputSummary{};
  gap_s = gap;
}

void print_summary(std::ostream& out, const InputSummary& summary, std::string_view prefix) {
  for (const auto& s : summary.streams) {
    if (s.read == 0) continue;  // absent, or an empty stream of a multi-sensor log
    out << prefix << s.name << ": read " << s.read << ", used " << s.used << ", rejected "
        << s.rejected;
    if (s.rejected > 0 && !s.file.empty()) out << " (" << s.file << ')';
    out << '\n';
    for (const auto& r : s.reasons) {
      out << prefix << "  " << r.count << " x " << r.reason;
      if (!r.lines.empty()) {
        out << ", line" << (r.lines.size() > 1 ? "s" : "");
        for (std::size_t i = 0; i < r.lines.size(); ++i) out << (i == 0 ? " " : ", ") << r.lines[i];
        if (r.count > r.lines.size()) out << ", ...";
      }
      out << ": " << r.example << '\n';
    }
  }
  // Bounded output: the first kWarningsShown warnings, then their count.
  const std::size_t shown = std::min(summary.warnings.size(), kWarningsShown);
  for (std::size_t i = 0; i < shown; ++i) out << prefix << "warning: " << summary.warnings[i] << '\n';
  if (summary.warnings.size() > shown)
    out << prefix << "warning: " << summary.warnings.size() - shown
        << " more warning(s) (not listed)\n";
}

}  // namespace walkcompass::io
