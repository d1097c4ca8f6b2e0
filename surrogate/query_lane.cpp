#include "surrogate/query_lane.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/text_format.hpp"
#include "fom/circulation/circulation_parameters.hpp"
#include "fom/lumped/lumped_driver.hpp"

namespace heartemu::surrogate {

QueryLane::QueryLane(const EmulatorModel& model, const std::vector<std::string>& overrides, const QueryOptions& options,
                     EmulatedCaseBuilder* cases)
    : model_(model), options_(options), wall_start_(std::chrono::steady_clock::now()) {
  r_.overrides = overrides;
  ec_ = cases ? cases->build(model_, overrides, options_.case_text) : emulated_case(model_, overrides);
  r_.resolved_case_text = ec_.resolved_case_text;
  r_.parameter_names = ec_.parameter_names;
  r_.parameter_values = ec_.parameter_values;
  r_.inputs = ec_.inputs;
  r_.warnings = ec_.warnings;
  const auto& p = ec_.setup.circulation;
  r_.T_HB = p.T_HB;
  dt_ = model_.dt;
  steps_ = static_cast<int>(std::lround(p.T_HB / dt_));  // (a multiple of dt: emulated_case checks it)
  max_beats_ = options_.max_beats > 0 ? options_.max_beats : p.max_beats;
  const std::size_t nc = model_.chambers.size();
  std::map<std::string, std::shared_ptr<const circulation::ChamberModel>> models;
  for (std::size_t c = 0; c < nc; ++c) {
    auto ch = std::make_shared<const EmulatedChamber>(model_.chambers[c].name, ec_.walls[c]);
    chambers_.push_back(ch);
    models[model_.chambers[c].name] = ch;
  }
  network_ = std::make_unique<circulation::Network>(circulation::build_network(ec_.setup.description, p, models));
  v_index_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) v_index_[c] = network_->state_index("V_" + model_.chambers[c].name);

  // What repeats every beat, tabulated once per step: the known inputs (phase harmonics, activation
  // features, θ̂; one row when they are θ̂ alone) and the mean calcium c̄; the drive
  // u[latent] = c̄/K_d(λ) is formed at run time. (A row per step of constant θ̂ made the batch's
  // network_input a sixth of its time: eight lanes' tables stream out of L2.)
  table_.resize(nc);
  calcium_.resize(nc);
  segment_calcium_.resize(nc);
  z_.resize(nc);
  instances_.assign(nc, 1);
  prescribed_.assign(nc, 0);
  permissivity_.assign(nc, 0.0);
  lambda_.assign(nc, 1.0);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& only = options_.prescribed_chambers;
    prescribed_[c] = options_.prescribed_permissivity && (only.empty() || std::find(only.begin(), only.end(), c) != only.end());
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const ChamberNet& net = model_.chambers[c];
    const int n_in = net.input_size();
    const int rows = net.known_inputs_vary() ? steps_ : 1;
    table_[c].assign(static_cast<std::size_t>(rows) * n_in, 0.0);
    calcium_[c].resize(steps_);
    const ChamberQuery& q = ec_.queries[c];
    const std::size_t segments = q.segment_times.size();
    const bool per_segment = net.steady_input || net.segment_states;
    if (per_segment) segment_calcium_[c].resize(static_cast<std::size_t>(steps_) * segments);
    for (int n = 0; n < steps_; ++n) {
      if (n < rows) known_inputs(net, q, n * dt_, p.T_HB, &table_[c][n * n_in + net.latent + net.drive_size()]);
      if (!per_segment) {
        calcium_[c][n] = mean_calcium(q, n * dt_);
        continue;
      }
      double* row = &segment_calcium_[c][n * segments];
      segment_calcium(q, n * dt_, row);
      double mean = 0.0;  // mean_calcium from the row (the same sum)
      for (std::size_t i = 0; i < segments; ++i) mean += row[i];
      calcium_[c][n] = mean / static_cast<double>(segments);
    }
    instances_[c] = latent_instances(net, q);
    z_[c].assign(instances_[c] * static_cast<std::size_t>(net.latent), 0.0);
    set_permissivity(c, prescribed_[c] ? options_.prescribed_permissivity(
                                             c, 0.0, lumped::fibre_stretch(p.initial.at("V_" + net.name), ec_.walls[c].geometry))
                                       : latent_permissivity(c));
  }
  y_ = circulation::initial_state(*network_, p);  // μ at the isometric state of P(z = 0)
  if (!options_.initial_state.empty()) {
    std::size_t latent = 0;
    for (const auto& zc : z_) latent += zc.size();
    if (options_.initial_state.size() != y_.size() + latent) {
      throw InputError("emulator: the warm-start state has the wrong size for this model and circulation");
    }
    std::size_t k = 0;
    for (double& v : y_) v = options_.initial_state[k++];
    for (auto& zc : z_) {
      for (double& v : zc) v = options_.initial_state[k++];
    }
    for (std::size_t c = 0; c < nc; ++c) set_permissivity(c, latent_permissivity(c));
  }
  stepper_ = std::make_unique<circulation::FixedStepper>(*network_, circulation::Integrator::bdf2);
  // 1e-8 relative: two orders below the BDF2 truncation error at 1 ms (the oracle's 0.15 %), and
  // about one Newton iteration per step fewer than the default 1e-10.
  stepper_->set_newton_tolerance(1e-8);
  std::vector<std::string> names;
  for (const auto& c : model_.chambers) names.push_back(c.name);
  if (!options_.generic_stepper && EmulatorLoopStepper::unsupported_reason(network_->description(), names).empty()) {
    loop_ = std::make_unique<EmulatorLoopStepper>(*network_, p, names, ec_.walls);
    loop_->set_newton_tolerance(1e-8);
  }
  options_.initial_state.clear();  // (kept in y_; the copy is not needed)
  outputs_.resize(network_->model_output_names().size());
  beats_start_ = std::chrono::steady_clock::now();
  start_ = full_state();
  magnitude_.resize(start_.size());
  for (std::size_t i = 0; i < start_.size(); ++i) magnitude_[i] = std::abs(start_[i]);
  if (max_beats_ <= 0) {  // no beat to converge: only the recorded one
    recording_ = options_.record;
    done_ = !recording_;
    if (recording_) record(0.0);
  }
}

std::vector<double> QueryLane::full_state() const {
  std::vector<double> s = y_;
  for (const auto& zc : z_) s.insert(s.end(), zc.begin(), zc.end());
  return s;
}

std::vector<double> QueryLane::set_full_state(const std::vector<double>& s) {
  std::vector<double> delta(y_.size());
  std::size_t k = 0;
  for (double& v : y_) delta[k] = s[k] - v, v = s[k], ++k;
  for (std::size_t c = 0; c < z_.size(); ++c) {
    for (double& v : z_[c]) v = std::clamp(s[k++], 0.0, 1.0);
    if (!prescribed_[c]) set_permissivity(c, latent_permissivity(c));
  }
  loop_stretch_ = false;
  return delta;
}

void QueryLane::jump_to(const std::vector<double>& s) {
  // The trajectory moves with the state (the jump is along the slow mode, nearly the same at the
  // previous steps): the steppers' histories are translated, not restarted, so that the jump adds no
  // implicit-Euler step's error (which kept a 1e-8 tolerance from ever being met).
  const std::vector<double> delta = set_full_state(s);
  stepper_->translate_history(delta);
  if (loop_) loop_->translate_history(delta);
}

double QueryLane::stretch(std::size_t c) const {
  return loop_stretch_ ? lambda_[c] : lumped::fibre_stretch(y_[v_index_[c]], ec_.walls[c].geometry);
}

void QueryLane::network_input(std::size_t c, std::size_t k, double* u, int stride) const {
  const ChamberNet& net = model_.chambers[c];
  const int n_in = net.input_size(), m = net.latent;
  const double* row = &table_[c][net.known_inputs_vary() ? static_cast<std::size_t>(n_) * n_in : 0];
  const double* z = &z_[c][k * static_cast<std::size_t>(m)];
  for (int j = 0; j < m; ++j) u[j * stride] = z[j];
  const ChamberQuery& q = ec_.queries[c];
  const double lambda = stretch(c);
  const double* segments = net.steady_input || net.segment_states
                               ? &segment_calcium_[c][static_cast<std::size_t>(n_) * q.segment_times.size()]
                               : nullptr;
  if (net.segment_states) {  // segment k's own calcium (segment_inputs)
    segment_drive_inputs(net, q, segments[k], lambda, u, stride);
  } else {
    u[m * stride] = calcium_drive(net, q, calcium_[c][n_], lambda);
    if (net.steady_input) u[(m + 1) * stride] = steady_input(net, q, segments, lambda);
  }
  for (int j = m + net.drive_size(); j < n_in; ++j) u[j * stride] = row[j];
}

double QueryLane::latent_permissivity(std::size_t c) const {
  return permissivity_readout(z_[c].data(), instances_[c], model_.chambers[c].latent);
}

void QueryLane::set_permissivity(std::size_t c, double P) {
  permissivity_[c] = P;
  chambers_[c]->set_permissivity(P);
  if (loop_) loop_->set_permissivity(c, P);
}

void QueryLane::apply_network_output(std::size_t c, std::size_t k, const double* dz) {
  if (prescribed_[c]) {  // the oracle leaves z = 0
    if (k == 0) set_permissivity(c, options_.prescribed_permissivity(c, step_time() + dt_, stretch(c)));
    return;
  }
  const int m = model_.chambers[c].latent;
  gated_update(model_.chambers[c], dz, dt_, &z_[c][k * static_cast<std::size_t>(m)]);
  if (k + 1 == instances_[c]) set_permissivity(c, latent_permissivity(c));
}

void QueryLane::apply_latent_update(std::size_t c, std::size_t k, const double* A, const double* F, int stride) {
  const int m = model_.chambers[c].latent;
  double* z = &z_[c][k * static_cast<std::size_t>(m)];
  for (int i = 0; i < m; ++i) z[i] += F[i * stride] * (A[i * stride] - z[i]);
  if (k + 1 == instances_[c]) set_permissivity(c, latent_permissivity(c));
}

void QueryLane::circulation_step() {
  if (!loop_) {
    stepper_->step(step_time(), dt_, y_);
    return;
  }
  save_state();
  loop_stretch_ = loop_->step(dt_, y_);
  if (loop_stretch_) {
    for (std::size_t c = 0; c < chambers_.size(); ++c) lambda_[c] = loop_->stretch(c);
  } else {
    fallback_step();
  }
}

void QueryLane::accept_batch_step(const double* lambda) {
  loop_->accept_external_step(y_before_, dt_);
  std::copy(lambda, lambda + chambers_.size(), lambda_.begin());
  loop_stretch_ = true;
}

void QueryLane::fallback_step() {
  // y unchanged (= y_before_): the generic stepper takes this step, the same BDF2 step (implicit
  // Euler substeps if its Newton fails too).
  const std::vector<double>* previous = loop_->history(dt_);
  if (previous) {
    stepper_->set_history(*previous, dt_);
  } else {
    stepper_->reset();
  }
  stepper_->step(step_time(), dt_, y_);
  loop_->accept_external_step(y_before_, dt_);
  loop_stretch_ = false;
}

void QueryLane::check_finite() const {
  for (double v : y_) {
    if (!std::isfinite(v)) throw SolverError("emulator: non-finite state in beat " + std::to_string(beat_ + 1));
  }
}

void QueryLane::record(double t_rel) {
  const auto& d = network_->description();
  const double t = beat_ * steps_ * dt_ + t_rel;
  const circulation::Network::Evaluation& e = evaluation_;
  network_->evaluate(t, y_.data(), evaluation_);
  std::vector<double> row{t_rel};
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    if (d.nodes[i].kind == circulation::NodeKind::chamber) row.push_back(e.node_volume[i]);
  }
  row.insert(row.end(), e.node_pressure.begin(), e.node_pressure.end());
  row.insert(row.end(), e.branch_flow.begin(), e.branch_flow.end());
  network_->model_outputs(t, y_.data(), outputs_.data());
  row.insert(row.end(), outputs_.begin(), outputs_.end());
  rows_.push_back(std::move(row));
}

void QueryLane::finish_step() {
  ++n_;
  if (recording_) {
    record(n_ * dt_);
  } else {
    std::size_t k = 0;
    for (double v : y_) magnitude_[k] = std::max(magnitude_[k], std::abs(v)), ++k;
    for (const auto& zc : z_) {
      for (double v : zc) magnitude_[k] = std::max(magnitude_[k], std::abs(v)), ++k;
    }
  }
  if (n_ == steps_) end_of_beat();
}

void QueryLane::end_of_beat() {
  n_ = 0;
  check_finite();
  ++beat_;
  if (recording_) {  // the recorded beat (t = 0 .. T_HB) is complete
    done_ = true;
    return;
  }
  const std::vector<double> now = full_state();
  double change = 0.0;
  for (std::size_t i = 0; i < now.size(); ++i) {
    change = std::max(change, std::abs(now[i] - start_[i]) / std::max(magnitude_[i], 1e-12));
  }
  r_.cycle_changes.push_back(change);
  start_ = now;
  const auto& p = ec_.setup.circulation;
  // A jump whose second beat did not shrink enough (e.g. next to the alternans, where the beat map
  // is not linear that far out; circulation::LimitCycleJumps): back to the beat start it left.
  const bool undone = jumps_.undo(change, p.cycle_tolerance);
  if (undone) {
    set_full_state(jumps_.before());
    stepper_->reset();
    if (loop_) loop_->reset();
    start_ = jumps_.before();
  }
  if (!undone && beat_ >= p.min_beats && change < p.cycle_tolerance) r_.converged = true;
  if (!undone && !r_.converged && beat_ < max_beats_ && options_.extrapolate_limit_cycle &&
      !options_.prescribed_permissivity && jumps_.jump(now, magnitude_, change, jump_)) {
    jump_to(jump_);
    start_ = jump_;
  }
  for (std::size_t i = 0; i < start_.size(); ++i) magnitude_[i] = std::abs(start_[i]);
  if (r_.converged || beat_ >= max_beats_) {
    if (options_.record) {  // one more beat, recorded at every step
      recording_ = true;
      record(0.0);
    } else {
      done_ = true;
    }
  }
}

QueryResult QueryLane::result() {
  if (options_.record && !rows_.empty()) {
    const auto& d = network_->description();
    std::vector<std::string> names{"t"};
    for (const auto& nd : d.nodes) {
      if (nd.kind == circulation::NodeKind::chamber) names.push_back("V_" + nd.name);
    }
    for (const auto& nd : d.nodes) names.push_back("p_" + nd.name);
    for (const auto& b : d.branches) names.push_back("Q_" + b.name);
    const std::vector<std::string> output_names = network_->model_output_names();
    names.insert(names.end(), output_names.begin(), output_names.end());
    for (std::size_t j = 0; j < names.size(); ++j) {
      std::vector<double> col(rows_.size());
      for (std::size_t k = 0; k < rows_.size(); ++k) col[k] = rows_[k][j];
      r_.last_beat.add(names[j], std::move(col));
    }
    r_.biomarkers = hemodynamic_biomarkers(r_.last_beat);
  }
  r_.beats = beat_;
  r_.extrapolations = jumps_.jumps();
  r_.undone_extrapolations = jumps_.undone();
  r_.cycle_multiplier = jumps_.jumps() > jumps_.undone() ? jumps_.last_ratio() : 0.0;
  // (|r| ≥ 1: a real multiplier ≤ −1, or a complex pair of modulus ≥ 1 reported with the sign of its real part)
  r_.unstable_cycle = r_.converged && std::abs(r_.cycle_multiplier) >= 1.0;
  if (r_.unstable_cycle) {
    r_.warnings.push_back("the limit cycle is unstable (beat-map multiplier " + format_number(r_.cycle_multiplier) +
                          "): found by the jumps along its oscillating mode; without them the loop alternates (period 2)");
  }
  r_.final_state = full_state();
  r_.steps = static_cast<long>(beat_) * steps_;
  r_.rhs_evaluations = stepper_->rhs_evaluations();
  r_.newton_iterations = stepper_->newton_iterations() + (loop_ ? loop_->newton_iterations() : 0);
  r_.dedicated_stepper = loop_ != nullptr;
  r_.fallback_steps = loop_ ? loop_->failed_steps() : 0;
  r_.implicit_euler_substeps = stepper_->substeps();
  const auto end = std::chrono::steady_clock::now();
  r_.wall_seconds = std::chrono::duration<double>(end - wall_start_).count();
  r_.seconds_per_beat = std::chrono::duration<double>(end - beats_start_).count() / std::max(1, r_.beats);
  return std::move(r_);
}

}  // namespace heartemu::surrogate
