#pragma once
/// @file emulator_run.hpp
/// A query of an emulator (docs/emulators.md §3): the emulated case (the model's base case plus
/// --set overrides, validated by the FOM kind's own registry), its 0D circulation built from the same
/// blocks as the FOM (fom/circulation), the four chambers replaced by EmulatedChamber, and a
/// staggered fixed-step scheme on the model's step dt:
///   1. every chamber's latent state advances explicitly, z_{n+1} = z_n + (dt/τ) N(z_n, u_n), with
///      u_n from V_n (exactly the update the network was trained with), giving P̄_{n+1};
///   2. the circulation and the chambers' crossbridge moments (μ0, μ1) advance together by one
///      BDF2 step (implicit Euler after a restart), the chamber pressures being
///      wall_pressure(V, a_XB μ1 f_SO) and the moments driven by P̄_{n+1} and v = −dλ_f/dt; solved
///      by EmulatorLoopStepper (emulator_loop.hpp: moments eliminated, exact Jacobian) where the
///      network qualifies, by circulation::FixedStepper otherwise (and for a step that fails there).
/// Beats run until the relative change of the state (circulation and latent) between beat starts
/// is below circulation.cycle_tolerance (as the FOM), then one more beat is recorded.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/output_files.hpp"
#include "core/run_output.hpp"
#include "surrogate/emulator_model.hpp"

namespace heartemu::surrogate {

enum class Backend { eigen, torch };
Backend parse_backend(const std::string& name);

/// N(u) of one chamber for the chosen backend (torch: surrogate/torch_backend.cpp).
std::unique_ptr<LatentRate> make_latent_rate(const ChamberNet& net, Backend backend);

struct QueryResult {
  ColumnTable last_beat;                       ///< t, V_*, p_*, Q_*, Ta_*
  std::map<std::string, double> biomarkers;
  std::vector<double> cycle_changes;
  int beats = 0;                               ///< including the recorded beat
  int extrapolations = 0;                      ///< jumps to the extrapolated limit cycle (QueryOptions)
  int undone_extrapolations = 0;               ///< of which undone (the next beat changed more than half as much)
  bool converged = false;
  /// Converged after jumps along an oscillating mode with multiplier |r| ≥ 1 (fom/circulation/
  /// limit_cycle_extrapolation.hpp; from a period-2 orbit too): a periodic orbit that the plain beats
  /// would leave for a period-2 one (the loop alternates); its biomarkers are those of that period-1 cycle.
  bool unstable_cycle = false;
  double cycle_multiplier = 0.0;               ///< r of the last jump kept (0: none)
  double wall_seconds = 0.0;
  double seconds_per_beat = 0.0;               ///< wall time / beats
  double T_HB = 0.0;
  std::vector<std::string> overrides;
  std::string resolved_case_text;
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_values;
  std::map<std::string, double> inputs;        ///< the model inputs' values of this query
  std::vector<std::string> warnings;           ///< e.g. an input outside its training range
  std::vector<double> final_state;             ///< circulation states, then every chamber's z
  long steps = 0, rhs_evaluations = 0, newton_iterations = 0;  ///< of the circulation's implicit solves
  bool dedicated_stepper = false;  ///< EmulatorLoopStepper took the steps (see QueryOptions::generic_stepper)
  long fallback_steps = 0;         ///< steps the dedicated stepper's Newton failed, taken by FixedStepper
  long implicit_euler_substeps = 0;  ///< FixedStepper steps whose BDF2 Newton failed: implicit Euler substeps
};

struct QueryOptions {
  bool record = true;             ///< record the last beat (series); biomarkers need it
  int max_beats = -1;             ///< -1: the case's circulation.max_beats
  /// Warm start: a QueryResult::final_state of the same model and circulation (the blood volume it
  /// holds is kept); empty = the case's initial state and z = 0.
  std::vector<double> initial_state;
  /// Verification only (the "oracle"): P̄ of chamber c (model.chambers order) at time t [s], given
  /// the fibre stretch λ of the step's start, from this function instead of the network (called once
  /// per chamber and step, in time order; e.g. the FOM's own RU integrated alongside). Empty = the network.
  std::function<double(std::size_t c, double t, double lambda)> prescribed_permissivity;
  /// With prescribed_permissivity: the chambers (model order) whose P̄ it gives; the others keep their
  /// network (a diagnostic: which chamber's network error moves a biomarker). Empty = every chamber.
  std::vector<std::size_t> prescribed_chambers;
  /// Verification only: step with the generic circulation::FixedStepper even where the dedicated
  /// EmulatorLoopStepper (emulator_loop.hpp) applies.
  bool generic_stepper = false;
  /// Jump to the limit cycle once the beat starts converge along one slow mode
  /// (circulation::LimitCycleExtrapolation: s* = s_k + r/(1 − r) Δ_k); the convergence test is
  /// unchanged (a beat after the jump must change the state by less than circulation.cycle_tolerance).
  /// Not with prescribed_permissivity (whose own state would not follow the jump).
  bool extrapolate_limit_cycle = true;
  /// Fill QueryResult::resolved_case_text (the output contract's case.toml; ~0.1 ms per query that
  /// rows of a batch do not need).
  bool case_text = true;
};

class QueryLane;
class EmulatedCaseBuilder;
class LaneLatentRate;

/// A loaded emulator, ready to answer queries (thread-compatible: one query at a time per object).
class Emulator {
 public:
  explicit Emulator(EmulatorModel model, Backend backend = Backend::eigen);
  ~Emulator();
  Emulator(Emulator&&) noexcept;
  const EmulatorModel& model() const { return model_; }
  Backend backend() const { return backend_; }
  /// Runs the emulated case with `overrides` ("key=value"). InputError for a bad key or value,
  /// SolverError when the state stops being finite.
  QueryResult query(const std::vector<std::string>& overrides, const QueryOptions& options = {}) const;
  /// Queries overrides[i], eight at a time in lockstep SIMD (emulator_batch.cpp: their networks and
  /// circulation steps evaluated together; a lane that finishes takes the next query). Each result
  /// agrees with query() to the Newton tolerance of the circulation step (1e-8 relative), not
  /// bitwise. warm_start: a lane's next query starts from the final state of the query it finished
  /// (as `query --samples` does), else from the case's initial state. A query whose state stops being
  /// finite gets its message in errors[i] and an empty result; InputError (a bad key or value) is
  /// thrown. With options.prescribed_permissivity or generic_stepper, the queries run one by one.
  std::vector<QueryResult> query_batch(const std::vector<std::vector<std::string>>& overrides, const QueryOptions& options,
                                       bool warm_start, std::vector<std::string>& errors) const;

 private:
  /// Runs a lane alone to its end.
  void run(QueryLane& lane) const;
  EmulatorModel model_;
  Backend backend_ = Backend::eigen;
  std::vector<std::unique_ptr<LatentRate>> rates_;
  /// For a ChamberNet::segment_states chamber (eigen backend): its segments' networks evaluated
  /// together, up to eight per call, as the lanes of the lockstep batch (null for the others).
  std::vector<std::unique_ptr<LaneLatentRate>> segment_rates_;
  std::unique_ptr<EmulatedCaseBuilder> cases_;  ///< the base case parsed once (emulator_setup.hpp)
};

/// The output contract of a query (biomarkers.json, series.csv, run.h5, report.html via
/// io/run_writer): the RunOutput with the emulator's metadata and report.
RunOutput query_run_output(const Emulator& emulator, const QueryResult& result, const std::string& model_path);

}  // namespace heartemu::surrogate
