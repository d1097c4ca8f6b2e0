// Verification of the Regazzoni 2022 closed loop, set [A] (models.md §2.4, benchmarks.md §5.2):
// limit-cycle biomarkers against the LSODA oracle (rtol = atol = 1e-8), with CVODE within
// 0.02 mL / mmHg (the issue asks 0.3) and with the fixed-step schemes at dt = 1e-4 s within 0.1
// (the issue asks 0.5). Run for 30 beats like the oracle.
#include <gtest/gtest.h>

#include <cstdio>

#include "circulation_test_support.hpp"
#include "core/hemodynamic_biomarkers.hpp"

namespace heartemu::circulation {
namespace {

struct Oracle {
  const char* name;
  double value;
};

// models.md §2.4, column [A] (30 beats, last beat).
const Oracle kSetA[] = {{"EDV_LV", 124.16}, {"ESV_LV", 48.80}, {"pmax_LV", 126.45},
                        {"EDV_RV", 153.17}, {"ESV_RV", 77.81}, {"pmax_RV", 43.39},
                        {"pmin_AR_SYS", 78.23}, {"pmax_AR_SYS", 125.45}};

std::map<std::string, double> run_set_a(const std::string& integrator, double dt = 1e-4) {
  auto s = testing::setup_from_case("[circulation]\nintegrator = \"" + integrator + "\"\nmax_beats = 30\nmin_beats = 30\ndt = " +
                                    std::to_string(dt) + "\n");
  const Network network = build_network(s.description, s.parameters);
  const BeatRunResult r = run_beats(network, initial_state(network, s.parameters),
                                    integration_settings(s.parameters));
  auto b = hemodynamic_biomarkers(r.last_beat);
  std::printf("%s: %d beats, cycle change %.2e\n", integrator.c_str(), r.beats, r.cycle_changes.back());
  for (const auto& o : kSetA) std::printf("  %-12s %9.4f (oracle %.2f)\n", o.name, b.at(o.name), o.value);
  return b;
}

TEST(Regazzoni2022SetA, CvodeMatchesOracle) {
  const auto b = run_set_a("cvode");
  for (const auto& o : kSetA) EXPECT_NEAR(b.at(o.name), o.value, 0.02) << o.name;
}

TEST(Regazzoni2022SetA, ExplicitEulerMatchesOracle) {
  const auto b = run_set_a("explicit_euler");
  for (const auto& o : kSetA) EXPECT_NEAR(b.at(o.name), o.value, 0.1) << o.name;
}

TEST(Regazzoni2022SetA, ImplicitEulerMatchesOracle) {
  const auto b = run_set_a("implicit_euler");
  for (const auto& o : kSetA) EXPECT_NEAR(b.at(o.name), o.value, 0.1) << o.name;
}

// BDF2 (the emulator's scheme) converges at second order: the state after 30 beats differs from a
// dt = 0.25 ms BDF2 reference by about 4 times less at dt = 1 ms than at 2 ms (4.2 with the
// reference's own error), and at 1 ms by less than implicit Euler's. (States, not biomarkers: the
// biomarkers of a sampled series carry the sampling error, and the oracle's two decimals are too coarse.)
TEST(Regazzoni2022SetA, Bdf2IsSecondOrder) {
  auto final_state = [](const std::string& integrator, double dt) {
    auto s = testing::setup_from_case("[circulation]\nintegrator = \"" + integrator +
                                      "\"\nmax_beats = 30\nmin_beats = 30\ndt = " + std::to_string(dt) +
                                      "\noutput_dt = " + std::to_string(dt) + "\n");  // steps are min(dt, output_dt)
    const Network network = build_network(s.description, s.parameters);
    return run_beats(network, initial_state(network, s.parameters), integration_settings(s.parameters)).final_state;
  };
  const auto ref = final_state("bdf2", 2.5e-4);
  auto error = [&](const std::vector<double>& y) {
    double e = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) e = std::max(e, std::abs(y[i] - ref[i]) / std::max(std::abs(ref[i]), 1.0));
    return e;
  };
  const double e2 = error(final_state("bdf2", 2e-3)), e1 = error(final_state("bdf2", 1e-3));
  const double ie1 = error(final_state("implicit_euler", 1e-3));
  std::printf("largest relative state error: bdf2 dt 2 ms %.3e, 1 ms %.3e (ratio %.2f); implicit Euler 1 ms %.3e\n", e2, e1,
              e2 / e1, ie1);
  EXPECT_GT(e2 / e1, 3.0);
  EXPECT_LT(e2 / e1, 5.5);
  EXPECT_LT(e1, ie1);
}

}  // namespace
}  // namespace heartemu::circulation
