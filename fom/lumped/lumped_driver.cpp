#include "fom/lumped/lumped_driver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/physiological_ranges.hpp"
#include "core/text_format.hpp"
#include "core/version.hpp"

namespace heartemu::lumped {

namespace {

std::set<std::string> replaced() { return {lumped_chambers().begin(), lumped_chambers().end()}; }

void bind_all(ParameterBinder& b, const RawCase& raw, LumpedSetup& s) {
  bind_circulation_parameters(b, s.description, s.circulation, replaced());
  std::string vset, aset;
  lumped_set_names(raw, vset, aset);
  bind_lumped_parameters(b, s.lumped, vset, aset);
}

circulation::NetworkDescription lumped_network(const RawCase& raw) {
  const std::string name = raw.text_or(circulation::kNetworkKey, "closed_loop");
  if (name != "closed_loop") {
    const CaseEntry* e = raw.find(circulation::kNetworkKey);
    throw InputError((e ? e->origin.where : raw.label()) + ": " + circulation::kNetworkKey +
                     ": the lumped heart replaces the four chambers of the closed loop; only "
                     "\"closed_loop\" is supported (got \"" + name + "\")");
  }
  return circulation::closed_loop_description();
}

report::Plot plot(const std::string& title, const std::string& x_label, const std::string& y_label) {
  report::Plot p;
  p.title = title;
  p.x_label = x_label;
  p.y_label = y_label;
  return p;
}

void add_curve(report::Plot& p, const ColumnTable& s, const std::string& x, const std::string& y,
               bool closed = false, const std::string& label = "") {
  if (!s.has(x) || !s.has(y)) return;
  report::Curve c;
  c.label = label.empty() ? y : label;
  c.x = s.column(x);
  c.y = s.column(y);
  c.closed = closed;
  p.curves.push_back(std::move(c));
}

std::string times_text(const std::vector<double>& t) {
  std::string s;
  for (std::size_t i = 0; i < t.size(); ++i) s += (i ? ", " : "") + format_number(1e3 * t[i]);
  return s + " ms";
}

report::ReportPage build_report(const RunOutput& run, const LumpedRun& r, const LumpedSetup& setup,
                                const LumpedHeart& heart) {
  const auto& p = setup.circulation;
  const auto& L = setup.lumped;
  const auto& b = r.beats;
  report::ReportPage page;
  const ColumnTable& s = run.series;
  page.title = "heartemu — lumped heart (one-fibre chambers, RDQ20-MF)";
  page.subtitle = run.case_path;
  page.metadata = {
      {"case", run.case_path},
      {"kind", run.kind},
      {"heart period T_HB", format_number(p.T_HB) + " s (" + format_number(60.0 / p.T_HB) + " bpm)"},
      {"RDQ20-MF sets", "ventricles " + L.ventricle_set + ", atria " + L.atrial_set},
      {"a_XB (scale x set value)", "scale " + format_number(L.a_XB_scale) + ": ventricles " +
                                       format_number(L.chamber_rdq20("LV").a_XB) + " kPa, atria " +
                                       format_number(L.chamber_rdq20("LA").a_XB) + " kPa"},
      {"calcium", "ventricles " + L.ventricular_calcium + ", atria " + L.atrial_calcium},
  };
  for (const auto& X : lumped_chambers()) {
    const auto& ch = *heart.chambers.at(X);
    const auto& c = ch.config();
    page.metadata.push_back(
        {X + " chamber", "V_wall " + format_number(c.geometry.V_wall) + " mL, V_cav0 " +
                             format_number(c.geometry.V_cav0) + " mL, C_pas " + format_number(c.passive.C) +
                             " kPa, k_pas " + format_number(c.passive.k) + "; activation " +
                             times_text(c.activation_times) + "; Ca " + c.calcium->label() + " (peak " +
                             format_number(c.calcium->peak()) + " uM, " + std::to_string(c.calcium->pacing_beats) +
                             " beats paced" + (c.calcium->converged ? "" : ", NOT converged") + ")"});
  }
  page.metadata.insert(
      page.metadata.end(),
      {{"integrator", L.integrator == "cvode"
                          ? "cvode (rtol " + format_number(p.cvode_rtol) + ", atol " + format_number(p.cvode_atol) +
                                ", max step " + format_number(p.cvode_max_step) + " s, " + L.linear_solver + ")"
                          : "partitioned (dt " + format_number(L.dt) + " s; ROS2 regulatory units, " +
                                (L.order == 2 ? "BDF2" : "implicit Euler") + " crossbridges + circulation)"},
       {"states", std::to_string(heart.network->n_states())},
       {"valve law", p.valve_law},
       {"beats", circulation::beats_summary(b)},
       {"cycle change, last beat", format_number(b.cycle_changes.back()) + " in " + b.cycle_change_state +
                                       " (tolerance " + format_number(p.cycle_tolerance) + ")"},
       {"blood volume", format_number(b.initial_volume) + " mL, drift " +
                            format_number(b.final_volume - b.initial_volume) + " mL"},
       {"solver steps / rhs evaluations", std::to_string(b.steps) + " / " + std::to_string(b.rhs_evaluations)},
       {"wall time (beats)", format_number(b.wall_seconds) + " s (" +
                                 format_number(1e3 * b.wall_seconds / std::max(1, b.beats)) + " ms/beat)"},
       {"code version", std::string(kVersion) + " (" + kGitDescribe + ")"},
       {"started / finished", run.start_time + " / " + run.end_time}});
  for (const auto& name : biomarker_display_order(run.biomarkers)) {
    report::BiomarkerRow row;
    row.name = name;
    row.unit = biomarker_unit(name);
    row.value = run.biomarkers.at(name);
    row.reference = physiological_range(name);
    page.biomarkers.push_back(row);
  }
  report::Section loops{"Pressure-volume loops", "Last heartbeat.", {}};
  for (const char* chamber : {"LV", "RV", "LA", "RA"}) {
    const std::string X = chamber;
    auto pl = plot(X + " pressure-volume loop", "V_" + X + " [mL]", "p_" + X + " [mmHg]");
    add_curve(pl, s, "V_" + X, "p_" + X, true, X);
    loops.plots.push_back(pl);
  }
  page.sections.push_back(loops);

  report::Section pressures{"Pressures", "t = 0 is the SAN activation.", {}};
  auto left = plot("Left heart and systemic arteries", "t [s]", "p [mmHg]");
  for (const char* c : {"p_LA", "p_LV", "p_AR_SYS"}) add_curve(left, s, "t", c);
  auto right = plot("Right heart and pulmonary arteries", "t [s]", "p [mmHg]");
  for (const char* c : {"p_RA", "p_RV", "p_AR_PUL"}) add_curve(right, s, "t", c);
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

  report::Section volumes{"Volumes", "", {}};
  auto v = plot("Chamber volumes", "t [s]", "V [mL]");
  for (const char* c : {"V_LA", "V_LV", "V_RA", "V_RV"}) add_curve(v, s, "t", c);
  volumes.plots = {v};
  page.sections.push_back(volumes);

  report::Section active{"Fibre mechanics",
                         "Mean RDQ20 active tension T_a of each chamber (and of each LV segment), fibre "
                         "stretch lambda_f and the calcium input.",
                         {}};
  auto ta = plot("Active tension", "t [s]", "T_a [kPa]");
  for (const auto& X : lumped_chambers()) add_curve(ta, s, "t", "Ta_" + X);
  active.plots.push_back(ta);
  if (heart.chambers.at("LV")->segments() > 1) {
    auto seg = plot("LV segments", "t [s]", "T_a [kPa]");
    for (std::size_t i = 0; i < heart.chambers.at("LV")->segments(); ++i) {
      add_curve(seg, s, "t", "Ta_LV_s" + std::to_string(i));
    }
    active.plots.push_back(seg);
  }
  auto lam = plot("Fibre stretch", "t [s]", "lambda_f [-]");
  for (const auto& X : lumped_chambers()) add_curve(lam, s, "t", "lambda_" + X);
  active.plots.push_back(lam);
  auto ca = plot("Calcium input (mean over segments)", "t [s]", "[Ca2+]_i [uM]");
  for (const auto& X : lumped_chambers()) add_curve(ca, s, "t", "Ca_" + X);
  active.plots.push_back(ca);
  page.sections.push_back(active);

  report::Section convergence{"Convergence to the limit cycle",
                              "log10 of the largest relative change of the state between the starts "
                              "of consecutive beats.",
                              {}};
  auto c = plot("Cycle-to-cycle change", "beat", "log10(change)");
  report::Curve curve;
  curve.label = "change";
  for (std::size_t i = 0; i < b.cycle_changes.size(); ++i) {
    curve.x.push_back(static_cast<double>(i + 1));
    curve.y.push_back(std::log10(std::max(b.cycle_changes[i], 1e-300)));
  }
  c.curves.push_back(curve);
  report::Curve tolerance;
  tolerance.label = "tolerance";
  tolerance.dashed = true;
  tolerance.x = {1.0, static_cast<double>(std::max<std::size_t>(2, b.cycle_changes.size()))};
  tolerance.y = {std::log10(p.cycle_tolerance), std::log10(p.cycle_tolerance)};
  c.curves.push_back(tolerance);
  convergence.plots = {c};
  page.sections.push_back(convergence);
  if (!b.converged) {
    page.notes.push_back("The run stopped at max_beats = " + std::to_string(p.max_beats) +
                         " before the cycle change fell below the tolerance: biomarkers are not "
                         "those of the limit cycle.");
  }
  page.notes.push_back(
      "One-fibre chambers (Arts et al. 1991) with RDQ20-MF active tension: docs/models/lumped_heart.md. "
      "EDV and ESV are the largest and smallest volumes of the beat; pmean is the time average. "
      "Reference ranges: seed paper (Zingaro et al.) Tables 3 and 5.");
  return page;
}

RunOutput run_lumped_case(const RawCase& raw, const ParameterValues& values, ProgressLine& progress) {
  RunOutput out;
  out.start_time = utc_now();
  out.kind = "lumped";
  out.case_path = raw.path.empty() ? std::string("<embedded case>") : raw.path;
  const LumpedSetup setup = read_lumped_setup(raw, values);
  progress.update("pacing the ionic models (calcium transients)");
  const LumpedHeart heart = build_lumped_heart(setup);
  const LumpedRun r = run_lumped(heart, [&](int beat, double change) {
    progress.update("beat " + std::to_string(beat) + "/" + std::to_string(setup.circulation.max_beats) +
                    ", cycle change " + format_number(change));
  });
  progress.finish();
  const auto& b = r.beats;
  out.series = b.last_beat;
  out.biomarkers = r.biomarkers;
  out.solver_statistics = {{"beats", static_cast<double>(b.beats)},
                           {"converged", b.converged ? 1.0 : 0.0},
                           {"extrapolations", static_cast<double>(b.extrapolations)},
                           {"undone_extrapolations", static_cast<double>(b.undone_extrapolations)},
                           {"cycle_change", b.cycle_changes.back()},
                           {"steps", static_cast<double>(b.steps)},
                           {"rhs_evaluations", static_cast<double>(b.rhs_evaluations)},
                           {"initial_volume_mL", b.initial_volume},
                           {"final_volume_mL", b.final_volume},
                           {"wall_seconds", b.wall_seconds},
                           {"states", static_cast<double>(heart.network->n_states())}};
  out.extra_series["cycle_changes"] = b.cycle_changes;
  out.extra_series["beat_start_state"] = b.beat_start_state;
  out.extra_series["final_state"] = b.final_state;
  for (const auto& X : lumped_chambers()) {
    out.extra_series["calcium_" + X] = heart.chambers.at(X)->config().calcium->samples();
  }
  out.end_time = utc_now();
  out.report = build_report(out, r, setup, heart);
  return out;
}

}  // namespace

void declare_lumped_parameters(const RawCase& raw, ParameterRegistry& registry) {
  LumpedSetup unused;
  unused.description = lumped_network(raw);
  DeclaringBinder declare(registry);
  bind_all(declare, raw, unused);
}

std::string registry_layout(const RawCase& raw) {
  // Exactly what bind_all reads from the raw case.
  std::string vset, aset;
  lumped_set_names(raw, vset, aset);
  return raw.text_or(circulation::kNetworkKey, "closed_loop") + "|" + vset + "|" + aset;
}

LumpedSetup read_lumped_setup(const RawCase& raw, const ParameterValues& values) {
  LumpedSetup s;
  s.description = lumped_network(raw);
  ReadingBinder read(values);
  bind_all(read, raw, s);
  if (s.circulation.min_beats > s.circulation.max_beats) {
    throw InputError(raw.label() + ": circulation.min_beats (" + std::to_string(s.circulation.min_beats) +
                     ") exceeds circulation.max_beats (" + std::to_string(s.circulation.max_beats) + ")");
  }
  return s;
}

namespace {
LumpedSetup setup_from_raw(RawCase raw, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) raw.apply_override(o);
  if (raw.kind != "lumped") {
    throw InputError(raw.label() + ": kind: expected \"lumped\", got \"" + raw.kind + "\"");
  }
  ParameterRegistry registry;
  declare_lumped_parameters(raw, registry);
  const ParameterValues values = resolve_case(raw, registry);
  return read_lumped_setup(raw, values);
}
}  // namespace

LumpedSetup lumped_setup(const std::string& case_text, const std::vector<std::string>& overrides,
                         const std::string& label) {
  return setup_from_raw(parse_case_text(case_text, label), overrides);
}

LumpedSetup lumped_setup_from_file(const std::string& path, const std::vector<std::string>& overrides) {
  return setup_from_raw(load_case_file(path), overrides);
}

LumpedHeart build_lumped_heart(const LumpedSetup& setup) {
  LumpedHeart heart;
  const auto& p = setup.circulation;
  std::map<std::string, std::shared_ptr<const circulation::ChamberModel>> models;
  for (const auto& X : lumped_chambers()) {
    Rdq20ChamberConfig c;
    c.name = X;
    c.geometry = setup.lumped.chambers.at(X).geometry;
    c.passive = setup.lumped.chambers.at(X).passive;
    c.passive.C_c = setup.lumped.compression_C;
    c.passive.k_c = setup.lumped.compression_k;
    c.passive.lambda_c = setup.lumped.compression_lambda;
    c.rdq20 = setup.lumped.chamber_rdq20(X);
    c.activation_times = setup.lumped.activation_times(X);
    c.calcium = steady_state_calcium(setup.lumped.calcium_pacing(X, p.T_HB));
    c.initial_volume = p.initial.at("V_" + X);
    c.series = X == "LV" && setup.lumped.LV_segment_coupling == "series";
    c.lengthening_detachment = !(X == "LV" && setup.lumped.LV_lengthening_detachment == "none");
    auto chamber = std::make_shared<const Rdq20Chamber>(std::move(c));
    heart.chambers[X] = chamber;
    models[X] = chamber;
  }
  if (setup.lumped.LV_lengthening_detachment == "none" && setup.lumped.integrator != "partitioned") {
    throw InputError("lumped.LV_lengthening_detachment = \"none\" needs lumped.integrator = \"partitioned\"");
  }
  if (setup.lumped.LV_segment_coupling == "series" && setup.lumped.integrator != "partitioned") {
    throw InputError("lumped.LV_segment_coupling = \"series\" needs lumped.integrator = \"partitioned\" "
                     "(with CVODE the segment equilibrium would be an algebraic constraint, a DAE)");
  }
  try {
    heart.network = std::make_unique<circulation::Network>(circulation::build_network(setup.description, p, models));
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("lumped heart network: ") + e.what());
  }
  heart.initial_state = circulation::initial_state(*heart.network, p);
  heart.settings = circulation::integration_settings(p);
  if (setup.lumped.integrator == "partitioned") {
    PartitionedOptions options;
    options.order = setup.lumped.order;
    const auto description = setup.description;
    heart.partitioned = std::make_shared<PartitionedScheme>(
        *heart.network, heart.chambers,
        [description, p](std::map<std::string, std::shared_ptr<const circulation::ChamberModel>> m) {
          return circulation::build_network(description, p, std::move(m));
        },
        options);
    heart.settings.dt = setup.lumped.dt;
  } else if (setup.lumped.linear_solver == "gmres") {
    heart.preconditioner = std::make_shared<BlockPreconditioner>(*heart.network, heart.chambers);
    auto pre = heart.preconditioner;
    heart.settings.cvode.linear_solver = ode::CvodeLinearSolver::gmres;
    heart.settings.cvode.krylov_dimension = setup.lumped.krylov_dimension;
    heart.settings.cvode.preconditioner_setup = [pre](double t, const double* y, const double* fy, bool jok,
                                                      bool& jcur, double gamma) {
      return pre->setup(t, y, fy, jok, jcur, gamma);
    };
    heart.settings.cvode.preconditioner_solve = [pre](double, const double*, const double*, const double* r,
                                                      double* z, double) { return pre->solve(r, z); };
  }
  return heart;
}

LumpedRun run_lumped(const LumpedHeart& heart, const circulation::BeatProgress& progress) {
  return run_lumped(heart, heart.initial_state, heart.settings, progress);
}

LumpedRun run_lumped(const LumpedHeart& heart, const std::vector<double>& y0,
                     const circulation::IntegrationSettings& settings, const circulation::BeatProgress& progress) {
  LumpedRun r;
  if (heart.partitioned) {
    auto scheme = heart.partitioned;
    const circulation::StepFunction step = [scheme](double t, double dt, std::vector<double>& y) {
      scheme->step(t, dt, y);
    };
    const PartitionedScheme::Statistics before = scheme->statistics();
    const circulation::HistoryShift shift = [scheme](const std::vector<double>& delta) {
      if (delta.empty()) {
        scheme->reset_history();
      } else {
        scheme->translate_history(delta);
      }
    };
    r.beats = circulation::run_beats(*heart.network, y0, settings, step, shift, progress);
    const PartitionedScheme::Statistics after = scheme->statistics();
    r.beats.rhs_evaluations = after.newton_iterations - before.newton_iterations;
  } else {
    r.beats = circulation::run_beats(*heart.network, y0, settings, progress);
  }
  r.biomarkers = hemodynamic_biomarkers(r.beats.last_beat);
  return r;
}

CaseKind lumped_case_kind() {
  CaseKind kind;
  kind.name = "lumped";
  kind.description =
      "Lumped heart: the Regazzoni 2022 closed loop with the four elastance chambers replaced by\n"
      "one-fibre thick-walled spheres (Arts 1991) whose fibres carry passive + RDQ20-MF active stress,\n"
      "driven by TTP06 (ventricles) and CRN (atria) calcium. Units: mmHg, mL, s; kPa, um, uM inside.";
  kind.declare = declare_lumped_parameters;
  kind.run = run_lumped_case;
  kind.variants = {};
  return kind;
}

}  // namespace heartemu::lumped
