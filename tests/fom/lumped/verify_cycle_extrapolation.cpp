// The lumped heart's beats with `circulation.cycle_extrapolation` (fom/circulation/time_integration.cpp,
// LimitCycleExtrapolation; the partitioned scheme's BDF2 history moved with the jump): at column E
// fewer beats to the same limit-cycle test, and biomarkers closer to the cycle converged to 1e-7
// than the plain run's (measured: 59 -> 25 beats; 2.1e-3 -> 8.8e-6 from the 1e-8 cycle).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lumped_test_support.hpp"

namespace hl = heartemu::lumped;

namespace {
double worst_deviation(const hl::LumpedRun& a, const hl::LumpedRun& ref) {
  double worst = 0.0;
  for (const char* k : {"EDV_LV", "ESV_LV", "SV_LV", "pmax_LV", "EDV_RV", "ESV_RV", "SV_RV", "pmax_RV", "Qmax_AV",
                        "Qmax_PV", "EDV_LA", "EDV_RA"}) {
    const double b = ref.biomarkers.at(k);
    worst = std::max(worst, std::fabs(a.biomarkers.at(k) - b) / std::fabs(b));
  }
  return worst;
}
hl::LumpedRun run(std::vector<std::string> overrides) {
  return hl::run_lumped(hl::build_lumped_heart(lumped_test::setup("rdq20_E", std::move(overrides))));
}
}  // namespace

TEST(CycleExtrapolation, LumpedHeartAtColumnEFewerBeatsAndCloserToTheCycle) {
  const hl::LumpedRun plain = run({});
  const hl::LumpedRun jump = run({"circulation.cycle_extrapolation=true"});
  const hl::LumpedRun ref = run({"circulation.cycle_tolerance=1e-7", "circulation.max_beats=1000"});
  ASSERT_TRUE(plain.beats.converged && jump.beats.converged && ref.beats.converged);
  EXPECT_EQ(plain.beats.extrapolations, 0);
  EXPECT_GE(jump.beats.extrapolations, 1);
  EXPECT_EQ(jump.beats.undone_extrapolations, 0);
  const double e_plain = worst_deviation(plain, ref), e_jump = worst_deviation(jump, ref);
  std::printf("beats: plain %d, with the jump %d (%d jumps), 1e-7 reference %d; largest biomarker deviation from the "
              "reference: plain %.2e, with the jump %.2e\n",
              plain.beats.beats, jump.beats.beats, jump.beats.extrapolations, ref.beats.beats, e_plain, e_jump);
  EXPECT_LT(jump.beats.beats, plain.beats.beats / 2);
  EXPECT_LT(e_jump, 0.1 * e_plain);
  EXPECT_LT(e_jump, 1e-4);
  // Blood volume is conserved through the jump (the extrapolation is a combination of beat starts
  // that each hold the same volume).
  EXPECT_NEAR(jump.beats.final_volume, jump.beats.initial_volume, 1e-6 * jump.beats.initial_volume);
}
