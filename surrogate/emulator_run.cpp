#include "surrogate/emulator_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/case_file.hpp"
#include "core/case_kind.hpp"
#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/text_format.hpp"
#include "fom/circulation/circulation_parameters.hpp"
#include "fom/circulation/time_integration.hpp"
#include "fom/lumped/lumped_driver.hpp"
#include "surrogate/emulator_loop.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/latent_chamber.hpp"

namespace heartemu::surrogate {

Backend parse_backend(const std::string& name) {
  if (name == "eigen") return Backend::eigen;
  if (name == "torch") return Backend::torch;
  throw InputError("--backend: expected eigen or torch, got \"" + name + "\"");
}

std::unique_ptr<LatentRate> make_torch_latent_rate(const ChamberNet& net);  // torch_backend.cpp

std::unique_ptr<LatentRate> make_latent_rate(const ChamberNet& net, Backend backend) {
  if (backend == Backend::torch) return make_torch_latent_rate(net);
  return std::make_unique<EigenLatentRate>(net);
}

Emulator::Emulator(EmulatorModel model, Backend backend) : model_(std::move(model)) {
  for (const auto& c : model_.chambers) rates_.push_back(make_latent_rate(c, backend));
}
Emulator::~Emulator() = default;
Emulator::Emulator(Emulator&&) noexcept = default;

QueryResult Emulator::query(const std::vector<std::string>& overrides, const QueryOptions& options) const {
  const auto wall_start = std::chrono::steady_clock::now();
  QueryResult r;
  r.overrides = overrides;
  const EmulatedCase ec = emulated_case(model_, overrides);
  r.resolved_case_text = ec.resolved_case_text;
  r.parameter_names = ec.parameter_names;
  r.parameter_values = ec.parameter_values;
  r.inputs = ec.inputs;
  r.warnings = ec.warnings;
  const auto& p = ec.setup.circulation;
  r.T_HB = p.T_HB;
  const double dt = model_.dt;
  const int steps = static_cast<int>(std::lround(p.T_HB / dt));
  // (T_HB is a multiple of dt: emulated_case checks it.)
  const std::size_t nc = model_.chambers.size();
  std::map<std::string, std::shared_ptr<const circulation::ChamberModel>> models;
  std::vector<std::shared_ptr<const EmulatedChamber>> chambers;
  for (std::size_t c = 0; c < nc; ++c) {
    auto ch = std::make_shared<const EmulatedChamber>(model_.chambers[c].name, ec.walls[c]);
    chambers.push_back(ch);
    models[model_.chambers[c].name] = ch;
  }
  circulation::Network network = circulation::build_network(ec.setup.description, p, models);
  std::vector<int> v_index(nc);
  for (std::size_t c = 0; c < nc; ++c) v_index[c] = network.state_index("V_" + model_.chambers[c].name);

  // What repeats every beat, tabulated once per step: the known inputs (phase harmonics, activation
  // features, θ̂) and the mean calcium c̄; the drive u[latent] = c̄/K_d(λ) is formed at run time.
  std::vector<std::vector<double>> u(nc);
  std::vector<std::vector<double>> table(nc);
  std::vector<std::vector<double>> z(nc), dz(nc), calcium(nc);
  std::vector<char> prescribed(nc, 0);  // P̄ from options.prescribed_permissivity instead of the network
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& only = options.prescribed_chambers;
    prescribed[c] = options.prescribed_permissivity && (only.empty() || std::find(only.begin(), only.end(), c) != only.end());
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const ChamberNet& net = model_.chambers[c];
    const int n_in = net.input_size();
    u[c].assign(n_in, 0.0);
    table[c].assign(static_cast<std::size_t>(steps) * n_in, 0.0);
    calcium[c].resize(steps);
    for (int n = 0; n < steps; ++n) {
      known_inputs(net, ec.queries[c], n * dt, p.T_HB, &table[c][n * n_in + net.latent + 1]);
      calcium[c][n] = mean_calcium(ec.queries[c], n * dt);
    }
    z[c].assign(net.latent, 0.0);
    dz[c].assign(2 * net.latent, 0.0);
    chambers[c]->set_permissivity(prescribed[c]
                                      ? options.prescribed_permissivity(c, 0.0, lumped::fibre_stretch(p.initial.at("V_" + net.name), ec.walls[c].geometry))
                                      : permissivity_readout(z[c].data()));
  }
  std::vector<double> y = circulation::initial_state(network, p);  // μ at the isometric state of P(z = 0)
  if (!options.initial_state.empty()) {
    if (options.initial_state.size() != y.size() + [&] {
          std::size_t m = 0;
          for (const auto& zc : z) m += zc.size();
          return m;
        }()) {
      throw InputError("emulator: the warm-start state has the wrong size for this model and circulation");
    }
    std::size_t k = 0;
    for (double& v : y) v = options.initial_state[k++];
    for (auto& zc : z) {
      for (double& v : zc) v = options.initial_state[k++];
    }
    for (std::size_t c = 0; c < nc; ++c) chambers[c]->set_permissivity(permissivity_readout(z[c].data()));
  }
  auto full_state = [&]() {
    std::vector<double> s = y;
    for (const auto& zc : z) s.insert(s.end(), zc.begin(), zc.end());
    return s;
  };
  circulation::FixedStepper stepper(network, circulation::Integrator::bdf2);
  // 1e-8 relative: two orders below the BDF2 truncation error at 1 ms (the oracle's 0.15 %), and
  // about one Newton iteration per step fewer than the default 1e-10.
  stepper.set_newton_tolerance(1e-8);
  std::unique_ptr<EmulatorLoopStepper> loop;
  {
    std::vector<std::string> names;
    for (const auto& c : model_.chambers) names.push_back(c.name);
    if (!options.generic_stepper && EmulatorLoopStepper::unsupported_reason(network.description(), names).empty()) {
      loop = std::make_unique<EmulatorLoopStepper>(network, p, names, ec.walls);
      loop->set_newton_tolerance(1e-8);
    }
  }
  std::vector<double> y_before;
  const int max_beats = options.max_beats > 0 ? options.max_beats : p.max_beats;
  const auto beats_start = std::chrono::steady_clock::now();
  std::vector<double> start = full_state();
  std::vector<double> magnitude(start.size());

  bool loop_stretch = false;  // the loop stepper's λ_f are those of y (its last step was its own)
  auto advance = [&](int beat, int n) {
    const double t = (beat * steps + n) * dt;
    for (std::size_t c = 0; c < nc; ++c) {
      const ChamberNet& net = model_.chambers[c];
      const int n_in = net.input_size();
      const double lambda = loop_stretch ? loop->stretch(c) : lumped::fibre_stretch(y[v_index[c]], ec.walls[c].geometry);
      std::copy(&table[c][n * n_in], &table[c][n * n_in] + n_in, u[c].begin());
      std::copy(z[c].begin(), z[c].end(), u[c].begin());
      u[c][net.latent] = calcium_drive(net, ec.queries[c], calcium[c][n], lambda);
      if (!prescribed[c]) {  // a prescribed chamber (the oracle) leaves z = 0
        rates_[c]->evaluate(u[c].data(), dz[c].data());
        gated_update(net, dz[c].data(), dt, z[c].data());
      }
      const double P = prescribed[c] ? options.prescribed_permissivity(c, t + dt, lambda) : permissivity_readout(z[c].data());
      chambers[c]->set_permissivity(P);
      if (loop) loop->set_permissivity(c, P);
    }
    if (!loop) {
      stepper.step(t, dt, y);
      return;
    }
    y_before = y;
    loop_stretch = loop->step(dt, y);
    if (!loop_stretch) {  // y unchanged: the generic stepper takes this step, the same BDF2 step
      const std::vector<double>* previous = loop->history(dt);
      if (previous) {
        stepper.set_history(*previous, dt);  // (implicit Euler substeps if its Newton fails too)
      } else {
        stepper.reset();
      }
      stepper.step(t, dt, y);
      loop->accept_external_step(y_before, dt);
    }
  };
  auto check_finite = [&](int beat) {
    for (double v : y) {
      if (!std::isfinite(v)) throw SolverError("emulator: non-finite state in beat " + std::to_string(beat + 1));
    }
  };

  int beat = 0;
  for (; beat < max_beats; ++beat) {
    std::fill(magnitude.begin(), magnitude.end(), 0.0);
    for (std::size_t i = 0; i < start.size(); ++i) magnitude[i] = std::abs(start[i]);
    for (int n = 0; n < steps; ++n) {
      advance(beat, n);
      std::size_t k = 0;
      for (double v : y) magnitude[k] = std::max(magnitude[k], std::abs(v)), ++k;
      for (const auto& zc : z) {
        for (double v : zc) magnitude[k] = std::max(magnitude[k], std::abs(v)), ++k;
      }
    }
    check_finite(beat);
    const std::vector<double> now = full_state();
    double change = 0.0;
    for (std::size_t i = 0; i < now.size(); ++i) {
      change = std::max(change, std::abs(now[i] - start[i]) / std::max(magnitude[i], 1e-12));
    }
    r.cycle_changes.push_back(change);
    start = now;
    if (beat + 1 >= p.min_beats && change < p.cycle_tolerance) {
      r.converged = true;
      ++beat;
      break;
    }
  }
  if (options.record) {
    // One more beat, recorded at every step (t = 0 .. T_HB).
    circulation::Network::Evaluation e;
    const auto& d = network.description();
    const std::vector<std::string> output_names = network.model_output_names();
    std::vector<double> outputs(output_names.size());
    std::vector<std::vector<double>> rows;
    auto record = [&](double t_rel) {
      network.evaluate(beat * steps * dt + t_rel, y.data(), e);
      std::vector<double> row{t_rel};
      for (std::size_t i = 0; i < d.nodes.size(); ++i) {
        if (d.nodes[i].kind == circulation::NodeKind::chamber) row.push_back(e.node_volume[i]);
      }
      row.insert(row.end(), e.node_pressure.begin(), e.node_pressure.end());
      row.insert(row.end(), e.branch_flow.begin(), e.branch_flow.end());
      network.model_outputs(beat * steps * dt + t_rel, y.data(), outputs.data());
      row.insert(row.end(), outputs.begin(), outputs.end());
      rows.push_back(std::move(row));
    };
    record(0.0);
    for (int n = 0; n < steps; ++n) {
      advance(beat, n);
      record((n + 1) * dt);
    }
    check_finite(beat);
    ++beat;
    std::vector<std::string> names{"t"};
    for (const auto& nd : d.nodes) {
      if (nd.kind == circulation::NodeKind::chamber) names.push_back("V_" + nd.name);
    }
    for (const auto& nd : d.nodes) names.push_back("p_" + nd.name);
    for (const auto& b : d.branches) names.push_back("Q_" + b.name);
    names.insert(names.end(), output_names.begin(), output_names.end());
    for (std::size_t j = 0; j < names.size(); ++j) {
      std::vector<double> col(rows.size());
      for (std::size_t k = 0; k < rows.size(); ++k) col[k] = rows[k][j];
      r.last_beat.add(names[j], std::move(col));
    }
    r.biomarkers = hemodynamic_biomarkers(r.last_beat);
  }
  r.beats = beat;
  r.final_state = full_state();
  r.steps = static_cast<long>(beat) * steps;
  r.rhs_evaluations = stepper.rhs_evaluations();
  r.newton_iterations = stepper.newton_iterations() + (loop ? loop->newton_iterations() : 0);
  r.dedicated_stepper = loop != nullptr;
  r.fallback_steps = loop ? loop->failed_steps() : 0;
  r.implicit_euler_substeps = stepper.substeps();
  const auto end = std::chrono::steady_clock::now();
  r.wall_seconds = std::chrono::duration<double>(end - wall_start).count();
  r.seconds_per_beat = std::chrono::duration<double>(end - beats_start).count() / std::max(1, r.beats);
  return r;
}

}  // namespace heartemu::surrogate
