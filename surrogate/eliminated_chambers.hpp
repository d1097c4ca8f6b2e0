#pragma once
/// @file eliminated_chambers.hpp
/// The emulated chambers of one implicit step with their crossbridge moments eliminated
/// (emulator_loop.hpp), evaluated for all chambers at once in SIMD (one lane per chamber;
/// eliminated_chambers.cpp is compiled with -ffast-math so that glibc's libmvec supplies vector
/// cbrt, exp, expm1, log1p). The equations, per chamber at the new volume V of a step with
/// g = γ dt and history terms h_V, h_μ0, h_μ1 (yₙ for implicit Euler, (4yₙ − yₙ₋₁)/3 for BDF2):
///   v_e = V (V ≥ V_s), V_s exp((V − V_s)/V_s) below       effective cavity volume (one_fibre.hpp)
///   λ = ((1 + 3 v_e/V_wall)/(1 + 3 V_cav0/V_wall))^(1/3),  v = −(dλ/dV)(V − h_V)/g
///   r = r0 + α|v| (α max(v, 0) without lengthening detachment)
///   μ0 = (g P μ0_fP + h_μ0)/(1 + g r),  μ1 = (g (P μ1_fP − v μ0) + h_μ1)/(1 + g r)
///   p = (σ_pas(λ) + a_XB μ1 f_SO(SL0 λ)) · ln(1 + V_wall/v_e)/3        [kPa → mmHg]
/// and dp/dV through all of them (exact, for Newton).

#include <vector>

#include "surrogate/latent_chamber.hpp"

namespace heartemu::surrogate {

/// The walls of the chambers, structure-of-arrays (one entry per chamber).
struct EliminatedChamberBlock {
  EliminatedChamberBlock() = default;
  explicit EliminatedChamberBlock(const std::vector<ChamberWall>& walls);
  /// n entries (each to be set).
  explicit EliminatedChamberBlock(int n) { resize(n); }
  void resize(int n);
  /// Entry i from a wall.
  void set(int i, const ChamberWall& w);
  /// Entry i from entry j of other.
  void copy_entry(int i, const EliminatedChamberBlock& other, int j);
  int size() const { return static_cast<int>(V_wall.size()); }
  std::vector<double> V_wall, stretch_denominator /* 1 + 3 V_cav0/V_wall */, K /* 1/(V_wall + 3 V_cav0) */;
  /// Below this V [mL] the cavity is soft (V < V_s) or λ may be below λ_c (the general kernel).
  std::vector<double> V_general;
  std::vector<double> C, k, C_c, k_c, lambda_c;                    ///< passive law
  std::vector<double> r0, alpha, mu0_fP, mu1_fP, a_XB, SL0;        ///< crossbridges
  std::vector<double> LA, LB, LM;                                  ///< single overlap f_SO
  std::vector<double> detach_on_lengthening;                       ///< 1: r = r0 + α|v|, 0: α max(v, 0)
};

/// Per chamber (arrays of block.size()): inputs V [mL], P [-], h_V, h_mu0, h_mu1, g = γ dt [s];
/// outputs p [mmHg], dpdV [mmHg/mL], mu0, mu1, lambda (λ_f).
struct EliminatedChamberArrays {
  const double *V, *P, *h_V, *h_mu0, *h_mu1, *g;
  double *p, *dpdV, *mu0, *mu1, *lambda;
};
/// pressure = false: the moments and λ only (the state at a converged step), p and dpdV untouched.
void evaluate_eliminated_chambers(const EliminatedChamberBlock& block, const EliminatedChamberArrays& a,
                                  bool pressure = true);
/// The same for many entries (the lockstep batch: chambers × lanes): also an AVX-512 clone, which
/// evaluate_eliminated_chambers leaves out (at 8 doubles per vector it would leave the four chambers
/// of one query to the scalar remainder).
void evaluate_eliminated_chambers_wide(const EliminatedChamberBlock& block, const EliminatedChamberArrays& a,
                                       bool pressure = true);

/// The smooth valve law of fom/circulation/blocks.hpp (valve_resistance_and_slope) for n valves at
/// once: R [mmHg s/mL] and dR/d(dp) from the pressure drops dp [mmHg].
void smooth_valve_resistances(int n, const double* log_min, const double* log_max, const double* dp, double* R,
                              double* dR);
/// The same for many valves (valves × lanes), with an AVX-512 clone.
void smooth_valve_resistances_wide(int n, const double* log_min, const double* log_max, const double* dp, double* R,
                                   double* dR);

}  // namespace heartemu::surrogate
