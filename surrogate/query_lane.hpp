#pragma once
/// @file query_lane.hpp
/// One emulator query in flight (emulator_run.hpp describes the scheme): the emulated case, its
/// circulation network and steppers, the per-step tables, the state, and the beat bookkeeping, as
/// a machine that advances one step at a time. Emulator::query drives one lane alone;
/// query_batch (emulator_batch.hpp) drives several in lockstep, evaluating their networks and
/// their circulation steps together in SIMD and calling back into the lane for the rest. Internal
/// to heartemu_surrogate.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "fom/circulation/limit_cycle_extrapolation.hpp"
#include "fom/circulation/network.hpp"
#include "fom/circulation/time_integration.hpp"
#include "surrogate/emulator_loop.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/latent_chamber.hpp"

namespace heartemu::surrogate {

class QueryLane {
 public:
  /// Resolves the case (InputError for a bad override; with `cases`, the builder of this model,
  /// whose parsed base case and registries it reuses) and sets up the first step.
  QueryLane(const EmulatorModel& model, const std::vector<std::string>& overrides, const QueryOptions& options,
            EmulatedCaseBuilder* cases = nullptr);
  QueryLane(const QueryLane&) = delete;
  QueryLane& operator=(const QueryLane&) = delete;

  /// Whether chamber c's latent state advances by its network (false: the prescribed permissivity).
  bool uses_network(std::size_t c) const { return !prescribed_[c]; }
  /// How many latent states chamber c carries: one per wall segment with ChamberNet::segment_states,
  /// else one. Each step, every one k < instances(c) goes through network_input and one of the two
  /// updates below, in order of k.
  std::size_t instances(std::size_t c) const { return instances_[c]; }
  /// Writes the network input u of latent state k of chamber c at the current step (z_k, the calcium
  /// drive — of segment k with segment_states —, the known inputs) to u[j stride], j < input size.
  void network_input(std::size_t c, std::size_t k, double* u, int stride = 1) const;
  /// Advances z_k of chamber c by the network output dz and, after the last k, sets the permissivity
  /// of the coming circulation step (mean_k z_{k,0}); a prescribed chamber ignores dz and takes its
  /// prescribed permissivity at k = 0.
  void apply_network_output(std::size_t c, std::size_t k, const double* dz);
  /// The same with the gate and factor of every latent entry given (gated_update_factors_lanes:
  /// z_i += F[i stride] (A[i stride] − z_i)); not for a prescribed chamber.
  void apply_latent_update(std::size_t c, std::size_t k, const double* A, const double* F, int stride);
  /// The circulation step (dedicated loop stepper, FixedStepper where it does not apply or fails).
  void circulation_step();
  /// Bookkeeping after the circulation step: magnitudes, the recorded beat, the end of a beat and
  /// the limit-cycle test. SolverError when the state stops being finite.
  void finish_step();
  bool done() const { return done_; }
  /// The result, once done().
  QueryResult result();

  // For the lockstep batch (emulator_batch.cpp), around its step of this lane's state():
  /// The dedicated loop stepper (null when the network does not qualify).
  EmulatorLoopStepper* loop() { return loop_.get(); }
  std::vector<double>& state() { return y_; }
  /// Keeps the state before the batch's step (for the stepper's history).
  void save_state() { y_before_ = y_; }
  /// The batch took the step; lambda: the chambers' fibre stretches at the new volumes
  /// (constructor order).
  void accept_batch_step(const double* lambda);
  /// The batch's Newton failed for this lane (y unchanged since save_state): FixedStepper takes the step.
  void fallback_step();

 private:
  double step_time() const { return (beat_ * steps_ + n_) * dt_; }
  double stretch(std::size_t c) const;
  /// P̄ of chamber c for the coming step, into the chamber model and the loop stepper.
  void set_permissivity(std::size_t c, double P);
  /// P̄ of chamber c read from its latent states (mean over the instances).
  double latent_permissivity(std::size_t c) const;
  std::vector<double> full_state() const;
  /// Sets the circulation states and every z from s (full_state's layout; z clamped to [0, 1]) and
  /// the chambers' permissivities; returns the change of the circulation states.
  std::vector<double> set_full_state(const std::vector<double>& s);
  /// set_full_state, and the steppers' histories moved with it (BDF2 goes on).
  void jump_to(const std::vector<double>& s);
  void record(double t_rel);
  void end_of_beat();
  void check_finite() const;

  const EmulatorModel& model_;
  QueryOptions options_;
  QueryResult r_;
  EmulatedCase ec_;
  double dt_ = 0.0;
  int steps_ = 0, max_beats_ = 0;
  std::vector<std::shared_ptr<const EmulatedChamber>> chambers_;
  std::unique_ptr<circulation::Network> network_;
  std::vector<int> v_index_;
  /// Per chamber: the tabulated known inputs (steps × input size), the mean calcium per step, the
  /// segments' calcium per step (steps × segments, only for ChamberNet::steady_input or
  /// segment_states), z (instances × latent), and whether P̄ is prescribed (the oracle) instead of
  /// the network's.
  std::vector<std::vector<double>> table_, calcium_, segment_calcium_, z_;
  std::vector<std::size_t> instances_;
  std::vector<char> prescribed_;
  std::vector<double> permissivity_, lambda_;
  std::vector<double> y_, y_before_, start_, magnitude_, jump_;
  /// With oscillating modes (next to the alternans the slowest multiplier is near −1).
  circulation::LimitCycleJumps jumps_{[] {
    circulation::LimitCycleExtrapolationSettings s;
    s.oscillating = true;
    return s;
  }()};
  std::unique_ptr<circulation::FixedStepper> stepper_;
  std::unique_ptr<EmulatorLoopStepper> loop_;
  bool loop_stretch_ = false;  ///< lambda_ holds the stretches of y (the last step was the loop's)
  int beat_ = 0, n_ = 0;
  bool recording_ = false, done_ = false;
  std::vector<std::vector<double>> rows_;  ///< the recorded beat
  circulation::Network::Evaluation evaluation_;
  std::vector<double> outputs_;              ///< the chamber models' outputs at a recorded step
  std::chrono::steady_clock::time_point wall_start_, beats_start_;
};

}  // namespace heartemu::surrogate
