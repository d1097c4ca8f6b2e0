/// @file test_svg_bar_chart.cpp
/// The report's grouped horizontal bar charts (svg_bar_chart.hpp): one bar per value with the
/// geometry of the value axis, whiskers with caps or, beyond the axis, arrows; escaped labels; no
/// bar for a non-finite value; the axis covers the data within its clip range; and a page
/// without its biomarker card.

#include "core/report/svg_bar_chart.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <regex>
#include <string>
#include <vector>

namespace {

using namespace heartemu::report;

std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + needle.size())) ++n;
  return n;
}

/// The value of attribute `name` of every `<rect class="bar" ...>`, in order.
std::vector<double> bar_attribute(const std::string& svg, const std::string& name) {
  std::vector<double> v;
  const std::regex bar("<rect class=\"bar\"[^>]*>");
  const std::regex attribute(" " + name + "=\"([-0-9.e]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bar); it != std::sregex_iterator(); ++it) {
    std::smatch m;
    const std::string tag = it->str();
    if (std::regex_search(tag, m, attribute)) v.push_back(std::stod(m[1]));
  }
  return v;
}

BarChart two_by_three() {
  BarChart c;
  c.title = "ESV_LV";
  c.value_label = "Sobol index";
  c.categories = {"Kd0", "a<b", "Koff"};
  c.series = {{"S1", {0.5, 0.25, 1.0}, {0.4, 0.2, 0.9}, {0.6, 0.3, 1.0}}, {"ST", {0.5, 0.0, 0.75}, {}, {}}};
  return c;
}

}  // namespace

TEST(SvgBarChart, OneBarPerValueWithTheAxisGeometry) {
  const BarChartOptions o;
  const std::string svg = render_bar_chart_svg(two_by_three(), o);
  EXPECT_EQ(count(svg, "<rect class=\"bar\""), 6u);
  // Axis [0, 1] (the data lie inside the default [0, 1]); the frame spans label_width + 8 to width − 16.
  const double frame = (o.width - 16.0) - (o.label_width + 8.0);
  const std::vector<double> width = bar_attribute(svg, "width"), x = bar_attribute(svg, "x");
  ASSERT_EQ(width.size(), 6u);
  // Order: category-major (Kd0: S1, ST; a<b: S1, ST; Koff: S1, ST).
  const double expected[6] = {0.5, 0.5, 0.25, 0.0, 1.0, 0.75};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(width[i], expected[i] * frame, 0.01) << i;
    EXPECT_NEAR(x[i], o.label_width + 8.0, 0.01) << i;  // every bar starts at zero, the left edge
  }
  EXPECT_EQ(count(svg, "<g class=\"whisker\""), 3u);  // only S1 has intervals
  EXPECT_EQ(count(svg, "class=\"clipped\""), 0u);
  EXPECT_NE(svg.find(">a&lt;b</text>"), std::string::npos);
  EXPECT_EQ(svg.find("a<b"), std::string::npos);
  EXPECT_NE(svg.find(">Sobol index</text>"), std::string::npos);
}

TEST(SvgBarChart, NegativeValuesGrowLeftOfZeroAndIntervalsBeyondTheClipAreArrows) {
  BarChart c = two_by_three();
  c.series[0].values[0] = -0.5;
  c.series[0].low[0] = -7.0;   // beyond clip_low = −1
  c.series[0].high[2] = 40.0;  // beyond clip_high = 2
  c.series[1].values[1] = std::numeric_limits<double>::quiet_NaN();
  const AxisTicks axis = bar_chart_axis(c);
  EXPECT_DOUBLE_EQ(axis.low, -1.0);
  EXPECT_DOUBLE_EQ(axis.high, 2.0);
  const BarChartOptions o;
  const std::string svg = render_bar_chart_svg(c, o);
  EXPECT_EQ(count(svg, "<rect class=\"bar\""), 5u);  // none for the NaN
  EXPECT_EQ(count(svg, "class=\"clipped\""), 2u);
  EXPECT_EQ(count(svg, "class=\"zero\""), 1u);
  const double left = o.label_width + 8.0, frame = (o.width - 16.0) - left, zero = left + frame / 3.0;
  const std::vector<double> width = bar_attribute(svg, "width"), x = bar_attribute(svg, "x");
  EXPECT_NEAR(x[0] + width[0], zero, 0.01);         // −0.5 ends at zero
  EXPECT_NEAR(width[0], 0.5 * frame / 3.0, 0.01);
  EXPECT_NEAR(x[1], zero, 0.01);                    // 0.5 starts there
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(SvgBarChart, APageWithoutItsBiomarkerCard) {
  ReportPage page;
  page.title = "Sobol";
  Section s{"Sobol indices", "", {}, {two_by_three()}};
  page.sections.push_back(s);
  EXPECT_NE(render_html(page).find("id=\"biomarkers\""), std::string::npos);
  page.biomarker_card = false;
  const std::string html = render_html(page);
  EXPECT_EQ(html.find("id=\"biomarkers\""), std::string::npos);
  EXPECT_EQ(count(html, "<rect class=\"bar\""), 6u);
}
