// ChamberNet::segment_states (surrogate/emulator_model.hpp): one latent state per wall segment, each
// advanced by the chamber's network from its own segment's calcium drive, P̄ their mean. Checked
// against the one-state network with the same weights where the two must agree (all segments
// activated at once: every segment sees the mean calcium), against itself where they must not
// (a spread), through a save/load round trip, and in the lockstep batch.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "synthetic_model.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

namespace {
/// The synthetic model with the FOM's LV segments (4, activated over lumped.LV_spread).
EmulatorModel segmented_model(bool segment_states) {
  EmulatorModel m = synthetic::synthetic_model(11);
  ChamberNet& lv = m.chambers[m.chamber_index("LV")];
  lv.spread = {{"lumped.LV_spread", 1.0}};
  lv.segments_key = "lumped.LV_segments";
  lv.segment_states = segment_states;
  lv.drive_scale = 0.3;  // the drive input saturates (min(d/d_s, 1.5)) over much of the upstroke: nonlinear in c
  return m;
}
}  // namespace

TEST(SegmentStates, CoincidentSegmentsEqualOneStateAndASpreadDoesNot) {
  const Emulator one(segmented_model(false)), per_segment(segmented_model(true));
  const std::size_t lv = one.model().chamber_index("LV");
  const int m = one.model().chambers[lv].latent;
  // All four segments at once: z_i = z of the one-state network at every step, up to rounding (the
  // segments go through the lanes' network evaluation, the one state through the scalar one), so
  // the two agree to the Newton tolerance (1e-8 relative).
  const QueryResult a = one.query({"lumped.LV_spread=0"}), b = per_segment.query({"lumped.LV_spread=0"});
  EXPECT_EQ(a.beats, b.beats);
  for (const auto& [name, value] : a.biomarkers) EXPECT_NEAR(b.biomarkers.at(name), value, 1e-7 * (1.0 + std::abs(value))) << name;
  EXPECT_EQ(b.final_state.size(), a.final_state.size() + 3 * static_cast<std::size_t>(m));  // 4 LV states instead of 1
  // A spread of 80 ms: the mean of four responses is not the response to the mean calcium.
  const QueryResult c = one.query({"lumped.LV_spread=0.08"}), d = per_segment.query({"lumped.LV_spread=0.08"});
  const auto& Pc = c.last_beat.column("P_LV");
  const auto& Pd = d.last_beat.column("P_LV");
  double largest = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < Pc.size(); ++k) largest = std::max(largest, std::abs(Pd[k] - Pc[k])), peak = std::max(peak, Pc[k]);
  // (Measured 6.7e-4 of the peak: the synthetic network is nearly linear in its drive. Were every
  // segment driven by the mean calcium it would be round-off, as with coincident segments.)
  EXPECT_GT(largest, 1e-4 * peak);
  // One segment (lumped.LV_segments = 1): the two are the same model.
  const QueryResult e = one.query({"lumped.LV_segments=1"}), f = per_segment.query({"lumped.LV_segments=1"});
  for (const auto& [name, value] : e.biomarkers) EXPECT_NEAR(f.biomarkers.at(name), value, 1e-7 * (1.0 + std::abs(value))) << name;
}

TEST(SegmentStates, FlagRoundTripsAndOldFilesHaveNone) {
  const EmulatorModel m = segmented_model(true);
  const std::string path = (std::filesystem::temp_directory_path() / "heartemu_segment_states.json").string();
  save_model(path, m);
  const EmulatorModel back = load_model(path);
  EXPECT_TRUE(back.chambers[back.chamber_index("LV")].segment_states);
  EXPECT_FALSE(back.chambers[back.chamber_index("RV")].segment_states);
  EXPECT_EQ(model_json(back), model_json(m));
  // A model without the key (every file written before it; the writer omits it when false) has none.
  const std::string old = model_json(synthetic::synthetic_model(11));
  EXPECT_EQ(old.find("segment_states"), std::string::npos);
  for (const auto& c : parse_model(old, "old").chambers) EXPECT_FALSE(c.segment_states) << c.name;
  std::filesystem::remove(path);
  // The same query from the loaded file.
  const Emulator e(m), f(back);
  EXPECT_EQ(e.query({}).biomarkers, f.query({}).biomarkers);
}

// Every lane of the lockstep batch runs its LV network once per segment; lanes with another number
// of segments (lumped.LV_segments = 2) sit the extra passes out. Each row equals its single query.
TEST(SegmentStates, LockstepBatchEqualsSingleQueries) {
  const Emulator e(segmented_model(true));
  std::vector<std::vector<std::string>> sets;
  for (int i = 0; i < 10; ++i) {
    sets.push_back({"lumped.LV_spread=" + std::to_string(0.01 * i), "lumped.rdq20.Koff=" + std::to_string(3.4 + 0.15 * i)});
  }
  sets[4].push_back("lumped.LV_segments=2");
  std::vector<std::string> errors;
  const std::vector<QueryResult> batch = e.query_batch(sets, {}, false, errors);
  ASSERT_EQ(batch.size(), sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    ASSERT_TRUE(errors[i].empty()) << errors[i];
    const QueryResult single = e.query(sets[i]);
    EXPECT_EQ(batch[i].beats, single.beats) << i;
    for (const auto& [name, value] : single.biomarkers) {
      EXPECT_NEAR(batch[i].biomarkers.at(name), value, 1e-6 * std::max(1.0, std::abs(value))) << i << " " << name;
    }
  }
}
