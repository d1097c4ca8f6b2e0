#include "fom/circulation/time_integration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/small_lu.hpp"
#include "core/text_format.hpp"
#include "fom/circulation/limit_cycle_extrapolation.hpp"

namespace heartemu::circulation {

Integrator parse_integrator(const std::string& name) {
  if (name == "cvode") return Integrator::cvode;
  if (name == "explicit_euler") return Integrator::explicit_euler;
  if (name == "implicit_euler") return Integrator::implicit_euler;
  if (name == "bdf2") return Integrator::bdf2;
  throw InputError("unknown integrator \"" + name + "\"");
}

std::string integrator_name(Integrator integrator) {
  switch (integrator) {
    case Integrator::cvode: return "cvode";
    case Integrator::explicit_euler: return "explicit_euler";
    case Integrator::implicit_euler: return "implicit_euler";
    case Integrator::bdf2: return "bdf2";
  }
  return "?";
}

FixedStepper::FixedStepper(const Network& network, Integrator scheme)
    : network_(network), scheme_(scheme) {
  const std::size_t n = network.n_states();
  f_.resize(n);
  f_perturbed_.resize(n);
  y_perturbed_.resize(n);
  jacobian_.resize(n * n);
  pivots_.resize(n);
}


void FixedStepper::step(double t, double dt, std::vector<double>& y) {
  if (scheme_ == Integrator::explicit_euler) {
    network_.rhs(t, y.data(), f_.data());
    ++rhs_evaluations_;
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += dt * f_[i];
    return;
  }
  if (scheme_ == Integrator::bdf2) {
    before_ = y;
    if (has_previous_ && previous_dt_ == dt) {
      history_.resize(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) history_[i] = (4.0 * y[i] - previous_[i]) / 3.0;
      // Predictor: the linear extrapolation 2 y − y− (Newton then needs about half the iterations).
      guess_.resize(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) guess_[i] = 2.0 * y[i] - previous_[i];
      if (!implicit_solve(t, dt, 2.0 / 3.0, history_, y, &guess_)) step_recursive(t, dt, y, 0);
    } else {
      step_recursive(t, dt, y, 0);
    }
    previous_.swap(before_);
    previous_dt_ = dt;
    has_previous_ = true;
    return;
  }
  step_recursive(t, dt, y, 0);
}

void FixedStepper::step_recursive(double t, double dt, std::vector<double>& y, int depth) {
  if (backward_euler(t, dt, y)) return;
  constexpr int kMaxDepth = 8;
  if (depth >= kMaxDepth) {
    std::ostringstream msg;
    msg << "circulation: implicit Euler did not converge at t = " << format_number(t)
        << " s even with dt = " << format_number(dt) << " s";
    throw SolverError(msg.str());
  }
  ++substeps_;
  step_recursive(t, 0.5 * dt, y, depth + 1);
  step_recursive(t + 0.5 * dt, 0.5 * dt, y, depth + 1);
}

void FixedStepper::refresh_iteration_matrix(double t_new, double dt, const std::vector<double>& z) {
  // M = I - dt df/dz (dt = γ dt for bdf2) with a finite-difference Jacobian, factorized; kept for
  // later steps with the same γ dt (modified Newton) until an iteration fails to converge.
  const std::size_t n = z.size();
  network_.rhs(t_new, z.data(), f_.data());
  y_perturbed_ = z;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-7 * std::max(std::fabs(z[j]), 1.0);
    y_perturbed_[j] = z[j] + h;
    network_.rhs(t_new, y_perturbed_.data(), f_perturbed_.data());
    y_perturbed_[j] = z[j];
    for (std::size_t i = 0; i < n; ++i) {
      jacobian_[i * n + j] = (i == j ? 1.0 : 0.0) - dt * (f_perturbed_[i] - f_[i]) / h;
    }
  }
  rhs_evaluations_ += static_cast<long>(n + 1);
  matrix_dt_ = dt;
  matrix_valid_ = small_lu_factor(jacobian_.data(), pivots_.data(), n);
}

bool FixedStepper::implicit_solve(double t, double dt_full, double gamma, const std::vector<double>& history,
                                  std::vector<double>& y, const std::vector<double>* guess) {
  const std::size_t n = y.size();
  const double t_new = t + dt_full;
  const double dt = gamma * dt_full;
  residual_.resize(n);
  // Attempt 0: modified Newton with the iteration matrix of earlier steps (cheap: one f per
  // iteration). Attempt 1: full Newton, the matrix refreshed at every iterate (for the sharp valve
  // switches, where a stale Jacobian does not converge).
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool full_newton = attempt == 1;
    const int max_iterations = full_newton ? 12 : 6;
    z_ = guess && attempt == 0 ? *guess : y;
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
      if (full_newton || !matrix_valid_ || matrix_dt_ != dt) refresh_iteration_matrix(t_new, dt, z_);
      if (!matrix_valid_) break;  // singular iteration matrix: this attempt fails
      ++newton_iterations_;
      // G(z) = z - y - dt f(t+dt, z);  M delta = -G(z).
      network_.rhs(t_new, z_.data(), f_.data());
      ++rhs_evaluations_;
      for (std::size_t i = 0; i < n; ++i) residual_[i] = -(z_[i] - history[i] - dt * f_[i]);
      small_lu_solve(jacobian_.data(), pivots_.data(), residual_.data(), n);
      const double update = apply_newton_update(z_.data(), residual_.data(), n);
      if (!std::isfinite(update)) break;
      if (update < newton_tolerance_) {
        y = z_;
        return true;
      }
    }
    matrix_valid_ = false;
  }
  return false;
}

ColumnTable record_columns(const Network& network, const std::vector<double>& times_since_start,
                           double beat_start, const std::vector<std::vector<double>>& states) {
  const NetworkDescription& d = network.description();
  const std::size_t n_samples = states.size();
  std::vector<std::vector<double>> pressure(d.nodes.size(), std::vector<double>(n_samples));
  std::vector<std::vector<double>> volume(d.nodes.size(), std::vector<double>(n_samples));
  std::vector<std::vector<double>> flow(d.branches.size(), std::vector<double>(n_samples));
  Network::Evaluation e;
  for (std::size_t k = 0; k < n_samples; ++k) {
    network.evaluate(beat_start + times_since_start[k], states[k].data(), e);
    for (std::size_t i = 0; i < d.nodes.size(); ++i) {
      pressure[i][k] = e.node_pressure[i];
      volume[i][k] = e.node_volume[i];
    }
    for (std::size_t b = 0; b < d.branches.size(); ++b) flow[b][k] = e.branch_flow[b];
  }
  ColumnTable table;
  table.add("t", times_since_start);
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    if (d.nodes[i].kind == NodeKind::chamber) table.add("V_" + d.nodes[i].name, volume[i]);
  }
  for (std::size_t i = 0; i < d.nodes.size(); ++i) table.add("p_" + d.nodes[i].name, pressure[i]);
  for (std::size_t b = 0; b < d.branches.size(); ++b) table.add("Q_" + d.branches[b].name, flow[b]);
  const std::vector<std::string> extra = network.model_output_names();
  if (!extra.empty()) {
    std::vector<std::vector<double>> values(extra.size(), std::vector<double>(n_samples));
    std::vector<double> row(extra.size());
    for (std::size_t k = 0; k < n_samples; ++k) {
      network.model_outputs(beat_start + times_since_start[k], states[k].data(), row.data());
      for (std::size_t j = 0; j < extra.size(); ++j) values[j][k] = row[j];
    }
    for (std::size_t j = 0; j < extra.size(); ++j) table.add(extra[j], values[j]);
  }
  return table;
}

namespace {

/// Largest change of a state between consecutive beat starts, relative to the largest magnitude
/// that state takes during the beat (so a valve flow that is ~0 at the beat start but 500 mL/s at
/// peak is judged against 500 mL/s, not against its leak).
double cycle_change(const std::vector<double>& current, const std::vector<double>& previous,
                    const std::vector<double>& amplitude, std::size_t& worst) {
  double change = 0.0;
  worst = 0;
  for (std::size_t i = 0; i < current.size(); ++i) {
    const double scale = std::max({std::fabs(current[i]), amplitude[i], 1e-12});
    const double c = std::fabs(current[i] - previous[i]) / scale;
    if (c > change) {
      change = c;
      worst = i;
    }
  }
  return change;
}

void check_finite(const Network& network, const std::vector<double>& y, double t, int beat) {
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      std::ostringstream msg;
      msg << "circulation: state " << network.state_names()[i] << " became " << y[i] << " at t = "
          << format_number(t) << " s (beat " << beat << ")";
      throw SolverError(msg.str());
    }
  }
}

}  // namespace

std::string beats_summary(const BeatRunResult& r) {
  std::string s = std::to_string(r.beats) + (r.converged ? " (limit cycle reached)" : " (NOT converged)");
  if (r.extrapolations > 0) {
    s += ", " + std::to_string(r.extrapolations) + " jump(s) to the extrapolated limit cycle";
    if (r.undone_extrapolations > 0) s += " (" + std::to_string(r.undone_extrapolations) + " undone)";
  }
  return s;
}

namespace {
BeatRunResult run_beats_impl(const Network& network, const std::vector<double>& y0,
                             const IntegrationSettings& s, const StepFunction* custom, const HistoryShift* shift,
                             const BeatProgress& progress);
}  // namespace

BeatRunResult run_beats(const Network& network, const std::vector<double>& y0,
                        const IntegrationSettings& s, const BeatProgress& progress) {
  return run_beats_impl(network, y0, s, nullptr, nullptr, progress);
}

BeatRunResult run_beats(const Network& network, const std::vector<double>& y0,
                        const IntegrationSettings& s, const StepFunction& step, const BeatProgress& progress) {
  return run_beats_impl(network, y0, s, &step, nullptr, progress);
}

BeatRunResult run_beats(const Network& network, const std::vector<double>& y0, const IntegrationSettings& s,
                        const StepFunction& step, const HistoryShift& shift, const BeatProgress& progress) {
  return run_beats_impl(network, y0, s, &step, &shift, progress);
}

namespace {
BeatRunResult run_beats_impl(const Network& network, const std::vector<double>& y0,
                             const IntegrationSettings& s, const StepFunction* custom, const HistoryShift* shift,
                             const BeatProgress& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double T = network.heart_period();
  if (y0.size() != network.n_states()) throw std::invalid_argument("run_beats: wrong state size");
  BeatRunResult result;
  result.initial_volume = network.total_volume(y0.data());

  const bool fixed = custom != nullptr || s.integrator != Integrator::cvode;
  // Samples per beat: a whole number of output intervals; for the fixed-step schemes, a whole
  // number of steps per output interval.
  const int n_out = std::max(1, static_cast<int>(std::lround(T / s.output_dt)));
  const int steps_per_out = fixed ? std::max(1, static_cast<int>(std::lround(T / n_out / s.dt))) : 1;
  const double dt_out = T / n_out;
  const double dt_step = dt_out / steps_per_out;

  std::unique_ptr<FixedStepper> stepper;
  std::unique_ptr<ode::CvodeIntegrator> cvode;
  if (custom) {
    // the caller's scheme
  } else if (fixed) {
    stepper = std::make_unique<FixedStepper>(network, s.integrator);
  } else {
    cvode = std::make_unique<ode::CvodeIntegrator>(
        network.n_states(), [&network](double t, const double* y, double* dydt) { network.rhs(t, y, dydt); },
        s.cvode);
    cvode->reset(0.0, y0);
  }

  std::vector<double> y = y0;
  std::vector<double> previous_start = y0;
  LimitCycleJumps jumps;
  std::vector<double> jump_target;
  const bool may_jump = s.extrapolate_limit_cycle && (!custom || (shift && *shift));
  std::vector<double> times(n_out + 1);
  for (int k = 0; k <= n_out; ++k) times[k] = k * dt_out;
  std::vector<std::vector<double>> samples(n_out + 1);

  for (int beat = 1; beat <= s.max_beats; ++beat) {
    const double t0 = (beat - 1) * T;
    samples[0] = y;
    for (int k = 1; k <= n_out; ++k) {
      const double t_target = t0 + k * dt_out;
      if (fixed) {
        for (int j = 0; j < steps_per_out; ++j) {
          const double t_step = t0 + (k - 1) * dt_out + j * dt_step;
          if (custom) {
            (*custom)(t_step, dt_step, y);
          } else {
            stepper->step(t_step, dt_step, y);
          }
        }
        result.steps += steps_per_out;
      } else {
        try {
          cvode->advance_to(t_target, y);
        } catch (const ode::CvodeError& e) {
          std::ostringstream msg;
          msg << "circulation: " << e.what() << " (beat " << beat << ")";
          throw SolverError(msg.str());
        }
      }
      check_finite(network, y, t_target, beat);
      samples[k] = y;
    }
    std::vector<double> amplitude(y.size(), 0.0);
    for (const auto& sample : samples) {
      for (std::size_t i = 0; i < y.size(); ++i) amplitude[i] = std::max(amplitude[i], std::fabs(sample[i]));
    }
    std::size_t worst = 0;
    const double change = cycle_change(y, previous_start, amplitude, worst);
    result.cycle_change_state = network.state_names()[worst];
    result.cycle_changes.push_back(change);
    result.beats = beat;
    result.beat_start_state = samples[0];
    result.last_beat_start = t0;
    previous_start = y;
    if (progress) progress(beat, change);
    // The jumps as in the emulator's queries (LimitCycleJumps); none undone at the last beat (the
    // recorded beat is the one just run, and it must end in final_state).
    const bool undone = may_jump && beat < s.max_beats && jumps.undo(change, s.cycle_tolerance);
    if (undone) {  // back to the beat start the jump left, the scheme restarted there
      y = jumps.before();
      previous_start = y;
      if (custom) {
        (*shift)({});
      } else if (stepper) {
        stepper->reset();
      } else {
        cvode->reset(beat * T, y);
      }
    }
    if (!undone && beat >= s.min_beats && change < s.cycle_tolerance) {
      result.converged = true;
      break;
    }
    if (!undone && may_jump && beat < s.max_beats && jumps.jump(y, amplitude, change, jump_target)) {
      std::vector<double> delta(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) delta[i] = jump_target[i] - y[i];
      y = jump_target;
      previous_start = y;
      if (custom) {
        (*shift)(delta);
      } else if (stepper) {
        stepper->translate_history(delta);
      } else {
        cvode->reset(beat * T, y);
      }
    }
  }
  result.extrapolations = jumps.jumps();
  result.undone_extrapolations = jumps.undone();
  result.final_state = y;
  result.final_volume = network.total_volume(y.data());
  result.last_beat = record_columns(network, times, result.last_beat_start, samples);
  if (stepper) {
    result.rhs_evaluations = stepper->rhs_evaluations();
  } else if (cvode) {
    const auto st = cvode->statistics();
    result.steps = st.steps;
    result.rhs_evaluations = st.rhs_evaluations;
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}
}  // namespace

}  // namespace heartemu::circulation
