#include "surrogate/sensitivity.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "core/report/html_report.hpp"
#include "core/text_file.hpp"
#include "core/text_format.hpp"
#include "surrogate/compare.hpp"
#include "surrogate/query_parallel.hpp"

namespace heartemu::surrogate {

SensitivitySpec parse_sensitivity_spec(const std::string& text, const std::string& label) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, std::string_view(label));
  } catch (const toml::parse_error& e) {
    throw InputError(label + ": " + std::string(e.description()));
  }
  SensitivitySpec s;
  s.label = label;
  s.samples = static_cast<std::size_t>(tbl["design"]["samples"].value_or<long long>(128));
  s.bootstrap = tbl["design"]["bootstrap"].value_or(s.bootstrap);
  s.seed = tbl["design"]["seed"].value_or<long long>(1);
  if (s.samples < 4) throw InputError(label + ": design.samples must be >= 4");
  if (const toml::table* f = tbl["fixed"].as_table()) {
    for (const auto& [k, v] : *f) {
      std::ostringstream val;
      if (v.is_string()) val << '"' << v.value_or(std::string()) << '"';
      else if (v.is_integer()) val << v.value_or<long long>(0);
      else val << format_number_exact(v.value_or(0.0));
      s.fixed.push_back(std::string(k.str()) + "=" + val.str());
    }
  }
  const toml::array* ps = tbl["parameters"].as_array();
  if (!ps || ps->empty()) throw InputError(label + ": at least one [[parameters]] entry is required");
  for (const auto& node : *ps) {
    const toml::table* t = node.as_table();
    if (!t) throw InputError(label + ": [[parameters]] entries must be tables");
    SensitivityParameter p;
    p.key = (*t)["key"].value_or(std::string());
    p.min = (*t)["min"].value_or(0.0);
    p.max = (*t)["max"].value_or(0.0);
    p.log = (*t)["log"].value_or(false);
    if (p.key.empty() || !(p.max > p.min) || (p.log && p.min <= 0)) {
      throw InputError(label + ": parameter " + p.key + ": key, min < max (min > 0 with log) required");
    }
    s.parameters.push_back(p);
  }
  return s;
}

SensitivitySpec load_sensitivity_spec(const std::string& path) {
  return parse_sensitivity_spec(read_text_file(path), path);
}

std::vector<std::string> extrapolation_warnings(const EmulatorModel& model, const SensitivitySpec& spec) {
  std::vector<std::string> warnings;
  auto range_of = [&](const std::string& key) -> const ModelInput* {
    for (const auto& in : model.inputs) {
      if (in.key == key && in.max > in.min) return &in;
    }
    return nullptr;
  };
  const auto beyond = [](double v, const ModelInput& in) {
    const double slack = 1e-9 * (in.max - in.min);
    return v < in.min - slack || v > in.max + slack;
  };
  for (const auto& p : spec.parameters) {
    const ModelInput* in = range_of(p.key);
    if (in && (beyond(p.min, *in) || beyond(p.max, *in))) {
      warnings.push_back(p.key + ": the box [" + format_number(p.min) + ", " + format_number(p.max) +
                         "] reaches beyond the training range [" + format_number(in->min) + ", " + format_number(in->max) +
                         "]: the emulator extrapolates there");
    }
  }
  for (const auto& f : spec.fixed) {
    const auto eq = f.find('=');
    const ModelInput* in = eq == std::string::npos ? nullptr : range_of(f.substr(0, eq));
    if (!in) continue;
    char* end = nullptr;
    const std::string text = f.substr(eq + 1);
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() && beyond(v, *in)) {
      warnings.push_back(f.substr(0, eq) + ": the fixed value " + text + " is outside the training range [" +
                         format_number(in->min) + ", " + format_number(in->max) + "]: the emulator extrapolates");
    }
  }
  return warnings;
}

SensitivityResult run_sensitivity(const Emulator& emulator, const SensitivitySpec& spec, std::ostream& progress,
                                  int threads) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t d = spec.parameters.size(), n = spec.samples;
  SensitivityResult r;
  r.warnings = extrapolation_warnings(emulator.model(), spec);  // (the command prints them)
  for (const auto& p : spec.parameters) r.parameters.push_back(p.key);
  const auto pts = saltelli_points(n, d);
  std::map<std::string, std::vector<double>> values;
  std::vector<std::vector<std::string>> sets;
  for (const auto& pt : pts) {
    std::vector<std::string> o = spec.fixed;
    for (std::size_t i = 0; i < d; ++i) {
      const auto& p = spec.parameters[i];
      const double v = p.log ? std::exp(std::log(p.min) + pt[i] * (std::log(p.max) - std::log(p.min)))
                             : p.min + pt[i] * (p.max - p.min);
      o.push_back(p.key + "=" + format_number_exact(v));
    }
    sets.push_back(std::move(o));
  }
  // In lockstep batches on `threads` threads (query_in_parallel), 400 queries per progress line. Each query starts from
  // the case's initial state, so an index does not depend on the order of the queries (warm starts
  // saved 7 % of the beats but moved low-variance biomarkers by up to 7 % of their spread).
  constexpr std::size_t kChunk = 400;
  for (std::size_t begin = 0; begin < sets.size(); begin += kChunk) {
    const std::size_t end = std::min(sets.size(), begin + kChunk);
    const std::vector<std::vector<std::string>> chunk(sets.begin() + begin, sets.begin() + end);
    std::vector<std::string> errors;
    QueryOptions options;
    options.case_text = false;
    std::vector<QueryResult> results;
    try {
      results = query_in_parallel(emulator, chunk, threads, errors, options);
    } catch (const InputError& e) {  // a bad key or value of the box: say which file
      throw InputError((spec.label.empty() ? std::string("sensitivity") : spec.label) + ": " + e.what());
    }
    for (std::size_t k = 0; k < results.size(); ++k) {
      if (!errors[k].empty()) throw SolverError("sensitivity: query " + std::to_string(begin + k + 1) + ": " + errors[k]);
      for (const auto& [name, v] : results[k].biomarkers) values[name].push_back(v);
    }
    progress << "sensitivity: " << end << "/" << sets.size() << " queries\n" << std::flush;
  }
  r.queries = static_cast<int>(pts.size());
  for (const auto& [k, v] : values) {
    if (v.size() == pts.size()) r.indices[k] = sobol_indices(v, n, d, spec.bootstrap, 0.95, spec.seed);
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string sensitivity_json(const SensitivityResult& r) {
  std::ostringstream o;
  o << "{\n  \"parameters\": [";
  for (std::size_t i = 0; i < r.parameters.size(); ++i) o << (i ? ", " : "") << quote_string(r.parameters[i]);
  o << "],\n  \"queries\": " << r.queries << ",\n  \"wall_seconds\": " << format_number_exact(r.wall_seconds)
    << ",\n  \"warnings\": [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) o << (i ? ", " : "") << quote_string(r.warnings[i]);
  o << "],\n  \"indices\": {";
  bool first = true;
  for (const auto& [b, idx] : r.indices) {
    o << (first ? "\n" : ",\n") << "    " << quote_string(b) << ": {";
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const auto& s = idx[i];
      o << (i ? ", " : "") << quote_string(r.parameters[i]) << ": {\"S1\": " << format_number_exact(s.first)
        << ", \"S1_low\": " << format_number_exact(s.first_low) << ", \"S1_high\": " << format_number_exact(s.first_high)
        << ", \"ST\": " << format_number_exact(s.total) << ", \"ST_low\": " << format_number_exact(s.total_low)
        << ", \"ST_high\": " << format_number_exact(s.total_high) << "}";
    }
    o << "}";
    first = false;
  }
  o << (first ? "}" : "\n  }") << "\n}\n";
  return o.str();
}

namespace {
/// The parameter keys without the dotted prefix they all share ("lumped.rdq20.Kd0", "lumped.AV_delay"
/// -> "rdq20.Kd0", "AV_delay"): the bar charts' row labels (the page's metadata has the full keys).
std::vector<std::string> short_names(const std::vector<std::string>& keys) {
  std::size_t common = keys.empty() ? 0 : keys[0].size();
  for (const auto& k : keys) {
    std::size_t n = 0;
    while (n < common && n < k.size() && k[n] == keys[0][n]) ++n;
    common = n;
  }
  while (common > 0 && keys[0][common - 1] != '.') --common;  // at a component boundary
  std::vector<std::string> names;
  for (const auto& k : keys) names.push_back(k.size() > common ? k.substr(common) : k);
  return names;
}
}  // namespace

std::string sensitivity_html(const SensitivityResult& r, const std::string& title) {
  report::ReportPage page;
  page.title = title;
  page.subtitle = std::to_string(r.queries) + " emulator queries, " + format_number(r.wall_seconds) + " s";
  page.biomarker_card = false;
  for (std::size_t i = 0; i < r.parameters.size(); ++i) page.metadata.push_back({"parameter " + std::to_string(i + 1), r.parameters[i]});
  report::Section sec{"Sobol indices",
                      "Per biomarker: the first-order index S1 (the share of the variance due to the parameter "
                      "alone) and the total index ST (with all its interactions) of each parameter; whiskers: "
                      "95 % bootstrap intervals. An interval that reaches below 0 or above 1 is noise of the "
                      "sample size (more samples in the box file narrow it).",
                      {}, {}};
  const std::vector<std::string> names = short_names(r.parameters);
  for (const auto& b : key_biomarkers()) {
    const auto it = r.indices.find(b);
    if (it == r.indices.end()) continue;
    report::BarChart chart;
    chart.title = b;
    chart.value_label = "Sobol index";
    chart.categories = names;
    report::BarSeries first{"S1 (first order)", {}, {}, {}}, total{"ST (total)", {}, {}, {}};
    for (const auto& s : it->second) {
      first.values.push_back(s.first);
      first.low.push_back(s.first_low);
      first.high.push_back(s.first_high);
      total.values.push_back(s.total);
      total.low.push_back(s.total_low);
      total.high.push_back(s.total_high);
    }
    chart.series = {first, total};
    sec.bar_charts.push_back(chart);
  }
  page.sections.push_back(sec);
  for (const auto& w : r.warnings) page.notes.push_back("warning: " + w);
  for (const auto& [b, idx] : r.indices) {
    std::string line = b + ":";
    for (std::size_t i = 0; i < idx.size(); ++i) {
      line += " " + r.parameters[i] + " S1 " + format_number(idx[i].first) + " [" + format_number(idx[i].first_low) + ", " +
              format_number(idx[i].first_high) + "] ST " + format_number(idx[i].total) + ";";
    }
    page.notes.push_back(line);
  }
  return report::render_html(page);
}

}  // namespace heartemu::surrogate
