#pragma once
/// @file time_integration.hpp
/// Time integration of a circulation network: CVODE (adaptive BDF) for standalone runs, and two
/// fixed-step first-order schemes for coupling with 3D solvers at their step:
///   explicit_euler       y+ = y + dt f(t, y)                         (the reference code's scheme)
///   implicit_euler       y+ = y + dt f(t + dt, y+)                    backward Euler, solved by
///                        modified Newton (finite-difference Jacobian, refreshed only when an
///                        iteration fails to converge) to 1e-10 relative;
///                        a step whose Newton iteration does not converge is split in two halves
///                        (up to 2^8 substeps). Stable for the stiff valve closure and inertances.
/// Both conserve the blood volume of a closed network to round-off (the volume is a linear
/// invariant of f, hence of every Newton correction).
/// Beats are run until the relative change of the state between the starts of two consecutive
/// beats, max_i |y_i^k - y_i^{k-1}| / max_{t in beat k} |y_i(t)|, is below the cycle tolerance.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/ode/cvode_integrator.hpp"
#include "core/output_files.hpp"
#include "fom/circulation/network.hpp"

namespace heartemu::circulation {

enum class Integrator { cvode, explicit_euler, implicit_euler, bdf2 };
Integrator parse_integrator(const std::string& name);
std::string integrator_name(Integrator integrator);

struct IntegrationSettings {
  Integrator integrator = Integrator::cvode;
  double dt = 1e-4;         ///< fixed-step schemes [s]
  ode::CvodeOptions cvode;  ///< adaptive scheme
  double output_dt = 5e-4;  ///< sampling of the recorded series [s]
  int max_beats = 100;
  int min_beats = 2;
  double cycle_tolerance = 1e-4;
  /// Jump to the extrapolated limit cycle once the beat starts converge along one slow mode
  /// (LimitCycleExtrapolation; the convergence test is unchanged). With a caller's StepFunction only
  /// when it also gives the HistoryShift that moves its step history with the state.
  bool extrapolate_limit_cycle = false;
};

/// One step of a fixed-step scheme. bdf2: y+ − (4/3) y + (1/3) y− = (2/3) dt f(t + dt, y+), solved as
/// implicit_euler (modified Newton), with y− the state before the previous step; its first step,
/// a step after reset() or after a change of dt, and a step that needs substeps are implicit Euler.
class FixedStepper {
 public:
  FixedStepper(const Network& network, Integrator scheme);
  /// Advances y from t to t + dt in place. Throws SolverError when even the smallest substep of
  /// the implicit scheme does not converge.
  void step(double t, double dt, std::vector<double>& y);
  /// Forgets the step history (bdf2 restarts with implicit Euler), e.g. after y was changed.
  void reset() { has_previous_ = false; }
  /// Sets the step history: `previous` is the state before the last step of `dt`, taken by another
  /// scheme (so that the next step of the same dt is bdf2, as if this stepper had taken it).
  void set_history(const std::vector<double>& previous, double dt) {
    previous_ = previous;
    previous_dt_ = dt;
    has_previous_ = true;
  }
  /// Adds delta to the step history (the caller moved y by delta and the trajectory with it, e.g. a
  /// jump to an extrapolated limit cycle), so that bdf2 goes on without a restart.
  void translate_history(const std::vector<double>& delta) {
    if (has_previous_) {
      for (std::size_t i = 0; i < previous_.size(); ++i) previous_[i] += delta[i];
    }
  }
  /// Newton stops when max_i |δ_i|/max(|z_i|, 1) is below this (default 1e-10).
  void set_newton_tolerance(double tolerance) { newton_tolerance_ = tolerance; }
  long rhs_evaluations() const { return rhs_evaluations_; }
  long newton_iterations() const { return newton_iterations_; }
  long substeps() const { return substeps_; }

 private:
  /// Solves z − history − γ dt f(t + dt, z) = 0 from the guess y; y = z on success.
  bool implicit_solve(double t, double dt, double gamma, const std::vector<double>& history, std::vector<double>& y,
                      const std::vector<double>* guess = nullptr);
  bool backward_euler(double t, double dt, std::vector<double>& y) { return implicit_solve(t, dt, 1.0, y, y); }
  void refresh_iteration_matrix(double t_new, double gamma_dt, const std::vector<double>& z);
  bool has_previous_ = false;
  double newton_tolerance_ = 1e-10;
  double previous_dt_ = 0.0;
  std::vector<double> previous_, history_, before_, guess_;
  bool matrix_valid_ = false;
  double matrix_dt_ = 0.0;
  void step_recursive(double t, double dt, std::vector<double>& y, int depth);
  long newton_iterations_ = 0;
  long substeps_ = 0;
  std::vector<double> z_, residual_;
  const Network& network_;
  Integrator scheme_;
  long rhs_evaluations_ = 0;
  std::vector<double> f_, f_perturbed_, y_perturbed_, jacobian_, lu_;
  std::vector<int> pivots_;
};

/// The recorded series of one beat: t (time since the beat started), V_ of chambers, p_ of all
/// nodes, Q_ of all branches.
ColumnTable record_columns(const Network& network, const std::vector<double>& times_since_start,
                           double beat_start, const std::vector<std::vector<double>>& states);

struct BeatRunResult {
  ColumnTable last_beat;         ///< series of the last beat
  std::vector<double> final_state;  ///< state at the end of the last beat
  std::vector<double> beat_start_state;  ///< state at the start of the last beat
  std::vector<double> cycle_changes;  ///< change between consecutive beat starts, per beat
  std::string cycle_change_state;     ///< state with the largest change in the last beat
  int beats = 0;
  bool converged = false;
  double last_beat_start = 0.0;  ///< absolute time [s]
  double initial_volume = 0.0;   ///< [mL]
  double final_volume = 0.0;     ///< [mL]
  long steps = 0;
  long rhs_evaluations = 0;
  double wall_seconds = 0.0;
  int extrapolations = 0;          ///< jumps to the extrapolated limit cycle (extrapolate_limit_cycle)
  int undone_extrapolations = 0;   ///< of which undone (the second beat after it did not shrink enough)
};

using BeatProgress = std::function<void(int beat, double cycle_change)>;

/// "59 (limit cycle reached)", with the jumps to the extrapolated limit cycle when there were any
/// (the drivers' report line).
std::string beats_summary(const BeatRunResult& r);

/// Runs beats from (t = 0, y0) until the limit cycle (or max_beats). Throws SolverError when the
/// integration fails or the state stops being finite, naming the time and the beat.
BeatRunResult run_beats(const Network& network, const std::vector<double>& y0,
                        const IntegrationSettings& settings, const BeatProgress& progress = {});

/// A caller-supplied fixed-step scheme: advances y from t to t + dt in place (SolverError on
/// failure). Used by models that integrate their own internal states (the lumped heart's
/// partitioned scheme).
using StepFunction = std::function<void(double t, double dt, std::vector<double>& y)>;
/// run_beats with `step` as the fixed-step scheme at settings.dt (settings.integrator is ignored;
/// the result's rhs_evaluations is 0: the scheme keeps its own statistics).
BeatRunResult run_beats(const Network& network, const std::vector<double>& y0,
                        const IntegrationSettings& settings, const StepFunction& step,
                        const BeatProgress& progress = {});
/// The caller's scheme moved with the state: adds delta to its step history (a jump to the
/// extrapolated limit cycle), or, with an empty delta, forgets its history (the jump was undone).
using HistoryShift = std::function<void(const std::vector<double>& delta)>;
/// run_beats with `step`, and `shift` so that settings.extrapolate_limit_cycle can jump.
BeatRunResult run_beats(const Network& network, const std::vector<double>& y0,
                        const IntegrationSettings& settings, const StepFunction& step, const HistoryShift& shift,
                        const BeatProgress& progress = {});

}  // namespace heartemu::circulation
