// The dedicated closed-loop step of the emulator (surrogate/emulator_loop.hpp): the eliminated
// chamber pressure and its derivative against central finite differences and against the moment
// equations it eliminates; whole queries of the shipped model give the same answer as the generic
// circulation::FixedStepper (same BDF2 equations), in fewer Newton iterations.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "surrogate/emulator_loop.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/query_parallel.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

namespace {
ChamberWall lv_wall(bool lengthening_detachment) {
  ChamberWall w;
  w.geometry = {140.0, 90.0};
  w.passive.C = 0.4;
  w.passive.k = 12.0;
  w.rdq20.a_XB = 1.55e6 * 0.4;
  w.lengthening_detachment = lengthening_detachment;
  return w;
}
}  // namespace

TEST(EmulatorLoop, EliminatedPressureSolvesTheMomentEquations) {
  // μ from the closed form must satisfy the BDF-type moment equations μ = h + g (P μ_fP − r μ) with
  // v, r from the discrete volume rate (V − h_V)/g.
  const ChamberWall w = lv_wall(true);
  const double g = 2.0 / 3.0 * 1e-3, h_V = 101.0, V = 100.0, P = 0.6, h0 = 0.02, h1 = 0.004;
  const ChamberPressureDerivative pc = eliminated_chamber_pressure(w, V, P, g, h_V, h0, h1);
  const double lambda = lumped::fibre_stretch(V, w.geometry);
  const double v = -lumped::fibre_stretch_rate(V, lambda, (V - h_V) / g, w.geometry);
  const double r = detachment_rate(v, w);
  EXPECT_NEAR(pc.mu0, h0 + g * (P * w.rdq20.mu0_fP - r * pc.mu0), 1e-15);
  EXPECT_NEAR(pc.mu1, h1 + g * (P * w.rdq20.mu1_fP - r * pc.mu1 - v * pc.mu0), 1e-15);
  EXPECT_NEAR(pc.p, wall_pressure(w, V, active_tension(pc.mu1, lambda, w)), 1e-12 * std::abs(pc.p));
}

TEST(EmulatorLoop, PressureDerivativeMatchesFiniteDifferences) {
  // Shortening and lengthening, both detachment laws, and the soft small-cavity branch (V < 1 mL).
  for (bool detachment : {true, false}) {
    const ChamberWall w = lv_wall(detachment);
    for (double V : {0.6, 40.0, 100.0, 130.0}) {
      for (double h_V : {V + 0.3, V - 0.2}) {
        const double g = 1e-3, P = 0.7, h0 = 0.03, h1 = 0.005;
        const double e = 1e-6 * std::max(1.0, V);
        const double fd = (eliminated_chamber_pressure(w, V + e, P, g, h_V, h0, h1).p -
                           eliminated_chamber_pressure(w, V - e, P, g, h_V, h0, h1).p) / (2.0 * e);
        const double exact = eliminated_chamber_pressure(w, V, P, g, h_V, h0, h1).dpdV;
        EXPECT_NEAR(exact, fd, 1e-6 * std::max(1.0, std::abs(fd))) << "V " << V << " h_V " << h_V << " detachment " << detachment;
      }
    }
  }
}

// The dedicated step against FixedStepper's BDF2 on the same equations. Only where FixedStepper takes
// BDF2 steps: where its Newton fails it substeps with implicit Euler (at column E with the shipped
// model about once per beat, 54 substeps in 58 beats, which moves its limit cycle by 6e-4 while the
// dedicated step stays BDF2 throughout), so the sets below are ones where it substeps only in the
// cold-start beat. Measured differences 3e-7 and 8e-7 (session 7's model; which sets keep
// FixedStepper in BDF2 changes with the weights: R_AR_SYS 0.576 and Koff 4.5 did for session 6's model).
TEST(EmulatorLoop, ShippedModelQueryEqualsTheGenericStepper) {
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  // Both to the limit cycle at 1e-8, without the jump: at 1e-4 the two can stop one beat apart, 1e-4
  // of the state from each other, and the cold start's implicit-Euler substeps leave a difference
  // that decays only at the slow mode's 0.93 per beat.
  // (Session 18's model: R_AR_SYS 0.52 and Koff 3.9 keep FixedStepper in BDF2, R_AR_SYS 0.56 did not: 147 substeps.
  // Session 23's: R_AR_SYS 0.48, 0.50 and Koff 3.3-4.8 do (differences 0.8-2.7e-7), R_AR_SYS 0.52-0.60 do not:
  // 169-324 substeps, differences 3e-3.)
  for (std::vector<std::string> set : {std::vector<std::string>{"circulation.R_AR_SYS=0.50"},
                                       std::vector<std::string>{"lumped.rdq20.Koff=3.9"}}) {
    set.insert(set.end(), {"circulation.cycle_tolerance=1e-8", "circulation.max_beats=600"});
    QueryOptions dedicated, generic;
    dedicated.extrapolate_limit_cycle = generic.extrapolate_limit_cycle = false;
    generic.generic_stepper = true;
    const QueryResult a = e.query(set, dedicated);
    const QueryResult b = e.query(set, generic);
    ASSERT_TRUE(a.dedicated_stepper);
    ASSERT_FALSE(b.dedicated_stepper);
    ASSERT_LE(b.implicit_euler_substeps, 2) << set.back() << ": FixedStepper left BDF2, the comparison means nothing";
    EXPECT_LE(a.fallback_steps, 2) << set.back();
    ASSERT_TRUE(a.converged && b.converged) << set.front();
    EXPECT_NEAR(a.beats, b.beats, 2);
    for (const auto& [name, value] : b.biomarkers) {
      EXPECT_NEAR(a.biomarkers.at(name), value, 1e-5 * std::max(1.0, std::abs(value))) << name;
    }
    // Fewer Newton iterations per step (measured ~2 vs ~5).
    EXPECT_LT(static_cast<double>(a.newton_iterations) / a.steps, 0.6 * static_cast<double>(b.newton_iterations) / b.steps);
  }
}

// Queries on three threads (query_parallel.hpp): each result equals the one-thread result to the
// lockstep Newton tolerance, whatever the threads' shares; a bad value is an InputError.
TEST(EmulatorLoop, ParallelQueriesEqualOneThread) {
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  std::vector<std::vector<std::string>> sets;
  for (int i = 0; i < 10; ++i) sets.push_back({"lumped.rdq20.Koff=" + std::to_string(3.4 + 0.15 * i)});
  EXPECT_EQ(query_threads(3, sets.size()), 3);
  EXPECT_EQ(query_threads(64, 2), 2);
  EXPECT_GE(query_threads(0, sets.size()), 1);
  std::vector<std::string> one_errors, three_errors;
  const auto one = query_in_parallel(e, sets, 1, one_errors);
  const auto three = query_in_parallel(e, sets, 3, three_errors);
  ASSERT_EQ(three.size(), sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    ASSERT_TRUE(one_errors[i].empty() && three_errors[i].empty()) << one_errors[i] << three_errors[i];
    EXPECT_EQ(three[i].beats, one[i].beats) << i;
    for (const auto& [name, value] : one[i].biomarkers) {
      EXPECT_NEAR(three[i].biomarkers.at(name), value, 1e-6 * std::max(1.0, std::abs(value))) << i << " " << name;
    }
  }
  sets[7] = {"lumped.rdq20.Koff=-1"};
  EXPECT_THROW(query_in_parallel(e, sets, 3, three_errors), InputError);
}

// The lockstep batch (eight lanes, refilled as queries finish) gives each query the result of the
// scalar query to the Newton tolerance: same beats, biomarkers within 1e-6 relative; a query of
// another network layout among them runs alone.
TEST(EmulatorLoop, LockstepBatchEqualsSingleQueries) {
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  std::vector<std::vector<std::string>> sets;
  for (int i = 0; i < 11; ++i) {  // more queries than lanes: lanes take new queries as theirs finish
    sets.push_back({"lumped.rdq20.Koff=" + std::to_string(3.4 + 0.14 * i),
                    "lumped.rdq20.Kbasic=" + std::to_string(2.4 - 0.045 * i),
                    "circulation.R_AR_SYS=" + std::to_string(0.58 + 0.012 * ((i * 7) % 11 - 5))});
  }
  // An aortic-valve inertance makes Q_AV a state: another layout, so this query runs alone.
  sets.insert(sets.begin() + 3, {"circulation.AV.L=0.0001"});
  std::vector<std::string> errors;
  const std::vector<QueryResult> batch = e.query_batch(sets, {}, false, errors);
  ASSERT_EQ(batch.size(), sets.size());
  // Warm-started lanes (as `query --samples`): the query of the other layout starts cold.
  std::vector<std::string> warm_errors;
  const std::vector<QueryResult> warm = e.query_batch(sets, {}, true, warm_errors);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    EXPECT_TRUE(warm_errors[i].empty()) << warm_errors[i];
    EXPECT_TRUE(warm[i].converged) << i;
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    ASSERT_TRUE(errors[i].empty()) << errors[i];
    const QueryResult single = e.query(sets[i]);
    EXPECT_EQ(batch[i].beats, single.beats) << i;
    EXPECT_EQ(batch[i].converged, single.converged) << i;
    EXPECT_LE(batch[i].fallback_steps, single.fallback_steps + 2) << i;
    ASSERT_EQ(batch[i].biomarkers.size(), single.biomarkers.size());
    for (const auto& [name, value] : single.biomarkers) {
      EXPECT_NEAR(batch[i].biomarkers.at(name), value, 1e-6 * std::max(1.0, std::abs(value))) << i << " " << name;
    }
    EXPECT_NEAR(static_cast<double>(batch[i].newton_iterations) / batch[i].steps,
                static_cast<double>(single.newton_iterations) / single.steps, 0.5) << i;
  }
}
