"""TTP06 epicardial cell (ten Tusscher & Panfilov 2006, Am J Physiol 291:H1088), vectorised over nodes.

A numpy restatement of heartemu's fom/cell/ttp06.cpp (the CellML encoding ten_tusscher_model_2006_epi):
the same state order, parameters, initial state and the same Rush-Larsen step (gates m ... Rbar
exponential, V and the concentrations forward Euler, the stimulus carried by K+), so that the
FEniCSx side-by-side benchmark integrates exactly the ionic model that heartemu's IonicField::react
integrates. State array y has shape (19, n): one column per node.
"""
import numpy as np

(V, M, H, J, XR1, XR2, XS, R, S, D, F, F2, FCASS, RBAR, CA_I, CA_SR, CA_SS, NA_I, K_I) = range(19)
N_STATES = 19
GATES = list(range(M, RBAR + 1))

# Parameters of the epicardial cell (fom/cell/ttp06.hpp, Ttp06Parameters with cell_type epi).
P = dict(R=8314.472, T=310.0, F=96485.3415, C_m=0.185, V_c=0.016404, V_sr=0.001094, V_ss=0.00005468,
         K_o=5.4, Na_o=140.0, Ca_o=2.0, g_Na=14.838, g_K1=5.405, g_to=0.294, g_Kr=0.153, g_Ks=0.392,
         p_KNa=0.03, g_CaL=3.98e-5, g_bNa=2.9e-4, g_bCa=5.92e-4, g_pCa=0.1238, K_pCa=5.0e-4, g_pK=0.0146,
         P_NaK=2.724, K_mK=1.0, K_mNa=40.0, k_NaCa=1000.0, k_sat=0.1, alpha_NaCa=2.5, gamma_NaCa=0.35,
         K_mCa=1.38, K_mNai=87.5, V_rel=0.102, V_leak=3.6e-4, V_xfer=3.8e-3, V_maxup=6.375e-3, K_up=2.5e-4,
         k1_prime=0.15, k2_prime=0.045, k3=0.060, k4=0.005, EC=1.5, max_sr=2.5, min_sr=1.0, Buf_c=0.2,
         K_bufc=0.001, Buf_sr=10.0, K_bufsr=0.3, Buf_ss=0.4, K_bufss=2.5e-4)

# CellML initial state of ten_tusscher_model_2006_epi.
INITIAL = np.array([-85.23, 0.00172, 0.7444, 0.7045, 0.00621, 0.4712, 0.0095, 2.42e-8, 0.999998, 3.373e-5,
                    0.7888, 0.9755, 0.9953, 0.9073, 1.26e-4, 3.64, 3.6e-4, 8.604, 136.89])


def initial_state(n):
    return np.repeat(INITIAL[:, None], n, axis=1).copy()


def _logistic(x):
    return 1.0 / (1.0 + np.exp(x))


def _buffer(total, K, c):
    return 1.0 / (1.0 + total * K / ((c + K) * (c + K)))


def rush_larsen_step(y, dt, i_stim=0.0, p=P):
    """One Rush-Larsen step of length dt [ms] in place; returns I_ion [pA/pF] at the old state."""
    v = y[V]
    rt_f = p["R"] * p["T"] / p["F"]
    f_rt = 1.0 / rt_f
    Ca_i, Ca_sr, Ca_ss, Na_i, K_i = y[CA_I], y[CA_SR], y[CA_SS], y[NA_I], y[K_I]
    E_Na = rt_f * np.log(p["Na_o"] / Na_i)
    E_K = rt_f * np.log(p["K_o"] / K_i)
    E_Ks = rt_f * np.log((p["K_o"] + p["p_KNa"] * p["Na_o"]) / (K_i + p["p_KNa"] * Na_i))
    E_Ca = 0.5 * rt_f * np.log(p["Ca_o"] / Ca_i)
    x_inf = {}
    tau = {}
    # I_Na.
    a_m = _logistic((-60.0 - v) / 5.0)
    b_m = 0.1 * _logistic((v + 35.0) / 5.0) + 0.1 * _logistic((v - 50.0) / 200.0)
    m_root = _logistic((-56.86 - v) / 9.03)
    x_inf[M] = m_root * m_root
    tau[M] = a_m * b_m
    hj_root = _logistic((v + 71.55) / 7.43)
    x_inf[H] = hj_root * hj_root
    x_inf[J] = x_inf[H]
    low = v < -40.0
    a_h = np.where(low, 0.057 * np.exp(-(v + 80.0) / 6.8), 0.0)
    b_h = np.where(low, 2.7 * np.exp(0.079 * v) + 3.1e5 * np.exp(0.3485 * v),
                   0.77 / (0.13 * (1.0 + np.exp(-(v + 10.66) / 11.1))))
    a_j = np.where(low, (-2.5428e4 * np.exp(0.2444 * v) - 6.948e-6 * np.exp(-0.04391 * v)) * (v + 37.78)
                   * _logistic(0.311 * (v + 79.23)), 0.0)
    b_j = np.where(low, 0.02424 * np.exp(-0.01052 * v) * _logistic(-0.1378 * (v + 40.14)),
                   0.6 * np.exp(0.057 * v) * _logistic(-0.1 * (v + 32.0)))
    tau[H] = 1.0 / (a_h + b_h)
    tau[J] = 1.0 / (a_j + b_j)
    i_Na = p["g_Na"] * y[M] ** 3 * y[H] * y[J] * (v - E_Na)
    # I_K1.
    dv = v - E_K
    a_k1 = 0.1 * _logistic(0.06 * (dv - 200.0))
    b_k1 = (3.0 * np.exp(0.0002 * (dv + 100.0)) + np.exp(0.1 * (dv - 10.0))) * _logistic(-0.5 * dv)
    i_K1 = p["g_K1"] * np.sqrt(p["K_o"] / 5.4) * a_k1 / (a_k1 + b_k1) * dv
    # I_Kr.
    x_inf[XR1] = _logistic((-26.0 - v) / 7.0)
    tau[XR1] = 450.0 * _logistic((-45.0 - v) / 10.0) * 6.0 * _logistic((v + 30.0) / 11.5)
    x_inf[XR2] = _logistic((v + 88.0) / 24.0)
    tau[XR2] = 3.0 * _logistic((-60.0 - v) / 20.0) * 1.12 * _logistic((v - 60.0) / 20.0)
    i_Kr = p["g_Kr"] * np.sqrt(p["K_o"] / 5.4) * y[XR1] * y[XR2] * (v - E_K)
    # I_Ks.
    x_inf[XS] = _logistic((-5.0 - v) / 14.0)
    tau[XS] = 1400.0 / np.sqrt(1.0 + np.exp((5.0 - v) / 6.0)) * _logistic((v - 35.0) / 15.0) + 80.0
    i_Ks = p["g_Ks"] * y[XS] ** 2 * (v - E_Ks)
    # I_to (epicardial s gate).
    x_inf[R] = _logistic((20.0 - v) / 6.0)
    tau[R] = 9.5 * np.exp(-(v + 40.0) ** 2 / 1800.0) + 0.8
    x_inf[S] = _logistic((v + 20.0) / 5.0)
    tau[S] = 85.0 * np.exp(-(v + 45.0) ** 2 / 320.0) + 5.0 * _logistic((v - 20.0) / 5.0) + 3.0
    i_to = p["g_to"] * y[R] * y[S] * (v - E_K)
    # I_CaL.
    x_inf[D] = _logistic((-8.0 - v) / 7.5)
    tau[D] = (1.4 * _logistic((-35.0 - v) / 13.0) + 0.25) * (1.4 * _logistic((v + 5.0) / 5.0)) + \
        _logistic((50.0 - v) / 20.0)
    x_inf[F] = _logistic((v + 20.0) / 7.0)
    tau[F] = 1102.5 * np.exp(-(v + 27.0) ** 2 / 225.0) + 200.0 * _logistic((13.0 - v) / 10.0) + \
        180.0 * _logistic((v + 30.0) / 10.0) + 20.0
    x_inf[F2] = 0.67 * _logistic((v + 35.0) / 7.0) + 0.33
    tau[F2] = 562.0 * np.exp(-(v + 27.0) ** 2 / 240.0) + 31.0 * _logistic((25.0 - v) / 10.0) + \
        80.0 * _logistic((v + 30.0) / 10.0)
    fcass_hill = 1.0 / (1.0 + (Ca_ss / 0.05) ** 2)
    x_inf[FCASS] = 0.6 * fcass_hill + 0.4
    tau[FCASS] = 80.0 * fcass_hill + 2.0
    z = 2.0 * (v - 15.0) * f_rt
    small = np.abs(z) < 1e-8
    z_safe = np.where(small, 1.0, z)
    z_over = np.where(small, 1.0 - 0.5 * z, z_safe / np.expm1(z_safe))
    ghk = 2.0 * p["F"] * z_over * (0.25 * Ca_ss * np.exp(z) - p["Ca_o"])
    i_CaL = p["g_CaL"] * y[D] * y[F] * y[F2] * y[FCASS] * ghk
    # Pumps, exchanger, background.
    vfrt = v * f_rt
    i_NaK = p["P_NaK"] * p["K_o"] / (p["K_o"] + p["K_mK"]) * Na_i / (Na_i + p["K_mNa"]) / \
        (1.0 + 0.1245 * np.exp(-0.1 * vfrt) + 0.0353 * np.exp(-vfrt))
    e_g = np.exp(p["gamma_NaCa"] * vfrt)
    e_g1 = np.exp((p["gamma_NaCa"] - 1.0) * vfrt)
    i_NaCa = p["k_NaCa"] * (e_g * Na_i ** 3 * p["Ca_o"] - e_g1 * p["Na_o"] ** 3 * Ca_i * p["alpha_NaCa"]) / \
        ((p["K_mNai"] ** 3 + p["Na_o"] ** 3) * (p["K_mCa"] + p["Ca_o"]) * (1.0 + p["k_sat"] * e_g1))
    i_pCa = p["g_pCa"] * Ca_i / (Ca_i + p["K_pCa"])
    i_pK = p["g_pK"] * (v - E_K) * _logistic((25.0 - v) / 5.98)
    i_bNa = p["g_bNa"] * (v - E_Na)
    i_bCa = p["g_bCa"] * (v - E_Ca)
    i_ion = i_Na + i_K1 + i_to + i_Kr + i_Ks + i_CaL + i_NaCa + i_NaK + i_pCa + i_pK + i_bNa + i_bCa
    # Calcium handling.
    k_casr = p["max_sr"] - (p["max_sr"] - p["min_sr"]) / (1.0 + (p["EC"] / Ca_sr) ** 2)
    k1 = p["k1_prime"] / k_casr
    k2 = p["k2_prime"] * k_casr
    O = k1 * Ca_ss ** 2 * y[RBAR] / (p["k3"] + k1 * Ca_ss ** 2)
    tau[RBAR] = 1.0 / (k2 * Ca_ss + p["k4"])
    x_inf[RBAR] = p["k4"] * tau[RBAR]
    j_rel = p["V_rel"] * O * (Ca_sr - Ca_ss)
    j_up = p["V_maxup"] / (1.0 + p["K_up"] ** 2 / Ca_i ** 2)
    j_leak = p["V_leak"] * (Ca_sr - Ca_i)
    j_xfer = p["V_xfer"] * (Ca_ss - Ca_i)
    cm_vcf = p["C_m"] / (p["V_c"] * p["F"])
    d_ca_i = _buffer(p["Buf_c"], p["K_bufc"], Ca_i) * ((j_leak - j_up) * p["V_sr"] / p["V_c"] + j_xfer -
                                                        0.5 * (i_bCa + i_pCa - 2.0 * i_NaCa) * cm_vcf)
    d_ca_sr = _buffer(p["Buf_sr"], p["K_bufsr"], Ca_sr) * (j_up - j_rel - j_leak)
    d_ca_ss = _buffer(p["Buf_ss"], p["K_bufss"], Ca_ss) * (-0.5 * i_CaL * p["C_m"] / (p["V_ss"] * p["F"]) +
                                                           j_rel * p["V_sr"] / p["V_ss"] - j_xfer * p["V_c"] / p["V_ss"])
    d_na_i = -(i_Na + i_bNa + 3.0 * i_NaK + 3.0 * i_NaCa) * cm_vcf
    d_k_i = -(i_K1 + i_to + i_Kr + i_Ks + i_pK - 2.0 * i_NaK + i_stim) * cm_vcf
    # Update: gates exponentially, the rest forward Euler (all from the old state).
    for g in GATES:
        y[g] = x_inf[g] + (y[g] - x_inf[g]) * np.exp(-dt / tau[g])
    y[V] = v - dt * (i_ion + i_stim)
    y[CA_I] += dt * d_ca_i
    y[CA_SR] += dt * d_ca_sr
    y[CA_SS] += dt * d_ca_ss
    y[NA_I] += dt * d_na_i
    y[K_I] += dt * d_k_i
    return i_ion
