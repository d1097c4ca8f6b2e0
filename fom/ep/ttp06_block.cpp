/// @file ttp06_block.cpp
/// Vectorisable TTP06 step (see ttp06_block.hpp). The formulas are those of fom/cell/ttp06.cpp, one
/// node per SIMD lane: branches as selects, no early exits. This file is compiled with -ffast-math
/// -fopenmp-simd (fom/ep/CMakeLists.txt) so that the exp/log calls map to libmvec's vector variants;
/// the kernel has no NaN/inf logic.

#include "fom/ep/ttp06_block.hpp"

#include <cmath>

namespace heartemu::ep {

namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define HEARTEMU_TTP06_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HEARTEMU_TTP06_CLONES
#endif

inline double logistic(double x) { return 1.0 / (1.0 + std::exp(x)); }

/// Instantaneous-buffering factor 1 / (1 + B K / (c + K)^2).
inline double buffer(double total, double K, double c) { return 1.0 / (1.0 + total * K / ((c + K) * (c + K))); }

#define Y(index) y[(index) * B + k]  // state `index` of lane k

HEARTEMU_TTP06_CLONES
void block_kernel(const cell::Ttp06Parameters& p, double* __restrict y, std::size_t n, double dt,
                  const double* __restrict i_stim) {
  using namespace cell::ttp06;
  constexpr std::size_t B = kTtp06Block;
  const double rt_f = p.R * p.T / p.F, f_rt = 1.0 / rt_f;
  const double sqrt_ko = std::sqrt(p.K_o / 5.4);
  const double cm_vcf = p.C_m / (p.V_c * p.F);
  const bool endo = p.cell_type == cell::Ttp06CellType::endo;
  const double s_shift = endo ? 28.0 : 20.0;
  const double nao3 = p.Na_o * p.Na_o * p.Na_o;
  const double ncx_den = (p.K_mNai * p.K_mNai * p.K_mNai + nao3) * (p.K_mCa + p.Ca_o);
  const double i_k_stim_factor = p.stimulus_carried_by_potassium ? 1.0 : 0.0;
#pragma omp simd
  for (std::size_t k = 0; k < B; ++k) {
    const double v = Y(V);
    const double Ca_i = Y(ca_i), Ca_sr = Y(ca_sr), Ca_ss = Y(ca_ss);
    const double Na_i = Y(na_i), K_i = Y(k_i);
    const double E_Na = rt_f * std::log(p.Na_o / Na_i);
    const double E_K = rt_f * std::log(p.K_o / K_i);
    const double E_Ks = rt_f * std::log((p.K_o + p.p_KNa * p.Na_o) / (K_i + p.p_KNa * Na_i));
    const double E_Ca = 0.5 * rt_f * std::log(p.Ca_o / Ca_i);

    // I_Na.
    const double a_m = logistic((-60.0 - v) / 5.0);
    const double b_m = 0.1 * logistic((v + 35.0) / 5.0) + 0.1 * logistic((v - 50.0) / 200.0);
    const double m_root = logistic((-56.86 - v) / 9.03);
    const double m_inf = m_root * m_root, tau_m = a_m * b_m;
    const double hj_root = logistic((v + 71.55) / 7.43);
    const double h_inf = hj_root * hj_root;
    const bool low = v < -40.0;
    const double a_h = low ? 0.057 * std::exp(-(v + 80.0) / 6.8) : 0.0;
    const double b_h = low ? 2.7 * std::exp(0.079 * v) + 3.1e5 * std::exp(0.3485 * v)
                           : 0.77 / (0.13 * (1.0 + std::exp(-(v + 10.66) / 11.1)));
    const double a_j = low ? (-2.5428e4 * std::exp(0.2444 * v) - 6.948e-6 * std::exp(-0.04391 * v)) * (v + 37.78) *
                                 logistic(0.311 * (v + 79.23))
                           : 0.0;
    const double b_j = low ? 0.02424 * std::exp(-0.01052 * v) * logistic(-0.1378 * (v + 40.14))
                           : 0.6 * std::exp(0.057 * v) * logistic(-0.1 * (v + 32.0));
    const double tau_h = 1.0 / (a_h + b_h), tau_j = 1.0 / (a_j + b_j);
    const double gm = Y(m);
    const double i_Na = p.g_Na * gm * gm * gm * Y(h) * Y(j) * (v - E_Na);

    // I_K1.
    const double dv = v - E_K;
    const double a_k1 = 0.1 * logistic(0.06 * (dv - 200.0));
    const double b_k1 = (3.0 * std::exp(0.0002 * (dv + 100.0)) + std::exp(0.1 * (dv - 10.0))) * logistic(-0.5 * dv);
    const double i_K1 = p.g_K1 * sqrt_ko * a_k1 / (a_k1 + b_k1) * dv;

    // I_Kr.
    const double xr1_inf = logistic((-26.0 - v) / 7.0);
    const double tau_xr1 = 450.0 * logistic((-45.0 - v) / 10.0) * 6.0 * logistic((v + 30.0) / 11.5);
    const double xr2_inf = logistic((v + 88.0) / 24.0);
    const double tau_xr2 = 3.0 * logistic((-60.0 - v) / 20.0) * 1.12 * logistic((v - 60.0) / 20.0);
    const double i_Kr = p.g_Kr * sqrt_ko * Y(xr1) * Y(xr2) * (v - E_K);

    // I_Ks.
    const double xs_inf = logistic((-5.0 - v) / 14.0);
    const double tau_xs = 1400.0 / std::sqrt(1.0 + std::exp((5.0 - v) / 6.0)) * logistic((v - 35.0) / 15.0) + 80.0;
    const double gxs = Y(xs);
    const double i_Ks = p.g_Ks * gxs * gxs * (v - E_Ks);

    // I_to.
    const double r_inf = logistic((20.0 - v) / 6.0);
    const double tau_r = 9.5 * std::exp(-(v + 40.0) * (v + 40.0) / 1800.0) + 0.8;
    const double s_inf = logistic((v + s_shift) / 5.0);
    const double tau_s = endo ? 1000.0 * std::exp(-(v + 67.0) * (v + 67.0) / 1000.0) + 8.0
                              : 85.0 * std::exp(-(v + 45.0) * (v + 45.0) / 320.0) + 5.0 * logistic((v - 20.0) / 5.0) + 3.0;
    const double i_to = p.g_to * Y(r) * Y(cell::ttp06::s) * (v - E_K);

    // I_CaL.
    const double d_inf = logistic((-8.0 - v) / 7.5);
    const double tau_d = (1.4 * logistic((-35.0 - v) / 13.0) + 0.25) * (1.4 * logistic((v + 5.0) / 5.0)) +
                         logistic((50.0 - v) / 20.0);
    const double f_inf = logistic((v + 20.0) / 7.0);
    const double tau_f = 1102.5 * std::exp(-(v + 27.0) * (v + 27.0) / 225.0) + 200.0 * logistic((13.0 - v) / 10.0) +
                         180.0 * logistic((v + 30.0) / 10.0) + 20.0;
    const double f2_inf = 0.67 * logistic((v + 35.0) / 7.0) + 0.33;
    const double tau_f2 = 562.0 * std::exp(-(v + 27.0) * (v + 27.0) / 240.0) + 31.0 * logistic((25.0 - v) / 10.0) +
                          80.0 * logistic((v + 30.0) / 10.0);
    const double ss_ratio = Ca_ss / 0.05;
    const double fcass_hill = 1.0 / (1.0 + ss_ratio * ss_ratio);
    const double fcass_inf = 0.6 * fcass_hill + 0.4, tau_fcass = 80.0 * fcass_hill + 2.0;
    const double z = 2.0 * (v - 15.0) * f_rt;
    const bool small = std::abs(z) < 1e-8;
    const double z_over = small ? 1.0 - 0.5 * z : z / std::expm1(small ? 1.0 : z);
    const double ghk = 2.0 * p.F * z_over * (0.25 * Ca_ss * std::exp(z) - p.Ca_o);
    const double i_CaL = p.g_CaL * Y(d) * Y(f) * Y(f2) * Y(fcass) * ghk;

    // Pumps, exchanger, background.
    const double vfrt = v * f_rt;
    const double i_NaK = p.P_NaK * p.K_o / (p.K_o + p.K_mK) * Na_i / (Na_i + p.K_mNa) /
                         (1.0 + 0.1245 * std::exp(-0.1 * vfrt) + 0.0353 * std::exp(-vfrt));
    const double e_g = std::exp(p.gamma_NaCa * vfrt), e_g1 = std::exp((p.gamma_NaCa - 1.0) * vfrt);
    const double i_NaCa = p.k_NaCa * (e_g * Na_i * Na_i * Na_i * p.Ca_o - e_g1 * nao3 * Ca_i * p.alpha_NaCa) /
                          (ncx_den * (1.0 + p.k_sat * e_g1));
    const double i_pCa = p.g_pCa * Ca_i / (Ca_i + p.K_pCa);
    const double i_pK = p.g_pK * (v - E_K) * logistic((25.0 - v) / 5.98);
    const double i_bNa = p.g_bNa * (v - E_Na);
    const double i_bCa = p.g_bCa * (v - E_Ca);
    const double i_ion = i_Na + i_K1 + i_to + i_Kr + i_Ks + i_CaL + i_NaCa + i_NaK + i_pCa + i_pK + i_bNa + i_bCa;

    // Calcium handling.
    const double sr_ratio = p.EC / Ca_sr;
    const double k_casr = p.max_sr - (p.max_sr - p.min_sr) / (1.0 + sr_ratio * sr_ratio);
    const double k1 = p.k1_prime / k_casr, k2 = p.k2_prime * k_casr;
    const double O = k1 * Ca_ss * Ca_ss * Y(rbar) / (p.k3 + k1 * Ca_ss * Ca_ss);
    const double tau_rbar = 1.0 / (k2 * Ca_ss + p.k4), rbar_inf = p.k4 * tau_rbar;
    const double j_rel = p.V_rel * O * (Ca_sr - Ca_ss);
    const double j_up = p.V_maxup / (1.0 + (p.K_up * p.K_up) / (Ca_i * Ca_i));
    const double j_leak = p.V_leak * (Ca_sr - Ca_i);
    const double j_xfer = p.V_xfer * (Ca_ss - Ca_i);
    const double d_ca_i = buffer(p.Buf_c, p.K_bufc, Ca_i) *
                          ((j_leak - j_up) * p.V_sr / p.V_c + j_xfer - 0.5 * (i_bCa + i_pCa - 2.0 * i_NaCa) * cm_vcf);
    const double d_ca_sr = buffer(p.Buf_sr, p.K_bufsr, Ca_sr) * (j_up - j_rel - j_leak);
    const double d_ca_ss = buffer(p.Buf_ss, p.K_bufss, Ca_ss) *
                           (-0.5 * i_CaL * p.C_m / (p.V_ss * p.F) + j_rel * p.V_sr / p.V_ss - j_xfer * p.V_c / p.V_ss);
    const double d_na_i = -(i_Na + i_bNa + 3.0 * i_NaK + 3.0 * i_NaCa) * cm_vcf;
    const double d_k_i = -(i_K1 + i_to + i_Kr + i_Ks + i_pK - 2.0 * i_NaK + i_k_stim_factor * i_stim[k]) * cm_vcf;

    // Update from the old state: gates exponentially, the rest forward Euler.
    Y(m) = m_inf + (Y(m) - m_inf) * std::exp(-dt / tau_m);
    Y(h) = h_inf + (Y(h) - h_inf) * std::exp(-dt / tau_h);
    Y(j) = h_inf + (Y(j) - h_inf) * std::exp(-dt / tau_j);
    Y(xr1) = xr1_inf + (Y(xr1) - xr1_inf) * std::exp(-dt / tau_xr1);
    Y(xr2) = xr2_inf + (Y(xr2) - xr2_inf) * std::exp(-dt / tau_xr2);
    Y(xs) = xs_inf + (Y(xs) - xs_inf) * std::exp(-dt / tau_xs);
    Y(r) = r_inf + (Y(r) - r_inf) * std::exp(-dt / tau_r);
    Y(cell::ttp06::s) = s_inf + (Y(cell::ttp06::s) - s_inf) * std::exp(-dt / tau_s);
    Y(d) = d_inf + (Y(d) - d_inf) * std::exp(-dt / tau_d);
    Y(f) = f_inf + (Y(f) - f_inf) * std::exp(-dt / tau_f);
    Y(f2) = f2_inf + (Y(f2) - f2_inf) * std::exp(-dt / tau_f2);
    Y(fcass) = fcass_inf + (Y(fcass) - fcass_inf) * std::exp(-dt / tau_fcass);
    Y(rbar) = rbar_inf + (Y(rbar) - rbar_inf) * std::exp(-dt / tau_rbar);
    Y(V) = v - dt * (i_ion + i_stim[k]);
    Y(ca_i) = Ca_i + dt * d_ca_i;
    Y(ca_sr) = Ca_sr + dt * d_ca_sr;
    Y(ca_ss) = Ca_ss + dt * d_ca_ss;
    Y(na_i) = Na_i + dt * d_na_i;
    Y(k_i) = K_i + dt * d_k_i;
  }
  (void)n;
}
#undef Y

}  // namespace

void ttp06_rush_larsen_block(const cell::Ttp06Parameters& p, double* y, std::size_t n, double dt,
                             const double* i_stim) {
  block_kernel(p, y, n, dt, i_stim);
}

}  // namespace heartemu::ep
