// Compiled with -ffast-math -fopenmp-simd (surrogate/CMakeLists.txt) so that the loops over chambers
// and valves call glibc's vector cbrt/exp/expm1/log1p/atan. No NaN or inf logic here (the stepper
// checks its updates), and no inline function of another header is called here: under -ffast-math
// its out-of-line copy could be the one the linker keeps for every other translation unit.
#include "surrogate/eliminated_chambers.hpp"

#include <algorithm>
#include <cmath>

// One query's four chambers and four valves: HEARTEMU_CLONES_AVX2 (one AVX2 vector each); the
// lockstep batch's chambers × lanes: the _wide entry points, HEARTEMU_CLONES_WIDE (simd_clones.hpp).
#include "surrogate/simd_clones.hpp"

namespace heartemu::surrogate {

EliminatedChamberBlock::EliminatedChamberBlock(const std::vector<ChamberWall>& walls) {
  resize(static_cast<int>(walls.size()));
  for (std::size_t i = 0; i < walls.size(); ++i) set(static_cast<int>(i), walls[i]);
}

namespace {
/// Every per-entry array of the block, once.
constexpr std::vector<double> EliminatedChamberBlock::* kEntryArrays[] = {
    &EliminatedChamberBlock::V_wall, &EliminatedChamberBlock::stretch_denominator, &EliminatedChamberBlock::K,
    &EliminatedChamberBlock::V_general, &EliminatedChamberBlock::C, &EliminatedChamberBlock::k,
    &EliminatedChamberBlock::C_c, &EliminatedChamberBlock::k_c, &EliminatedChamberBlock::lambda_c,
    &EliminatedChamberBlock::r0, &EliminatedChamberBlock::alpha, &EliminatedChamberBlock::mu0_fP,
    &EliminatedChamberBlock::mu1_fP, &EliminatedChamberBlock::a_XB, &EliminatedChamberBlock::SL0,
    &EliminatedChamberBlock::LA, &EliminatedChamberBlock::LB, &EliminatedChamberBlock::LM,
    &EliminatedChamberBlock::detach_on_lengthening};
}  // namespace

void EliminatedChamberBlock::resize(int n) {
  for (auto array : kEntryArrays) (this->*array).assign(static_cast<std::size_t>(n), 0.0);
}

void EliminatedChamberBlock::copy_entry(int i, const EliminatedChamberBlock& o, int j) {
  for (auto array : kEntryArrays) (this->*array)[i] = (o.*array)[j];
}

void EliminatedChamberBlock::set(int i, const ChamberWall& w) {
  const auto& geo = w.geometry;
  V_wall[i] = geo.V_wall;
  stretch_denominator[i] = 1.0 + 3.0 * geo.V_cav0 / geo.V_wall;
  K[i] = 1.0 / (geo.V_wall + 3.0 * geo.V_cav0);
  C[i] = w.passive.C;
  k[i] = w.passive.k;
  C_c[i] = w.passive.C_c;
  k_c[i] = w.passive.k_c;
  lambda_c[i] = w.passive.lambda_c;
  // λ = λ_c at v_e = V_wall (λ_c³ (1 + 3 V_cav0/V_wall) − 1)/3; a relative margin for rounding.
  const double lc = w.passive.lambda_c;
  const double V_compressive = geo.V_wall * (lc * lc * lc * stretch_denominator[i] - 1.0) / 3.0;
  V_general[i] = std::max(lumped::kSoftCavityVolume, V_compressive * (1.0 + 1e-9) + 1e-9);
  r0[i] = w.rdq20.r0;
  alpha[i] = w.rdq20.alpha;
  mu0_fP[i] = w.rdq20.mu0_fP;
  mu1_fP[i] = w.rdq20.mu1_fP;
  a_XB[i] = w.rdq20.a_XB;
  SL0[i] = w.rdq20.SL0;
  LA[i] = w.rdq20.LA;
  LB[i] = w.rdq20.LB;
  LM[i] = w.rdq20.LM;
  detach_on_lengthening[i] = w.lengthening_detachment ? 1.0 : 0.0;
}

namespace {
/// kGeneral false: every V ≥ V_s (no soft cavity) and above the volume of the compressive branch,
/// so two of the five transcendental functions drop out (the common case; same values).
/// kPressure false: the moments and λ only (p, dpdV untouched).
template <bool kGeneral, bool kPressure>
HEARTEMU_INLINE void eliminated_chambers(const EliminatedChamberBlock& b, const EliminatedChamberArrays& a) {
  constexpr double Vs = lumped::kSoftCavityVolume;
  const int n = b.size();
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    // Effective cavity volume and its first two derivatives in V (one_fibre.hpp).
    const double V = a.V[i];
    const double g = a.g[i];
    double ve = V, s = 1.0, ds = 0.0;  // v_e, dve/dV, d²ve/dV²
    if constexpr (kGeneral) {
      const bool soft = V < Vs;
      const double soft_volume = Vs * std::exp(std::fmax((V - Vs) / Vs, -50.0));  // (no call in a branch: SIMD)
      ve = soft ? soft_volume : V;
      s = soft ? ve / Vs : 1.0;
      ds = soft ? s / Vs : 0.0;
    }
    // Fibre stretch, dλ/dV and d²λ/dV².
    const double Vw = b.V_wall[i];
    const double lambda = std::cbrt((1.0 + 3.0 * ve / Vw) / b.stretch_denominator[i]);
    const double l2 = lambda * lambda;
    const double K = b.K[i];
    const double dl = s * K / l2;
    const double ddl = K * (ds / l2 - 2.0 * s * dl / (l2 * lambda));
    // Shortening velocity from the step's discrete volume rate, detachment rate.
    const double Vdot = (V - a.h_V[i]) / g;
    const double v = -dl * Vdot;
    const double dv = -(ddl * Vdot + dl / g);
    const bool symmetric = b.detach_on_lengthening[i] > 0.5;
    const double speed = symmetric ? std::fabs(v) : std::fmax(v, 0.0);
    const double dspeed = symmetric ? (v >= 0.0 ? dv : -dv) : (v > 0.0 ? dv : 0.0);
    const double r = b.r0[i] + b.alpha[i] * speed;
    const double dr = b.alpha[i] * dspeed;
    // The two linear moment equations of the step, solved at V.
    const double D = 1.0 + g * r;
    const double P = a.P[i];
    const double mu0 = (g * P * b.mu0_fP[i] + a.h_mu0[i]) / D;
    const double dmu0 = -mu0 * g * dr / D;
    const double mu1 = (g * (P * b.mu1_fP[i] - v * mu0) + a.h_mu1[i]) / D;
    const double dmu1 = (-g * (dv * mu0 + v * dmu0) - mu1 * g * dr) / D;
    if constexpr (kPressure) {
      // Single-overlap function f_SO(SL) of RDQ20 and its slope (fom/cell/rdq20_model.cpp).
      const double SL = b.SL0[i] * lambda;
      const double LA = b.LA[i], LB = b.LB[i], LM = b.LM[i];
      const double h = 0.5 * (LM - LB);
      // f is continuous and piecewise linear: rising (LA, LM], rising at half the slope to 1 at
      // 2LA − LB, 1 up to 2LA + LB, falling to 0 at 2LA + LM; hence the min/max form (no branches).
      const double rise = std::fmin((SL - LA) / h, (SL + LM - 2.0 * LA) / (2.0 * h));
      const double f = std::fmax(0.0, std::fmin(std::fmin(rise, 1.0), (LM + 2.0 * LA - SL) / (2.0 * h)));
      // Its slope with the intervals closed on the left, as rdq20_single_overlap_derivative.
      const bool steep = (SL >= LA) & (SL < LM);
      const bool gentle = (SL >= LM) & (SL < 2.0 * LA - LB);
      const bool falling = (SL >= 2.0 * LA + LB) & (SL < 2.0 * LA + LM);
      const double df_dSL = steep ? 1.0 / h : gentle ? 0.5 / h : falling ? -0.5 / h : 0.0;
      const double Ta = b.a_XB[i] * mu1 * f;
      const double dTa = b.a_XB[i] * (dmu1 * f + mu1 * df_dSL * b.SL0[i] * dl);
      // Passive fibre stress (exponential law and compressive branch, one_fibre.hpp).
      const double e = std::expm1(b.k[i] * (lambda - 1.0));
      double sigma = b.C[i] * e;
      double dsigma = b.C[i] * b.k[i] * (e + 1.0);
      if constexpr (kGeneral) {
        const double u = b.k_c[i] * (b.lambda_c[i] - lambda);
        const double eu = std::expm1(u);
        const bool compressed = lambda < b.lambda_c[i];
        const double C_c = b.C_c[i], k_c = b.k_c[i];  // (loaded outside the selects: SIMD)
        sigma -= compressed ? C_c * (eu - u) : 0.0;
        dsigma += compressed ? C_c * k_c * eu : 0.0;
      }
      // Cavity pressure p = σ ln(1 + V_wall/v_e)/3.
      const double total = sigma + Ta;
      const double dtotal = dsigma * dl + dTa;
      const double G = std::log1p(Vw / ve) / 3.0;
      const double dG = -Vw * s / (3.0 * ve * (ve + Vw));
      a.p[i] = lumped::kMmHgPerKPa * total * G;
      a.dpdV[i] = lumped::kMmHgPerKPa * (dtotal * G + total * dG);
    }
    a.mu0[i] = mu0;
    a.mu1[i] = mu1;
    a.lambda[i] = lambda;
  }
}

/// Whether an entry is soft (V < V_s) or may be on the compressive branch (V below the volume at
/// λ_c: v_e ≥ V, so V ≥ that volume rules it out).
HEARTEMU_INLINE bool needs_general(const EliminatedChamberBlock& b, const double* V) {
  bool any = false;
  for (int i = 0; i < b.size(); ++i) any |= V[i] < b.V_general[i];
  return any;
}

HEARTEMU_INLINE void dispatch(const EliminatedChamberBlock& b, const EliminatedChamberArrays& a, bool pressure) {
  const bool general = needs_general(b, a.V);
  if (general && pressure) eliminated_chambers<true, true>(b, a);
  if (!general && pressure) eliminated_chambers<false, true>(b, a);
  if (general && !pressure) eliminated_chambers<true, false>(b, a);
  if (!general && !pressure) eliminated_chambers<false, false>(b, a);
}

}  // namespace

HEARTEMU_CLONES_AVX2 void evaluate_eliminated_chambers(const EliminatedChamberBlock& b, const EliminatedChamberArrays& a,
                                                       bool pressure) {
  dispatch(b, a, pressure);
}

HEARTEMU_CLONES_WIDE void evaluate_eliminated_chambers_wide(const EliminatedChamberBlock& b,
                                                            const EliminatedChamberArrays& a, bool pressure) {
  dispatch(b, a, pressure);
}

namespace {
HEARTEMU_INLINE void smooth_valves(int n, const double* log_min, const double* log_max, const double* dp, double* R,
                                   double* dR) {
  constexpr double pi = 3.14159265358979323846;
  constexpr double ln10 = 2.30258509299404568402;
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const double s = 100.0 * pi * dp[i];
    const double h = 0.5 - std::atan(s) / pi;  // H(−dp)
    const double span = log_max[i] - log_min[i];
    R[i] = std::exp(ln10 * (log_min[i] + span * h));
    dR[i] = R[i] * ln10 * span * (-100.0 / (1.0 + s * s));
  }
}
}  // namespace

HEARTEMU_CLONES_AVX2 void smooth_valve_resistances(int n, const double* log_min, const double* log_max,
                                                   const double* dp, double* R, double* dR) {
  smooth_valves(n, log_min, log_max, dp, R, dR);
}

HEARTEMU_CLONES_WIDE void smooth_valve_resistances_wide(int n, const double* log_min, const double* log_max,
                                                        const double* dp, double* R, double* dR) {
  smooth_valves(n, log_min, log_max, dp, R, dR);
}

}  // namespace heartemu::surrogate
