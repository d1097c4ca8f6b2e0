// query_run_output (emulator_run.hpp): the output contract and report page of an emulator query.
#include <algorithm>

#include "core/hemodynamic_biomarkers.hpp"
#include "core/physiological_ranges.hpp"
#include "core/text_format.hpp"
#include "core/version.hpp"
#include "surrogate/emulator_run.hpp"

namespace heartemu::surrogate {

namespace {
void add_curve(report::Plot& p, const ColumnTable& s, const std::string& x, const std::string& y, bool closed = false) {
  if (!s.has(x) || !s.has(y)) return;
  report::Curve c;
  c.label = y;
  c.x = s.column(x);
  c.y = s.column(y);
  c.closed = closed;
  p.curves.push_back(std::move(c));
}
report::Plot plot(const std::string& title, const std::string& xl, const std::string& yl) {
  report::Plot p;
  p.title = title;
  p.x_label = xl;
  p.y_label = yl;
  return p;
}
}  // namespace

RunOutput query_run_output(const Emulator& emulator, const QueryResult& r, const std::string& model_path) {
  const EmulatorModel& m = emulator.model();
  RunOutput out;
  out.kind = "emulator:" + m.kind;
  out.case_path = model_path;
  out.case_text = m.base_case;
  out.overrides = r.overrides;
  out.resolved_case_text = r.resolved_case_text;
  out.parameter_names = r.parameter_names;
  out.parameter_values = r.parameter_values;
  out.series = r.last_beat;
  out.biomarkers = r.biomarkers;
  out.solver_statistics = {{"beats", static_cast<double>(r.beats)},
                           {"converged", r.converged ? 1.0 : 0.0},
                           {"cycle_change", r.cycle_changes.empty() ? 0.0 : r.cycle_changes.back()},
                           {"cycle_extrapolations", static_cast<double>(r.extrapolations)},
                           {"cycle_extrapolations_undone", static_cast<double>(r.undone_extrapolations)},
                           {"unstable_cycle", r.unstable_cycle ? 1.0 : 0.0},
                           {"cycle_multiplier", r.cycle_multiplier},
                           {"wall_seconds", r.wall_seconds},
                           {"seconds_per_beat", r.seconds_per_beat},
                           {"dt", m.dt}};
  out.extra_series["cycle_changes"] = r.cycle_changes;
  out.extra_series["final_state"] = r.final_state;
  out.end_time = utc_now();
  out.start_time = out.end_time;
  report::ReportPage& page = out.report;
  page.title = "heartemu — emulator " + m.name + " (latent neural ODE chambers, live 0D circulation)";
  page.subtitle = model_path;
  page.metadata = {{"model", model_path},
                   {"emulates", m.kind + " case " + m.case_label + " (heartemu run with the same --set reproduces it)"},
                   {"training dataset", (m.dataset.count("design_name") ? m.dataset.at("design_name") : "?") + " (design sha256 " +
                                            (m.dataset.count("design_sha256") ? m.dataset.at("design_sha256").substr(0, 12) : "?") + ")"},
                   {"step", format_number(m.dt) + " s (latent: gated exponential update; circulation and crossbridge moments: BDF2)"},
                   {"beats", std::to_string(r.beats) + (r.converged ? (r.unstable_cycle ? " (unstable limit cycle reached" : " (limit cycle reached") : " (NOT converged") +
                                 (r.extrapolations > 0 ? "; " + std::to_string(r.extrapolations) + " jump(s) to the extrapolated limit cycle" +
                                                             (r.undone_extrapolations > 0 ? ", " + std::to_string(r.undone_extrapolations) + " undone" : "")
                                                       : std::string()) +
                                 ")"},
                   {"time per heartbeat", format_number(1e3 * r.seconds_per_beat) + " ms (" +
                                              format_number(r.T_HB / std::max(r.seconds_per_beat, 1e-12)) + "x real time)"},
                   {"code version", std::string(kVersion) + " (" + kGitDescribe + ")"}};
  for (const auto& [k, v] : r.inputs) page.metadata.push_back({"input " + k, format_number(v)});
  for (const auto& o : r.overrides) page.metadata.push_back({"--set", o});
  for (const auto& name : biomarker_display_order(r.biomarkers)) {
    report::BiomarkerRow row;
    row.name = name;
    row.unit = biomarker_unit(name);
    row.value = r.biomarkers.at(name);
    row.reference = physiological_range(name);
    page.biomarkers.push_back(row);
  }
  const ColumnTable& s = r.last_beat;
  report::Section loops{"Pressure-volume loops", "Last heartbeat.", {}};
  for (const char* X : {"LV", "RV", "LA", "RA"}) {
    auto pl = plot(std::string(X) + " pressure-volume loop", std::string("V_") + X + " [mL]", std::string("p_") + X + " [mmHg]");
    add_curve(pl, s, std::string("V_") + X, std::string("p_") + X, true);
    loops.plots.push_back(pl);
  }
  page.sections.push_back(loops);
  report::Section traces{"Pressures, flows, active tension", "t = 0 is the SAN activation.", {}};
  auto pr = plot("Pressures", "t [s]", "p [mmHg]");
  for (const char* c : {"p_LV", "p_AR_SYS", "p_LA", "p_RV", "p_AR_PUL", "p_RA"}) add_curve(pr, s, "t", c);
  auto fl = plot("Valve flows", "t [s]", "Q [mL/s]");
  for (const char* c : {"Q_MV", "Q_AV", "Q_TV", "Q_PV"}) add_curve(fl, s, "t", c);
  auto ta = plot("Emulated active tension", "t [s]", "T_a [kPa]");
  for (const char* c : {"Ta_LV", "Ta_RV", "Ta_LA", "Ta_RA"}) add_curve(ta, s, "t", c);
  traces.plots = {pr, fl, ta};
  page.sections.push_back(traces);
  for (const auto& w : r.warnings) page.notes.push_back("warning: " + w);
  page.notes.push_back("Emulator: docs/emulators.md. Validation/test errors of this model are in the model file (errors).");
  return out;
}

}  // namespace heartemu::surrogate
