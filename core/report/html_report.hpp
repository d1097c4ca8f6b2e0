#pragma once
/// @file html_report.hpp
/// The self-contained report page of every run (architecture.md §7): inline SVG plots, a biomarker
/// table against reference ranges, run metadata. No external resources (no scripts, fonts or
/// images fetched), so the page opens offline and can be mailed as one file.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace heartemu::report {

/// One line on a plot. For a closed curve (a PV loop), the last point is joined to the first.
struct Curve {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  bool closed = false;
  bool dashed = false;
};

struct Plot {
  std::string title;
  std::string x_label;  ///< with unit, e.g. "V_LV [mL]"
  std::string y_label;
  std::vector<Curve> curves;
};

/// A normal range for a biomarker, with the text as printed in the source and the citation.
struct ReferenceRange {
  double low = 0.0;
  double high = 0.0;
  std::string text;    ///< e.g. "119 ± 13"
  std::string source;  ///< e.g. "Sugimoto 2017 (seed Table 3)"
};

struct BiomarkerRow {
  std::string name;  ///< e.g. "EDV_LV"
  std::string unit;  ///< e.g. "mL"
  double value = 0.0;
  std::optional<ReferenceRange> reference;
};

/// One series of a bar chart: a value per category, and optionally an interval per category.
struct BarSeries {
  std::string label;            ///< e.g. "S1 (first order)"
  std::vector<double> values;   ///< one per category
  std::vector<double> low;      ///< interval ends per category (both empty: no intervals)
  std::vector<double> high;
};

/// A grouped horizontal bar chart: a group of bars per category (one bar per series), each with
/// its interval drawn as a whisker (svg_bar_chart.hpp).
struct BarChart {
  std::string title;
  std::string value_label;              ///< the value axis, e.g. "Sobol index"
  std::vector<std::string> categories;  ///< e.g. the parameters
  std::vector<BarSeries> series;
  /// The value axis covers the values and intervals, at least [axis_low, axis_high], and at most
  /// [clip_low, clip_high]: an interval beyond is cut at the frame and marked with an arrow.
  double axis_low = 0.0, axis_high = 1.0;
  double clip_low = -1.0, clip_high = 2.0;
};

/// A plain table of text cells (escaped on output); numeric-looking cells are right-aligned.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Section {
  std::string heading;
  std::string text;  ///< optional paragraph (plain text, escaped on output)
  std::vector<Plot> plots;
  std::vector<BarChart> bar_charts = {};  ///< after the plots, in the same grid
  std::vector<Table> tables = {};         ///< after the grid
};

struct ReportPage {
  std::string title;
  std::string subtitle;
  std::vector<std::pair<std::string, std::string>> metadata;  ///< run facts, shown as a table
  std::vector<BiomarkerRow> biomarkers;
  bool biomarker_card = true;  ///< false: no biomarker card (a page that computes none, e.g. Sobol indices)
  std::vector<Section> sections;
  std::vector<std::string> notes;  ///< warnings or remarks shown at the end
};

/// Renders the page as one HTML document (UTF-8), all plots as inline SVG.
std::string render_html(const ReportPage& page);

/// Where a biomarker value lies with respect to its reference range.
enum class RangeStatus {
  none,      ///< no reference range, or a non-finite value: nothing to judge
  below,     ///< value < low
  in_range,  ///< low <= value <= high
  above,     ///< value > high
};

/// Classifies `value` against `reference` (bounds inclusive).
RangeStatus range_status(double value, const std::optional<ReferenceRange>& reference);

}  // namespace heartemu::report
