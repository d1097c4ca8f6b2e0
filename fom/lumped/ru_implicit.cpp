#include "fom/lumped/ru_implicit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/small_lu.hpp"

namespace heartemu::lumped {

namespace {
constexpr std::size_t kN = cell::kRdq20NumRuStates;
constexpr double kTolerance = 1e-10;  ///< Newton: max |update| (the states are probabilities)
}  // namespace

bool RuImplicit::refresh(const double* x, double h, double a0, double binding_rate) const {
  double f0[kN], xp[kN], fp[kN];
  cell::rdq20_ru_rhs(x, binding_rate, kinetics_, f0);
  constexpr double eps = 1e-8;
  std::copy(x, x + kN, xp);
  for (std::size_t j = 0; j < kN; ++j) {
    xp[j] = x[j] + eps;
    cell::rdq20_ru_rhs(xp, binding_rate, kinetics_, fp);
    xp[j] = x[j];
    for (std::size_t i = 0; i < kN; ++i) lu_[i * kN + j] = (i == j ? a0 : 0.0) - h * (fp[i] - f0[i]) / eps;
  }
  rhs_evaluations_ += kN + 1;
  ++jacobians_;
  valid_ = small_lu_factor(lu_, pivots_, kN);
  h_ = h;
  a0_ = a0;
  return valid_;
}

bool RuImplicit::solve(double* x, const double* history, double h, double a0, double binding_rate) const {
  double z[kN], f[kN], d[kN];
  // Attempt 0: modified Newton with the matrix of earlier steps (refreshed when convergence is
  // slow); attempt 1: from the initial guess again with a fresh matrix.
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::copy(x, x + kN, z);
    if ((attempt == 1 || !valid_ || h_ != h || a0_ != a0) && !refresh(z, h, a0, binding_rate)) return false;
    double previous = HUGE_VAL;
    for (int it = 0; it < 10; ++it) {
      cell::rdq20_ru_rhs(z, binding_rate, kinetics_, f);
      ++rhs_evaluations_;
      for (std::size_t i = 0; i < kN; ++i) d[i] = history[i] + h * f[i] - a0 * z[i];
      small_lu_solve(lu_, pivots_, d, kN);
      double update = 0.0;
      for (std::size_t i = 0; i < kN; ++i) {
        z[i] += d[i];
        update = std::max(update, std::fabs(d[i]));
      }
      if (!std::isfinite(update)) break;
      if (update < kTolerance) {
        std::copy(z, z + kN, x);
        return true;
      }
      if (update > 0.25 * previous && !refresh(z, h, a0, binding_rate)) break;  // slow: refresh here
      previous = update;
    }
    valid_ = false;
  }
  return false;
}

RuSegmentStepper::RuSegmentStepper(const cell::Rdq20Parameters& p, double calcium, double SL)
    : solver_(cell::make_rdq20_kinetics(p)), x_(cell::rdq20_steady_state(calcium, SL, 0.0, p)) {}

void RuSegmentStepper::step(double dt, double binding_rate) {
  // a0 x+ − (b1 x + b2 x−) = dt f(x+): BDF2 (a0 = 3/2, 2 x − x−/2), implicit Euler on the first step.
  double history[cell::kRdq20NumRuStates];
  double a0 = 1.0;
  for (std::size_t j = 0; j < cell::kRdq20NumRuStates; ++j) history[j] = x_[j];
  if (has_previous_) {
    for (std::size_t j = 0; j < cell::kRdq20NumRuStates; ++j) history[j] = 2.0 * x_[j] - 0.5 * previous_[j];
    a0 = 1.5;
  }
  previous_ = x_;
  has_previous_ = true;
  if (!solver_.solve(x_.data(), history, dt, a0, binding_rate)) {
    throw SolverError("regulatory units: Newton did not converge in a step of " + std::to_string(dt) + " s");
  }
}

}  // namespace heartemu::lumped
