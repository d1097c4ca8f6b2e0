// The jump to the extrapolated limit cycle in emulator queries (QueryOptions::extrapolate_limit_cycle,
// circulation::LimitCycleExtrapolation), with the shipped model at column E: a third of the beats,
// and an answer closer to the limit cycle than the plain run to the same tolerance (measured against
// a plain run to 1e-8); the lockstep batch does the same. Next to the alternans: jumps along an
// oscillating mode, and out of a period-2 orbit onto the unstable period-1 cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "core/text_format.hpp"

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

/// The parameter overrides of one sample of models/lumped_emulator_<set>.csv and its FOM ESV_LV.
std::vector<std::string> held_out_sample(const std::string& set, const std::string& sample, double& fom_esv) {
  std::ifstream in(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator_" + set + ".csv");
  std::string header, line;
  std::getline(in, header);
  const auto names = split(header, ',');
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    cells = split(line, ',');
    if (!cells.empty() && cells[0] == sample) break;
  }
  EXPECT_EQ(cells.size(), names.size()) << set << " " << sample;
  std::vector<std::string> overrides;
  for (std::size_t j = 2; j < names.size() && j < cells.size(); ++j) {
    if (names[j].find('.') != std::string::npos) overrides.push_back(names[j] + "=" + cells[j]);
    if (names[j] == "ESV_LV") fom_esv = std::stod(cells[j]);
  }
  return overrides;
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
  // Session 18's model: 1.9e-4 (plain 9.6e-4); session 12's: 3.3e-5 (plain 9.5e-4, Qmax_PV). How close
  // the jump lands depends on how far the slow mode dominates the model's other modes at the jump.
  EXPECT_LT(largest_relative_difference(jumped, reference), 3e-4);
  EXPECT_GT(largest_relative_difference(cold, reference), 4 * largest_relative_difference(jumped, reference));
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

// Next to the alternans the slowest mode of the beat map oscillates: at sample 19 of the fourth held-out
// set (models/lumped_emulator_fourth.csv; FOM EF_LV 74 %, 114 FOM beats to its limit cycle) the shipped
// model's multiplier is about −1.07 (session 17's model: −0.995), so 400 plain beats end in (or on the
// way to) a period-2 orbit, not converged. The jump along that mode
// (LimitCycleExtrapolationSettings::oscillating) reaches the period-1 cycle to the tolerance, flagged
// unstable where the multiplier is below −1, within the 2 % of the FOM's ESV_LV.
TEST(CycleExtrapolation, OscillatingModeNextToTheAlternans) {
  double fom_esv = 0.0;
  const std::vector<std::string> overrides = held_out_sample("fourth", "19", fom_esv);
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  QueryOptions plain;
  plain.extrapolate_limit_cycle = false;
  const QueryResult a = e.query(overrides, plain), b = e.query(overrides);
  EXPECT_FALSE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_LT(b.beats, 200);
  EXPECT_LT(b.cycle_multiplier, -0.9);  // the oscillating mode
  EXPECT_GT(b.cycle_multiplier, -1.5);
  EXPECT_EQ(b.unstable_cycle, b.cycle_multiplier <= -1.0);
  EXPECT_EQ(b.unstable_cycle, !b.warnings.empty() && b.warnings.back().find("unstable") != std::string::npos);
  std::printf("fourth set, sample 19: ESV_LV FOM %.3f, plain (%d beats) %.3f, with the jumps (%d beats, r = %.4f) %.3f mL\n", fom_esv,
              a.beats, a.biomarkers.at("ESV_LV"), b.beats, b.cycle_multiplier, b.biomarkers.at("ESV_LV"));
  EXPECT_LT(std::abs(b.biomarkers.at("ESV_LV") / fom_esv - 1.0), 0.02);
}

// Deeper in: at sample 23 of the sixth held-out set (FOM EF_LV 76.5 %, periodic after 108 FOM beats)
// the shipped model's beats settle into a period-2 orbit by beat 4 (scaled change 0.25 per beat, ESV_LV
// −14.6 % on the last of 400 beats), too far out for any jump of ≤ 0.1. The orbit's midpoint, then
// two-mode jumps (LimitCycleExtrapolationSettings::period_two_ratio, two_mode_residual) reach the
// emulator's unstable period-1 cycle, and it lies where the FOM's cycle is.
TEST(CycleExtrapolation, FromAPeriodTwoOrbitToTheUnstableCycle) {
  double fom_esv = 0.0;
  const std::vector<std::string> overrides = held_out_sample("sixth", "23", fom_esv);
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  const QueryResult b = e.query(overrides);
  ASSERT_TRUE(b.converged);
  EXPECT_LT(b.beats, 100);
  EXPECT_TRUE(b.unstable_cycle);
  EXPECT_LT(b.cycle_multiplier, -1.0);
  std::printf("sixth set, sample 23: ESV_LV FOM %.3f, emulator %.3f mL (%d beats, %d jumps, r = %.4f)\n", fom_esv,
              b.biomarkers.at("ESV_LV"), b.beats, b.extrapolations, b.cycle_multiplier);
  EXPECT_LT(std::abs(b.biomarkers.at("ESV_LV") / fom_esv - 1.0), 0.02);
}
