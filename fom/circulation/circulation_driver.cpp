#include "fom/circulation/circulation_driver.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/physiological_ranges.hpp"
#include "core/text_format.hpp"
#include "core/version.hpp"
#include "fom/circulation/circulation_parameters.hpp"

namespace heartemu::circulation {

namespace {

/// Periodic piecewise-linear interpolation of the prescribed flows, columns Q_<branch> in the
/// order of Network::prescribed_branches().
class PeriodicFlows {
 public:
  PeriodicFlows(const ColumnTable& table, std::vector<std::string> columns, double period)
      : time_(table.column("t")), period_(period) {
    for (const auto& c : columns) flows_.push_back(table.column(c));
  }
  void operator()(double t, double* Q, double* dQdt) const {
    const double t0 = time_.front();
    const double span = time_.back() - t0;
    const double s = t0 + periodic_time(t - t0, std::min(span, period_));
    // Binary search for the interval [time_[k], time_[k+1]] holding s.
    std::size_t k = static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), s) - time_.begin());
    k = k == 0 ? 0 : std::min(k - 1, time_.size() - 2);
    const double h = time_[k + 1] - time_[k];
    const double w = (s - time_[k]) / h;
    for (std::size_t i = 0; i < flows_.size(); ++i) {
      Q[i] = (1.0 - w) * flows_[i][k] + w * flows_[i][k + 1];
      dQdt[i] = (flows_[i][k + 1] - flows_[i][k]) / h;
    }
  }

 private:
  std::vector<double> time_;
  std::vector<std::vector<double>> flows_;
  double period_;
};

report::Plot plot(const std::string& title, const std::string& x_label, const std::string& y_label) {
  report::Plot p;
  p.title = title;
  p.x_label = x_label;
  p.y_label = y_label;
  return p;
}

void add_curve(report::Plot& p, const ColumnTable& s, const std::string& x, const std::string& y,
               bool closed = false) {
  if (!s.has(x) || !s.has(y)) return;
  report::Curve c;
  c.label = y;
  c.x = s.column(x);
  c.y = s.column(y);
  c.closed = closed;
  p.curves.push_back(std::move(c));
}

report::ReportPage build_report(const RunOutput& run, const BeatRunResult& r, const CirculationParameters& p) {
  report::ReportPage page;
  const ColumnTable& s = run.series;
  page.title = "heartemu — 0D circulation (" + p.network + ")";
  page.subtitle = run.case_path;
  page.metadata = {
      {"case", run.case_path},
      {"kind", run.kind},
      {"network", p.network},
      {"heart period T_HB", format_number(p.T_HB) + " s (" + format_number(60.0 / p.T_HB) + " bpm)"},
      {"integrator", p.integrator +
                         (p.integrator == "cvode" ? " (rtol " + format_number(p.cvode_rtol) + ", atol " +
                                                        format_number(p.cvode_atol) + ")"
                                                  : " (dt " + format_number(p.dt) + " s)")},
      {"valve law", p.valve_law},
      {"beats", circulation::beats_summary(r)},
      {"cycle change, last beat", format_number(r.cycle_changes.back()) + " in " + r.cycle_change_state + " (tolerance " +
                                      format_number(p.cycle_tolerance) + ")"},
      {"blood volume", format_number(r.initial_volume) + " mL, drift " +
                           format_number(r.final_volume - r.initial_volume) + " mL"},
      {"solver steps / rhs evaluations", std::to_string(r.steps) + " / " + std::to_string(r.rhs_evaluations)},
      {"wall time", format_number(r.wall_seconds) + " s"},
      {"code version", std::string(kVersion) + " (" + kGitDescribe + ")"},
      {"started / finished", run.start_time + " / " + run.end_time},
  };
  for (const auto& name : biomarker_display_order(run.biomarkers)) {
    const double value = run.biomarkers.at(name);
    report::BiomarkerRow row;
    row.name = name;
    row.unit = biomarker_unit(name);
    row.value = value;
    row.reference = physiological_range(name);
    page.biomarkers.push_back(row);
  }
  report::Section loops{"Pressure-volume loops", "Last heartbeat.", {}};
  for (const char* chamber : {"LV", "RV", "LA", "RA"}) {
    const std::string X = chamber;
    if (!s.has("V_" + X)) continue;
    auto pl = plot(X + " pressure-volume loop", "V_" + X + " [mL]", "p_" + X + " [mmHg]");
    add_curve(pl, s, "V_" + X, "p_" + X, true);
    pl.curves.back().label = X;
    loops.plots.push_back(pl);
  }
  if (!loops.plots.empty()) page.sections.push_back(loops);

  report::Section pressures{"Pressures", "", {}};
  auto left = plot("Left heart and systemic arteries", "t [s]", "p [mmHg]");
  for (const char* c : {"p_LA", "p_LV", "p_AR_SYS", "p_LH_in", "p_LH_out"}) add_curve(left, s, "t", c);
  auto right = plot("Right heart and pulmonary arteries", "t [s]", "p [mmHg]");
  for (const char* c : {"p_RA", "p_RV", "p_AR_PUL", "p_RH_in", "p_RH_out"}) add_curve(right, s, "t", c);
  auto veins = plot("Veins", "t [s]", "p [mmHg]");
  for (const char* c : {"p_VEN_SYS", "p_VEN_PUL"}) add_curve(veins, s, "t", c);
  pressures.plots = {left, right, veins};
  page.sections.push_back(pressures);

  report::Section flows{"Flows", "Valve flowrates (positive forward) and compartment flows.", {}};
  auto lv = plot("Left-heart valves", "t [s]", "Q [mL/s]");
  for (const char* c : {"Q_MV", "Q_AV"}) add_curve(lv, s, "t", c);
  auto rv = plot("Right-heart valves", "t [s]", "Q [mL/s]");
  for (const char* c : {"Q_TV", "Q_PV"}) add_curve(rv, s, "t", c);
  auto vessels = plot("Compartments", "t [s]", "Q [mL/s]");
  for (const char* c : {"Q_AR_SYS", "Q_VEN_SYS", "Q_AR_PUL", "Q_VEN_PUL"}) add_curve(vessels, s, "t", c);
  flows.plots = {lv, rv, vessels};
  page.sections.push_back(flows);

  if (s.has("V_LV")) {
    report::Section volumes{"Volumes", "", {}};
    auto v = plot("Chamber volumes", "t [s]", "V [mL]");
    for (const char* c : {"V_LA", "V_LV", "V_RA", "V_RV"}) add_curve(v, s, "t", c);
    volumes.plots = {v};
    page.sections.push_back(volumes);
  }
  report::Section convergence{"Convergence to the limit cycle",
                              "log10 of the largest relative change of the state between the starts "
                              "of consecutive beats.",
                              {}};
  auto c = plot("Cycle-to-cycle change", "beat", "log10(change)");
  report::Curve curve;
  curve.label = "change";
  for (std::size_t i = 0; i < r.cycle_changes.size(); ++i) {
    curve.x.push_back(static_cast<double>(i + 1));
    curve.y.push_back(std::log10(std::max(r.cycle_changes[i], 1e-300)));
  }
  c.curves.push_back(curve);
  report::Curve tolerance;
  tolerance.label = "tolerance";
  tolerance.dashed = true;
  tolerance.x = {1.0, static_cast<double>(r.cycle_changes.size())};
  tolerance.y = {std::log10(p.cycle_tolerance), std::log10(p.cycle_tolerance)};
  c.curves.push_back(tolerance);
  convergence.plots = {c};
  page.sections.push_back(convergence);
  if (!r.converged) {
    page.notes.push_back("The run stopped at max_beats = " + std::to_string(p.max_beats) +
                         " before the cycle change fell below the tolerance: biomarkers are not "
                         "those of the limit cycle.");
  }
  page.notes.push_back(
      "EDV and ESV are the largest and smallest volumes of the beat; pmean is the time average. "
      "Reference ranges: seed paper (Zingaro et al.) Tables 3 and 5.");
  return page;
}

RunOutput run_circulation(const RawCase& raw, const ParameterValues& values, ProgressLine& progress) {
  RunOutput out;
  out.start_time = utc_now();
  out.kind = "circulation";
  out.case_path = raw.path.empty() ? std::string("<embedded default case>") : raw.path;
  const NetworkDescription description = network_of_case(raw);
  CirculationParameters p;
  ReadingBinder read(values);
  bind_circulation_parameters(read, description, p);
  if (p.min_beats > p.max_beats) {
    throw InputError(raw.label() + ": circulation.min_beats (" + std::to_string(p.min_beats) +
                     ") exceeds circulation.max_beats (" + std::to_string(p.max_beats) + ")");
  }
  Network network = [&]() {
    try {
      return build_network(description, p);
    } catch (const std::invalid_argument& e) {
      throw InputError(raw.label() + ": circulation network: " + e.what());
    }
  }();
  if (!network.prescribed_branches().empty()) {
    if (p.interface_flows.empty()) {
      throw InputError(raw.label() + ": circulation.interface_flows: this network has prescribed 3D "
                       "interface flows and needs a CSV of them");
    }
    std::filesystem::path flows = p.interface_flows;
    if (flows.is_relative() && !raw.path.empty()) {
      flows = std::filesystem::path(raw.path).parent_path() / flows;
    }
    std::vector<std::string> columns;
    for (int b : network.prescribed_branches()) columns.push_back("Q_" + description.branches[b].name);
    network.set_prescribed_flows(PeriodicFlows(read_interface_flows(flows.string(), columns), columns, p.T_HB));
  }
  const IntegrationSettings settings = integration_settings(p);
  const BeatRunResult r = run_beats(network, initial_state(network, p), settings, [&](int beat, double change) {
    progress.update("beat " + std::to_string(beat) + "/" + std::to_string(p.max_beats) +
                    ", cycle change " + format_number(change));
  });
  progress.finish();
  out.series = r.last_beat;
  out.biomarkers = hemodynamic_biomarkers(r.last_beat);
  out.solver_statistics = {{"beats", static_cast<double>(r.beats)},
                           {"converged", r.converged ? 1.0 : 0.0},
                           {"extrapolations", static_cast<double>(r.extrapolations)},
                           {"undone_extrapolations", static_cast<double>(r.undone_extrapolations)},
                           {"cycle_change", r.cycle_changes.back()},
                           {"steps", static_cast<double>(r.steps)},
                           {"rhs_evaluations", static_cast<double>(r.rhs_evaluations)},
                           {"initial_volume_mL", r.initial_volume},
                           {"final_volume_mL", r.final_volume},
                           {"wall_seconds", r.wall_seconds}};
  out.extra_series["cycle_changes"] = r.cycle_changes;
  out.extra_series["beat_start_state"] = r.beat_start_state;
  out.extra_series["final_state"] = r.final_state;
  out.end_time = utc_now();
  out.report = build_report(out, r, p);
  return out;
}

}  // namespace

ColumnTable read_interface_flows(const std::string& path, const std::vector<std::string>& flow_columns) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the interface-flow file");
  std::string line;
  int line_number = 0;
  // Lines starting with '#' before the header are comments (provenance of the data).
  do {
    if (!std::getline(in, line)) throw InputError(path + ": empty file");
    ++line_number;
  } while (!line.empty() && line[0] == '#');
  const std::vector<std::string> header = split(line, ',');
  std::vector<std::vector<double>> columns(header.size());
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    if (cells.size() != header.size()) {
      throw InputError(path + ":" + std::to_string(line_number) + ": expected " +
                       std::to_string(header.size()) + " values");
    }
    for (std::size_t j = 0; j < cells.size(); ++j) {
      char* end = nullptr;
      const double v = std::strtod(cells[j].c_str(), &end);
      if (end == cells[j].c_str() || !std::isfinite(v)) {
        throw InputError(path + ":" + std::to_string(line_number) + ": " + header[j] +
                         ": not a finite number: \"" + cells[j] + "\"");
      }
      columns[j].push_back(v);
    }
  }
  ColumnTable table;
  std::vector<std::string> wanted = {"t"};
  wanted.insert(wanted.end(), flow_columns.begin(), flow_columns.end());
  for (const auto& name : wanted) {
    std::size_t j = 0;
    while (j < header.size() && header[j] != name) ++j;
    if (j == header.size()) throw InputError(path + ": missing column " + name);
    table.add(name, columns[j]);
  }
  const auto& t = table.column("t");
  if (t.size() < 2) throw InputError(path + ": needs at least two rows");
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) throw InputError(path + ": times must increase (row " + std::to_string(i + 2) + ")");
  }
  return table;
}

CaseKind circulation_case_kind() {
  CaseKind kind;
  kind.name = "circulation";
  kind.description =
      "0D circulation: the Regazzoni 2022 closed loop (circulation.network = \"closed_loop\") run to\n"
      "its limit cycle, or the seed's open loop driven by prescribed 3D interface flows\n"
      "(circulation.network = \"open_loop\"). Units: mmHg, mL, s.";
  kind.declare = [](const RawCase& raw, ParameterRegistry& registry) {
    CirculationParameters unused;
    DeclaringBinder declare(registry);
    bind_circulation_parameters(declare, network_of_case(raw), unused);
  };
  kind.run = run_circulation;
  kind.variants = {"circulation.network=open_loop"};
  return kind;
}

}  // namespace heartemu::circulation
