#include "walkcompass/report/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

namespace walkcompass::report {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  const auto t = nice_ticks(0.3, 9.7, 6);
  ASSERT_GE(t.size(), 3u);
  EXPECT_LE(t.front(), 0.3);
  EXPECT_GE(t.back(), 9.7);
  const double step = t[1] - t[0];
  EXPECT_DOUBLE_EQ(step, 2.0);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-12);
}

TEST(NiceTicks, SmallAndNegativeRanges) {
  const auto t = nice_ticks(-0.93, 0.41, 5);
  EXPECT_LE(t.front(), -0.93);
  EXPECT_GE(t.back(), 0.41);
  bool zero = false;
  for (const double v : t) zero = zero || v == 0.0;
  EXPECT_TRUE(zero) << "0 is on the grid, exactly";
}

TEST(NiceTicks, DegenerateRanges) {
  const auto same = nice_ticks(5.0, 5.0);
  EXPECT_LE(same.front(), 4.5);
  EXPECT_GE(same.back(), 5.5);
  const auto bad = nice_ticks(NAN, 1.0);
  EXPECT_EQ(bad, (std::vector<double>{0.0, 1.0}));
}

TEST(XmlEscape, EscapesMarkup) {
  EXPECT_EQ(xml_escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
}

TEST(SvgPlot, HasTitleLabelsTicksLegendAndSeries) {
  Plot p;
  p.title = "Heading <over> time";
  p.x_label = "time (s)";
  p.y_label = "heading (deg)";
  p.y_min = 0;
  p.y_max = 360;
  p.y_ticks = {0, 90, 180, 270, 360};
  p.x_ticks = {0, 1, 2};
  Series a{"estimate", "#123456", Series::Style::line, false, false, 1.5, {0, 1, 2}, {10, 20, 30}};
  Series b{"compass", "red", Series::Style::points, false, false, 2.0, {0, 1, 2}, {15, 25, 35}};
  const std::string svg = svg_plot(p, {a, b});
  EXPECT_EQ(count(svg, "<svg"), 1u);
  EXPECT_EQ(count(svg, "</svg>"), 1u);
  EXPECT_NE(svg.find("Heading &lt;over&gt; time"), std::string::npos);
  EXPECT_NE(svg.find(">time (s)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">heading (deg)</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"tick\""), 5u + 3u) << "every tick given, with its value";
  for (const char* v : {">0<", ">90<", ">180<", ">270<", ">360<"})
    EXPECT_NE(svg.find(v), std::string::npos) << v;
  EXPECT_NE(svg.find(">estimate</text>"), std::string::npos);
  EXPECT_NE(svg.find(">compass</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "<circle"), 3u + 1u) << "three points and the legend's marker";
  EXPECT_EQ(count(svg, "<path class=\"series\""), 1u);
}

TEST(SvgPlot, TitleAndLegendAreAboveThePlotArea) {
  Plot p;
  p.title = "t";
  Series a;
  a.label = "a";
  a.x = {0, 1};
  a.y = {0, 1};
  const std::string svg = svg_plot(p, {a});
  // The y attribute of the first element matching `prefix`.
  auto y_of = [&](const std::string& prefix) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(svg, m, std::regex(prefix + " x=\"[0-9.]+\" y=\"([0-9.]+)\"")))
        << prefix;
    return m.empty() ? -1.0 : std::stod(m[1]);
  };
  const double area_top = y_of("<clipPath id=\"plot-area\"><rect");
  EXPECT_LT(y_of("class=\"legend\""), area_top);
  const double title = y_of("class=\"title\"");
  EXPECT_GT(title, 12.0) << "the title's baseline leaves room for its 15 px font";
  EXPECT_LT(title, area_top);
}

TEST(SvgPlot, ALongTitleIsSetSmallerNotClipped) {
  Plot p;
  p.width = 400;
  p.title = "short";
  EXPECT_NE(svg_plot(p, {}).find("font-size=\"15.0\" font-weight=\"bold\""), std::string::npos);
  p.title = std::string(70, 'w');
  const std::string svg = svg_plot(p, {});
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("font-size=\"([0-9.]+)\" font-weight=\"bold\"")));
  const double size = std::stod(m[1]);
  EXPECT_LT(size, 15.0);
  EXPECT_LE(size * 0.62 * 70, 400 - 16 + 0.5) << "the estimated title width fits the figure";
}

TEST(SvgPlot, LinesBreakAtGapsAndAtWraps) {
  Plot p;
  Series s;
  s.x = {0, 1, 2, 3, 4, 5};
  s.y = {350, 355, 5, 10, NAN, 20};
  s.break_on_wrap = true;
  const std::string wrapped = svg_plot(p, {s});
  // Three pieces: 350..355, 5..10, 20 (the NaN breaks it).
  EXPECT_EQ(count(wrapped, "M"), 3u);
  s.break_on_wrap = false;
  const std::string plain = svg_plot(p, {s});
  EXPECT_EQ(count(plain, "M"), 2u);
}

TEST(SvgPlot, ShadedSpansAndTheirLegend) {
  Plot p;
  p.shaded = {{1.0, 2.0}, {3.0, 3.5}};
  p.shaded_label = "flagged";
  Series s;
  s.x = {0, 4};
  s.y = {0, 1};
  const std::string svg = svg_plot(p, {s});
  EXPECT_EQ(count(svg, "class=\"shade\""), 2u);
  EXPECT_NE(svg.find(">flagged</text>"), std::string::npos);
}

TEST(SvgPlot, EqualAspectGivesOneScale) {
  Plot p;
  p.equal_aspect = true;
  p.width = 400;
  p.height = 300;
  Series s;
  s.x = {0, 100};
  s.y = {0, 10};
  const std::string svg = svg_plot(p, {s});
  // The path's two points: 100 m across and 10 m up must have the same px per metre.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      svg, m, std::regex("d=\"M([0-9.]+),([0-9.]+)L([0-9.]+),([0-9.]+)\"")));
  const double dx = std::stod(m[3]) - std::stod(m[1]);
  const double dy = std::stod(m[2]) - std::stod(m[4]);
  EXPECT_NEAR(dy / dx, 0.1, 0.005);
}

}  // namespace
}  // namespace walkcompass::report
