// walkcompass — a small SVG plot writer for the figures of `walkcompass report` and `hwa`: line
// and point series over linear axes with ticks, axis labels (with their units), a title and a
// legend, shaded x spans. Self-contained SVG text (no scripts, no external resources), so that a
// page embedding it needs no network (docs/report.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace walkcompass::report {

/// One data series. Points with a non-finite x or y are not drawn and break a line.
struct Series {
  enum class Style { line, points };
  std::string label;            ///< legend text; empty: not in the legend
  std::string color = "#1f77b4";  ///< any CSS colour
  Style style = Style::line;
  bool dashed = false;
  /// Angles in degrees on a [0, 360) axis: a line is broken where consecutive y differ by more
  /// than 180 (a wrap through north), instead of crossing the plot.
  bool break_on_wrap = false;
  double width = 1.5;  ///< px, line width or point radius
  std::vector<double> x, y;
};

/// An x interval drawn as a shaded band behind the series (e.g. flagged steps).
struct Span {
  double x0 = 0.0, x1 = 0.0;
};

struct Plot {
  std::string id = "plot";  ///< prefix of the element ids (clip path): unique on a page
  std::string title;
  std::string x_label;  ///< with the unit, e.g. "time (s)"
  std::string y_label;
  double width = 760.0, height = 300.0;  ///< px, the whole figure
  /// Axis ranges; empty: the data's range (with a 3% margin), widened to nice tick values.
  std::optional<double> x_min, x_max, y_min, y_max;
  /// Explicit tick positions; empty: about 6 "nice" ticks (1, 2 or 5 times a power of ten).
  std::vector<double> x_ticks, y_ticks;
  /// Same scale on both axes (a track in metres): the data range of the shorter axis is widened.
  bool equal_aspect = false;
  std::vector<Span> shaded;
  std::string shaded_label;  ///< legend text of the shaded spans (none when empty)
  std::string shaded_color = "#f4c2c2";
};

/// About `target` tick values covering [lo, hi]: multiples of 1, 2 or 5 times a power of ten,
/// the first <= lo and the last >= hi. lo == hi gives a unit-wide range around it; non-finite
/// bounds give {0, 1}.
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// `text` with &, <, >, " and ' as XML entities.
[[nodiscard]] std::string xml_escape(std::string_view text);

/// The figure as one <svg> element (width x height px; viewBox set, so it scales): frame, grid
/// and ticks with their values, axis labels, the title above the plot, a legend row under the
/// title (never overlapping the data area), the shaded spans, then the series clipped to the
/// plot area. The element has role="img" and an aria-label (the title) and a class "plot".
[[nodiscard]] std::string svg_plot(const Plot& plot, const std::vector<Series>& series);

}  // namespace walkcompass::report
