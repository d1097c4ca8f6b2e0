// The jump to the extrapolated limit cycle in emulator queries (QueryOptions::extrapolate_limit_cycle,
// circulation::LimitCycleExtrapolation), with the shipped model at column E: a third of the beats,
// and an answer closer to the limit cycle than the plain run to the same tolerance (measured against
// a plain run to 1e-8); the lockstep batch does the same.
#include <gtest/gtest.h>

#include <cmath>

#include "surrogate/emulator_run.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

namespace {

double largest_relative_difference(const QueryResult& a, const QueryResult& b) {
  double worst = 0.0;
  for (const char* k : {"EDV_LV", "ESV_LV", "SV_LV", "pmax_LV", "EDV_RV", "ESV_RV", "Qmax_AV", "Qmax_PV", "EDV_LA"}) {
    worst = std::max(worst, std::abs(a.biomarkers.at(k) - b.biomarkers.at(k)) / std::abs(b.biomarkers.at(k)));
  }
  return worst;
}

}  // namespace

TEST(CycleExtrapolation, FewerBeatsAndCloserToTheLimitCycleAtColumnE) {
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  QueryOptions plain;
  plain.extrapolate_limit_cycle = false;
  const QueryResult reference = e.query({"circulation.cycle_tolerance=1e-8", "circulation.max_beats=400"}, plain);
  const QueryResult cold = e.query({}, plain), jumped = e.query({});
  ASSERT_TRUE(reference.converged && cold.converged && jumped.converged);
  std::printf("beats: plain %d, with the jump %d (%d jump(s)); to 1e-8: %d\n", cold.beats, jumped.beats, jumped.extrapolations,
              reference.beats);
  std::printf("largest relative biomarker difference from the 1e-8 cycle: plain %.2e, with the jump %.2e\n",
              largest_relative_difference(cold, reference), largest_relative_difference(jumped, reference));
  EXPECT_EQ(jumped.extrapolations, 1);
  EXPECT_EQ(jumped.undone_extrapolations, 0);
  EXPECT_LE(3 * jumped.beats, cold.beats + 3);                   // 18 against 58
  EXPECT_LT(largest_relative_difference(jumped, reference), 1e-4);  // 3.3e-5 (plain: 9.5e-4, Qmax_PV)
  EXPECT_GT(largest_relative_difference(cold, reference), 5 * largest_relative_difference(jumped, reference));
  // To the tight tolerance as well (the steppers' histories move with the jump: no restart error).
  const QueryResult tight = e.query({"circulation.cycle_tolerance=1e-8", "circulation.max_beats=400"});
  ASSERT_TRUE(tight.converged);
  EXPECT_LE(4 * tight.beats, reference.beats);  // 27 against 181
  EXPECT_LT(largest_relative_difference(tight, reference), 1e-6);
  // The lockstep batch jumps the same way.
  std::vector<std::string> errors;
  const auto batch = e.query_batch({{}, {"lumped.rdq20.Koff=4.5"}}, {}, false, errors);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_EQ(batch[0].beats, jumped.beats);
  EXPECT_LT(largest_relative_difference(batch[0], jumped), 1e-6);
}
