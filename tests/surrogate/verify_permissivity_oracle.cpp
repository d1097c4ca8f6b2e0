// The exact part of the emulator (surrogate/emulator_model.hpp: total crossbridge moments, f_SO, the
// one-fibre wall, the live 0D circulation, the emulator's staggered implicit-Euler scheme) driven by
// a perfect "network": the FOM's own 16 regulatory-unit states of every segment, integrated alongside
// by BDF2 at the emulator's step (as the FOM's partitioned scheme) from the calcium drive of the
// live stretch (training/train/ru_oracle.hpp). The differences to the FOM's biomarkers are the error of the emulator's structure
// and time scheme alone, with no learning: the budget the network's error adds to.
// Samples: tests/surrogate/data/lumped_emulator_live0d (column E with R_AR_SYS / C_AR_SYS at ±20 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>

#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "synthetic_model.hpp"
#include "training/sample_file.hpp"
#include "training/train/permissivity_sensitivity.hpp"
#include "training/train/ru_oracle.hpp"

using namespace heartemu;

TEST(PermissivityOracle, FomRegulatoryUnitsThroughTheExactCrossbridgesReproduceTheFom) {
  // HEARTEMU_ORACLE_SAMPLES=DATASET/samples/ checks another dataset of the lumped_emulator designs
  // (e.g. the held-out test set: is the exact part right at the design corners too?).
  const char* other = std::getenv("HEARTEMU_ORACLE_SAMPLES");
  const std::string dir = other ? std::string(other) + "/"
                                : std::string(HEARTEMU_SOURCE_DIR) + "/tests/surrogate/data/lumped_emulator_live0d/samples/";
  auto model = surrogate::synthetic::synthetic_model();
  if (const char* e = std::getenv("HEARTEMU_ORACLE_DT")) model.dt = std::atof(e);
  const surrogate::Emulator emulator(model);
  double worst_volume = 0.0, worst_flow = 0.0;
  for (int i = 0;; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "sample_%06d.h5", i);
    if (!std::filesystem::exists(dir + name)) {
      EXPECT_GE(i, 4) << dir;  // the shipped live-0D set has 4 samples
      break;
    }
    const auto sample = training::read_sample(dir + name, true);
    surrogate::QueryOptions o;
    training::RuPermissivityOracle oracle(surrogate::emulated_case(emulator.model(), sample.record.overrides), emulator.model().dt);
    // HEARTEMU_ORACLE_LV_GAIN=g multiplies the LV's P̄ by g (a sensitivity probe: how a learned gain
    // error maps to the biomarkers; docs/emulators.md §7).
    const double gain = std::getenv("HEARTEMU_ORACLE_LV_GAIN") ? std::atof(std::getenv("HEARTEMU_ORACLE_LV_GAIN")) : 1.0;
    o.prescribed_permissivity = [&](std::size_t c, double tq, double lambda) {
      const double P = oracle(c, tq, lambda);
      return emulator.model().chambers[c].name == "LV" ? std::min(1.0, gain * P) : P;
    };
    const auto q = emulator.query(sample.record.overrides, o);
    EXPECT_TRUE(q.converged) << name << ": " << q.beats << " beats, last change " << q.cycle_changes.back();
    std::printf("%s (%s)\n", name, sample.record.overrides.empty() ? "" : sample.record.overrides.back().c_str());
    for (const char* k : {"EDV_LV", "ESV_LV", "SV_LV", "pmax_LV", "EDV_RV", "ESV_RV", "SV_RV", "pmax_RV", "Qmax_AV", "Qmax_PV"}) {
      const double f = sample.biomarkers.at(k), e = q.biomarkers.at(k);
      const double rel = std::abs(e - f) / std::abs(f);
      std::printf("  %-8s FOM %8.3f  oracle %8.3f  rel %+.5f\n", k, f, e, (e - f) / f);
      (k[0] == 'Q' ? worst_flow : worst_volume) = std::max(k[0] == 'Q' ? worst_flow : worst_volume, rel);
    }
  }
  std::printf("worst relative error: volumes/pressures %.5f, peak flows %.5f\n", worst_volume, worst_flow);
  // Measured 0.0015 / 0.0002 (BDF2 at 1 ms): gate at a quarter of the 2 % / 5 % budget.
  EXPECT_LT(worst_volume, 0.005);
  EXPECT_LT(worst_flow, 0.005);
}


// The first-order model behind the biomarker term of the training loss (TrainSpec::biomarker_weight):
// a permissivity error that is constant over each window of the beat changes each biomarker at the
// limit cycle by Σ_j g_j δ_j (relative), with g from permissivity_sensitivity. Checked against the
// closed loop run with that error, at column E (live-0D sample 0), for the LV, with 4 windows.
TEST(PermissivitySensitivity, PredictsTheClosedLoopAnswerToAWindowedPermissivityError) {
  const std::string path = std::string(HEARTEMU_SOURCE_DIR) + "/tests/surrogate/data/lumped_emulator_live0d/samples/sample_000000.h5";
  const auto sample = training::read_sample(path, false);
  const surrogate::Emulator emulator(surrogate::synthetic::synthetic_model());
  training::SensitivityOptions o;
  o.windows = 4;
  o.chambers = {"LV"};
  o.biomarkers = {"EDV_LV", "ESV_LV", "pmax_LV", "Qmax_AV"};
  const auto g = training::permissivity_sensitivity(emulator, sample.record.overrides, o);
  ASSERT_TRUE(g.ok());
  const int lv = static_cast<int>(emulator.model().chamber_index("LV"));
  // The error: one value per window, of both signs and unequal sizes (absolute P̄).
  const std::vector<double> delta = {1.5e-3, -1.0e-3, 0.5e-3, 2.0e-3};
  const auto ov = training::sensitivity_overrides(sample.record.overrides, o);
  const int steps = 800;
  training::RuPermissivityOracle cold(surrogate::emulated_case(emulator.model(), ov), emulator.model().dt);
  const auto first = training::perturbed_oracle_query(emulator, ov, cold, -1, steps, [](int) { return 0.0; }, {});
  ASSERT_TRUE(first.converged);
  training::RuPermissivityOracle reference_oracle = cold, perturbed_oracle = cold;
  const auto reference = training::perturbed_oracle_query(emulator, ov, reference_oracle, -1, steps, [](int) { return 0.0; }, first.final_state);
  const auto perturbed = training::perturbed_oracle_query(
      emulator, ov, perturbed_oracle, lv, steps, [&](int k) { return delta[training::sensitivity_window(k, steps, 4)]; },
      first.final_state);
  ASSERT_TRUE(perturbed.converged);
  for (std::size_t b = 0; b < o.biomarkers.size(); ++b) {
    double predicted = 0.0;
    for (int j = 0; j < 4; ++j) predicted += g.g[b * 4 + j] * delta[j];
    const double b0 = reference.biomarkers.at(o.biomarkers[b]);
    const double actual = (perturbed.biomarkers.at(o.biomarkers[b]) - b0) / b0;
    std::printf("%-8s predicted %+.5f actual %+.5f\n", o.biomarkers[b].c_str(), predicted, actual);
    EXPECT_NEAR(predicted, actual, 0.05 * std::abs(actual) + 2e-5) << o.biomarkers[b];
  }
}

// QueryOptions::prescribed_chambers: the oracle in some chambers, the network in the others (the
// diagnostic of docs/emulators.md §7 that finds which chamber's network moves a biomarker). Listing
// every chamber is the full oracle; the LV alone differs from both the full oracle and the network.
TEST(PermissivityOracle, PrescribedChambersMixTheOracleAndTheNetwork) {
  const std::string path = std::string(HEARTEMU_SOURCE_DIR) + "/tests/surrogate/data/lumped_emulator_live0d/samples/sample_000000.h5";
  const auto sample = training::read_sample(path, false);
  const surrogate::Emulator emulator(surrogate::load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  const auto ec = surrogate::emulated_case(emulator.model(), sample.record.overrides);
  auto run = [&](std::vector<std::size_t> only, bool oracle_on) {
    training::RuPermissivityOracle oracle(ec, emulator.model().dt);
    surrogate::QueryOptions o;
    if (oracle_on) o.prescribed_permissivity = [&](std::size_t c, double t, double l) { return oracle(c, t, l); };
    o.prescribed_chambers = std::move(only);
    return emulator.query(sample.record.overrides, o).biomarkers.at("ESV_LV");
  };
  const std::size_t lv = emulator.model().chamber_index("LV");
  const double all = run({}, true), listed = run({0, 1, 2, 3}, true), network = run({}, false), lv_only = run({lv}, true);
  EXPECT_EQ(all, listed);
  EXPECT_NE(lv_only, all);
  EXPECT_NE(lv_only, network);
  std::printf("ESV_LV: oracle %.3f, network %.3f, oracle in the LV only %.3f (FOM %.3f)\n", all, network, lv_only,
              sample.biomarkers.at("ESV_LV"));
}

// Why the shipped spec measures 80 windows (10 ms) and not 16: the closed loop's sensitivity to the
// LV's P̄ changes several-fold within the 50 ms windows of the filling phase (docs/emulators.md §7,
// item 13), so an error that changes sign within a window moves the biomarkers although its window
// means are zero. Here one period of a sine per 50 ms window over the filling phase (50–250 ms): 16
// windows predict nothing, 80 windows predict the closed loop's answer.
TEST(PermissivitySensitivity, AnErrorThatChangesSignWithinAWindowNeedsFinerWindows) {
  const std::string path = std::string(HEARTEMU_SOURCE_DIR) + "/tests/surrogate/data/lumped_emulator_live0d/samples/sample_000000.h5";
  const auto sample = training::read_sample(path, false);
  const surrogate::Emulator emulator(surrogate::synthetic::synthetic_model());
  const int lv = static_cast<int>(emulator.model().chamber_index("LV"));
  const int steps = 800;  // dt = 1 ms, T_HB = 0.8 s
  auto delta = [](int k) {
    const double t = 1e-3 * k;
    return t >= 0.05 && t < 0.25 ? 3e-3 * std::sin(2.0 * M_PI * (t - 0.05) / 0.05) : 0.0;
  };
  training::SensitivityOptions o;
  o.chambers = {"LV"};
  o.biomarkers = {"EDV_LV", "ESV_LV"};
  const auto ov = training::sensitivity_overrides(sample.record.overrides, o);
  training::RuPermissivityOracle cold(surrogate::emulated_case(emulator.model(), ov), emulator.model().dt);
  const auto first = training::perturbed_oracle_query(emulator, ov, cold, -1, steps, [](int) { return 0.0; }, {});
  ASSERT_TRUE(first.converged);
  training::RuPermissivityOracle reference_oracle = cold, perturbed_oracle = cold;
  const auto reference = training::perturbed_oracle_query(emulator, ov, reference_oracle, -1, steps, [](int) { return 0.0; }, first.final_state);
  const auto perturbed = training::perturbed_oracle_query(emulator, ov, perturbed_oracle, lv, steps, delta, first.final_state);
  ASSERT_TRUE(perturbed.converged);
  // g of 80 windows; by linearity a 50 ms window's g is the sum of its five 10 ms windows'.
  o.windows = 80;
  const auto g = training::permissivity_sensitivity(emulator, sample.record.overrides, o);
  ASSERT_TRUE(g.ok());
  auto predicted = [&](int windows) {
    const std::size_t esv = 1;  // o.biomarkers[1]
    std::vector<double> values(steps), gw(windows, 0.0);
    for (int k = 0; k < steps; ++k) values[k] = delta(k);
    const std::vector<double> mean = training::window_means(values, windows);
    for (int j = 0; j < 80; ++j) gw[j * windows / 80] += g.g[esv * 80 + j];
    double p = 0.0;
    for (int j = 0; j < windows; ++j) p += gw[j] * mean[j];
    return p;
  };
  const double b0 = reference.biomarkers.at("ESV_LV");
  const double actual = (perturbed.biomarkers.at("ESV_LV") - b0) / b0;
  const double coarse = predicted(16), fine = predicted(80);
  std::printf("ESV_LV: closed loop %+.5f, predicted with 16 windows %+.5f, with 80 windows %+.5f\n", actual, coarse, fine);
  EXPECT_GT(std::abs(actual), 5e-4);            // the error matters (measured 9e-4) ...
  EXPECT_LT(std::abs(coarse), 1e-6);            // ... but its 50 ms means are zero
  EXPECT_NEAR(fine, actual, 0.1 * std::abs(actual));
}

// The sensitivities at an imperfect network's closed loop (permissivity_sensitivity's `base`, the
// relinearization of TrainSpec::biomarker_rounds): at errors of the size the fits leave, the closed
// loop's answer has a second-order part (here 5 % of it, measured −3.53 % vs −3.71 % predicted at
// the FOM; in a fit whose biomarker term has cancelled the linear part, most of what is left:
// docs/emulators.md §7, item 13). The sensitivities at half the error (the midpoint rule
// b(δ) − b(0) ≈ g(δ/2)·δ, third-order accurate) predict it (measured −3.52 %).
TEST(PermissivitySensitivity, SensitivitiesAtHalfTheErrorPredictTheNonlinearAnswer) {
  const std::string path = std::string(HEARTEMU_SOURCE_DIR) + "/tests/surrogate/data/lumped_emulator_live0d/samples/sample_000000.h5";
  const auto sample = training::read_sample(path, false);
  const surrogate::Emulator emulator(surrogate::synthetic::synthetic_model());
  const std::size_t lv = emulator.model().chamber_index("LV");
  const int steps = 800, J = 8;
  training::SensitivityOptions o;
  o.windows = J;
  o.chambers = {"LV"};
  o.biomarkers = {"EDV_LV", "ESV_LV"};
  // An error of the shape the fits leave: too much residual tension early in filling, a late rise.
  const std::vector<double> delta = {8e-3, -4e-3, 2e-2, 1e-2, 0.0, 0.0, 0.0, 5e-3};
  auto error_at = [&](double scale) {
    std::vector<std::vector<double>> base(emulator.model().chambers.size());
    base[lv].resize(steps);
    for (int k = 0; k < steps; ++k) base[lv][k] = scale * delta[training::sensitivity_window(k, steps, J)];
    return base;
  };
  const auto at_fom = training::permissivity_sensitivity(emulator, sample.record.overrides, o);
  const auto at_half = training::permissivity_sensitivity(emulator, sample.record.overrides, o, error_at(0.5));
  ASSERT_TRUE(at_fom.ok() && at_half.ok());
  const auto ov = training::sensitivity_overrides(sample.record.overrides, o);
  auto run = [&](double scale) {
    training::RuPermissivityOracle oracle(surrogate::emulated_case(emulator.model(), ov), emulator.model().dt);
    const auto base = error_at(scale);
    const auto r = training::perturbed_oracle_query(emulator, ov, oracle, steps, [&](std::size_t c, int k) { return base[c].empty() ? 0.0 : base[c][k]; }, {});
    EXPECT_TRUE(r.converged);
    return r.biomarkers.at("ESV_LV");
  };
  const double b0 = run(0.0), actual = run(1.0) / b0 - 1.0;
  double linear = 0.0, midpoint = 0.0;
  for (int j = 0; j < J; ++j) {
    linear += at_fom.g[1 * J + j] * delta[j];
    midpoint += at_half.g[1 * J + j] * delta[j];
  }
  std::printf("ESV_LV: closed loop %+.5f, predicted at the FOM %+.5f, at half the error %+.5f\n", actual, linear, midpoint);
  EXPECT_LT(std::abs(midpoint - actual), 0.05 * std::abs(actual));
  EXPECT_GT(std::abs(linear - actual), 4.0 * std::abs(midpoint - actual));
}
