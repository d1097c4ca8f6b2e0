#include "core/report/svg_bar_chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <locale>
#include <sstream>
#include <tuple>

namespace heartemu::report {

namespace {

std::string coord(double v) { return svg_coordinate(v); }

void write_text(std::ostringstream& out, double x, double y, const std::string& text, const std::string& attributes) {
  write_svg_text(out, x, y, text, attributes);
}

double value_at(const std::vector<double>& v, std::size_t i) {
  return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
}

/// The chart's layout: the frame and the value-to-x map.
struct Layout {
  double left = 0, right = 0, top = 0, bottom = 0, height = 0, row = 0, legend_y = 0;
  AxisTicks axis;
  double px(double v) const {
    const double c = std::clamp(v, axis.low, axis.high);
    return left + (c - axis.low) / (axis.high - axis.low) * (right - left);
  }
};

Layout layout(const BarChart& chart, const BarChartOptions& o) {
  Layout l;
  const double font = o.font_size;
  const std::size_t series = std::max<std::size_t>(1, chart.series.size());
  l.axis = bar_chart_axis(chart);
  l.left = o.label_width + 8.0;
  l.right = o.width - 16.0;
  l.legend_y = (chart.title.empty() ? 0.5 : 2.0) * font + 0.9 * font;
  l.top = l.legend_y + 0.9 * font;
  l.row = static_cast<double>(series) * o.bar_height + o.group_gap;
  l.bottom = l.top + o.group_gap + static_cast<double>(std::max<std::size_t>(1, chart.categories.size())) * l.row;
  l.height = l.bottom + (chart.value_label.empty() ? 1.8 : 3.2) * font + 4.0;
  return l;
}

void write_legend(std::ostringstream& out, const BarChart& chart, const Layout& l, double font) {
  const auto& colours = palette();
  out << "<g class=\"legend\" font-size=\"" << coord(0.92 * font) << "\" fill=\"#1d2430\">\n";
  double x = l.left;
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    out << "<rect x=\"" << coord(x) << "\" y=\"" << coord(l.legend_y - 0.75 * font) << "\" width=\"12\" height=\""
        << coord(0.8 * font) << "\" fill=\"" << colours[s % colours.size()] << "\"/>\n";
    write_text(out, x + 17.0, l.legend_y, chart.series[s].label, "");
    x += 17.0 + 0.56 * font * static_cast<double>(chart.series[s].label.size()) + 18.0;
  }
  if (std::any_of(chart.series.begin(), chart.series.end(), [](const BarSeries& s) { return !s.low.empty(); })) {
    const double mid = l.legend_y - 0.35 * font;
    out << "<line x1=\"" << coord(x) << "\" y1=\"" << coord(mid) << "\" x2=\"" << coord(x + 14.0) << "\" y2=\""
        << coord(mid) << "\" stroke=\"#1d2430\" stroke-width=\"1.4\"/>\n";
    write_text(out, x + 19.0, l.legend_y, "interval", "");
  }
  out << "</g>\n";
}

/// An arrow head at x pointing outwards (direction ±1): an interval cut at the frame.
void write_arrow(std::ostringstream& out, double x, double y, double direction) {
  out << "<path class=\"clipped\" d=\"M" << coord(x) << " " << coord(y) << "L" << coord(x - 6.0 * direction) << " "
      << coord(y - 3.5) << "L" << coord(x - 6.0 * direction) << " " << coord(y + 3.5) << "Z\" fill=\"#1d2430\"/>\n";
}

void write_whisker(std::ostringstream& out, double lo, double hi, double y, const Layout& l) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return;
  if (lo > hi) std::swap(lo, hi);
  const double x0 = l.px(lo), x1 = l.px(hi);
  out << "<g class=\"whisker\" stroke=\"#1d2430\" stroke-width=\"1.4\">\n<line x1=\"" << coord(x0) << "\" y1=\""
      << coord(y) << "\" x2=\"" << coord(x1) << "\" y2=\"" << coord(y) << "\"/>\n";
  for (const auto& [v, x, direction] : {std::tuple{lo, x0, -1.0}, std::tuple{hi, x1, 1.0}}) {
    const bool cut = direction < 0 ? v < l.axis.low : v > l.axis.high;
    if (cut) {
      write_arrow(out, x, y, direction);
    } else {
      out << "<line x1=\"" << coord(x) << "\" y1=\"" << coord(y - 3.5) << "\" x2=\"" << coord(x) << "\" y2=\""
          << coord(y + 3.5) << "\"/>\n";
    }
  }
  out << "</g>\n";
}

}  // namespace

AxisTicks bar_chart_axis(const BarChart& chart) {
  double lo = chart.axis_low, hi = chart.axis_high;
  auto cover = [&](double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, std::max(v, chart.clip_low));
    hi = std::max(hi, std::min(v, chart.clip_high));
  };
  for (const BarSeries& s : chart.series) {
    for (double v : s.values) cover(v);
    for (double v : s.low) cover(v);
    for (double v : s.high) cover(v);
  }
  return nice_ticks(lo, hi, 6);
}

std::string render_bar_chart_svg(const BarChart& chart, const BarChartOptions& o) {
  const double font = o.font_size;
  const Layout l = layout(chart, o);
  const auto& colours = palette();
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "<svg class=\"plot bar-chart\" viewBox=\"0 0 " << coord(o.width) << " " << coord(l.height)
      << "\" role=\"img\" aria-label=\"" << escape_html(chart.title) << "\" font-family=\"system-ui, -apple-system, "
      << "'Segoe UI', Roboto, 'Helvetica Neue', Arial, sans-serif\" font-size=\"" << coord(font) << "\">\n";
  if (!chart.title.empty()) {
    out << "<title>" << escape_html(chart.title) << "</title>\n";
    write_text(out, 0.5 * o.width, 1.45 * font, chart.title,
               "class=\"plot-title\" text-anchor=\"middle\" font-weight=\"600\" font-size=\"" + coord(1.08 * font) +
                   "\" fill=\"#1d2430\"");
  }
  write_legend(out, chart, l, font);
  out << "<rect x=\"" << coord(l.left) << "\" y=\"" << coord(l.top) << "\" width=\"" << coord(l.right - l.left)
      << "\" height=\"" << coord(l.bottom - l.top) << "\" fill=\"#ffffff\" stroke=\"#4a4f57\" stroke-width=\"1\"/>\n";
  out << "<g class=\"grid\" stroke=\"#e3e6ea\" stroke-width=\"1\">\n";
  for (double v : l.axis.values) {
    out << "<line x1=\"" << coord(l.px(v)) << "\" y1=\"" << coord(l.top) << "\" x2=\"" << coord(l.px(v)) << "\" y2=\""
        << coord(l.bottom) << "\"/>\n";
  }
  out << "</g>\n<g class=\"tick-labels\" fill=\"#3a3f47\" font-size=\"" << coord(0.92 * font) << "\">\n";
  for (double v : l.axis.values) {
    write_text(out, l.px(v), l.bottom + 6.0 + 0.95 * font, format_tick(v, l.axis.step), "text-anchor=\"middle\"");
  }
  out << "</g>\n";
  if (l.axis.low < 0.0 && l.axis.high > 0.0) {
    out << "<line class=\"zero\" x1=\"" << coord(l.px(0.0)) << "\" y1=\"" << coord(l.top) << "\" x2=\""
        << coord(l.px(0.0)) << "\" y2=\"" << coord(l.bottom) << "\" stroke=\"#4a4f57\" stroke-width=\"1\"/>\n";
  }
  out << "<g class=\"categories\" fill=\"#1d2430\" font-size=\"" << coord(0.92 * font) << "\">\n";
  for (std::size_t c = 0; c < chart.categories.size(); ++c) {
    const double mid = l.top + o.group_gap + static_cast<double>(c) * l.row + 0.5 * (l.row - o.group_gap);
    write_text(out, l.left - 8.0, mid + 0.33 * font, chart.categories[c], "text-anchor=\"end\"");
  }
  out << "</g>\n<g class=\"bars\">\n";
  for (std::size_t c = 0; c < chart.categories.size(); ++c) {
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const double v = value_at(chart.series[s].values, c);
      const double y = l.top + o.group_gap + static_cast<double>(c) * l.row + static_cast<double>(s) * o.bar_height;
      if (std::isfinite(v)) {
        const double x0 = l.px(0.0), x1 = l.px(v);
        out << "<rect class=\"bar\" data-series=\"" << escape_html(chart.series[s].label) << "\" data-category=\""
            << escape_html(chart.categories[c]) << "\" data-value=\"" << format_significant(v, 4) << "\" x=\""
            << coord(std::min(x0, x1)) << "\" y=\"" << coord(y) << "\" width=\"" << coord(std::abs(x1 - x0))
            << "\" height=\"" << coord(o.bar_height - 1.5) << "\" fill=\"" << colours[s % colours.size()] << "\"/>\n";
      }
      write_whisker(out, value_at(chart.series[s].low, c), value_at(chart.series[s].high, c),
                    y + 0.5 * (o.bar_height - 1.5), l);
    }
  }
  out << "</g>\n";
  if (!chart.value_label.empty()) {
    write_text(out, 0.5 * (l.left + l.right), l.height - 0.6 * font - 2.0, chart.value_label,
               "class=\"axis-label\" text-anchor=\"middle\" fill=\"#1d2430\"");
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace heartemu::report
