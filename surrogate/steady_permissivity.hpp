#pragma once
/// @file steady_permissivity.hpp
/// P_ss(d): the raw permissivity of the RDQ20-MF regulatory units (RU) at steady state under the
/// calcium drive d = [Ca²⁺]/K_d(SL), tabulated for an optional network input of the emulator
/// (ChamberNet::steady_input, docs/emulators.md §1).
///
/// Why it is a useful input: the RU steady state depends on d alone (every calcium rate ∝ Koff,
/// every tropomyosin rate ∝ Kbasic, SL only through K_d: test
/// Rdq20Steady.SteadyPermissivityDependsOnTheCalciumDriveAlone), and it is steep (Hill coefficient
/// ≈ 4.75, half-activation at d ≈ 0.795). The mean over a chamber's wall segments of P_ss(d_i), each
/// segment with its own shifted calcium transient, is NOT a function of the mean drive c̄/K_d: it
/// carries what the activation spread does to the quasi-steady permissivity, which a network fed the
/// mean drive alone has to learn from θ. The network then learns the lag of the RU behind it.

#include <memory>
#include <vector>

#include "fom/cell/rdq20_parameters.hpp"

namespace heartemu::surrogate {

/// P_ss on a uniform grid in w = d/(1 + d) ∈ [0, w_max] (all of d ≥ 0 in a bounded variable, the
/// steep part d ∈ [0.3, 2] finely), Catmull–Rom cubic between nodes (C¹), P_ss(w_max) beyond.
class SteadyPermissivity {
 public:
  /// Tabulates the RU steady state of `p` (only Q, mu, gamma matter; the grid is solved at
  /// SL = SL_Kd_ref, where K_d = Kd0). About 15 ms.
  explicit SteadyPermissivity(const cell::Rdq20Parameters& p, int nodes = 513, double w_max = 0.95);
  /// P_ss(d) [-], d ≥ 0 (negative d is read as 0).
  double operator()(double d) const;
  double largest_drive() const { return w_max_ / (1.0 - w_max_); }

 private:
  double w_max_ = 0.95, inverse_h_ = 0.0;
  std::vector<double> P_;  ///< nodes, plus one ghost node at each end (linear extrapolation)
};

/// The table of parameter set `p`, built once per distinct (Q, mu, gamma) in the process and shared
/// (thread-safe).
std::shared_ptr<const SteadyPermissivity> steady_permissivity_table(const cell::Rdq20Parameters& p);

}  // namespace heartemu::surrogate
