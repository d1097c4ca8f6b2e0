#pragma once
/// @file svg_plot.hpp
/// Inline-SVG line plots for the report page (architecture.md §7), written without any plotting
/// library: "nice" axis ticks (1-2-5 steps), locale-independent number formatting, decimation of
/// long series that keeps their extremes, HTML/XML escaping, and the renderer itself.
///
/// The SVG produced here carries no xmlns attribute and no external reference: it is meant to be
/// embedded in an HTML5 document, whose parser places it in the SVG namespace by itself.

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "core/report/html_report.hpp"

namespace heartemu::report {

/// The ticks of one axis: the axis runs from `low` to `high`, both multiples of `step`, and
/// `values` lists every tick from `low` to `high` inclusive.
struct AxisTicks {
  double low = 0.0;
  double high = 1.0;
  double step = 0.5;
  std::vector<double> values;
};

/// Ticks covering [lo, hi] with a step of 1, 2 or 5 times a power of ten, about `target_count`
/// intervals long. A zero-width range (a constant series) is padded so the axis keeps a height;
/// non-finite bounds give the axis [0, 1]. The bounds may come in either order.
AxisTicks nice_ticks(double lo, double hi, int target_count = 5);

/// Formats `value` with `significant` significant digits, in fixed notation for magnitudes in
/// [1e-4, 1e6) and scientific notation otherwise; never depends on the C or C++ locale.
/// Non-finite values give "n/a"; negative zero prints as "0".
std::string format_significant(double value, int significant = 3);

/// Formats `value` with exactly `decimals` digits after the point (locale-independent).
std::string format_fixed(double value, int decimals);

/// Formats a tick value so that ticks `step` apart are told apart and carry no spurious digits
/// (e.g. step 0.2 gives "0.4", step 20 gives "40"); very large or small steps use scientific form.
std::string format_tick(double value, double step);

/// Escapes `&`, `<`, `>`, `"` and `'` so the text is safe in HTML/XML content and attributes.
std::string escape_html(const std::string& text);

/// A coordinate in SVG user units, two decimals (a non-finite one, which only data beyond the
/// double range could produce, becomes 0 rather than breaking the path).
std::string svg_coordinate(double value);

/// `<text x y attributes>text</text>` (the text escaped), for the plots and the bar charts.
void write_svg_text(std::ostream& out, double x, double y, const std::string& text, const std::string& attributes);

/// One plotted point.
struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// The finite points of a curve (points with NaN or infinite x or y are skipped; a length
/// mismatch between x and y uses the shorter length).
std::vector<Point> finite_points(const Curve& curve);

/// Reduces `points` to at most about `max_points` points, in their original order, by splitting
/// them into consecutive buckets and keeping, in each bucket, the points with the smallest and
/// largest x and y. The first and last points are always kept; short series come back unchanged.
std::vector<Point> decimate(const std::vector<Point>& points, std::size_t max_points = 2000);

/// The colour-blind-safe palette (Okabe & Ito 2008, without yellow), as CSS hex colours.
const std::vector<std::string>& palette();

/// Size and style of a rendered plot, in SVG user units (the SVG scales to its container).
struct SvgOptions {
  double width = 640.0;
  double height = 420.0;
  double font_size = 13.0;
  std::size_t max_points_per_curve = 2000;
};

/// Renders `plot` as one `<svg>` element: frame, grid, ticks and tick labels, axis labels, title,
/// a legend when there is more than one curve, and one `<path class="curve">` per non-empty
/// curve (closed curves end with "Z", dashed curves carry a dash pattern). Curves with a single
/// finite point are drawn as a dot; a plot with no finite point at all says "no data".
std::string render_svg(const Plot& plot, const SvgOptions& options = {});

}  // namespace heartemu::report
