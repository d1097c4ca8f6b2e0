#pragma once
/// @file svg_bar_chart.hpp
/// Inline-SVG grouped horizontal bar charts for the report page (html_report.hpp's BarChart): one
/// row per category with its label at the left, one bar per series in the row (the palette's
/// colours in series order, as in the line plots), the interval of each bar as a black whisker
/// with end caps, a vertical line at zero, ticks of 1-2-5 steps along the value axis, and a legend
/// of the series. Written without a plotting library, like svg_plot.hpp.

#include <string>

#include "core/report/html_report.hpp"
#include "core/report/svg_plot.hpp"

namespace heartemu::report {

/// Geometry of a rendered chart, in SVG user units (the SVG scales to its container).
struct BarChartOptions {
  double width = 640.0;
  double font_size = 13.0;
  double bar_height = 11.0;   ///< one bar
  double group_gap = 9.0;     ///< between the rows of two categories
  double label_width = 150.0; ///< the category labels' column
};

/// The value axis of `chart`: its values and interval ends, widened to [axis_low, axis_high] and
/// cut to [clip_low, clip_high] (non-finite entries ignored), as nice ticks.
AxisTicks bar_chart_axis(const BarChart& chart);

/// Renders `chart` as one `<svg>` element. Each bar is a `<rect class="bar">` from zero to its
/// value (none for a non-finite value), each interval a `<g class="whisker">`; an interval end
/// beyond the axis is drawn at the frame with an arrow head (`class="clipped"`).
std::string render_bar_chart_svg(const BarChart& chart, const BarChartOptions& options = {});

}  // namespace heartemu::report
