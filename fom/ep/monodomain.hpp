#pragma once
/// @file monodomain.hpp
/// The monodomain equation on a distributed P1/P2 space,
///
///   χ (C_m ∂V/∂t + I_ion(V, y)) = ∇·(σ ∇V) + I_app,   n·σ∇V = 0,
///
/// divided by χ C_m: ∂V/∂t = ∇·(D ∇V) − I_ion + s with D = σ/(χ C_m) [mm²/ms] and
/// s = I_app/(χ C_m) [mV/ms]. Discretisation (IMEX / SBDF; docs/models/electrophysiology.md §2):
///
///   BDF1:  (M + Δt K) Vⁿ⁺¹ = M Vⁿ + Δt Lⁿ
///   BDF2:  (3/2 M + Δt K) Vⁿ⁺¹ = M (2Vⁿ − ½Vⁿ⁻¹) + Δt (2Lⁿ − Lⁿ⁻¹)     (first step BDF1)
///
/// with M the (consistent or row-sum lumped) mass matrix, K_ij = ∫ D∇φ_j·∇φ_i and the explicit
/// reaction load L_i = ∫ (−I_ion + s) φ_i:
///   ICI  L = M f, f_j = −I_ion(y_j) + s_j at the nodes (the ionic current interpolated);
///   SVI  L = −∫ I_ion(Σ_j y_j φ_j) φ_i (quadrature on interpolated states) + M s.
/// The gates and concentrations advance node-wise with Rush–Larsen (IonicField::react) at Vⁿ.
/// The linear solve: PETSc KSP (CG) with AMG (hypre BoomerAMG, or GAMG), options prefix `ep_`,
/// warm-started from Vⁿ. Non-conductive cells get no mass and no stiffness; the rows of nodes that
/// touch no conductive cell become identity rows with V = 0.
///
/// The ionic states live at every node of the local vector (owned and shared), which is advanced
/// redundantly on each rank that holds it, so SVI can interpolate over every owned cell.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "fom/ep/ionic_field.hpp"
#include "fom/fe/function_space.hpp"

namespace heartemu::ep {

struct MonodomainOptions {
  double dt = 0.05;              ///< [ms]
  int bdf_order = 1;             ///< 1 or 2
  bool svi = false;              ///< state-variable interpolation (else ionic-current interpolation)
  bool mass_lumping = false;
  std::string ksp_type = "cg";
  std::string pc_type = "hypre";
  double rtol = 1e-9;
  std::string prefix = "ep_";
  double activation_threshold = 0.0;  ///< [mV]
};

struct MonodomainStatistics {
  long long steps = 0;
  long long krylov_iterations = 0;
  double seconds_reaction = 0.0;  ///< ionic model (and SVI load)
  double seconds_solve = 0.0;     ///< right-hand side and KSP solve
  double seconds_assembly = 0.0;
};

class Monodomain {
 public:
  /// `cell_diffusivity` per local cell of `space` [mm²/ms] (zero for non-conductive cells),
  /// `cell_active` per local cell, `node_kind` per local node (local-vector order).
  Monodomain(const fe::FunctionSpace& space, const std::vector<std::array<double, 9>>& cell_diffusivity,
             const std::vector<char>& cell_active, const std::vector<IonicKind>& node_kind,
             const MonodomainOptions& options);

  /// Advances from t to t + dt with applied current s [mV/ms] per local node, given to the ionic
  /// models (held over the step), and optionally a PDE source `load` = ∫ s φ_i over the stimulated
  /// cells [mV/ms · mm³] (a global vector; nullptr for none).
  void step(const std::vector<double>& s, Vec load = nullptr);
  /// ∫_{flagged cells} φ_i dx [mm³] as a global vector (unit source on a set of local cells).
  fe::Vector cell_source(const std::vector<char>& cell_flag) const;

  double time() const { return t_; }
  std::size_t n_local_nodes() const { return v_.size(); }
  /// Potential [mV] of each local node.
  const std::vector<double>& potential() const { return v_; }
  /// First upward crossing of the threshold [ms] per local node (+inf before).
  const std::vector<double>& activation_time() const { return at_; }
  IonicField& ionic() { return ionic_; }
  const MonodomainStatistics& statistics() const { return stats_; }
  /// Global number of dofs.
  PetscInt n_global_dofs() const;
  /// The potential as a global vector of the space (for output).
  void potential_global(Vec out) const;
  /// Any local array (local-vector order) as a global vector (owned entries).
  void local_to_global(const std::vector<double>& local, Vec out) const;
  std::string preconditioner() const { return pc_used_; }

 private:
  void svi_load(const std::vector<double>& s, Vec load);
  void solve(fe::Matrix& A, fe::KrylovSolver& ksp, Vec rhs);
  fe::KrylovSolver make_solver(Mat A);

  const fe::FunctionSpace& space_;
  MonodomainOptions options_;
  IonicField ionic_;
  std::vector<char> cell_active_;
  fe::Matrix M_, A1_, A2_;
  fe::Vector lumped_;  ///< diagonal of the lumped mass (when used)
  fe::KrylovSolver ksp1_, ksp2_;
  fe::Vector V_, rhs_, w_, Lsvi_, Lsvi_old_, load_old_, local_;
  std::vector<double> v_, v_old_, f_, f_old_, s_old_, at_;
  /// (local-vector offset, offset in the owned part of a global vector) of every owned dof: the
  /// local-to-global copy without DMLocalToGlobal, whose INSERT_VALUES path visits every mesh point.
  std::vector<std::pair<PetscInt, PetscInt>> owned_map_;
  double t_ = 0.0;
  MonodomainStatistics stats_;
  std::string pc_used_;
};

}  // namespace heartemu::ep
