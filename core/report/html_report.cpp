/// @file html_report.cpp
/// The self-contained report page; see html_report.hpp. Inline CSS, inline SVG, no script and no
/// external reference of any kind.

#include "core/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>

#include "core/report/svg_bar_chart.hpp"
#include "core/report/svg_plot.hpp"

namespace heartemu::report {
namespace {

/// The page's style sheet: a light, print-friendly layout with a two-column plot grid.
constexpr const char* kStyle = R"css(
:root {
  --fg: #1d2430; --muted: #5b6472; --line: #dde1e7; --bg: #f4f6f9; --card: #ffffff;
  --head: #eef1f5; --accent: #0072b2;
  --ok-bg: #e2f3e8; --ok-fg: #156136; --warn-bg: #fcefd2; --warn-fg: #8a4f00;
}
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; }
body {
  margin: 0; background: var(--bg); color: var(--fg);
  font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
}
.page { max-width: 1320px; margin: 0 auto; padding: 28px 32px 40px; }
header.page-header { border-bottom: 3px solid var(--accent); padding-bottom: 12px; margin-bottom: 22px; }
h1 { font-size: 27px; line-height: 1.25; margin: 0 0 4px; }
.subtitle { color: var(--muted); margin: 0; font-size: 16px; }
section.card {
  background: var(--card); border: 1px solid var(--line); border-radius: 8px;
  padding: 18px 22px 20px; margin: 0 0 20px;
}
h2 { font-size: 19px; margin: 0 0 10px; }
.section-text { margin: 0 0 14px; color: var(--fg); max-width: 80em; }
table { border-collapse: collapse; width: 100%; font-size: 14px; }
th, td { padding: 6px 10px; border-bottom: 1px solid var(--line); text-align: left; vertical-align: top; }
thead th { background: var(--head); font-weight: 600; border-bottom: 2px solid #c9cfd8; white-space: nowrap; }
tbody tr:last-child td, tbody tr:last-child th { border-bottom: none; }
table.metadata th { width: 24%; font-weight: 600; color: var(--muted); }
table.metadata td { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, "Liberation Mono", monospace;
  font-size: 13px; overflow-wrap: anywhere; white-space: pre-wrap; }
td.name { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, "Liberation Mono", monospace; font-size: 13.5px; }
td.value { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; font-weight: 600; }
td.unit, td.reference { white-space: nowrap; }
td.reference { font-variant-numeric: tabular-nums; }
td.source { color: var(--muted); }
td.bar, th.bar { text-align: center; white-space: nowrap; width: 140px; }
th.bar { font-weight: 400; color: var(--muted); font-size: 12px; }
td.bar svg { display: inline-block; vertical-align: middle; }
.interval { color: var(--muted); font-size: 13px; }
th.value { text-align: right; }
table.data { margin-top: 14px; }
table.data td.value { font-weight: 400; }
table.data td:first-child { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, "Liberation Mono", monospace; font-size: 13.5px; }
td.status { text-align: center; white-space: nowrap; font-weight: 600; width: 8.5em; }
th.status { text-align: center; }
td.status.in-range { background: var(--ok-bg); color: var(--ok-fg); }
td.status.below, td.status.above { background: var(--warn-bg); color: var(--warn-fg); }
td.status.no-value { color: var(--muted); font-weight: 400; }
.summary { margin: 0 0 12px; color: var(--muted); }
.summary strong { color: var(--fg); }
.plot-grid { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 18px; }
@media (max-width: 960px) { .plot-grid { grid-template-columns: minmax(0, 1fr); } .page { padding: 18px 14px; } }
figure.plot-cell { margin: 0; border: 1px solid var(--line); border-radius: 6px; padding: 6px; background: #fff; }
svg.plot { display: block; width: 100%; height: auto; }
.empty { color: var(--muted); font-style: italic; margin: 0; }
ul.notes { margin: 0; padding-left: 1.3em; }
ul.notes li { margin: 0 0 4px; }
@page { margin: 14mm; }
@media print {
  body { background: #fff; font-size: 10.5pt; }
  .page { max-width: none; padding: 0; }
  section.card { border: none; border-radius: 0; padding: 0; margin: 0 0 14pt; }
  header.page-header { margin-bottom: 12pt; }
  figure.plot-cell, tr { break-inside: avoid; page-break-inside: avoid; }
  h2 { break-after: avoid; page-break-after: avoid; }
  td.status, thead th { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
}
)css";

/// The CSS class and the text of a status cell.
struct StatusCell {
  const char* css_class;
  const char* text;
};

StatusCell status_cell(RangeStatus status) {
  switch (status) {
    case RangeStatus::below: return {"status below", "&#8595; below"};
    case RangeStatus::in_range: return {"status in-range", "&#10003; in range"};
    case RangeStatus::above: return {"status above", "&#8593; above"};
    case RangeStatus::none: break;
  }
  return {"status", ""};
}

/// "low–high" with three significant digits.
std::string interval_text(const ReferenceRange& range) {
  return format_significant(range.low, 3) + "\u2013" + format_significant(range.high, 3);
}

/// The reference cell's content: the text as printed in the source (or the interval when the
/// source gave none), followed by the interval itself when the text is "mean ± sd".
std::string reference_cell(const ReferenceRange& range) {
  if (range.text.empty()) return escape_html(interval_text(range));
  std::string cell = escape_html(range.text);
  if (range.text.find("\u00b1") != std::string::npos) {
    cell += " <span class=\"interval\">(" + escape_html(interval_text(range)) + ")</span>";
  }
  return cell;
}

/// A small inline SVG placing `value` on the seed's normalized scale (low = −1, high = +1):
/// a grey band for the reference range and a marker for the value, clamped to [−2, 2] with an
/// arrowhead when beyond. Empty when there is nothing to place.
std::string range_bar(double value, const std::optional<ReferenceRange>& reference, RangeStatus status) {
  if (status == RangeStatus::none || !(reference->high > reference->low)) return "";
  const double normalized = 2.0 * (value - reference->low) / (reference->high - reference->low) - 1.0;
  const double clamped = std::clamp(normalized, -2.0, 2.0);
  const double x = 60.0 + 25.0 * clamped;
  const char* colour = status == RangeStatus::in_range ? "#1b7f46" : "#c27400";
  std::ostringstream svg;
  svg.imbue(std::locale::classic());
  svg << "<svg class=\"range-bar\" viewBox=\"0 0 120 16\" width=\"120\" height=\"16\" role=\"img\" "
      << "aria-label=\"normalized value " << format_fixed(normalized, 2) << "\">"
      << "<line x1=\"10\" y1=\"8\" x2=\"110\" y2=\"8\" stroke=\"#c9cfd8\" stroke-width=\"1\"/>"
      << "<rect x=\"35\" y=\"3\" width=\"50\" height=\"10\" rx=\"2\" fill=\"#dfe4ea\"/>"
      << "<line x1=\"60\" y1=\"3\" x2=\"60\" y2=\"13\" stroke=\"#aab2bd\" stroke-width=\"1\"/>";
  if (normalized > 2.0) {
    svg << "<path d=\"M104 3L112 8L104 13Z\" fill=\"" << colour << "\"/>";
  } else if (normalized < -2.0) {
    svg << "<path d=\"M16 3L8 8L16 13Z\" fill=\"" << colour << "\"/>";
  } else {
    svg << "<circle cx=\"" << format_fixed(x, 2) << "\" cy=\"8\" r=\"4.2\" fill=\"" << colour
        << "\" stroke=\"#ffffff\" stroke-width=\"1\"/>";
  }
  svg << "</svg>";
  return svg.str();
}

void write_head(std::ostringstream& out, const ReportPage& page) {
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<meta name=\"generator\" content=\"heartemu\">\n"
      << "<title>" << escape_html(page.title.empty() ? "heartemu report" : page.title)
      << "</title>\n<style>" << kStyle << "</style>\n</head>\n";
}

void write_header(std::ostringstream& out, const ReportPage& page) {
  out << "<header class=\"page-header\">\n<h1>"
      << escape_html(page.title.empty() ? "heartemu report" : page.title) << "</h1>\n";
  if (!page.subtitle.empty()) out << "<p class=\"subtitle\">" << escape_html(page.subtitle) << "</p>\n";
  out << "</header>\n";
}

void write_metadata(std::ostringstream& out, const ReportPage& page) {
  if (page.metadata.empty()) return;
  out << "<section class=\"card\" id=\"metadata\">\n<h2>Run metadata</h2>\n"
      << "<table class=\"metadata\">\n<tbody>\n";
  for (const auto& [key, value] : page.metadata) {
    out << "<tr><th scope=\"row\">" << escape_html(key) << "</th><td>" << escape_html(value)
        << "</td></tr>\n";
  }
  out << "</tbody>\n</table>\n</section>\n";
}

/// "9 of 12 biomarkers with a reference range lie within it; 2 below, 1 above."
void write_biomarker_summary(std::ostringstream& out, const std::vector<BiomarkerRow>& rows) {
  int judged = 0, inside = 0, below = 0, above = 0;
  for (const BiomarkerRow& row : rows) {
    const RangeStatus status = range_status(row.value, row.reference);
    if (status == RangeStatus::none) continue;
    ++judged;
    inside += status == RangeStatus::in_range;
    below += status == RangeStatus::below;
    above += status == RangeStatus::above;
  }
  if (judged == 0) return;
  out << "<p class=\"summary\"><strong>" << inside << " of " << judged
      << "</strong> biomarkers with a reference range lie within it";
  if (below + above > 0) out << "; " << below << " below, " << above << " above";
  out << ".</p>\n";
}

void write_biomarker_row(std::ostringstream& out, const BiomarkerRow& row) {
  const RangeStatus status = range_status(row.value, row.reference);
  const bool finite = std::isfinite(row.value);
  StatusCell cell = status_cell(status);
  if (!finite && row.reference) cell = {"status no-value", "no value"};
  out << "<tr><td class=\"name\">" << escape_html(row.name) << "</td><td class=\"value\">"
      << (finite ? format_significant(row.value, 3) : "&#8212;") << "</td><td class=\"unit\">"
      << escape_html(row.unit) << "</td><td class=\"reference\">"
      << (row.reference ? reference_cell(*row.reference) : "") << "</td><td class=\"bar\">"
      << range_bar(row.value, row.reference, status) << "</td><td class=\"source\">" << (row.reference ? escape_html(row.reference->source) : "")
      << "</td><td class=\"" << cell.css_class << "\">" << cell.text << "</td></tr>\n";
}

void write_biomarkers(std::ostringstream& out, const ReportPage& page) {
  out << "<section class=\"card\" id=\"biomarkers\">\n<h2>Biomarkers</h2>\n";
  if (page.biomarkers.empty()) {
    out << "<p class=\"empty\">No biomarkers were computed.</p>\n</section>\n";
    return;
  }
  write_biomarker_summary(out, page.biomarkers);
  out << "<table class=\"biomarkers\">\n<thead><tr><th>Biomarker</th><th class=\"value\">Value</th>"
      << "<th>Unit</th><th>Reference</th>"
      << "<th class=\"bar\" title=\"value normalized to the reference range: low = -1, high = +1\">"
      << "Position in range</th><th>Source</th><th class=\"status\">Status</th></tr></thead>\n"
      << "<tbody>\n";
  for (const BiomarkerRow& row : page.biomarkers) write_biomarker_row(out, row);
  out << "</tbody>\n</table>\n</section>\n";
}

/// Whether a cell reads as a number ("1.23", "-4e-05", "n/a"): right-aligned.
bool numeric_cell(const std::string& text) {
  if (text == "n/a") return true;
  if (text.empty()) return false;
  return text.find_first_not_of("0123456789.-+eE %") == std::string::npos &&
         text.find_first_of("0123456789") != std::string::npos;
}

void write_table(std::ostringstream& out, const Table& table) {
  out << "<table class=\"data\">\n<thead><tr>";
  for (const std::string& h : table.header) out << "<th>" << escape_html(h) << "</th>";
  out << "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    out << "<tr>";
    for (const std::string& cell : row) {
      out << (numeric_cell(cell) ? "<td class=\"value\">" : "<td>") << escape_html(cell) << "</td>";
    }
    out << "</tr>\n";
  }
  out << "</tbody>\n</table>\n";
}

void write_section(std::ostringstream& out, const Section& section) {
  out << "<section class=\"card plots\">\n";
  if (!section.heading.empty()) out << "<h2>" << escape_html(section.heading) << "</h2>\n";
  if (!section.text.empty()) out << "<p class=\"section-text\">" << escape_html(section.text) << "</p>\n";
  if (!section.plots.empty() || !section.bar_charts.empty()) {
    out << "<div class=\"plot-grid\">\n";
    for (const Plot& plot : section.plots) {
      out << "<figure class=\"plot-cell\">\n" << render_svg(plot) << "</figure>\n";
    }
    for (const BarChart& chart : section.bar_charts) {
      out << "<figure class=\"plot-cell\">\n" << render_bar_chart_svg(chart) << "</figure>\n";
    }
    out << "</div>\n";
  }
  for (const Table& table : section.tables) write_table(out, table);
  out << "</section>\n";
}

void write_notes(std::ostringstream& out, const ReportPage& page) {
  if (page.notes.empty()) return;
  out << "<section class=\"card\" id=\"notes\">\n<h2>Notes</h2>\n<ul class=\"notes\">\n";
  for (const std::string& note : page.notes) out << "<li>" << escape_html(note) << "</li>\n";
  out << "</ul>\n</section>\n";
}

}  // namespace

RangeStatus range_status(double value, const std::optional<ReferenceRange>& reference) {
  if (!reference || !std::isfinite(value)) return RangeStatus::none;
  if (value < reference->low) return RangeStatus::below;
  if (value > reference->high) return RangeStatus::above;
  return RangeStatus::in_range;
}

std::string render_html(const ReportPage& page) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  write_head(out, page);
  out << "<body>\n<main class=\"page\">\n";
  write_header(out, page);
  write_metadata(out, page);
  if (page.biomarker_card) write_biomarkers(out, page);
  for (const Section& section : page.sections) write_section(out, section);
  write_notes(out, page);
  out << "</main>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace heartemu::report
