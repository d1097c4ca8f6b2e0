#include "fom/ep/monodomain.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/errors.hpp"
#include "fom/fe/assembly.hpp"
#include "fom/fe/lagrange.hpp"
#include "fom/fe/quadrature.hpp"

namespace heartemu::ep {

namespace {
/// The space's geometry is in metres; the operators are assembled in mm³ (and D in mm²/ms), so
/// that M, K and the identity rows of passive nodes have comparable scales.
constexpr double kCubicMillimetresPerCubicMetre = 1e9;
constexpr double kSquareMetresPerSquareMillimetre = 1e-6;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Monodomain::Monodomain(const fe::FunctionSpace& space, const std::vector<std::array<double, 9>>& cell_diffusivity,
                       const std::vector<char>& cell_active, const std::vector<IonicKind>& node_kind,
                       const MonodomainOptions& options)
    : space_(space), options_(options), ionic_(node_kind), cell_active_(cell_active) {
  if (space.n_components() != 1) throw std::invalid_argument("Monodomain: scalar space required");
  if (cell_diffusivity.size() != static_cast<std::size_t>(space.n_cells()) ||
      cell_active.size() != static_cast<std::size_t>(space.n_cells()))
    throw std::invalid_argument("Monodomain: one tensor and one flag per local cell");
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = node_kind.size();
  {
    const PetscInt first = space.first_owned_dof(), n_owned = space.n_owned_dofs();
    std::vector<PetscInt> owner_slot(n, -1);
    for (PetscInt c = 0; c < space.n_cells(); ++c)
      for (int j = 0; j < space.nodes_per_cell(); ++j) {
        const PetscInt g = space.global_dofs(c)[j] - first;
        if (g >= 0 && g < n_owned) owner_slot[space.local_dofs(c)[j]] = g;
      }
    for (std::size_t i = 0; i < n; ++i)
      if (owner_slot[i] >= 0) owned_map_.emplace_back(static_cast<PetscInt>(i), owner_slot[i]);
    if (static_cast<PetscInt>(owned_map_.size()) != n_owned)
      throw std::logic_error("Monodomain: an owned dof belongs to no local cell");
  }
  v_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (const double* y = ionic_.state(i)) v_[i] = y[IonicField::potential_index(node_kind[i])];
  v_old_ = v_;
  f_.assign(n, 0.0);
  f_old_ = f_;
  s_old_ = f_;
  at_.assign(n, std::numeric_limits<double>::infinity());

  // Mass over the conductive cells (exact quadrature, degree 2p).
  M_ = space.create_matrix();
  HEARTEMU_PETSC(MatZeroEntries(M_));
  const fe::ShapeTable mass_table = fe::shape_table(space.degree(), fe::tetrahedron_rule(2 * space.degree()));
  const int nn = space.nodes_per_cell();
  std::vector<PetscScalar> ke(nn * nn);
  for (PetscInt c = 0; c < space.n_cells(); ++c) {
    if (!space.owned_cell(c) || !cell_active[c]) continue;
    std::fill(ke.begin(), ke.end(), 0.0);
    const double det = space.geometry(c).det * kCubicMillimetresPerCubicMetre;
    for (std::size_t q = 0; q < mass_table.rule.size(); ++q) {
      const double* phi = &mass_table.values[q * nn];
      const double w = mass_table.rule.weights[q] * det;
      for (int i = 0; i < nn; ++i)
        for (int j = 0; j < nn; ++j) ke[i * nn + j] += w * phi[i] * phi[j];
    }
    HEARTEMU_PETSC(MatSetValues(M_, nn, space.global_dofs(c), nn, space.global_dofs(c), ke.data(), ADD_VALUES));
  }
  HEARTEMU_PETSC(MatAssemblyBegin(M_, MAT_FINAL_ASSEMBLY));
  HEARTEMU_PETSC(MatAssemblyEnd(M_, MAT_FINAL_ASSEMBLY));

  fe::Matrix K = space.create_matrix();
  fe::assemble_anisotropic_stiffness(space, K, [&](PetscInt cell, double* D) {
    for (int k = 0; k < 9; ++k) D[k] = cell_diffusivity[cell][k] * kSquareMetresPerSquareMillimetre;
  });
  HEARTEMU_PETSC(MatScale(K, kCubicMillimetresPerCubicMetre));

  V_ = space.create_global_vector();
  HEARTEMU_PETSC(VecDuplicate(V_, rhs_.out()));
  HEARTEMU_PETSC(VecDuplicate(V_, w_.out()));
  HEARTEMU_PETSC(VecDuplicate(V_, Lsvi_.out()));
  HEARTEMU_PETSC(VecDuplicate(V_, Lsvi_old_.out()));
  HEARTEMU_PETSC(VecDuplicate(V_, load_old_.out()));
  HEARTEMU_PETSC(VecSet(load_old_, 0.0));
  local_ = space.create_local_vector();
  local_to_global(v_, V_);

  fe::Vector diagonal;
  HEARTEMU_PETSC(VecDuplicate(V_, diagonal.out()));
  if (options_.mass_lumping) {
    HEARTEMU_PETSC(VecDuplicate(V_, lumped_.out()));
    fe::Vector one;
    HEARTEMU_PETSC(VecDuplicate(V_, one.out()));
    HEARTEMU_PETSC(VecSet(one, 1.0));
    HEARTEMU_PETSC(MatMult(M_, one, lumped_));
    HEARTEMU_PETSC(VecCopy(lumped_, diagonal));
  } else {
    HEARTEMU_PETSC(MatGetDiagonal(M_, diagonal));
  }
  // Rows of nodes without conductive cells.
  std::vector<PetscInt> passive_rows;
  {
    PetscInt lo, hi;
    HEARTEMU_PETSC(VecGetOwnershipRange(diagonal, &lo, &hi));
    const PetscScalar* d;
    HEARTEMU_PETSC(VecGetArrayRead(diagonal, &d));
    for (PetscInt r = lo; r < hi; ++r)
      if (PetscRealPart(d[r - lo]) == 0.0) passive_rows.push_back(r);
    HEARTEMU_PETSC(VecRestoreArrayRead(diagonal, &d));
  }
  auto system = [&](double mass_factor) {
    fe::Matrix A;
    HEARTEMU_PETSC(MatDuplicate(K, MAT_COPY_VALUES, A.out()));
    HEARTEMU_PETSC(MatScale(A, options_.dt));
    if (options_.mass_lumping) {
      fe::Vector d;
      HEARTEMU_PETSC(VecDuplicate(lumped_, d.out()));
      HEARTEMU_PETSC(VecCopy(lumped_, d));
      HEARTEMU_PETSC(VecScale(d, mass_factor));
      HEARTEMU_PETSC(MatDiagonalSet(A, d, ADD_VALUES));
    } else {
      HEARTEMU_PETSC(MatAXPY(A, mass_factor, M_, SAME_NONZERO_PATTERN));
    }
    HEARTEMU_PETSC(MatZeroRows(A, static_cast<PetscInt>(passive_rows.size()), passive_rows.data(), 1.0, nullptr,
                               nullptr));
    HEARTEMU_PETSC(MatSetOption(A, MAT_SYMMETRIC, PETSC_TRUE));
    return A;
  };
  A1_ = system(1.0);
  ksp1_ = make_solver(A1_);
  if (options_.bdf_order == 2) {
    A2_ = system(1.5);
    ksp2_ = make_solver(A2_);
  }
  stats_.seconds_assembly = seconds_since(t0);
}

fe::KrylovSolver Monodomain::make_solver(Mat A) {
  fe::KrylovSolver ksp;
  HEARTEMU_PETSC(KSPCreate(space_.comm(), ksp.out()));
  HEARTEMU_PETSC(KSPSetOperators(ksp, A, A));
  HEARTEMU_PETSC(KSPSetType(ksp, options_.ksp_type.c_str()));
  PC pc;
  HEARTEMU_PETSC(KSPGetPC(ksp, &pc));
  pc_used_ = options_.pc_type;
#if defined(PETSC_HAVE_HYPRE)
  if (options_.pc_type == "hypre") {
    HEARTEMU_PETSC(PCSetType(pc, PCHYPRE));
    HEARTEMU_PETSC(PCHYPRESetType(pc, "boomeramg"));
  } else {
    HEARTEMU_PETSC(PCSetType(pc, options_.pc_type.c_str()));
  }
#else
  if (options_.pc_type == "hypre") pc_used_ = "gamg";  // this PETSc has no hypre
  HEARTEMU_PETSC(PCSetType(pc, pc_used_.c_str()));
#endif
  HEARTEMU_PETSC(KSPSetTolerances(ksp, options_.rtol, 1e-50, PETSC_DEFAULT, 10000));
  HEARTEMU_PETSC(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE));
  HEARTEMU_PETSC(KSPSetOptionsPrefix(ksp, options_.prefix.c_str()));
  HEARTEMU_PETSC(KSPSetFromOptions(ksp));
  HEARTEMU_PETSC(KSPSetUp(ksp));
  return ksp;
}

PetscInt Monodomain::n_global_dofs() const { return space_.n_global_dofs(); }

void Monodomain::local_to_global(const std::vector<double>& local, Vec out) const {
  // The owned entries of `local` (what DMLocalToGlobal with INSERT_VALUES copies), written directly.
  PetscScalar* a;
  HEARTEMU_PETSC(VecGetArray(out, &a));
  for (const auto& [i, g] : owned_map_) a[g] = local[i];
  HEARTEMU_PETSC(VecRestoreArray(out, &a));
}

void Monodomain::potential_global(Vec out) const { local_to_global(v_, out); }

void Monodomain::svi_load(const std::vector<double>& s, Vec load) {
  (void)s;
  HEARTEMU_PETSC(VecSet(load, 0.0));
  const fe::ShapeTable t = fe::shape_table(space_.degree(), fe::tetrahedron_rule(2 * space_.degree()));
  const int nn = space_.nodes_per_cell();
  std::vector<double> y, I_nodal(nn);
  std::vector<PetscScalar> be(nn);
  for (PetscInt c = 0; c < space_.n_cells(); ++c) {
    if (!space_.owned_cell(c) || !cell_active_[c]) continue;
    const PetscInt* nodes = space_.local_dofs(c);
    const IonicKind k0 = ionic_.kind(nodes[0]);
    bool same_model = k0 != IonicKind::none;
    for (int j = 1; j < nn; ++j) {
      const IonicKind kj = ionic_.kind(nodes[j]);
      same_model = same_model && ionic_kind_states(kj) == ionic_kind_states(k0) && (kj == IonicKind::crn) == (k0 == IonicKind::crn);
    }
    const std::size_t ns = ionic_kind_states(k0);
    if (!same_model) {  // cell between models: interpolate the nodal currents (ICI) there
      for (int j = 0; j < nn; ++j) {
        const IonicKind kj = ionic_.kind(nodes[j]);
        if (kj == IonicKind::none) { I_nodal[j] = 0.0; continue; }
        std::vector<double> yj(ionic_.state(nodes[j]), ionic_.state(nodes[j]) + ionic_kind_states(kj));
        yj[IonicField::potential_index(kj)] = v_[nodes[j]];
        I_nodal[j] = ionic_.ionic_current(kj, yj.data());
      }
    }
    std::fill(be.begin(), be.end(), 0.0);
    const double det = space_.geometry(c).det * kCubicMillimetresPerCubicMetre;
    for (std::size_t q = 0; q < t.rule.size(); ++q) {
      const double* phi = &t.values[q * nn];
      double I = 0.0;
      if (same_model) {
        y.assign(ns, 0.0);
        for (int j = 0; j < nn; ++j) {
          const double* yj = ionic_.state(nodes[j]);
          for (std::size_t m = 0; m < ns; ++m) y[m] += phi[j] * yj[m];
          y[IonicField::potential_index(k0)] += phi[j] * (v_[nodes[j]] - yj[IonicField::potential_index(k0)]);
        }
        I = ionic_.ionic_current(k0, y.data());
      } else {
        for (int j = 0; j < nn; ++j) I += phi[j] * I_nodal[j];
      }
      const double w = t.rule.weights[q] * det * I;
      for (int i = 0; i < nn; ++i) be[i] += w * phi[i];
    }
    HEARTEMU_PETSC(VecSetValues(load, nn, space_.global_dofs(c), be.data(), ADD_VALUES));
  }
  HEARTEMU_PETSC(VecAssemblyBegin(load));
  HEARTEMU_PETSC(VecAssemblyEnd(load));
}

void Monodomain::solve(fe::Matrix& A, fe::KrylovSolver& ksp, Vec rhs) {
  (void)A;
  HEARTEMU_PETSC(KSPSolve(ksp, rhs, V_));
  KSPConvergedReason reason;
  HEARTEMU_PETSC(KSPGetConvergedReason(ksp, &reason));
  PetscInt its;
  HEARTEMU_PETSC(KSPGetIterationNumber(ksp, &its));
  stats_.krylov_iterations += its;
  if (reason < 0)
    throw SolverError("monodomain: the diffusion solve did not converge at t = " + std::to_string(t_) +
                      " ms (KSP reason " + std::to_string(static_cast<int>(reason)) + ")");
}

fe::Vector Monodomain::cell_source(const std::vector<char>& cell_flag) const {
  fe::Vector b = space_.create_global_vector();
  HEARTEMU_PETSC(VecSet(b, 0.0));
  const fe::ShapeTable t = fe::shape_table(space_.degree(), fe::tetrahedron_rule(space_.degree()));
  const int nn = space_.nodes_per_cell();
  std::vector<PetscScalar> be(nn);
  for (PetscInt c = 0; c < space_.n_cells(); ++c) {
    if (!space_.owned_cell(c) || !cell_flag[c] || !cell_active_[c]) continue;
    std::fill(be.begin(), be.end(), 0.0);
    const double det = space_.geometry(c).det * kCubicMillimetresPerCubicMetre;
    for (std::size_t q = 0; q < t.rule.size(); ++q)
      for (int i = 0; i < nn; ++i) be[i] += t.rule.weights[q] * det * t.values[q * nn + i];
    HEARTEMU_PETSC(VecSetValues(b, nn, space_.global_dofs(c), be.data(), ADD_VALUES));
  }
  HEARTEMU_PETSC(VecAssemblyBegin(b));
  HEARTEMU_PETSC(VecAssemblyEnd(b));
  return b;
}

void Monodomain::step(const std::vector<double>& s, Vec load) {
  const double dt = options_.dt;
  const std::size_t n = v_.size();
  const bool second = options_.bdf_order == 2 && stats_.steps > 0;
  auto t0 = std::chrono::steady_clock::now();
  if (options_.svi) svi_load(s, Lsvi_);
  ionic_.react(dt, v_.data(), s.data(), f_.data());
  stats_.seconds_reaction += seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  // g = the explicit rate multiplying the mass: f (ICI, ionic and applied) or s (SVI, applied only).
  const std::vector<double>& g = options_.svi ? s : f_;
  const std::vector<double>& g_old = options_.svi ? s_old_ : f_old_;
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = second ? 2.0 * v_[i] - 0.5 * v_old_[i] + dt * (2.0 * g[i] - g_old[i]) : v_[i] + dt * g[i];
  local_to_global(w, w_);
  if (options_.mass_lumping) HEARTEMU_PETSC(VecPointwiseMult(rhs_, lumped_, w_));
  else HEARTEMU_PETSC(MatMult(M_, w_, rhs_));
  if (options_.svi) {
    if (second) {
      HEARTEMU_PETSC(VecAXPY(rhs_, -2.0 * dt, Lsvi_));
      HEARTEMU_PETSC(VecAXPY(rhs_, dt, Lsvi_old_));
    } else {
      HEARTEMU_PETSC(VecAXPY(rhs_, -dt, Lsvi_));
    }
    HEARTEMU_PETSC(VecCopy(Lsvi_, Lsvi_old_));
  }
  if (load) {
    if (second) {
      HEARTEMU_PETSC(VecAXPY(rhs_, 2.0 * dt, load));
      HEARTEMU_PETSC(VecAXPY(rhs_, -dt, load_old_));
    } else {
      HEARTEMU_PETSC(VecAXPY(rhs_, dt, load));
    }
    HEARTEMU_PETSC(VecCopy(load, load_old_));
  } else if (second) {
    HEARTEMU_PETSC(VecAXPY(rhs_, -dt, load_old_));
    HEARTEMU_PETSC(VecSet(load_old_, 0.0));
  }
  if (second) solve(A2_, ksp2_, rhs_);
  else solve(A1_, ksp1_, rhs_);
  v_old_ = v_;
  f_old_ = f_;
  s_old_ = s;
  space_.global_to_local(V_, local_);
  const PetscScalar* a;
  HEARTEMU_PETSC(VecGetArrayRead(local_, &a));
  for (std::size_t i = 0; i < n; ++i) v_[i] = PetscRealPart(a[i]);
  HEARTEMU_PETSC(VecRestoreArrayRead(local_, &a));
  stats_.seconds_solve += seconds_since(t0);

  const double t_old = t_;
  ++stats_.steps;
  t_ = static_cast<double>(stats_.steps) * dt;
  const double thr = options_.activation_threshold;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(at_[i])) continue;
    if (v_old_[i] < thr && v_[i] >= thr) at_[i] = t_old + dt * (thr - v_old_[i]) / (v_[i] - v_old_[i]);
  }
}

}  // namespace heartemu::ep
