#pragma once
/// @file emulator_loop.hpp
/// The dedicated time step of an emulator's closed loop (docs/emulators.md §3): the same BDF2 step
/// as circulation::FixedStepper on the same network (circulation states and every chamber's
/// crossbridge moments μ0, μ1), solved ~4× cheaper by exploiting the structure:
///
///  * the moments are eliminated in closed form. At the BDF2 solution the volume rate of a chamber
///    equals the discrete derivative V̇ = (V − h_V)/(γ dt) (the V residual is zero), so given the new
///    volume V the two linear moment equations give
///      μ0 = (γdt P μ0_fP + h_μ0) / (1 + γdt r),  μ1 = (γdt (P μ1_fP − v μ0) + h_μ1) / (1 + γdt r),
///    with v = −(dλ_f/dV) V̇ and r = r0 + α|v|, and the chamber pressure becomes a function of V
///    alone, p_c(V) = wall_pressure(V, a_XB μ1(V) f_SO(SL0 λ_f(V)));
///  * Newton runs on the circulation states only (12 for the closed loop of Regazzoni 2022), with
///    the exact Jacobian (analytic derivatives of p_c, of the valve law and of the branch flows),
///    from the quadratic extrapolation 3yₙ − 3yₙ₋₁ + yₙ₋₂ (linear after a restart), factorised once
///    per step at the predictor (again only if an iteration contracts by less than 1/4), without
///    pivoting over the structural nonzeros of the factors (lane_lu.hpp; a pivot below 1e-12 of its
///    row fails the step, which FixedStepper then takes): 2.0
///    iterations (2.1 with the linear predictor; at a 2.5 ms step 2.1 vs 2.9) and one 12×12 LU per step,
///    instead of 5.1 iterations on the 20 coupled states of FixedStepper.
///
/// The solution is that of FixedStepper (same equations, same Newton tolerance on the circulation
/// states; the moments are exact given V). Supported: every chamber an EmulatedChamber, compliance
/// nodes, R-L branches and valves (with or without inertance), no 3D interfaces. `supported()` says
/// whether a network qualifies; the query falls back to FixedStepper otherwise, and for a step
/// whose Newton iteration fails here (FixedStepper then substeps).

#include <string>
#include <vector>

#include "fom/circulation/circulation_parameters.hpp"
#include "fom/circulation/network.hpp"
#include "surrogate/eliminated_chambers.hpp"
#include "surrogate/lu_pattern.hpp"
#include "surrogate/latent_chamber.hpp"

namespace heartemu::surrogate {

/// Pressure of an emulated chamber at the new volume V of an implicit step, with the moments
/// eliminated, and its derivative dp/dV.
struct ChamberPressureDerivative {
  double p = 0.0;     ///< [mmHg]
  double dpdV = 0.0;  ///< [mmHg/mL]
  double mu0 = 0.0, mu1 = 0.0;
};
/// g = γ dt [s]; h_V, h_mu0, h_mu1 the history terms of the step (yₙ for implicit Euler,
/// (4yₙ − yₙ₋₁)/3 for BDF2); P the permissivity of the step.
ChamberPressureDerivative eliminated_chamber_pressure(const ChamberWall& w, double V, double P, double g, double h_V,
                                                      double h_mu0, double h_mu1);

class EmulatorLoopStepper {
 public:
  /// "" when the network qualifies, else why not.
  static std::string unsupported_reason(const circulation::NetworkDescription& description,
                                        const std::vector<std::string>& emulated_chambers);
  /// walls[c] is the wall of chamber chambers[c]; `network` gives the state order.
  EmulatorLoopStepper(const circulation::Network& network, const circulation::CirculationParameters& p,
                      const std::vector<std::string>& chambers, const std::vector<ChamberWall>& walls);
  /// The permissivity P̄ of chamber chambers[c] (constructor order) for the next step.
  void set_permissivity(std::size_t c, double P) { chamber_P_[slot_[c]] = P; }
  /// The fibre stretch λ_f of chamber chambers[c] at the volume of the last successful step.
  double stretch(std::size_t c) const { return stretch_[slot_[c]]; }
  /// One step of y (the network's full state) over dt: BDF2 after a step of the same dt, implicit
  /// Euler otherwise. false when Newton does not converge (y unchanged, history kept).
  bool step(double dt, std::vector<double>& y);
  /// Tells the stepper that y advanced by another scheme (keeps the BDF2 history consistent).
  void accept_external_step(const std::vector<double>& y_before, double dt);
  void reset() { has_previous_ = has_older_ = false; }
  /// Adds delta to the step history (y moved by delta with its trajectory): BDF2 and the quadratic
  /// predictor go on without a restart.
  void translate_history(const std::vector<double>& delta) {
    for (std::size_t i = 0; i < delta.size(); ++i) {
      if (has_previous_) previous_[i] += delta[i];
      if (has_older_) older_[i] += delta[i];
    }
  }
  /// The state before the last step when that step had this dt (the next step is BDF2), else null.
  const std::vector<double>* history(double dt) const { return has_previous_ && previous_dt_ == dt ? &previous_ : nullptr; }
  void set_newton_tolerance(double tolerance) { tolerance_ = tolerance; }
  long newton_iterations() const { return newton_iterations_; }
  long failed_steps() const { return failed_steps_; }

 private:
  friend class EmulatorLoopBatch;  // the lockstep SIMD step of several queries (emulator_loop_batch.hpp)
  struct Chamber {
    int V = -1, mu0 = -1, mu1 = -1;  ///< indices into y
    int state = -1;                  ///< V's index into x
  };
  struct Node {
    circulation::NodeKind kind;
    int state = -1;    ///< index into the circulation unknowns x
    int chamber = -1;  ///< into chambers_
    double C = 0.0, R_upstream = 0.0;
  };
  struct Branch {
    circulation::BranchKind kind;
    int from = -1, to = -1;  ///< node indices
    int state = -1;          ///< into x (inertial branches)
    double R = 0.0, L = 0.0, R_series = 0.0;
    circulation::ValveLogResistances valve{circulation::ValveParameters{}};
    int valve_slot = -1;  ///< into the valve arrays (valves only)
  };
  /// The chambers' pressures and slopes at the volumes in x (into the chamber arrays; only with
  /// `pressure`), and their moments and stretches.
  void evaluate_chambers(const double* x, double g, bool pressure = true);
  /// F(x) = x − h − g f(x) and, with_jacobian, J = I − g ∂f/∂x at x (n×n row-major).
  void residual_and_jacobian(const double* x, double g, const double* h_full, bool with_jacobian);
  /// The structural nonzeros of J (row-major n×n flags): the diagonal and what
  /// residual_and_jacobian writes.
  std::vector<char> jacobian_pattern() const;
  /// y_before becomes yₙ₋₁ (and yₙ₋₁ becomes yₙ₋₂ when that step had the same dt).
  void shift_history(const std::vector<double>& y_before, double dt);
  std::vector<Chamber> chambers_;  ///< in network node order
  EliminatedChamberBlock block_;   ///< their walls, in the same order
  /// Per chamber (chambers_ order): permissivity of the step, history terms, and what
  /// evaluate_eliminated_chambers returns; stretch_ at the last accepted step.
  std::vector<double> chamber_P_, chamber_V_, chamber_g_, chamber_hV_, chamber_hmu0_, chamber_hmu1_, chamber_p_, chamber_dpdV_,
      chamber_mu0_, chamber_mu1_, chamber_lambda_, stretch_;
  /// Per valve: log10 R_min, log10 R_max, pressure drop, resistance and slope.
  std::vector<double> valve_log_min_, valve_log_max_, valve_dp_, valve_R_, valve_dR_;
  std::vector<int> valve_branches_;
  std::vector<int> slot_;          ///< constructor order -> chambers_
  std::vector<Node> nodes_;
  std::vector<Branch> branches_;
  std::vector<int> unknowns_;  ///< x_k = y[unknowns_[k]]
  circulation::ValveLaw valve_law_;
  double tolerance_ = 1e-8;
  bool has_previous_ = false, has_older_ = false;
  double previous_dt_ = 0.0;
  std::vector<double> previous_, older_, history_, x_, F_, J_, pressure_, dpdx_, flow_, dQdp_, dQdQ_;
  LuPattern lu_;  ///< the structure of J's factors (no pivoting; lane_lu.hpp)
  long newton_iterations_ = 0, failed_steps_ = 0;
};

}  // namespace heartemu::surrogate
