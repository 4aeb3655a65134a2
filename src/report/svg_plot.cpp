#include "walkcompass/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>

namespace walkcompass::report {
namespace {

// Layout, px: room for the tick values and the rotated y label on the left, the tick values
// and the x label below, the title and the legend above.
constexpr double kLeft = 72.0, kRight = 18.0, kBottom = 50.0;
constexpr double kTitleY = 22.0, kLegendTop = 34.0, kLegendRow = 18.0;
constexpr double kCharWidth = 6.6;  // px per character at the 12 px legend font (estimate)
constexpr double kBoldCharEm = 0.62;  // width of a bold sans-serif character, em (estimate)

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.front() == '-' && std::strtod(s.c_str(), nullptr) == 0.0) s.erase(0, 1);  // no "-0"
  return s;
}

std::string px(double v) { return fmt(v, 1); }

// Decimals that show every tick distinctly.
int tick_decimals(const std::vector<double>& ticks) {
  for (int d = 0; d < 6; ++d) {
    bool ok = true;
    for (const double t : ticks)
      if (std::abs(std::round(t * std::pow(10.0, d)) - t * std::pow(10.0, d)) > 1e-6) ok = false;
    if (ok) return d;
  }
  return 6;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return !(lo <= hi); }
};

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) {
    lo -= 0.5;
    hi += 0.5;
  }
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::floor(lo / step + 1e-9) * step;
  std::vector<double> out;
  for (double v = first;; v += step) {
    // Snap to the step grid so that 0.1 + 0.2 prints as 0.3.
    const double snapped = std::round(v / step) * step;
    out.push_back(std::abs(snapped) < step * 1e-9 ? 0.0 : snapped);
    if (snapped >= hi - step * 1e-9 || out.size() > 1000) break;
  }
  return out;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// Legend entries, laid out in rows under the title.
struct Legend {
  struct Entry {
    std::string label, color;
    bool dashed = false, points = false, band = false;
  };
  std::vector<Entry> entries;
  std::vector<std::pair<double, int>> pos;  // px x offset, row
  int rows = 0;
};

Legend layout_legend(const Plot& plot, const std::vector<Series>& series) {
  Legend l;
  if (!plot.shaded_label.empty() && !plot.shaded.empty())
    l.entries.push_back({plot.shaded_label, plot.shaded_color, false, false, true});
  for (const auto& s : series)
    if (!s.label.empty())
      l.entries.push_back({s.label, s.color, s.dashed, s.style == Series::Style::points, false});
  const double avail = plot.width - kLeft - kRight;
  double x = 0.0;
  int row = 0;
  for (const auto& e : l.entries) {
    const double w = 28.0 + kCharWidth * static_cast<double>(e.label.size()) + 16.0;
    if (x > 0.0 && x + w > avail) {
      x = 0.0;
      ++row;
    }
    l.pos.emplace_back(x, row);
    x += w;
  }
  l.rows = l.entries.empty() ? 0 : row + 1;
  return l;
}

// The plot area (px) and the data ranges and ticks it shows.
struct Frame {
  double x0 = 0.0, y0 = 0.0, plot_w = 0.0, plot_h = 0.0;  // px
  Range xr, yr;
  std::vector<double> xt, yt;
  [[nodiscard]] double sx(double v) const { return x0 + (v - xr.lo) / (xr.hi - xr.lo) * plot_w; }
  [[nodiscard]] double sy(double v) const {
    return y0 + plot_h - (v - yr.lo) / (yr.hi - yr.lo) * plot_h;
  }
};

// The data's ranges (finite points and shaded spans), with the plot's fixed limits.
void data_ranges(const Plot& plot, const std::vector<Series>& series, Range& xr, Range& yr) {
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xr.add(s.x[i]);
      yr.add(s.y[i]);
    }
  }
  for (const auto& sp : plot.shaded) {
    xr.add(sp.x0);
    xr.add(sp.x1);
  }
  if (xr.empty()) xr = {0.0, 1.0};
  if (yr.empty()) yr = {0.0, 1.0};
  if (plot.x_min) xr.lo = *plot.x_min;
  if (plot.x_max) xr.hi = *plot.x_max;
  if (plot.y_min) yr.lo = *plot.y_min;
  if (plot.y_max) yr.hi = *plot.y_max;
  if (xr.hi - xr.lo < 1e-12) { xr.lo -= 0.5; xr.hi += 0.5; }
  if (yr.hi - yr.lo < 1e-12) { yr.lo -= 0.5; yr.hi += 0.5; }
}

// Equal aspect: a margin, then the shorter side widened so that one unit is as long on both
// axes; ticks inside the ranges.
void equal_aspect_axes(Frame& f) {
  Range& xr = f.xr;
  Range& yr = f.yr;
  const double mx = 0.04 * (xr.hi - xr.lo), my = 0.04 * (yr.hi - yr.lo);
  xr.lo -= mx; xr.hi += mx; yr.lo -= my; yr.hi += my;
  const double sx = f.plot_w / (xr.hi - xr.lo), sy = f.plot_h / (yr.hi - yr.lo);
  if (sx > sy) {
    const double half = 0.5 * f.plot_w / sy, c = 0.5 * (xr.lo + xr.hi);
    xr = {c - half, c + half};
  } else {
    const double half = 0.5 * f.plot_h / sx, c = 0.5 * (yr.lo + yr.hi);
    yr = {c - half, c + half};
  }
  auto inside = [](std::vector<double> t, const Range& r) {
    std::erase_if(t, [&](double v) { return v < r.lo - 1e-9 || v > r.hi + 1e-9; });
    return t;
  };
  if (f.xt.empty()) f.xt = inside(nice_ticks(xr.lo, xr.hi, 8), xr);
  if (f.yt.empty()) f.yt = inside(nice_ticks(yr.lo, yr.hi, 6), yr);
}

// Without given ticks: a 3% margin (which does not carry a range that starts at or above 0
// below 0), widened to the nice ticks where the limit is not fixed.
void widen_to_ticks(Range& r, std::vector<double>& t, bool fixed_lo, bool fixed_hi, int n) {
  if (!t.empty()) return;
  const double m = 0.03 * (r.hi - r.lo);
  const double lo = r.lo >= 0.0 ? std::max(0.0, r.lo - m) : r.lo - m;
  t = nice_ticks(fixed_lo ? r.lo : lo, fixed_hi ? r.hi : r.hi + m, n);
  if (!fixed_lo) r.lo = std::min(r.lo, t.front());
  if (!fixed_hi) r.hi = std::max(r.hi, t.back());
  std::erase_if(t, [&](double v) { return v < r.lo - 1e-9 || v > r.hi + 1e-9; });
}

Frame frame_of(const Plot& plot, const std::vector<Series>& series, int legend_rows) {
  Frame f;
  const double top = kLegendTop + kLegendRow * legend_rows + 8.0;
  f.plot_w = std::max(10.0, plot.width - kLeft - kRight);
  f.plot_h = std::max(10.0, plot.height - top - kBottom);
  data_ranges(plot, series, f.xr, f.yr);
  f.xt = plot.x_ticks;
  f.yt = plot.y_ticks;
  if (plot.equal_aspect) {
    equal_aspect_axes(f);
  } else {
    widen_to_ticks(f.xr, f.xt, plot.x_min.has_value(), plot.x_max.has_value(), 8);
    widen_to_ticks(f.yr, f.yt, plot.y_min.has_value(), plot.y_max.has_value(), 6);
  }
  f.x0 = kLeft;
  f.y0 = top;
  return f;
}

// The <svg> element's start, its title, the clip path and the background.
void write_head(std::ostream& o, const Plot& plot, const Frame& f, const std::string& clip) {
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" role=\"img\" width=\""
    << px(plot.width) << "\" height=\"" << px(plot.height) << "\" viewBox=\"0 0 "
    << px(plot.width) << ' ' << px(plot.height) << "\" aria-label=\"" << xml_escape(plot.title)
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<title>" << xml_escape(plot.title) << "</title>\n";
  o << "<defs><clipPath id=\"" << clip << "\"><rect x=\"" << px(f.x0) << "\" y=\"" << px(f.y0)
    << "\" width=\"" << px(f.plot_w) << "\" height=\"" << px(f.plot_h) << "\"/></clipPath></defs>\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // A title too long for the figure at 15 px is set smaller rather than clipped.
  const double title_px = std::clamp(
      (plot.width - 16.0) / (kBoldCharEm * std::max<double>(1.0, static_cast<double>(plot.title.size()))),
      8.0, 15.0);
  o << "<text class=\"title\" x=\"" << px(plot.width / 2) << "\" y=\"" << px(kTitleY)
    << "\" text-anchor=\"middle\" font-size=\"" << px(title_px) << "\" font-weight=\"bold\">"
    << xml_escape(plot.title) << "</text>\n";
}

// Shaded spans, grid, ticks, the frame and the axis labels.
void write_axes(std::ostream& o, const Plot& plot, const Frame& f) {
  const double x0 = f.x0, y0 = f.y0, plot_w = f.plot_w, plot_h = f.plot_h;
  for (const auto& sp : plot.shaded) {
    const double a = std::clamp(f.sx(std::min(sp.x0, sp.x1)), x0, x0 + plot_w);
    const double b = std::clamp(f.sx(std::max(sp.x0, sp.x1)), x0, x0 + plot_w);
    if (b - a <= 0.0) continue;
    o << "<rect class=\"shade\" x=\"" << px(a) << "\" y=\"" << px(y0) << "\" width=\""
      << px(std::max(b - a, 0.8)) << "\" height=\"" << px(plot_h) << "\" fill=\""
      << xml_escape(plot.shaded_color) << "\" fill-opacity=\"0.55\"/>\n";
  }
  const int xd = tick_decimals(f.xt), yd = tick_decimals(f.yt);
  for (const double t : f.xt) {
    const double X = f.sx(t);
    o << "<line x1=\"" << px(X) << "\" y1=\"" << px(y0) << "\" x2=\"" << px(X) << "\" y2=\""
      << px(y0 + plot_h) << "\" stroke=\"#e0e0e0\"/>";
    o << "<line x1=\"" << px(X) << "\" y1=\"" << px(y0 + plot_h) << "\" x2=\"" << px(X)
      << "\" y2=\"" << px(y0 + plot_h + 5) << "\" stroke=\"black\"/>";
    o << "<text class=\"tick\" x=\"" << px(X) << "\" y=\"" << px(y0 + plot_h + 18)
      << "\" text-anchor=\"middle\">" << fmt(t, xd) << "</text>\n";
  }
  for (const double t : f.yt) {
    const double Y = f.sy(t);
    o << "<line x1=\"" << px(x0) << "\" y1=\"" << px(Y) << "\" x2=\"" << px(x0 + plot_w)
      << "\" y2=\"" << px(Y) << "\" stroke=\"#e0e0e0\"/>";
    o << "<line x1=\"" << px(x0 - 5) << "\" y1=\"" << px(Y) << "\" x2=\"" << px(x0) << "\" y2=\""
      << px(Y) << "\" stroke=\"black\"/>";
    o << "<text class=\"tick\" x=\"" << px(x0 - 8) << "\" y=\"" << px(Y + 4)
      << "\" text-anchor=\"end\">" << fmt(t, yd) << "</text>\n";
  }
  o << "<rect x=\"" << px(x0) << "\" y=\"" << px(y0) << "\" width=\"" << px(plot_w)
    << "\" height=\"" << px(plot_h) << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text class=\"xlabel\" x=\"" << px(x0 + plot_w / 2) << "\" y=\""
    << px(y0 + plot_h + 40) << "\" text-anchor=\"middle\" font-size=\"13\">"
    << xml_escape(plot.x_label) << "</text>\n";
  o << "<text class=\"ylabel\" x=\"0\" y=\"0\" transform=\"translate(16," << px(y0 + plot_h / 2)
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">" << xml_escape(plot.y_label)
    << "</text>\n";
}

// The series (points or paths broken at non-finite points), clipped to the plot area.
void write_series(std::ostream& o, const std::vector<Series>& series, const Frame& f,
                  const std::string& clip) {
  o << "<g clip-path=\"url(#" << clip << ")\">\n";
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const std::string color = xml_escape(s.color);
    if (s.style == Series::Style::points) {
      o << "<g class=\"series\" fill=\"" << color << "\">";
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        o << "<circle cx=\"" << px(f.sx(s.x[i])) << "\" cy=\"" << px(f.sy(s.y[i])) << "\" r=\""
          << px(s.width) << "\"/>";
      }
      o << "</g>\n";
      continue;
    }
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen = false;
        continue;
      }
      if (pen && s.break_on_wrap && std::abs(s.y[i] - s.y[i - 1]) > 180.0) pen = false;
      d += (pen ? 'L' : 'M') + px(f.sx(s.x[i])) + ',' + px(f.sy(s.y[i]));
      pen = true;
    }
    if (d.empty()) continue;
    o << "<path class=\"series\" d=\"" << d << "\" fill=\"none\" stroke=\"" << color
      << "\" stroke-width=\"" << px(s.width) << "\" stroke-linejoin=\"round\""
      << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
  }
  o << "</g>\n";
}

void write_legend(std::ostream& o, const Legend& legend, double x0) {
  for (std::size_t i = 0; i < legend.entries.size(); ++i) {
    const auto& e = legend.entries[i];
    const double lx = x0 + legend.pos[i].first;
    const double ly = kLegendTop + kLegendRow * legend.pos[i].second + 9.0;
    const std::string color = xml_escape(e.color);
    if (e.band) {
      o << "<rect x=\"" << px(lx) << "\" y=\"" << px(ly - 6) << "\" width=\"22\" height=\"12\" "
        << "fill=\"" << color << "\"/>";
    } else if (e.points) {
      o << "<circle cx=\"" << px(lx + 11) << "\" cy=\"" << px(ly) << "\" r=\"3\" fill=\"" << color
        << "\"/>";
    } else {
      o << "<line x1=\"" << px(lx) << "\" y1=\"" << px(ly) << "\" x2=\"" << px(lx + 22)
        << "\" y2=\"" << px(ly) << "\" stroke=\"" << color << "\" stroke-width=\"2\""
        << (e.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>";
    }
    o << "<text class=\"legend\" x=\"" << px(lx + 28) << "\" y=\"" << px(ly + 4) << "\">"
      << xml_escape(e.label) << "</text>\n";
  }
}

}  // namespace

std::string svg_plot(const Plot& plot, const std::vector<Series>& series) {
  const Legend legend = layout_legend(plot, series);
  const Frame frame = frame_of(plot, series, legend.rows);
  std::ostringstream o;
  const std::string clip = xml_escape(plot.id) + "-area";
  write_head(o, plot, frame, clip);
  write_axes(o, plot, frame);
  write_series(o, series, frame, clip);
  write_legend(o, legend, frame.x0);
  o << "</svg>\n";
  return o.str();
}

}  // namespace walkcompass::report
