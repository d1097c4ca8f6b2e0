#pragma once
/// @file partitioned_scheme.hpp
/// The fixed-step partitioned time integration of the lumped heart (the default,
/// lumped.integrator = "partitioned"; CVODE on the whole system stays as the accuracy reference).
///
/// The state is the full network state (circulation states, then 20 RDQ20 states per segment), so
/// the beat loop, the recorded series and the cycle test are those of fom/circulation. One step
/// t_n -> t_n+1 = t_n + h:
///  1. Regulatory units (16 states per segment) by BDF2 with Newton (ru_implicit.hpp). Their inputs
///     are [Ca](t_n+1) and SL(t_n+1); SL is extrapolated from the last step's rate (the RU feel SL
///     only through K_d(SL), a weak, non-stiff coupling), so this stage is explicit in the
///     mechanics. It gives P, k_PN, k_NP at t_n+1.
///  2. Crossbridges and circulation together, implicitly, by BDF2 (implicit Euler on the first step
///     and after a restart): the circulation states z (12 without valve inertances) solve
///        (3/2) z − 2 z_n + (1/2) z_n−1 = h f(t_n+1, z)
///     by Newton's method, where each chamber pressure p(V) is evaluated with the active tension of
///     the crossbridge moments solved by the same BDF2 formula at the fibre velocity
///        v = −λ̇,  λ̇ = ((3/2) λ(V) − 2 λ_n + (1/2) λ_n−1)/h,
///     (the XB moments are linear given P, k_PN, k_NP and v: two 2×2 solves per segment). So the
///     force–velocity feedback is fully implicit; no linearisation of T_a in v is needed because
///     the XB solve is exact and cheap. The Newton matrix is a finite-difference Jacobian of the
///     circulation system, kept across steps (modified Newton) and refreshed when an iteration does
///     not converge in a few iterations; a step that still fails is split into halves (implicit
///     Euler, up to 2^6 substeps) and the error names t.
///  3. The XB moments are then set from the converged volumes.
/// Accuracy against CVODE at tight tolerance and cost: docs/models/lumped_heart.md §6.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fom/circulation/network.hpp"
#include "fom/lumped/rdq20_chamber.hpp"

namespace heartemu::lumped {

struct PartitionedOptions {
  int order = 2;               ///< 2 = BDF2 (implicit Euler on the first step), 1 = implicit Euler
  double newton_tolerance = 1e-8;  ///< relative update max_i |δz_i| / max(|z_i|, 1)
};

class PartitionedScheme {
 public:
  /// `full`: the network with the Rdq20Chamber models (state layout). `make_network` builds the same
  /// circulation with the given (stateless) chamber models in place of the RDQ20 chambers.
  using NetworkFactory = std::function<circulation::Network(
      std::map<std::string, std::shared_ptr<const circulation::ChamberModel>>)>;
  PartitionedScheme(const circulation::Network& full,
                    const std::map<std::string, std::shared_ptr<const Rdq20Chamber>>& chambers,
                    const NetworkFactory& make_network, PartitionedOptions options = {});
  ~PartitionedScheme();

  /// Advances the full state y from t to t + h in place. SolverError when even the smallest
  /// substep does not converge. Consecutive calls (t = previous t + h, same h, y as left) use BDF2.
  void step(double t, double h, std::vector<double>& y);
  /// The caller moved y by delta and the trajectory with it (a jump to the extrapolated limit
  /// cycle): the BDF2 history moves too, so the next step stays BDF2.
  void translate_history(const std::vector<double>& delta);
  /// Forget the history: the next step is implicit Euler.
  void reset_history() { has_history_ = false; }

  struct Statistics {
    long steps = 0, newton_iterations = 0, jacobians = 0, substeps = 0, ru_rhs_evaluations = 0, ru_jacobians = 0;
  };
  Statistics statistics() const;

  struct Chamber;  // per-chamber step context (partitioned_scheme.cpp)

 private:
  bool try_step(double t, double h, std::vector<double>& y, int order);
  void step_recursive(double t, double h, std::vector<double>& y, int depth);
  void refresh_matrix(double t_new, double h, double a0, const std::vector<double>& z);

  const circulation::Network& full_;
  std::vector<std::unique_ptr<Chamber>> chambers_;
  std::unique_ptr<circulation::Network> circulation_;  ///< the circulation alone (stateless chambers)
  std::size_t n_c_ = 0;
  PartitionedOptions options_;
  // BDF2 history.
  bool has_history_ = false;
  double history_t_ = 0.0, history_h_ = 0.0;
  std::vector<double> y_prev_, y_last_;
  // Newton.
  std::vector<double> z_, f_, fp_, zp_, history_c_;
  std::vector<double> y_new_, g_, g_try_, d_;
  std::vector<double> matrix_;  ///< LU factors of a0 I − h ∂f/∂z (row-major)
  std::vector<int> pivots_;
  bool matrix_valid_ = false;
  double matrix_h_ = 0.0, matrix_a0_ = 0.0;
  Statistics stats_;
};

}  // namespace heartemu::lumped
