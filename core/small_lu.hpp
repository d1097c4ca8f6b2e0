#pragma once
/// @file small_lu.hpp
/// Dense LU factorisation with partial pivoting of a small row-major n×n matrix, the solve, and the
/// Newton update with its stopping measure,
/// for small Newton matrices: the lumped heart's partitioned scheme (n = 16 for the regulatory
/// units, 12-14 for the circulation) and the circulation's fixed-step implicit schemes. Plain loops:
/// at these sizes they beat a general library's dispatch.

#include <cmath>
#include <cstddef>
#include <utility>

namespace heartemu {

/// Factorises a (row-major, n×n) in place: P a = L U, L unit lower. false if a pivot is 0 or not finite.
inline bool small_lu_factor(double* a, int* pivots, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < n; ++i) {
      if (std::fabs(a[i * n + k]) > std::fabs(a[p * n + k])) p = i;
    }
    pivots[k] = static_cast<int>(p);
    if (p != k) {
      for (std::size_t j = 0; j < n; ++j) std::swap(a[k * n + j], a[p * n + j]);
    }
    const double pivot = a[k * n + k];
    if (!(std::fabs(pivot) > 0.0) || !std::isfinite(pivot)) return false;
    const double inv = 1.0 / pivot;
    for (std::size_t i = k + 1; i < n; ++i) {
      const double factor = (a[i * n + k] *= inv);
      if (factor == 0.0) continue;
      for (std::size_t j = k + 1; j < n; ++j) a[i * n + j] -= factor * a[k * n + j];
    }
  }
  return true;
}

/// Solves L U x = P b in place (b becomes x).
inline void small_lu_solve(const double* a, const int* pivots, double* b, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    if (static_cast<std::size_t>(pivots[k]) != k) std::swap(b[k], b[pivots[k]]);
  }
  for (std::size_t i = 1; i < n; ++i) {
    double s = b[i];
    for (std::size_t j = 0; j < i; ++j) s -= a[i * n + j] * b[j];
    b[i] = s;
  }
  for (std::size_t k = n; k-- > 0;) {
    double s = b[k];
    for (std::size_t j = k + 1; j < n; ++j) s -= a[k * n + j] * b[j];
    b[k] = s / a[k * n + k];
  }
}

/// z += δ; returns the Newton stopping measure max_i |δ_i| / max(|z_i|, 1) of the updated z
/// (relative for large entries, absolute for small ones), as both fixed-step Newton solvers use it;
/// NaN when an entry of δ or z is not finite.
inline double apply_newton_update(double* z, const double* delta, std::size_t n) {
  double update = 0.0;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    z[i] += delta[i];
    finite = finite && std::isfinite(z[i]);
    // (comparisons rather than std::fmax, a libm call without -ffast-math: the same values where
    // finite, and a non-finite entry returns NaN below)
    const double magnitude = std::fabs(z[i]), u = std::fabs(delta[i]) / (magnitude > 1.0 ? magnitude : 1.0);
    update = u > update ? u : update;
  }
  return finite ? update : NAN;
}

}  // namespace heartemu
