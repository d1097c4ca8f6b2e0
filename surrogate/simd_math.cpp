// SIMD kernels of the emulator's per-step network work (compiled with -ffast-math -fopenmp-simd so
// that GCC calls glibc's libmvec for tanh/exp/log1p/expm1; surrogate/CMakeLists.txt). No NaN or inf
// logic here: the caller checks the state. Agrees with the scalar libm versions to a few ulp
// (test EmulatorModel.TorchAndEigenAgreeTo1e6 compares against libtorch).
#include <cmath>
#include <cstddef>

#include "surrogate/latent_chamber.hpp"

// AVX-512 (8 doubles per vector) or AVX2 (4) where the CPU has it, SSE2 otherwise (resolved at load
// time; AVX-512 measured 3 % faster per beat than AVX2 on the EPYC dev machine, biomarkers identical).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define HEARTEMU_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define HEARTEMU_SIMD_CLONES
#endif

namespace heartemu::surrogate {

HEARTEMU_SIMD_CLONES void tanh_in_place(double* x, int n) {
  // tanh x = e/(e + 2), e = expm1(2x): a few ulp, and libmvec's vector expm1 is ~2.5x faster than
  // its vector tanh (measured in the lockstep batch). |x| ≤ 20 (tanh = ±1 to double precision beyond).
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const double e = std::expm1(2.0 * std::fmin(std::fmax(x[i], -20.0), 20.0));
    x[i] = e / (e + 2.0);
  }
}

HEARTEMU_SIMD_CLONES void dense_layer(int rows, int cols, const double* W, const double* b, const double* x, double* y) {
#pragma omp simd
  for (int i = 0; i < rows; ++i) y[i] = b[i];
  for (int j = 0; j < cols; ++j) {
    const double xj = x[j];
    const double* w = W + static_cast<std::ptrdiff_t>(j) * rows;
#pragma omp simd
    for (int i = 0; i < rows; ++i) y[i] += w[i] * xj;
  }
}

HEARTEMU_SIMD_CLONES void dense_layer_lanes(int rows, int cols, const double* W, const double* b, const double* X,
                                          double* Y) {
  constexpr int L = LaneLatentRate::kLanes;
  constexpr int R = 4;  // rows per pass: four independent accumulation chains (one chain is FMA-latency bound)
  int i = 0;
  for (; i + R <= rows; i += R) {
    double acc[R][L];
    for (int r = 0; r < R; ++r) {
#pragma omp simd
      for (int l = 0; l < L; ++l) acc[r][l] = b[i + r];
    }
    for (int j = 0; j < cols; ++j) {
      for (int r = 0; r < R; ++r) {
        const double w = W[static_cast<std::ptrdiff_t>(i + r) * cols + j];
#pragma omp simd
        for (int l = 0; l < L; ++l) acc[r][l] += w * X[j * L + l];
      }
    }
    for (int r = 0; r < R; ++r) {
#pragma omp simd
      for (int l = 0; l < L; ++l) Y[(i + r) * L + l] = acc[r][l];
    }
  }
  for (; i < rows; ++i) {
    double acc[L];
#pragma omp simd
    for (int l = 0; l < L; ++l) acc[l] = b[i];
    for (int j = 0; j < cols; ++j) {
      const double w = W[static_cast<std::ptrdiff_t>(i) * cols + j];
#pragma omp simd
      for (int l = 0; l < L; ++l) acc[l] += w * X[j * L + l];
    }
#pragma omp simd
    for (int l = 0; l < L; ++l) Y[i * L + l] = acc[l];
  }
}

HEARTEMU_SIMD_CLONES void gated_update(const ChamberNet& net, const double* out, double dt, double* z) {
  const int m = net.latent;
  const double inv_tau = 1.0 / net.time_scale;
#pragma omp simd
  for (int i = 0; i < m; ++i) {
    const double a = 1.0 / (1.0 + std::exp(-out[i]));
    const double o = out[m + i];
    const double k = (o > 30.0 ? o : std::log1p(std::exp(o))) * inv_tau;  // softplus / τ
    z[i] += -std::expm1(-k * dt) * (a - z[i]);
  }
}

HEARTEMU_SIMD_CLONES void gated_update_factors_lanes(const ChamberNet& net, const double* DZ, double dt, double* A,
                                                   double* F) {
  constexpr int L = LaneLatentRate::kLanes;
  const int m = net.latent;
  const double inv_tau = 1.0 / net.time_scale;
#pragma omp simd
  for (int e = 0; e < m * L; ++e) {
    A[e] = 1.0 / (1.0 + std::exp(-DZ[e]));
    const double o = DZ[m * L + e];
    const double k = (o > 30.0 ? o : std::log1p(std::exp(o))) * inv_tau;
    F[e] = -std::expm1(-k * dt);
  }
}

}  // namespace heartemu::surrogate
