#pragma once
/// @file emulator_loop_batch.hpp
/// The dedicated loop step of EmulatorLoopStepper (emulator_loop.hpp: moments eliminated, Newton
/// on the circulation states with the exact Jacobian) for kLanes queries at once, in lockstep: every
/// array is [entity][lane], so each loop over lanes is one SIMD vector (8 doubles with AVX-512).
/// The queries share the layout of their networks (the same unknowns, nodes, branches and valve
/// law) and differ in every value (walls, R, C, L, valve resistances, history, permissivity, dt
/// history). Per lane the equations, the predictor, the stopping rule and the tolerance are those
/// of the scalar stepper, and so is the LU (no pivoting, over the structural nonzeros of the factors,
/// lane_lu.hpp; a lane whose pivot falls below 1e-12 of its row fails the step: the caller takes it
/// with FixedStepper, as for a scalar Newton failure). What differs: the Jacobian is refreshed for
/// all lanes when one active lane needs it (its contraction rate is above 1/4), and the iterations
/// run until every lane converged or failed; a converged lane is left alone.
/// So a lane's solution agrees with the scalar stepper's to the Newton tolerance (1e-8), not bitwise.

#include <vector>

#include "surrogate/eliminated_chambers.hpp"
#include "surrogate/emulator_loop.hpp"
#include "surrogate/lu_pattern.hpp"

namespace heartemu::surrogate {

class EmulatorLoopBatch {
 public:
  static constexpr int kLanes = 8;
  /// The layout of `prototype` (copied); every lane starts with its values (load() replaces them).
  explicit EmulatorLoopBatch(const EmulatorLoopStepper& prototype);
  /// Whether s has this batch's layout (same unknowns, nodes, branches, valve law, tolerance).
  bool compatible(const EmulatorLoopStepper& s) const;
  /// Lane l takes the values of s (walls, resistances, compliances, inertances, valves).
  void load(int lane, const EmulatorLoopStepper& s);
  /// One step over dt of every lane with active[l]: s[l] is the lane's scalar stepper (its history,
  /// permissivities and counters are read; its iteration and failure counters updated), y[l] its
  /// full network state. On return ok[l] says whether the lane converged: then y[l] holds the new
  /// state (circulation and moments) and lambda[l * nc + c] (nc chambers) the fibre stretch of chamber c
  /// (constructor order of the scalar stepper); else y[l] is unchanged. s[l]'s history is not
  /// shifted: the caller does it (EmulatorLoopStepper::accept_external_step).
  void step(double dt, EmulatorLoopStepper* const* s, std::vector<double>* const* y, const bool* active, bool* ok,
            double* lambda);

 private:
  static constexpr int L = kLanes;
  /// pressure_, dpdx_ of the nodes and F_ (and J_) at x_ (as EmulatorLoopStepper::residual_and_jacobian).
  void residual_and_jacobian(bool with_jacobian);
  void evaluate_chambers(bool pressure);
  const EmulatorLoopStepper prototype_;  ///< the layout (nodes_, branches_, chambers_, unknowns_), a copy
  int n_ = 0;                             ///< circulation unknowns
  LuPattern lu_;                          ///< of J (EmulatorLoopStepper::jacobian_pattern)
  // Values per lane, [entity * L + lane].
  EliminatedChamberBlock walls_;          ///< entry c * L + lane, c in the stepper's chambers_ order
  std::vector<double> inverse_C_;         ///< per node: 1/C (compliance), 1 (chamber)
  std::vector<double> R_, R_series_, inverse_L_;  ///< per branch
  std::vector<double> valve_log_min_, valve_log_max_;  ///< per valve
  std::vector<circulation::ValveLogResistances> valves_;  ///< per valve and lane (the ideal law)
  // Per step and iteration, [entity * L + lane].
  std::vector<double> g_, chamber_g_, history_, x_, F_, J_, pressure_, dpdx_;
  std::vector<double> chamber_V_, chamber_P_, chamber_hV_, chamber_hmu0_, chamber_hmu1_, chamber_p_, chamber_dpdV_,
      chamber_mu0_, chamber_mu1_, chamber_lambda_;
  std::vector<double> valve_dp_, valve_R_, valve_dR_;
};

}  // namespace heartemu::surrogate
