#include "surrogate/compare.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "core/report/html_report.hpp"
#include "core/text_file.hpp"
#include "core/text_format.hpp"
#include "training/dataset.hpp"
#include "training/json.hpp"
#include "training/sample_file.hpp"

namespace heartemu::surrogate {

namespace {

ColumnTable parse_csv(const std::string& text) {
  ColumnTable t;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return t;
  const auto names = split(line, ',');
  std::vector<std::vector<double>> cols(names.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    for (std::size_t j = 0; j < names.size() && j < cells.size(); ++j) cols[j].push_back(std::strtod(cells[j].c_str(), nullptr));
  }
  for (std::size_t j = 0; j < names.size(); ++j) t.add(names[j], cols[j]);
  return t;
}

double interpolate(const std::vector<double>& t, const std::vector<double>& v, double tq) {
  if (tq <= t.front()) return v.front();
  if (tq >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), tq);
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double a = (tq - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - a) * v[k - 1] + a * v[k];
}

void accumulate(ErrorStats& s, double abs_err, double rel_err) {
  s.mean_abs += abs_err;
  s.mean_rel += rel_err;
  s.max_abs = std::max(s.max_abs, abs_err);
  s.max_rel = std::max(s.max_rel, rel_err);
  ++s.count;
}

void finish(std::map<std::string, ErrorStats>& m) {
  for (auto& [k, s] : m) {
    if (s.count) s.mean_abs /= s.count, s.mean_rel /= s.count;
  }
}

bool is_trace(const std::string& name) {
  for (const char* p : {"V_", "p_LV", "p_RV", "p_LA", "p_RA", "p_AR_SYS", "p_AR_PUL", "Q_MV", "Q_AV", "Q_TV", "Q_PV"}) {
    if (starts_with(name, p)) return true;
  }
  return false;
}

std::string stats_json(const ErrorStats& s) {
  return "{\"mean_abs\": " + format_number_exact(s.mean_abs) + ", \"max_abs\": " + format_number_exact(s.max_abs) +
         ", \"mean_rel\": " + format_number_exact(s.mean_rel) + ", \"max_rel\": " + format_number_exact(s.max_rel) +
         ", \"count\": " + std::to_string(s.count) + "}";
}

}  // namespace

const std::vector<std::string>& key_biomarkers() {
  static const std::vector<std::string> k{"EDV_LV", "ESV_LV", "SV_LV", "pmax_LV", "EDV_RV", "ESV_RV",
                                          "SV_RV",  "pmax_RV", "Qmax_AV", "Qmax_PV"};
  return k;
}

RunData read_run(const std::string& directory) {
  RunData r;
  r.label = directory;
  const training::JsonValue j = training::parse_json(read_text_file(directory + "/biomarkers.json"));
  for (const auto& [k, v] : j.members) {
    r.biomarkers[k] = v.type == training::JsonValue::Type::number ? v.number : std::nan("");
  }
  std::ifstream probe(directory + "/series.csv");
  if (probe) r.series = parse_csv(read_text_file(directory + "/series.csv"));
  return r;
}

RunPair emulate_sample(const Emulator& emulator, const std::vector<std::string>& overrides,
                       const std::map<std::string, double>& fom_biomarkers, const ColumnTable& fom_series,
                       const std::string& label) {
  RunPair p;
  const QueryResult q = emulator.query(overrides);
  p.a.label = "emulator, " + label;
  p.a.biomarkers = q.biomarkers;
  p.a.series = q.last_beat;
  p.a.extrapolated = !q.warnings.empty();
  p.a.periodic = q.converged;
  p.b.label = "FOM, " + label;
  p.b.biomarkers = fom_biomarkers;
  p.b.series = fom_series;
  return p;
}

Comparison compare_with_dataset(const Emulator& emulator, const std::string& dataset, bool test_split_only) {
  training::DatasetPaths paths{dataset};
  const training::DatasetIdentity id = training::read_identity(paths.identity());
  const auto& m = emulator.model();
  std::vector<long long> only;
  if (test_split_only) {
    const auto it = m.dataset.find("design_sha256");
    if (it == m.dataset.end() || it->second != id.design_sha256) {
      throw InputError(dataset + ": --test-split needs the model's own training dataset (design " + id.design_name + ")");
    }
    for (const auto& item : split(m.training.count("split") ? m.training.at("split") : "", ',')) {
      const auto colon = item.find(':');
      if (colon != std::string::npos && item.substr(colon + 1) == "s") only.push_back(std::stoll(item.substr(0, colon)));
    }
    if (only.empty()) throw InputError(m.name + ": the model has no test split (test_fraction = 0)");
  }
  std::vector<RunPair> pairs;
  std::vector<std::string> not_periodic;
  for (const auto& [index, entry] : training::read_all_manifests(paths)) {
    if (entry.status != training::kStatusOk) continue;
    if (test_split_only && std::find(only.begin(), only.end(), index) == only.end()) continue;
    const training::SampleData s = training::read_sample(dataset + "/" + entry.file, true);
    if (!training::reached_limit_cycle(s)) {
      not_periodic.push_back(id.design_name + " sample " + std::to_string(index));
      continue;
    }
    try {
      pairs.push_back(emulate_sample(emulator, s.record.overrides, s.biomarkers, s.series,
                                     id.design_name + " sample " + std::to_string(index)));
    } catch (const SolverError& e) {
      // A failed emulation is an outcome: the pair carries no emulator biomarkers and is counted.
      RunPair p;
      p.a.label = "emulator FAILED (" + std::string(e.what()) + "), " + id.design_name + " sample " + std::to_string(index);
      p.b.label = "FOM, " + id.design_name + " sample " + std::to_string(index);
      p.b.biomarkers = s.biomarkers;
      pairs.push_back(p);
    }
  }
  if (pairs.empty()) throw InputError(dataset + ": no ok samples (that reached a limit cycle) to compare with");
  Comparison c = compare_pairs(pairs);
  c.left_out = std::move(not_periodic);
  return c;
}

Comparison compare_pairs(const std::vector<RunPair>& pairs) {
  Comparison c;
  c.pairs = pairs;
  for (const auto& p : pairs) {
    if (p.a.biomarkers.empty() && !p.b.biomarkers.empty()) ++c.failed;
    for (const auto& [name, b] : p.b.biomarkers) {
      const auto it = p.a.biomarkers.find(name);
      if (it == p.a.biomarkers.end() || !std::isfinite(b) || !std::isfinite(it->second)) continue;
      const double abs_err = std::abs(it->second - b);
      const double rel = abs_err == 0.0 ? 0.0 : abs_err / std::max(std::abs(b), 1e-300);
      accumulate(c.biomarkers[name], abs_err, rel);
      if (!p.a.extrapolated) accumulate(c.biomarkers_in_range[name], abs_err, rel);
    }
    if (p.a.extrapolated) c.extrapolated.push_back(p.a.label);
    if (!p.a.periodic) c.candidate_not_periodic.push_back(p.a.label);
    if (p.a.series.rows() == 0 || p.b.series.rows() == 0 || !p.a.series.has("t") || !p.b.series.has("t")) continue;
    const auto& tb = p.b.series.column("t");
    const auto& ta = p.a.series.column("t");
    for (const auto& name : p.b.series.names) {
      if (!is_trace(name) || !p.a.series.has(name)) continue;
      const auto& vb = p.b.series.column(name);
      const auto& va = p.a.series.column(name);
      double num = 0.0, den = 0.0;
      for (std::size_t k = 0; k < tb.size(); ++k) {
        const double d = interpolate(ta, va, tb[k]) - vb[k];
        num += d * d;
        den += vb[k] * vb[k];
      }
      const double rel = num == 0.0 ? 0.0 : std::sqrt(num / std::max(den, 1e-300));
      accumulate(c.traces[name], std::sqrt(num / tb.size()), rel);
    }
  }
  finish(c.biomarkers);
  finish(c.biomarkers_in_range);
  finish(c.traces);
  return c;
}

void store_errors(const Comparison& c, std::map<std::string, double>& into) {
  into["pairs"] = static_cast<double>(c.pairs.size());
  into["failed"] = static_cast<double>(c.failed);
  into["left_out_not_periodic"] = static_cast<double>(c.left_out.size());
  for (const auto& [k, s] : c.biomarkers) {
    into[k + ".mean_rel"] = s.mean_rel;
    into[k + ".max_rel"] = s.max_rel;
    into[k + ".max_abs"] = s.max_abs;
  }
  for (const auto& [k, s] : c.traces) into["trace." + k + ".max_rel"] = s.max_rel;
  into["extrapolated"] = static_cast<double>(c.extrapolated.size());
  into["candidate_not_periodic"] = static_cast<double>(c.candidate_not_periodic.size());
  if (!c.extrapolated.empty()) {
    for (const auto& [k, s] : c.biomarkers_in_range) into["in_range." + k + ".max_rel"] = s.max_rel;
  }
}

std::string summary_line(const Comparison& c) {
  std::string s = std::to_string(c.pairs.size()) + " pairs (" + std::to_string(c.failed) + " emulations failed" +
                  (c.left_out.empty() ? std::string()
                                      : ", " + std::to_string(c.left_out.size()) + " FOM samples not periodic, left out") +
                  "), max rel:";
  for (const auto& k : key_biomarkers()) {
    const auto it = c.biomarkers.find(k);
    if (it != c.biomarkers.end()) s += " " + k + " " + format_number(100 * it->second.max_rel) + "%";
  }
  if (!c.candidate_not_periodic.empty()) {
    s += "; " + std::to_string(c.candidate_not_periodic.size()) + " emulation(s) did not reach a limit cycle";
  }
  if (!c.extrapolated.empty() && c.extrapolated.size() == c.pairs.size()) {
    s += "; all " + std::to_string(c.pairs.size()) + " extrapolate (an input outside its training range)";
  } else if (!c.extrapolated.empty()) {
    s += "; without the " + std::to_string(c.extrapolated.size()) + " that extrapolate (an input outside its training range):";
    for (const auto& k : key_biomarkers()) {
      const auto it = c.biomarkers_in_range.find(k);
      if (it != c.biomarkers_in_range.end()) s += " " + k + " " + format_number(100 * it->second.max_rel) + "%";
    }
  }
  return s;
}

std::string comparison_json(const Comparison& c) {
  std::ostringstream o;
  o << "{\n  \"pairs\": " << c.pairs.size() << ",\n  \"failed\": " << c.failed << ",\n  \"left_out_not_periodic\": [";
  for (std::size_t i = 0; i < c.left_out.size(); ++i) o << (i ? ", " : "") << quote_string(c.left_out[i]);
  o << "],\n  \"extrapolated\": [";
  for (std::size_t i = 0; i < c.extrapolated.size(); ++i) o << (i ? ", " : "") << quote_string(c.extrapolated[i]);
  o << "],\n  \"candidate_not_periodic\": [";
  for (std::size_t i = 0; i < c.candidate_not_periodic.size(); ++i) o << (i ? ", " : "") << quote_string(c.candidate_not_periodic[i]);
  o << "],\n  \"labels\": [";
  for (std::size_t i = 0; i < c.pairs.size(); ++i) {
    o << (i ? ", " : "") << "[" << quote_string(c.pairs[i].a.label) << ", " << quote_string(c.pairs[i].b.label) << "]";
  }
  o << "],\n  \"biomarkers\": {";
  bool first = true;
  for (const auto& [k, s] : c.biomarkers) {
    o << (first ? "\n" : ",\n") << "    " << quote_string(k) << ": " << stats_json(s);
    first = false;
  }
  o << (first ? "}" : "\n  }") << ",\n  \"biomarkers_in_range\": {";
  first = true;
  for (const auto& [k, s] : c.biomarkers_in_range) {
    o << (first ? "\n" : ",\n") << "    " << quote_string(k) << ": " << stats_json(s);
    first = false;
  }
  o << (first ? "}" : "\n  }") << ",\n  \"traces\": {";
  first = true;
  for (const auto& [k, s] : c.traces) {
    o << (first ? "\n" : ",\n") << "    " << quote_string(k) << ": " << stats_json(s);
    first = false;
  }
  o << (first ? "}" : "\n  }") << "\n}\n";
  return o.str();
}

std::string comparison_html(const Comparison& c, const std::string& title) {
  report::ReportPage page;
  page.title = title;
  page.subtitle = std::to_string(c.pairs.size()) + " pair(s): A = candidate, B = reference; rel = |A - B| / |B|";
  for (std::size_t i = 0; i < c.pairs.size() && i < 20; ++i) {
    page.metadata.push_back({"pair " + std::to_string(i + 1), c.pairs[i].a.label + "  vs  " + c.pairs[i].b.label});
  }
  if (c.pairs.size() > 20) {
    page.metadata.push_back({"pairs 21-" + std::to_string(c.pairs.size()), "not listed here (" + std::to_string(c.pairs.size() - 20) + " more)"});
  }
  for (const auto& label : c.left_out) {
    page.metadata.push_back({"left out", label + " (the FOM did not reach a limit cycle)"});
  }
  for (const auto& label : c.extrapolated) {
    page.metadata.push_back({"extrapolates", label + " (an input outside the training range)"});
  }
  for (const auto& label : c.candidate_not_periodic) {
    page.metadata.push_back({"not periodic", label + " (no limit cycle within circulation.max_beats)"});
  }
  // The errors: a bar chart of the key biomarkers' and the traces' relative errors, then a table of
  // every biomarker (no reference ranges: this page has no biomarker card).
  page.biomarker_card = false;
  report::Section errors{"Errors",
                         "Relative errors |A − B| / |B| over the pairs, in %: mean and maximum. The emulator issue's "
                         "limits: 2 % on EDV, ESV, SV and pmax of both ventricles, 5 % on Qmax_AV and Qmax_PV.",
                         {}};
  // Mean and max relative error [%] per entry, the axis to at least 2 % (the tightest limit).
  auto error_chart = [](const std::string& title, const std::string& axis,
                        const std::vector<std::pair<std::string, const ErrorStats*>>& entries) {
    report::BarChart chart{title, axis, {}, {}};
    report::BarSeries mean{"mean", {}, {}, {}}, max{"max", {}, {}, {}};
    for (const auto& [name, stats] : entries) {
      chart.categories.push_back(name);
      mean.values.push_back(100.0 * stats->mean_rel);
      max.values.push_back(100.0 * stats->max_rel);
    }
    chart.series = {mean, max};
    chart.axis_high = 2.0;
    chart.clip_low = 0.0;
    chart.clip_high = 1e300;
    return chart;
  };
  std::vector<std::pair<std::string, const ErrorStats*>> key, traces;
  for (const auto& k : key_biomarkers()) {
    if (const auto it = c.biomarkers.find(k); it != c.biomarkers.end()) key.emplace_back(k, &it->second);
  }
  for (const auto& [k, s] : c.traces) traces.emplace_back(k, &s);
  if (!key.empty()) errors.bar_charts.push_back(error_chart("Key biomarkers", "relative error [%]", key));
  if (!traces.empty()) errors.bar_charts.push_back(error_chart("Traces (relative L2)", "relative L2 error [%]", traces));
  report::Table table{{"biomarker", "mean abs", "max abs", "mean rel [%]", "max rel [%]"}, {}};
  for (const auto& [k, s] : c.biomarkers) {
    table.rows.push_back({k, format_number_or_na(s.mean_abs), format_number_or_na(s.max_abs),
                          format_number_or_na(100 * s.mean_rel), format_number_or_na(100 * s.max_rel)});
  }
  errors.tables.push_back(table);
  page.sections.push_back(errors);
  report::Section loops{"Pressure-volume loops", "Solid: A; dashed: B (first pairs).", {}};
  for (const char* X : {"LV", "RV"}) {
    report::Plot pl;
    pl.title = std::string(X) + " PV loops";
    pl.x_label = std::string("V_") + X + " [mL]";
    pl.y_label = std::string("p_") + X + " [mmHg]";
    for (std::size_t i = 0; i < c.pairs.size() && i < 4; ++i) {
      for (int side = 0; side < 2; ++side) {
        const RunData& r = side == 0 ? c.pairs[i].a : c.pairs[i].b;
        const std::string V = std::string("V_") + X, P = std::string("p_") + X;
        if (!r.series.has(V) || !r.series.has(P)) continue;
        report::Curve cu;
        cu.label = (side == 0 ? "A" : "B") + std::to_string(i + 1);
        cu.x = r.series.column(V);
        cu.y = r.series.column(P);
        cu.closed = true;
        cu.dashed = side == 1;
        pl.curves.push_back(cu);
      }
    }
    if (!pl.curves.empty()) loops.plots.push_back(pl);
  }
  if (!loops.plots.empty()) page.sections.push_back(loops);
  return report::render_html(page);
}

void write_comparison(const std::string& directory, const Comparison& c, const std::string& title) {
  make_directories(directory);
  write_file_atomic(directory + "/compare.json", comparison_json(c));
  write_file_atomic(directory + "/compare.html", comparison_html(c, title));
}

}  // namespace heartemu::surrogate
