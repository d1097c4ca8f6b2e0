#pragma once
/// @file lane_lu.hpp
/// LU without pivoting of L small n×n matrices at once, stored [(i n + j) L + lane] (L = 1: one
/// row-major matrix), over the structural nonzeros of the factors only. For the Newton matrices of
/// the emulator's loop step (emulator_loop.hpp, emulator_loop_batch.hpp): the same sparsity for
/// every step and lane, so the symbolic factorisation is done once. Without pivoting a pivot may
/// be small: the factorisation reports it (below 1e-12 of its row), and the caller takes the step
/// another way. Internal to heartemu_surrogate; header-only so that each caller's SIMD clones
/// inline it (include it only from sources compiled with -fopenmp-simd, surrogate/CMakeLists.txt).

#include <cstddef>

#include "surrogate/lu_pattern.hpp"
#include "surrogate/simd_clones.hpp"

namespace heartemu::surrogate {

// (std::fmax is a libm call without -ffast-math, and the callers keep IEEE semantics for their NaN
// tests: these compile to vector max/and.)
HEARTEMU_INLINE double max_of(double a, double b) { return a > b ? a : b; }
HEARTEMU_INLINE double magnitude(double a) { return a < 0.0 ? -a : a; }

/// LU without pivoting of the n×n matrices a[(i n + j) L + lane], all lanes, over the structural
/// nonzeros of the factors only (s: the symbolic factorisation); good[lane] = 0 where a pivot is
/// below 1e-12 of the largest entry of its row (or not finite). In place: L below the diagonal (its
/// unit diagonal implied), U above it, and 1/U_kk on it.
template <int L>
HEARTEMU_INLINE void lanes_lu_factor(double* a, int n, const LuPattern& s, bool* good) {
  double inv[L], f[L];
  for (int k = 0; k < n; ++k) {
    double* rk = a + static_cast<std::ptrdiff_t>(k) * n * L;
    double row_max[L];
#pragma omp simd
    for (int l = 0; l < L; ++l) row_max[l] = magnitude(rk[k * L + l]);
    for (int j : s.upper[k]) {
#pragma omp simd
      for (int l = 0; l < L; ++l) row_max[l] = max_of(row_max[l], magnitude(rk[j * L + l]));
    }
#pragma omp simd
    for (int l = 0; l < L; ++l) {
      const double pivot = rk[k * L + l];
      // (false for NaN; an infinite row_max gives inf·1e-12 = inf: false too)
      good[l] = good[l] && magnitude(pivot) > 1e-12 * row_max[l] && row_max[l] - row_max[l] == 0.0;
      inv[l] = 1.0 / pivot;
      rk[k * L + l] = inv[l];  // (the solve multiplies by it)
    }
    for (int i : s.below[k]) {
      double* ri = a + static_cast<std::ptrdiff_t>(i) * n * L;
#pragma omp simd
      for (int l = 0; l < L; ++l) f[l] = (ri[k * L + l] *= inv[l]);
      for (int j : s.upper[k]) {
#pragma omp simd
        for (int l = 0; l < L; ++l) ri[j * L + l] -= f[l] * rk[j * L + l];
      }
    }
  }
}

/// Solves L U x = b in place for all lanes (b[i L + lane]); a as lanes_lu_factor left it (the
/// diagonal holds 1/U_kk).
template <int L>
HEARTEMU_INLINE void lanes_lu_solve(const double* a, int n, const LuPattern& s, double* b) {
  for (int i = 1; i < n; ++i) {
    const double* ri = a + static_cast<std::ptrdiff_t>(i) * n * L;
    for (int j : s.lower[i]) {
#pragma omp simd
      for (int l = 0; l < L; ++l) b[i * L + l] -= ri[j * L + l] * b[j * L + l];
    }
  }
  for (int k = n; k-- > 0;) {
    const double* rk = a + static_cast<std::ptrdiff_t>(k) * n * L;
    for (int j : s.upper[k]) {
#pragma omp simd
      for (int l = 0; l < L; ++l) b[k * L + l] -= rk[j * L + l] * b[j * L + l];
    }
#pragma omp simd
    for (int l = 0; l < L; ++l) b[k * L + l] *= rk[k * L + l];
  }
}

}  // namespace heartemu::surrogate
