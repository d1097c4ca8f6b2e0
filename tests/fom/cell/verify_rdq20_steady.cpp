// Verification of the RDQ20-MF steady states against shared/docs/models.md §1.9:
//  (b) isometric steady states (P, Ta) within 0.5 %, and the saturated crossbridge state;
//  (c) force-pCa Hill fits (T_max, Ca50, pCa50, n_H) for the human and rat sets, and the
//      structural invariants Ca50 ≈ 0.795 K_d(SL) and Ta_sat ∝ f_SO(SL);
//  (f) the steady force-velocity relation, by the steady-state solver, by the analytic formula
//      and by time integration of the imposed-velocity protocol.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fom/cell/calcium_protocol.hpp"
#include "fom/cell/force_velocity.hpp"
#include "fom/cell/rdq20_model.hpp"
#include "fom/cell/rdq20_stepper.hpp"
#include "fom/cell/sarcomere_protocol.hpp"
#include "fom/cell/twitch_analysis.hpp"

namespace heartemu::cell {
namespace {

constexpr double kSteadyTol = 0.005;  // 0.5 % (issue: steady states within 0.5 %)

struct SteadyRow {
  double SL, calcium, P, Ta;
};

TEST(Rdq20Steady, OracleB_IsometricSteadyStates) {
  const std::vector<SteadyRow> rows{
      {2.2, 0.1, 0.02385, 2.904},  {2.2, 0.2, 0.15288, 18.62}, {2.2, 0.3, 0.58065, 70.72},
      {2.2, 0.5, 0.90381, 110.07}, {2.2, 1.0, 0.96608, 117.66}, {2.2, 10.0, 0.98539, 120.010},
      {2.0, 0.1, 0.01477, 1.532},  {2.0, 0.2, 0.06216, 6.449}, {2.0, 0.3, 0.24168, 25.07},
      {2.0, 0.5, 0.79725, 82.71},  {2.0, 1.0, 0.95321, 98.89}, {2.0, 10.0, 0.98495, 102.18}};
  const Rdq20Parameters p = rdq20_human();
  const Rdq20Kinetics k = make_rdq20_kinetics(p);
  for (const auto& r : rows) {
    const Rdq20State x = rdq20_steady_state(r.calcium, r.SL, 0.0, p);
    const double P = rdq20_raw_permissivity(x), Ta = rdq20_active_tension(x, r.SL, p);
    EXPECT_NEAR(P, r.P, kSteadyTol * r.P) << "SL " << r.SL << " Ca " << r.calcium;
    EXPECT_NEAR(Ta, r.Ta, kSteadyTol * r.Ta) << "SL " << r.SL << " Ca " << r.calcium;
    // It is a steady state: the residual vanishes and Σx = 1.
    Rdq20State d{};
    rdq20_rhs(x.data(), r.calcium, r.SL, 0.0, k, d.data());
    double sum = 0.0;
    for (std::size_t i = 0; i < kRdq20NumStates; ++i) EXPECT_LT(std::abs(d[i]), 1e-9) << i;
    for (std::size_t i = 0; i < kRdq20NumRuStates; ++i) sum += x[i];
    EXPECT_NEAR(sum, 1.0, 1e-13);
    std::printf("steady SL %.1f Ca %5.2f: P %.5f (oracle %.5f)  Ta %8.4f kPa (oracle %.3f)\n", r.SL,
                r.calcium, P, r.P, Ta, r.Ta);
  }
  // At (SL 2.2, Ca 10): μ0 = 0.23956, μ1 = 0.005708, k_PN = 15.15, k_NP = 1021.8.
  const Rdq20State x = rdq20_steady_state(10.0, 2.2, 0.0, p);
  const Rdq20RegulatoryRates rr = rdq20_regulatory_rates(x.data(), k);
  EXPECT_NEAR(rdq20_total_mu0(x), 0.23956, kSteadyTol * 0.23956);
  EXPECT_NEAR(rdq20_total_mu1(x), 0.005708, kSteadyTol * 0.005708);
  EXPECT_NEAR(rr.k_PN, 15.15, kSteadyTol * 15.15);
  EXPECT_NEAR(rr.k_NP, 1021.8, kSteadyTol * 1021.8);
  // Printed to 5 digits, the agreement is in fact to the last digit.
  EXPECT_NEAR(rdq20_total_mu0(x), 0.23956, 5e-6);
  EXPECT_NEAR(rdq20_active_tension(x, 2.2, p), 120.010, 5e-4);
}

TEST(Rdq20Steady, SteadyStateAgreesWithLongTimeIntegration) {
  const Rdq20Parameters p = rdq20_rat();
  const ConstantCalcium ca(0.8);
  const FixedSarcomere sl(2.1);
  const Rdq20Trace tr = simulate_rdq20_cvode(p, ca, sl, 3.0, 0.5, 1e-10, 1e-13, true);
  const Rdq20State xs = rdq20_steady_state(0.8, 2.1, 0.0, p);
  for (std::size_t i = 0; i < kRdq20NumStates; ++i) {
    EXPECT_NEAR(tr.states.back()[i], xs[i], 1e-8) << i;
  }
}

struct HillRow {
  double SL, T_max, Ca50, pCa50, n_H;
};

void check_hill(const Rdq20Parameters& p, const std::vector<HillRow>& rows) {
  const std::vector<double> c = log_spaced(0.05, 10.0, 29);
  for (const auto& r : rows) {
    const HillFit fit = fit_hill(steady_force_pca(p, r.SL, c));
    std::printf("%s SL %.1f: T_max %.2f (%.2f)  Ca50 %.4f (%.4f)  pCa50 %.3f (%.3f)  n_H %.3f (%.2f)"
                "  max residual %.2f kPa\n",
                p.name.c_str(), r.SL, fit.T_max, r.T_max, fit.Ca50, r.Ca50, fit.pCa50, r.pCa50,
                fit.n_H, r.n_H, fit.max_residual);
    // Half a unit of the last printed digit.
    EXPECT_NEAR(fit.T_max, r.T_max, 0.005 + 1e-9) << p.name << " SL " << r.SL;
    EXPECT_NEAR(fit.Ca50, r.Ca50, 0.00005 + 1e-9) << p.name << " SL " << r.SL;
    EXPECT_NEAR(fit.pCa50, r.pCa50, 0.0005 + 1e-9) << p.name << " SL " << r.SL;
    EXPECT_NEAR(fit.n_H, r.n_H, 0.005 + 1e-9) << p.name << " SL " << r.SL;
    EXPECT_LE(fit.max_residual, 2.7) << p.name << " SL " << r.SL;
    // Invariant: Ca50 ≈ 0.795 K_d(SL) (the steady state depends on Ca only via Ca/K_d).
    EXPECT_NEAR(fit.Ca50 / rdq20_calcium_dissociation(r.SL, p), 0.795, 0.003) << p.name;
  }
}

TEST(Rdq20Steady, OracleC_HillFitsHuman) {
  check_hill(rdq20_human(), {{1.8, 83.59, 0.4613, 6.336, 4.75},
                             {1.9, 92.43, 0.4161, 6.381, 4.75},
                             {2.0, 101.27, 0.3708, 6.431, 4.74},
                             {2.1, 110.13, 0.3255, 6.487, 4.74},
                             {2.2, 119.00, 0.2802, 6.552, 4.73},
                             {2.3, 127.87, 0.2349, 6.629, 4.73}});
}

TEST(Rdq20Steady, OracleC_HillFitsRat) {
  check_hill(rdq20_rat(), {{1.8, 83.35, 1.0102, 5.996, 4.81},
                           {1.9, 92.19, 0.9110, 6.040, 4.80},
                           {2.0, 101.04, 0.8116, 6.091, 4.79},
                           {2.1, 109.91, 0.7122, 6.147, 4.78},
                           {2.2, 118.79, 0.6127, 6.213, 4.77},
                           {2.3, 127.69, 0.5132, 6.290, 4.76}});
}

TEST(Rdq20Steady, OracleC_SaturatedTensionScalesWithSingleOverlap) {
  const Rdq20Parameters p = rdq20_human();
  const std::vector<double> SL{1.8, 1.9, 2.0, 2.1, 2.2, 2.3};
  const std::vector<double> Ta{84.37, 93.28, 102.18, 111.10, 120.01, 128.93};
  for (std::size_t i = 0; i < SL.size(); ++i) {
    const Rdq20State x = rdq20_steady_state(10.0, SL[i], 0.0, p);
    const double T = rdq20_active_tension(x, SL[i], p);
    EXPECT_NEAR(T, Ta[i], 0.005 + 1e-9) << SL[i];
    // Ta_sat / f_SO is nearly SL-independent (P_sat varies by < 0.1 %).
    EXPECT_NEAR(T / rdq20_single_overlap(SL[i], p), 120.01 / rdq20_single_overlap(2.2, p),
                1e-3 * 130.0);
  }
}

// The RU steady state depends on the calcium drive d = [Ca]/K_d(SL) alone: every calcium rate is
// proportional to Koff (binding Koff·d, unbinding Koff or Koff/μ) and every tropomyosin rate to
// Kbasic, so both cancel at equilibrium, and SL enters only through K_d. Hence the emulator's
// networks (docs/emulators.md §1) learn from Koff and Kbasic only the kinetics, not the equilibrium,
// and an "exact steady-state input" P_ss(d) would be a fixed function of the drive they already see.
TEST(Rdq20Steady, SteadyPermissivityDependsOnTheCalciumDriveAlone) {
  const Rdq20Parameters base = rdq20_human();
  for (double d : {0.2, 0.5, 1.0, 2.0}) {
    const double P0 = rdq20_raw_permissivity(rdq20_steady_state(d * rdq20_calcium_dissociation(2.2, base), 2.2, 0.0, base));
    for (double koff : {0.5, 2.0}) {
      for (double kbasic : {0.5, 2.0}) {
        for (double SL : {1.9, 2.3}) {
          Rdq20Parameters p = base;
          p.Koff *= koff;
          p.Kbasic *= kbasic;
          const double P = rdq20_raw_permissivity(rdq20_steady_state(d * rdq20_calcium_dissociation(SL, p), SL, 0.0, p));
          EXPECT_NEAR(P, P0, 1e-9) << "d " << d << " Koff x" << koff << " Kbasic x" << kbasic << " SL " << SL;
        }
      }
    }
    EXPECT_GT(P0, 0.0);
  }
}

// (f): [Ca] = 10 µM, SL held at 2.2 µm for the RU and f_SO, v imposed; F0 = 120.010 kPa.
TEST(Rdq20Steady, OracleF_ForceVelocity) {
  const Rdq20Parameters p = rdq20_human();
  const std::vector<double> v{-2, -1, 0.5, 1, 2, 4, 6};
  const std::vector<double> ratio{1.05783, 1.06370, 0.78368, 0.62050, 0.39670, 0.16328, 0.05538};
  const Rdq20State x0 = rdq20_steady_state(10.0, 2.2, 0.0, p);
  const double F0 = rdq20_active_tension(x0, 2.2, p);
  EXPECT_NEAR(F0, 120.010, 5e-4);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Rdq20State x = rdq20_steady_state(10.0, 2.2, -v[i] * p.SL0, p);
    const double num = rdq20_active_tension(x, 2.2, p) / F0;
    EXPECT_NEAR(num, ratio[i], 5e-6) << "v " << v[i];
    EXPECT_NEAR(rdq20_steady_force_ratio(v[i], p), ratio[i], 5e-6) << "v " << v[i];
    EXPECT_NEAR(num, rdq20_steady_force_ratio(v[i], p), 1e-10) << "v " << v[i];
  }
  // v = 8: ≈ 2e-5 (just below v_max = 8.0011).
  EXPECT_NEAR(rdq20_steady_force_ratio(8.0, p), 2.2e-5, 0.5e-5);
}

TEST(Rdq20Steady, OracleF_ForceVelocityByTimeIntegration) {
  // From the isometric steady state, switch on v at t = 0 and integrate with the 1-ms stepper for
  // 0.2 s (the crossbridges relax at rate >= r0 = 134 /s).
  const Rdq20Parameters p = rdq20_human();
  const Rdq20State x0 = rdq20_steady_state(10.0, 2.2, 0.0, p);
  const double F0 = rdq20_active_tension(x0, 2.2, p);
  const ConstantCalcium ca(10.0);
  for (double v : {-2.0, 1.0, 4.0}) {
    ImposedVelocitySettings s;
    s.SL_start = 2.2;
    s.v = v;
    s.SL_ref = p.SL0;
    s.t_start = 0.0;
    s.hold_length = true;
    const ImposedVelocitySarcomere sl(s);
    const Rdq20Trace fixed = simulate_rdq20(p, ca, sl, 0.2, 1e-3, {},
                                           Rdq20InputSampling::interpolated, false, &x0);
    EXPECT_NEAR(fixed.active_tension.back() / F0, rdq20_steady_force_ratio(v, p), 1e-7) << v;
    // CVODE with the protocol inputs.
    const Rdq20Trace tr = simulate_rdq20_cvode(p, ca, sl, 0.2, 0.01, 1e-10, 1e-13, false, &x0);
    EXPECT_NEAR(tr.active_tension.back() / F0, rdq20_steady_force_ratio(v, p), 1e-7) << v;
  }
}

}  // namespace
}  // namespace heartemu::cell
