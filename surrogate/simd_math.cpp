// SIMD kernels of the emulator's per-step network work (compiled with -ffast-math -fopenmp-simd so
// that GCC calls glibc's libmvec for tanh/exp/log1p/expm1; surrogate/CMakeLists.txt). No NaN or inf
// logic here: the caller checks the state. Agrees with the scalar libm versions to a few ulp
// (test EmulatorModel.TorchAndEigenAgreeTo1e6 compares against libtorch).
#include <cmath>
#include <cstddef>

#include "surrogate/latent_chamber.hpp"

// AVX-512 (8 doubles per vector) or AVX2 (4) where the CPU has it, SSE2 otherwise (resolved at load
// time; AVX-512 measured 3 % faster per beat than AVX2 on the EPYC dev machine, biomarkers identical).
#include "surrogate/simd_clones.hpp"

namespace heartemu::surrogate {

HEARTEMU_CLONES_WIDE void tanh_in_place(double* x, int n) {
  // tanh x = e/(e + 2), e = expm1(2x): a few ulp, and libmvec's vector expm1 is ~2.5x faster than
  // its vector tanh (measured in the lockstep batch). |x| ≤ 20 (tanh = ±1 to double precision beyond).
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const double e = std::expm1(2.0 * std::fmin(std::fmax(x[i], -20.0), 20.0));
    x[i] = e / (e + 2.0);
  }
}

namespace {

/// y = W x + b for R rows (a multiple of the vector width): the accumulators stay in registers (a
/// runtime row count kept them on the stack, a store-to-load chain per FMA), in two chains (even and
/// odd columns; one chain is bound by the FMA latency).
template <int R>
HEARTEMU_INLINE void dense_fixed_rows(int cols, const double* W, const double* b, const double* x, double* y) {
  double even[R], odd[R];
#pragma omp simd
  for (int i = 0; i < R; ++i) even[i] = b[i], odd[i] = 0.0;
  int j = 0;
  for (; j + 2 <= cols; j += 2) {
    const double x0 = x[j], x1 = x[j + 1];
    const double* w0 = W + static_cast<std::ptrdiff_t>(j) * R;
    const double* w1 = w0 + R;
#pragma omp simd
    for (int i = 0; i < R; ++i) even[i] += w0[i] * x0, odd[i] += w1[i] * x1;
  }
  if (j < cols) {
    const double xj = x[j];
    const double* w = W + static_cast<std::ptrdiff_t>(j) * R;
#pragma omp simd
    for (int i = 0; i < R; ++i) even[i] += w[i] * xj;
  }
#pragma omp simd
  for (int i = 0; i < R; ++i) y[i] = even[i] + odd[i];
}

}  // namespace

HEARTEMU_CLONES_WIDE void dense_layer(int rows, int cols, const double* W, const double* b, const double* x, double* y) {
  // The exported layers' rows are padded to a multiple of 8 (ExportedLatentRate): 8 and 16 for the
  // shipped networks. 0.81 -> 0.68 ms per beat (benchmark, session 19, both cores busy).
  switch (rows) {
    case 8: return dense_fixed_rows<8>(cols, W, b, x, y);
    case 16: return dense_fixed_rows<16>(cols, W, b, x, y);
    case 24: return dense_fixed_rows<24>(cols, W, b, x, y);
    case 32: return dense_fixed_rows<32>(cols, W, b, x, y);
    default: break;
  }
#pragma omp simd
  for (int i = 0; i < rows; ++i) y[i] = b[i];
  for (int j = 0; j < cols; ++j) {
    const double xj = x[j];
    const double* w = W + static_cast<std::ptrdiff_t>(j) * rows;
#pragma omp simd
    for (int i = 0; i < rows; ++i) y[i] += w[i] * xj;
  }
}

namespace {

/// Rows i .. i + R − 1 of Y = W X + b over the lanes: R independent accumulation chains (one chain
/// is bound by the FMA latency).
template <int R>
HEARTEMU_INLINE void dense_rows_lanes(int i, int cols, const double* W, const double* b, const double* X, double* Y) {
  constexpr int L = LaneLatentRate::kLanes;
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

/// The gate σ(o_a) and the factor 1 − exp(−softplus(o_k) dt/τ) of the gated update.
HEARTEMU_INLINE void gate_and_factor(double o_a, double o_k, double dt_over_tau, double& gate, double& factor) {
  gate = 1.0 / (1.0 + std::exp(-o_a));
  const double softplus = o_k > 30.0 ? o_k : std::log1p(std::exp(o_k));
  factor = -std::expm1(-softplus * dt_over_tau);
}

}  // namespace

HEARTEMU_CLONES_WIDE void dense_layer_lanes(int rows, int cols, const double* W, const double* b, const double* X,
                                          double* Y) {
  int i = 0;
  for (; i + 4 <= rows; i += 4) dense_rows_lanes<4>(i, cols, W, b, X, Y);
  for (; i < rows; ++i) dense_rows_lanes<1>(i, cols, W, b, X, Y);
}

HEARTEMU_CLONES_WIDE void gated_update(const ChamberNet& net, const double* out, double dt, double* z) {
  const int m = net.latent;
  const double dt_over_tau = dt / net.time_scale;
#pragma omp simd
  for (int i = 0; i < m; ++i) {
    double a, f;
    gate_and_factor(out[i], out[m + i], dt_over_tau, a, f);
    z[i] += f * (a - z[i]);
  }
}

HEARTEMU_CLONES_WIDE void gated_update_factors_lanes(const ChamberNet& net, const double* DZ, double dt, double* A,
                                                   double* F) {
  constexpr int L = LaneLatentRate::kLanes;
  const int m = net.latent;
  const double dt_over_tau = dt / net.time_scale;
#pragma omp simd
  for (int e = 0; e < m * L; ++e) gate_and_factor(DZ[e], DZ[m * L + e], dt_over_tau, A[e], F[e]);
}

}  // namespace heartemu::surrogate
