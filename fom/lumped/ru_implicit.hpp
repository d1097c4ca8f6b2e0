#pragma once
/// @file ru_implicit.hpp
/// The implicit step of the 16 regulatory-unit (RU) states of RDQ20-MF, for the partitioned
/// lumped-heart scheme (partitioned_scheme.hpp).
///
/// Why implicit: the largest RU rate is the cooperative tropomyosin flip Q γ² K_basic (seed sets
/// with lumped.rdq20_rate_scale 10: 2·30²·40 = 72 000 s⁻¹), so an explicit method (fom/cell's rk4
/// Rdq20Stepper) needs ~40 substeps per millisecond and segment, which alone exceeds the 50 ms/beat
/// target.
///
/// Scheme: BDF2 (a0 = 3/2) or implicit Euler (a0 = 1),
///   a0 x − history − h f(t_n+1, x) = 0,   history = b1 x_n + b2 x_n−1,
/// solved by Newton's method with the matrix a0 I − h J (finite-difference J), kept across steps of
/// the same (h, a0) and refreshed when an iteration converges slowly (modified Newton): a step costs
/// 2–3 RU right-hand sides. The RU depend on time through the Ca-binding rate k_on(SL) [Ca] only,
/// given at t_n+1. Linear invariants (Σx = 1) are kept to the Newton tolerance.
/// A linearly implicit alternative (the Rosenbrock method ROS2 with a finite-difference Jacobian or
/// with the frozen mean-field generator) was tried and rejected: at h = 1 ms it does not follow the
/// strongly nonlinear cooperative switch of the mean-field closure (γ = 30) for the stiff seed sets
/// (errors of 30–150 % of the peak tension; docs/models/lumped_heart.md §6).
/// One object per segment (it holds that segment's Newton matrix).

#include "fom/cell/rdq20_model.hpp"

namespace heartemu::lumped {

class RuImplicit {
 public:
  explicit RuImplicit(const cell::Rdq20Kinetics& kinetics) : kinetics_(kinetics) {}
  /// Solves for x[0..15] (in: initial guess, out: x_n+1); false when Newton does not converge
  /// (x unchanged).
  bool solve(double* x, const double* history, double h, double a0, double binding_rate) const;
  const cell::Rdq20Kinetics& kinetics() const { return kinetics_; }
  long rhs_evaluations() const { return rhs_evaluations_; }
  long jacobians() const { return jacobians_; }

 private:
  bool refresh(const double* x, double h, double a0, double binding_rate) const;
  cell::Rdq20Kinetics kinetics_;
  mutable double lu_[cell::kRdq20NumRuStates * cell::kRdq20NumRuStates] = {};
  mutable int pivots_[cell::kRdq20NumRuStates] = {};
  mutable bool valid_ = false;
  mutable double h_ = 0.0, a0_ = 0.0;
  mutable long rhs_evaluations_ = 0, jacobians_ = 0;
};

/// One wall segment's RU on their own, stepped by BDF2 (implicit Euler on the first step) at a fixed
/// step from a prescribed binding rate: the FOM's RU outside the partitioned scheme (the emulator's
/// training augmentation, training/train/ru_response.hpp, and its oracle test).
class RuSegmentStepper {
 public:
  /// Starts at the RDQ20 steady state at (calcium [µM], SL [µm]), isometric.
  RuSegmentStepper(const cell::Rdq20Parameters& p, double calcium, double SL);
  /// One step of dt [s] with the Ca-binding rate k_on(SL) [Ca] [1/s] at the step's end. SolverError
  /// when Newton does not converge.
  void step(double dt, double binding_rate);
  /// Raw permissivity P [-].
  double permissivity() const { return cell::rdq20_raw_permissivity(x_); }

 private:
  RuImplicit solver_;
  cell::Rdq20State x_{};
  cell::Rdq20State previous_{};
  bool has_previous_ = false;
};

}  // namespace heartemu::lumped
