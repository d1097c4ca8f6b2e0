// The exact part of the emulator (surrogate/emulator_model.hpp: total crossbridge moments, f_SO, the
// one-fibre wall, the live 0D circulation, the emulator's staggered implicit-Euler scheme) driven by
// a perfect "network": the FOM's own 16 regulatory-unit states of every segment, integrated alongside
// by BDF2 at the emulator's step (as the FOM's partitioned scheme) from the calcium drive of the
// live stretch. The differences to the FOM's biomarkers are the error of the emulator's structure
// and time scheme alone, with no learning: the budget the network's error adds to.
// Samples: tests/surrogate/data/lumped_emulator_live0d (column E with R_AR_SYS / C_AR_SYS at ±20 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>

#include "fom/lumped/ru_implicit.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "synthetic_model.hpp"
#include "training/sample_file.hpp"

using namespace heartemu;

namespace {

/// The FOM's RU of every segment of every chamber (lumped::RuSegmentStepper, BDF2 at dt), stepped
/// online from the live stretch.
struct RuOracle {
  struct Chamber {
    cell::Rdq20Parameters p;
    std::shared_ptr<const lumped::PeriodicCalcium> calcium;
    std::vector<double> times;
    std::vector<lumped::RuSegmentStepper> segments;
  };
  std::vector<Chamber> chambers;
  double dt = 1e-3;
  RuOracle(const surrogate::EmulatedCase& ec, double dt_) : dt(dt_) {
    for (std::size_t c = 0; c < ec.walls.size(); ++c) {
      chambers.push_back({ec.walls[c].rdq20, ec.queries[c].calcium, ec.queries[c].segment_times, {}});
    }
  }
  double operator()(std::size_t c, double t, double lambda) {
    Chamber& ch = chambers[c];
    const double SL = ch.p.SL0 * lambda;
    double P = 0.0;
    for (std::size_t i = 0; i < ch.times.size(); ++i) {
      const double ca = (*ch.calcium)(t - ch.times[i]);
      if (t == 0.0) {
        ch.segments.emplace_back(ch.p, ca, SL);
      } else {
        ch.segments[i].step(dt, cell::rdq20_calcium_binding_rate(SL, ch.p) * ca);
      }
      P += ch.segments[i].permissivity();
    }
    return P / static_cast<double>(ch.times.size());
  }
};

}  // namespace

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
    RuOracle oracle(surrogate::emulated_case(emulator.model(), sample.record.overrides), emulator.model().dt);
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

