#pragma once
/// @file blocks.hpp
/// Pointwise laws of the 0D circulation blocks (Regazzoni et al., J Comput Phys 457:111083, 2022;
/// equations as in docs/models/circulation.md). Units: mmHg, mL, s.
///
///   chamber        p = E(t) (V - V0),  E(t) = EB + EA e(t)               state V       [mL]
///   compliance     C dp/dt = Q_in - Q_out                                 state p       [mmHg]
///   RL branch      L dQ/dt = p_up - p_down - R Q   (L = 0: Q = dp / R)     state Q       [mL/s]
///   valve          Q = (p_up - p_down) / R_valve(p_up - p_down)            (optional L)  [mL/s]
///
/// The activation e(t) is the Regazzoni cosine law: a contraction window of length TC starting at
/// tC, then a relaxation window of length TR, both periodic in T_HB, the sum clipped to [0, 1].

#include <cmath>

namespace heartemu::circulation {

struct ElastanceChamberParameters {
  double EA = 0.0;  ///< active elastance amplitude [mmHg/mL]
  double EB = 0.0;  ///< passive (baseline) elastance [mmHg/mL]
  double TC = 0.0;  ///< contraction duration [s]
  double TR = 0.0;  ///< relaxation duration [s]
  double tC = 0.0;  ///< contraction onset within the beat [s]
  double V0 = 0.0;  ///< unstressed volume [mL]
};

/// Non-negative remainder of t modulo period.
inline double periodic_time(double t, double period) {
  const double r = std::fmod(t, period);
  return r < 0.0 ? r + period : r;
}

/// Regazzoni 2022 cosine activation e(t) in [0, 1] (wraps across the beat boundary).
inline double cosine_activation(double t, double T_HB, double tC, double TC, double TR) {
  constexpr double pi = 3.14159265358979323846;
  double e = 0.0;
  const double s_contraction = periodic_time(t - tC, T_HB);
  if (s_contraction < TC) e += 0.5 * (1.0 - std::cos(pi * s_contraction / TC));
  // The relaxation phase is measured from the same s: computing it as (t - tC - TC) mod T_HB instead
  // leaves a round-off gap at s = TC where neither window is active and e drops to 0 for an instant
  // (seen as a one-sample valve opening at end-systole that broke beat-to-beat periodicity).
  const double s_relaxation = periodic_time(s_contraction - TC, T_HB);
  if (s_relaxation < TR) e += 0.5 * (1.0 + std::cos(pi * s_relaxation / TR));
  return std::fmin(1.0, std::fmax(0.0, e));
}

inline double chamber_elastance(const ElastanceChamberParameters& c, double t, double T_HB) {
  return c.EB + c.EA * cosine_activation(t, T_HB, c.tC, c.TC, c.TR);
}

inline double chamber_pressure(const ElastanceChamberParameters& c, double t, double T_HB, double V) {
  return chamber_elastance(c, t, T_HB) * (V - c.V0);
}

enum class ValveLaw {
  smooth,  ///< log-linear blend of R_min and R_max with an arctan switch (reference code default)
  ideal    ///< R_min when open (p_up >= p_down), R_max when closed
};

struct ValveParameters {
  double R_min = 0.0075;   ///< open resistance [mmHg s/mL]
  double R_max = 75006.2;  ///< closed resistance [mmHg s/mL]
};

/// Valve resistance as a function of the pressure drop dp = p_up - p_down [mmHg].
/// smooth: R = 10^(log10 R_min + (log10 R_max - log10 R_min) H(-dp)), H(x) = 1/2 + atan(100 pi x)/pi
/// (Regazzoni's cardioemulator reference class; the factor 100 pi has unit 1/mmHg).
inline double valve_resistance(const ValveParameters& v, ValveLaw law, double dp) {
  if (law == ValveLaw::ideal) return dp >= 0.0 ? v.R_min : v.R_max;
  constexpr double pi = 3.14159265358979323846;
  const double h = 0.5 + std::atan(100.0 * pi * (-dp)) / pi;
  const double log_min = std::log10(v.R_min);
  const double log_max = std::log10(v.R_max);
  return std::pow(10.0, log_min + (log_max - log_min) * h);
}

/// log10 R_min, log10 R_max of a valve, precomputed for solvers that evaluate R and its slope often.
struct ValveLogResistances {
  double log_min = 0.0;
  double log_max = 0.0;
  explicit ValveLogResistances(const ValveParameters& v) : log_min(std::log10(v.R_min)), log_max(std::log10(v.R_max)) {}
};

/// valve_resistance and its slope dR/d(dp) (ideal law: 0), for Newton solvers with an exact Jacobian.
inline void valve_resistance_and_slope(const ValveLogResistances& v, ValveLaw law, double dp, double& R, double& dR) {
  constexpr double pi = 3.14159265358979323846;
  constexpr double ln10 = 2.30258509299404568402;
  if (law == ValveLaw::ideal) {
    R = std::pow(10.0, dp >= 0.0 ? v.log_min : v.log_max);
    dR = 0.0;
    return;
  }
  const double s = 100.0 * pi * dp;
  const double h = 0.5 - std::atan(s) / pi;  // H(−dp)
  R = std::exp(ln10 * (v.log_min + (v.log_max - v.log_min) * h));
  dR = R * ln10 * (v.log_max - v.log_min) * (-100.0 / (1.0 + s * s));
}

}  // namespace heartemu::circulation
