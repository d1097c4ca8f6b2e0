/// @file svg_plot.cpp
/// Inline-SVG line plots for the report page; see svg_plot.hpp.

#include "core/report/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <locale>
#include <sstream>
#include <utility>

namespace heartemu::report {
namespace {

/// Removes a leading minus sign from a formatted zero ("-0", "-0.00", "-0.0e+00").
std::string strip_negative_zero(std::string text) {
  if (text.empty() || text.front() != '-') return text;
  const std::size_t e = text.find('e');
  const bool zero_mantissa =
      std::all_of(text.begin() + 1, e == std::string::npos ? text.end() : text.begin() + e,
                  [](char c) { return c == '0' || c == '.'; });
  if (zero_mantissa) text.erase(0, 1);
  return text;
}

/// std::to_chars with a format and precision, returned as a string (locale-independent).
std::string to_chars_string(double value, std::chars_format format, int precision) {
  std::array<char, 400> buffer{};
  const auto result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, format, precision);
  if (result.ec != std::errc()) return "n/a";
  return std::string(buffer.data(), result.ptr);
}

/// The decimal exponent of `value` after rounding to `significant` digits (e.g. 99.96 at 3
/// digits rounds to 1.00e+02, exponent 2).
int rounded_exponent(double value, int significant) {
  const std::string s = to_chars_string(value, std::chars_format::scientific, significant - 1);
  const std::size_t e = s.find('e');
  return e == std::string::npos ? 0 : std::atoi(s.c_str() + e + 1);
}

/// Scientific notation with a tidy exponent: "1.5e+07" becomes "1.5e7", "2.0e-05" "2.0e-5".
std::string tidy_scientific(const std::string& s) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e);
  std::string exponent = s.substr(e + 1);
  const bool negative = !exponent.empty() && exponent.front() == '-';
  if (!exponent.empty() && (exponent.front() == '+' || exponent.front() == '-')) exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

/// The number of Unicode code points in a UTF-8 string (for text-width estimates).
std::size_t utf8_length(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(
      text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

/// A rough width of `text` in SVG user units at `font_size` (sans-serif averages ~0.55 em).
double text_width(const std::string& text, double font_size) {
  return 0.6 * font_size * static_cast<double>(utf8_length(text));
}

std::string coord(double value) { return svg_coordinate(value); }

/// The smallest and largest finite values of one coordinate over all points of all curves.
struct Bounds {
  double x_min = std::numeric_limits<double>::infinity();
  double x_max = -std::numeric_limits<double>::infinity();
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -std::numeric_limits<double>::infinity();
  bool empty() const { return !(x_min <= x_max); }
};

Bounds bounds_of(const std::vector<std::vector<Point>>& curves) {
  Bounds b;
  for (const auto& curve : curves) {
    for (const Point& p : curve) {
      b.x_min = std::min(b.x_min, p.x);
      b.x_max = std::max(b.x_max, p.x);
      b.y_min = std::min(b.y_min, p.y);
      b.y_max = std::max(b.y_max, p.y);
    }
  }
  return b;
}

/// The plot area inside the SVG, and the data-to-pixel mapping.
struct Frame {
  double left = 0.0;
  double top = 0.0;
  double right = 0.0;
  double bottom = 0.0;
  AxisTicks x;
  AxisTicks y;
  double px(double v) const { return left + (v - x.low) / (x.high - x.low) * (right - left); }
  double py(double v) const { return bottom - (v - y.low) / (y.high - y.low) * (bottom - top); }
};

/// One legend entry placed in the band between the title and the plot area.
struct LegendItem {
  double x = 0.0;
  double y = 0.0;
  std::size_t curve = 0;
  std::string text;
};

constexpr double kSwatch = 26.0;      ///< legend line sample length
constexpr double kSwatchGap = 6.0;    ///< between sample and text
constexpr double kItemGap = 20.0;     ///< between legend entries
constexpr double kRightMargin = 18.0;
constexpr double kOuterPad = 10.0;

/// Lays out the legend in rows from `x0` to `x1`, starting at baseline `y0`; returns the items
/// and advances `y0` past the last row.
std::vector<LegendItem> layout_legend(const Plot& plot, const std::vector<std::vector<Point>>& pts,
                                      double x0, double x1, double& y0, double font) {
  std::vector<LegendItem> items;
  if (plot.curves.size() < 2) return items;
  const double row_height = 1.5 * font;
  double x = x0;
  double y = y0 + font;
  for (std::size_t i = 0; i < plot.curves.size(); ++i) {
    std::string text = plot.curves[i].label.empty() ? "curve " + std::to_string(i + 1)
                                                    : plot.curves[i].label;
    if (pts[i].empty()) text += " (no data)";
    const double width = kSwatch + kSwatchGap + text_width(text, font);
    if (x > x0 && x + width > x1) {
      x = x0;
      y += row_height;
    }
    items.push_back({x, y, i, text});
    x += width + kItemGap;
  }
  y0 = y + 0.6 * font;
  return items;
}

/// Picks x ticks whose labels fit side by side in `width` units.
AxisTicks fitting_x_ticks(double lo, double hi, double width, double font) {
  AxisTicks ticks;
  for (int target = 6; target >= 1; --target) {
    ticks = nice_ticks(lo, hi, target);
    double widest = 0.0;
    for (double v : ticks.values) widest = std::max(widest, text_width(format_tick(v, ticks.step), font));
    const double spacing = width / std::max<std::size_t>(1, ticks.values.size() - 1);
    if (widest + 0.8 * font <= spacing) break;
  }
  return ticks;
}

/// Builds the frame: margins from the title, legend, tick labels and axis labels.
Frame make_frame(const Plot& plot, const Bounds& b, const SvgOptions& o, double legend_bottom) {
  Frame f;
  const double font = o.font_size;
  f.top = legend_bottom + 0.4 * font;
  f.bottom = o.height - (0.6 * font + font + (plot.x_label.empty() ? 0.0 : 1.6 * font) + 6.0);
  const double height = f.bottom - f.top;
  const int y_target = std::clamp(static_cast<int>(height / (3.2 * font)), 2, 6);
  f.y = b.empty() ? nice_ticks(0.0, 1.0, y_target) : nice_ticks(b.y_min, b.y_max, y_target);
  double widest = 0.0;
  for (double v : f.y.values) widest = std::max(widest, text_width(format_tick(v, f.y.step), font));
  f.left = kOuterPad + (plot.y_label.empty() ? 0.0 : 1.6 * font) + widest + 10.0;
  f.right = o.width - kRightMargin;
  f.x = b.empty() ? nice_ticks(0.0, 1.0, 5) : fitting_x_ticks(b.x_min, b.x_max, f.right - f.left, font);
  return f;
}

void write_text(std::ostringstream& out, double x, double y, const std::string& text,
                const std::string& attributes) {
  write_svg_text(out, x, y, text, attributes);
}

void write_grid_and_ticks(std::ostringstream& out, const Frame& f, double font) {
  out << "<g class=\"grid\" stroke=\"#e3e6ea\" stroke-width=\"1\">\n";
  for (double v : f.x.values) {
    out << "<line x1=\"" << coord(f.px(v)) << "\" y1=\"" << coord(f.top) << "\" x2=\""
        << coord(f.px(v)) << "\" y2=\"" << coord(f.bottom) << "\"/>\n";
  }
  for (double v : f.y.values) {
    out << "<line x1=\"" << coord(f.left) << "\" y1=\"" << coord(f.py(v)) << "\" x2=\""
        << coord(f.right) << "\" y2=\"" << coord(f.py(v)) << "\"/>\n";
  }
  out << "</g>\n<g class=\"ticks\" stroke=\"#4a4f57\" stroke-width=\"1\">\n";
  for (double v : f.x.values) {
    out << "<line x1=\"" << coord(f.px(v)) << "\" y1=\"" << coord(f.bottom) << "\" x2=\""
        << coord(f.px(v)) << "\" y2=\"" << coord(f.bottom + 5.0) << "\"/>\n";
  }
  for (double v : f.y.values) {
    out << "<line x1=\"" << coord(f.left - 5.0) << "\" y1=\"" << coord(f.py(v)) << "\" x2=\""
        << coord(f.left) << "\" y2=\"" << coord(f.py(v)) << "\"/>\n";
  }
  out << "</g>\n<g class=\"tick-labels\" fill=\"#3a3f47\" font-size=\"" << coord(0.92 * font)
      << "\">\n";
  for (double v : f.x.values) {
    write_text(out, f.px(v), f.bottom + 6.0 + 0.95 * font, format_tick(v, f.x.step),
               "text-anchor=\"middle\"");
  }
  for (double v : f.y.values) {
    write_text(out, f.left - 8.0, f.py(v) + 0.33 * font, format_tick(v, f.y.step),
               "text-anchor=\"end\"");
  }
  out << "</g>\n";
}

void write_axis_labels(std::ostringstream& out, const Plot& plot, const Frame& f,
                       const SvgOptions& o) {
  const double font = o.font_size;
  if (!plot.x_label.empty()) {
    write_text(out, 0.5 * (f.left + f.right), o.height - 0.6 * font - 2.0, plot.x_label,
               "class=\"axis-label\" text-anchor=\"middle\" fill=\"#1d2430\"");
  }
  if (!plot.y_label.empty()) {
    const double x = kOuterPad + font;
    const double y = 0.5 * (f.top + f.bottom);
    write_text(out, x, y, plot.y_label,
               "class=\"axis-label\" text-anchor=\"middle\" fill=\"#1d2430\" transform=\"rotate(-90 " +
                   coord(x) + " " + coord(y) + ")\"");
  }
}

/// Stroke attributes shared by a curve and its legend sample.
std::string stroke_attributes(const Curve& curve, std::size_t index) {
  const auto& colours = palette();
  std::string attributes = "stroke=\"" + colours[index % colours.size()] +
                           "\" stroke-width=\"2.2\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (curve.dashed) attributes += " stroke-dasharray=\"7 5\"";
  return attributes;
}

void write_curve(std::ostringstream& out, const Curve& curve, const std::vector<Point>& pts,
                 std::size_t index, const Frame& f) {
  if (pts.empty()) return;
  const std::string label = escape_html(curve.label);
  if (pts.size() == 1) {
    out << "<circle class=\"curve point\" data-label=\"" << label << "\" cx=\""
        << coord(f.px(pts[0].x)) << "\" cy=\"" << coord(f.py(pts[0].y)) << "\" r=\"3.5\" fill=\""
        << palette()[index % palette().size()] << "\"/>\n";
    return;
  }
  out << "<path class=\"curve\" data-label=\"" << label << "\" fill=\"none\" "
      << stroke_attributes(curve, index) << " d=\"M";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out << (i == 1 ? "L" : (i == 0 ? "" : " ")) << coord(f.px(pts[i].x)) << " "
        << coord(f.py(pts[i].y));
  }
  if (curve.closed) out << "Z";
  out << "\"/>\n";
}

void write_legend(std::ostringstream& out, const Plot& plot, const std::vector<LegendItem>& items,
                  double font) {
  if (items.empty()) return;
  out << "<g class=\"legend\" font-size=\"" << coord(0.92 * font) << "\" fill=\"#1d2430\">\n";
  for (const LegendItem& item : items) {
    const double mid = item.y - 0.32 * font;
    out << "<line x1=\"" << coord(item.x) << "\" y1=\"" << coord(mid) << "\" x2=\""
        << coord(item.x + kSwatch) << "\" y2=\"" << coord(mid) << "\" "
        << stroke_attributes(plot.curves[item.curve], item.curve) << "/>\n";
    write_text(out, item.x + kSwatch + kSwatchGap, item.y, item.text, "");
  }
  out << "</g>\n";
}

}  // namespace

AxisTicks nice_ticks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (lo > hi) std::swap(lo, hi);
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= 1e-12 * magnitude || hi == lo) {
    const double pad = magnitude > 0.0 ? 0.1 * magnitude : 1.0;
    lo -= pad;
    hi += pad;
  }
  AxisTicks ticks;
  const double span = hi - lo;
  if (!std::isfinite(span)) {  // beyond double range: two ticks at the bounds
    ticks.low = lo;
    ticks.high = hi;
    ticks.step = 0.5 * hi - 0.5 * lo;
    ticks.values = {lo, hi};
    return ticks;
  }
  // Of the 1-2-5 steps around span/target, take the one whose axis has the number of intervals
  // closest to the target (the coarser one on a tie).
  const int target = std::max(1, target_count);
  const double power = std::pow(10.0, std::floor(std::log10(span / target)));
  double first = 0.0, last = 0.0;
  int best_miss = std::numeric_limits<int>::max();
  for (double nice : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    const double step = nice * power;
    const double f = std::floor(lo / step + 1e-9);
    const double l = std::ceil(hi / step - 1e-9);
    const int miss = std::abs(static_cast<int>(std::llround(l - f)) - target);
    if (miss <= best_miss) {
      best_miss = miss;
      ticks.step = step;
      first = f;
      last = l;
    }
  }
  ticks.low = first * ticks.step;
  ticks.high = last * ticks.step;
  const auto n = static_cast<long>(std::llround(last - first));
  for (long i = 0; i <= n; ++i) {
    double v = (first + static_cast<double>(i)) * ticks.step;
    if (std::abs(v) < 1e-9 * ticks.step) v = 0.0;
    ticks.values.push_back(v);
  }
  return ticks;
}

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  return strip_negative_zero(
      to_chars_string(value, std::chars_format::fixed, std::clamp(decimals, 0, 17)));
}

std::string format_significant(double value, int significant) {
  if (!std::isfinite(value)) return "n/a";
  significant = std::clamp(significant, 1, 17);
  if (value == 0.0) return "0";
  const int exponent = rounded_exponent(value, significant);
  if (exponent < -4 || exponent >= 6) {
    return strip_negative_zero(tidy_scientific(
        to_chars_string(value, std::chars_format::scientific, significant - 1)));
  }
  return format_fixed(value, std::max(0, significant - 1 - exponent));
}

std::string format_tick(double value, double step) {
  if (!std::isfinite(value)) return "n/a";
  if (!(step > 0.0) || !std::isfinite(step)) return format_significant(value, 3);
  if (value == 0.0) return "0";
  const int step_exponent = static_cast<int>(std::floor(std::log10(step) + 1e-6));
  if (step_exponent >= 6 || step_exponent < -4) {
    const int value_exponent = static_cast<int>(std::floor(std::log10(std::abs(value)) + 1e-9));
    const int digits = std::max(0, value_exponent - step_exponent);
    return strip_negative_zero(
        tidy_scientific(to_chars_string(value, std::chars_format::scientific, digits)));
  }
  return format_fixed(value, std::max(0, -step_exponent));
}

std::string svg_coordinate(double value) { return format_fixed(std::isfinite(value) ? value : 0.0, 2); }

void write_svg_text(std::ostream& out, double x, double y, const std::string& text, const std::string& attributes) {
  out << "<text x=\"" << svg_coordinate(x) << "\" y=\"" << svg_coordinate(y) << "\"" << (attributes.empty() ? "" : " ")
      << attributes << ">" << escape_html(text) << "</text>\n";
}

std::string escape_html(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<Point> finite_points(const Curve& curve) {
  const std::size_t n = std::min(curve.x.size(), curve.y.size());
  std::vector<Point> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(curve.x[i]) && std::isfinite(curve.y[i])) points.push_back({curve.x[i], curve.y[i]});
  }
  return points;
}

std::vector<Point> decimate(const std::vector<Point>& points, std::size_t max_points) {
  max_points = std::max<std::size_t>(max_points, 6);
  if (points.size() <= max_points) return points;
  const std::size_t interior = points.size() - 2;
  const std::size_t buckets = (max_points - 2) / 4;
  std::vector<Point> out;
  out.reserve(max_points);
  out.push_back(points.front());
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = 1 + b * interior / buckets;
    const std::size_t end = 1 + (b + 1) * interior / buckets;
    if (begin >= end) continue;
    std::array<std::size_t, 4> keep = {begin, begin, begin, begin};  // min x, max x, min y, max y
    for (std::size_t i = begin; i < end; ++i) {
      if (points[i].x < points[keep[0]].x) keep[0] = i;
      if (points[i].x > points[keep[1]].x) keep[1] = i;
      if (points[i].y < points[keep[2]].y) keep[2] = i;
      if (points[i].y > points[keep[3]].y) keep[3] = i;
    }
    std::sort(keep.begin(), keep.end());
    const auto unique_end = std::unique(keep.begin(), keep.end());
    for (auto it = keep.begin(); it != unique_end; ++it) out.push_back(points[*it]);
  }
  out.push_back(points.back());
  return out;
}

const std::vector<std::string>& palette() {
  static const std::vector<std::string> colours = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                   "#E69F00", "#56B4E9", "#000000"};
  return colours;
}

std::string render_svg(const Plot& plot, const SvgOptions& options) {
  const double font = options.font_size;
  std::vector<std::vector<Point>> pts;
  for (const Curve& curve : plot.curves) pts.push_back(decimate(finite_points(curve), options.max_points_per_curve));
  const Bounds bounds = bounds_of(pts);

  double band = 0.5 * font;  // y of the lower edge of the title/legend band
  if (!plot.title.empty()) band += 1.5 * font;
  // The legend band's height sets the plot height, which sets the y tick labels and so the left
  // margin; lay the legend out once to size the band, then again aligned with the plot area.
  const double band_top = band;
  std::vector<LegendItem> legend =
      layout_legend(plot, pts, kOuterPad + 2.0 * font, options.width - kRightMargin, band, font);
  const Frame f = make_frame(plot, bounds, options, band);
  double aligned_band = band_top;
  std::vector<LegendItem> aligned =
      layout_legend(plot, pts, f.left, options.width - kRightMargin, aligned_band, font);
  if (aligned_band <= band) legend = std::move(aligned);

  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "<svg class=\"plot\" viewBox=\"0 0 " << coord(options.width) << " " << coord(options.height)
      << "\" role=\"img\" aria-label=\"" << escape_html(plot.title) << "\" font-family=\"system-ui, "
      << "-apple-system, 'Segoe UI', Roboto, 'Helvetica Neue', Arial, sans-serif\" font-size=\""
      << coord(font) << "\">\n";
  if (!plot.title.empty()) out << "<title>" << escape_html(plot.title) << "</title>\n";
  out << "<rect x=\"" << coord(f.left) << "\" y=\"" << coord(f.top) << "\" width=\""
      << coord(f.right - f.left) << "\" height=\"" << coord(f.bottom - f.top)
      << "\" fill=\"#ffffff\"/>\n";
  write_grid_and_ticks(out, f, font);
  out << "<rect class=\"frame\" x=\"" << coord(f.left) << "\" y=\"" << coord(f.top) << "\" width=\""
      << coord(f.right - f.left) << "\" height=\"" << coord(f.bottom - f.top)
      << "\" fill=\"none\" stroke=\"#4a4f57\" stroke-width=\"1\"/>\n";
  if (bounds.empty()) {
    write_text(out, 0.5 * (f.left + f.right), 0.5 * (f.top + f.bottom), "no data",
               "class=\"no-data\" text-anchor=\"middle\" fill=\"#7a808a\" font-style=\"italic\"");
  }
  out << "<g class=\"curves\">\n";
  for (std::size_t i = 0; i < plot.curves.size(); ++i) write_curve(out, plot.curves[i], pts[i], i, f);
  out << "</g>\n";
  write_axis_labels(out, plot, f, options);
  if (!plot.title.empty()) {
    write_text(out, 0.5 * options.width, 1.45 * font, plot.title,
               "class=\"plot-title\" text-anchor=\"middle\" font-weight=\"600\" font-size=\"" +
                   coord(1.08 * font) + "\" fill=\"#1d2430\"");
  }
  write_legend(out, plot, legend, font);
  out << "</svg>\n";
  return out.str();
}

}  // namespace heartemu::report
