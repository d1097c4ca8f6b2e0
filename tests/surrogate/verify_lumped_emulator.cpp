// Accuracy of the shipped emulator models/lumped_emulator.json against the lumped FOM
// (docs/emulators.md §7), on data shipped with it (exports of `heartemu dataset export-csv`):
//   models/lumped_emulator_test.csv    the held-out samples (design lumped_emulator_test.toml: 30 points,
//                                      the 28 where the FOM reaches a limit cycle; limit_cycle = 1)
//   models/lumped_emulator_live0d.csv  column E with R_AR_SYS or C_AR_SYS 20 % outside the training range
//   models/lumped_emulator_confirm.csv a second held-out set (lumped_emulator_confirm.toml: the test box,
//                                      another seed; 29 of 30 periodic)
//   models/lumped_emulator_third.csv   a third (lumped_emulator_third.toml, seed 7005; 28 of 30 periodic),
//                                      drawn in session 13 after the first two had ranked that session's
//                                      candidate fits; evaluated with the candidate and the shipped model
//   models/lumped_emulator_fourth.csv  a fourth (lumped_emulator_fourth.toml, seed 7011; 30 of 30 periodic),
//                                      drawn in session 14 before that session's candidates were trained
//   models/lumped_emulator_fifth.csv   a fifth (lumped_emulator_fifth.toml, seed 7019; 28 of 30 periodic),
//                                      drawn in session 15 before that session's candidates were trained
// Also: calibrate() recovers known parameters from targets the shipped emulator generated itself.
// STATUS (session 23's model: segment states in the LV, six RU-augmented trajectories per sample,
// 20 closed-loop iterations): it meets every limit on the eleven held-out sets and the live-0D set
// (docs/emulators.md §7, item 32; the iteration count was chosen on sets 1-10 and judged by the
// eleventh). The twelfth set is the next candidate's judge and was not run on this model. The
// label is `slow` for the minutes these take, and because a retrained model may miss a set.
// Requirements of the emulator issue: held-out relative errors ≤ 2 % on EDV, ESV, SV, pmax of both
// ventricles and ≤ 5 % on Qmax_AV, Qmax_PV; live 0D ≤ 5 % on all of them. Every error is printed.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/text_format.hpp"
#include "surrogate/calibrate.hpp"
#include "surrogate/compare.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

namespace {

std::vector<RunPair> pairs_from_export(const Emulator& e, const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  std::getline(in, line);
  const auto names = split(line, ',');
  EXPECT_EQ(names.back(), "limit_cycle") << path << ": re-export with `heartemu dataset export-csv`";
  std::vector<RunPair> pairs;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    if (cells.size() != names.size() || cells[1] != "ok" || cells.back() != "1") continue;  // ok, limit cycle reached
    std::vector<std::string> overrides;
    std::map<std::string, double> fom;
    for (std::size_t j = 2; j + 1 < names.size(); ++j) {
      if (names[j].find('.') != std::string::npos) overrides.push_back(names[j] + "=" + cells[j]);
      else fom[names[j]] = std::stod(cells[j]);
    }
    pairs.push_back(emulate_sample(e, overrides, fom, ColumnTable{}, "sample " + cells[0]));
  }
  return pairs;
}

void check(const Comparison& c, double volume_pressure_limit, double flow_limit) {
  for (const auto& k : key_biomarkers()) {
    ASSERT_TRUE(c.biomarkers.count(k)) << k;
    const auto& s = c.biomarkers.at(k);
    const double limit = k.rfind("Qmax", 0) == 0 ? flow_limit : volume_pressure_limit;
    std::printf("  %-8s mean rel %6.3f %%  max rel %6.3f %%  (limit %.0f %%)\n", k.c_str(), 100 * s.mean_rel,
                100 * s.max_rel, 100 * limit);
    EXPECT_LE(s.max_rel, limit) << k;
  }
}

Emulator shipped() { return Emulator(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json")); }

/// The shipped emulator against the FOM on the periodic samples of models/<file>.
std::vector<RunPair> shipped_pairs(const std::string& file) {
  return pairs_from_export(shipped(), std::string(HEARTEMU_SOURCE_DIR) + "/models/" + file);
}

enum class Pairs { at_least, exactly };

/// The shipped emulator on the periodic samples of models/<file> (`count` of them, at least or
/// exactly) within the issue's limits: 2 % for the volumes and pressures, 5 % for the Qmax.
void check_held_out_set(const std::string& file, std::size_t count, Pairs how) {
  const auto pairs = shipped_pairs(file);
  if (how == Pairs::exactly) {
    ASSERT_EQ(pairs.size(), count);
  } else {
    ASSERT_GE(pairs.size(), count);
  }
  check(compare_pairs(pairs), 0.02, 0.05);
}

}  // namespace

TEST(LumpedEmulator, HeldOutErrorsWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_test.csv", 20, Pairs::at_least);  // the issue's 20 held-out samples (28 periodic of 30)
}

TEST(LumpedEmulator, SecondHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_confirm.csv", 20, Pairs::at_least);  // 29 periodic of 30
}

TEST(LumpedEmulator, ThirdHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_third.csv", 20, Pairs::at_least);  // 28 periodic of 30
}

TEST(LumpedEmulator, FourthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_fourth.csv", 30, Pairs::exactly);  // 30 periodic of 30
}

TEST(LumpedEmulator, FifthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_fifth.csv", 28, Pairs::exactly);  // 28 periodic of 30
}

// The sixth set was drawn in session 15 and first met a model in session 16. Session 18's model FAILS
// here by sample 2 (ESV_LV +2.02 %); sample 23 (FOM EF_LV 76.5 %), where the emulator alternates,
// is met since session 19's way out of a period-2 orbit (−14.6 → −0.12 %, an unstable cycle)
// (session 17's: ESV_LV 2.69 % at sample 6 and ESV_RV 2.25 %; docs/emulators.md §7, items 25, 27, 28).
TEST(LumpedEmulator, SixthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_sixth.csv", 28, Pairs::exactly);  // 28 periodic of 30
}

// Drawn in session 16 to check the three-emulator mean of item 25 (d); session 18's model passes
// (ESV_LV 1.34 %; session 17's failed with 2.24 % at sample 5).
TEST(LumpedEmulator, SeventhHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_seventh.csv", 30, Pairs::exactly);  // 30 periodic of 30
}

// Drawn in session 16 (seed 7039) and kept from every model until session 18's: it FAILS on ESV_RV
// only (−2.29 % at sample 26, a_XB at the low end; ESV_LV 0.95 %; session 17's model: ESV_LV 3.85 %,
// ESV_RV 3.46 %). Session 21's model failed it by ESV_LV −2.58 % at sample 6; session 23's passes (0.90 %).
TEST(LumpedEmulator, EighthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_eighth.csv", 28, Pairs::exactly);  // 28 periodic of 30
}

// Drawn at the end of session 18 (seed 7043), after that session's model was chosen. It FAILS: ESV_LV
// +2.19 % at sample 16 and ESV_RV −3.03 % at sample 24 (a_XB 1.35e6, Kd0 0.386: the RV network's
// upstroke, docs/emulators.md §7 item 28).
TEST(LumpedEmulator, NinthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_ninth.csv", 30, Pairs::exactly);  // 30 periodic of 30
}

// Drawn in session 20 (seed 7057) while that session's last candidate trained, and committed before
// any model was evaluated on it (that candidate, LV and RV hidden 24, did not finish in the session):
// the judge of the next candidate, untouched so far.
TEST(LumpedEmulator, TenthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_tenth.csv", 29, Pairs::exactly);  // 29 periodic of 30
}

// Drawn in session 21 after the tenth had judged that session's choice; evaluated with no model when
// committed (docs/emulators.md §7 item 30): the judge of session 23's choice, which passes (ESV_LV
// 0.90 %; session 21's model fails it by ESV_LV +2.28 % at sample 1).
TEST(LumpedEmulator, EleventhHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_eleventh.csv", 30, Pairs::exactly);  // 30 periodic of 30
}

// Drawn in session 23 (seed 7079) after the eleventh had judged that session's choice; evaluated with
// no model when committed (docs/emulators.md §7 item 32): the judge of the next candidate.
TEST(LumpedEmulator, TwelfthHeldOutSetWithinTheIssueLimits) {
  check_held_out_set("lumped_emulator_twelfth.csv", 30, Pairs::exactly);  // 30 periodic of 30
}

TEST(LumpedEmulator, LiveCirculationOutsideTheTrainingRangeWithinFivePercent) {
  const auto pairs = shipped_pairs("lumped_emulator_live0d.csv");
  ASSERT_EQ(pairs.size(), 4u);
  check(compare_pairs(pairs), 0.05, 0.05);
}

TEST(Calibrate, RecoversKnownParametersFromEmulatorTargets) {
  const Emulator e(load_model(std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json"));
  const double koff = 4.4, axb = 1.62e6;
  const auto truth = e.query({"lumped.rdq20.Koff=4.4", "lumped.rdq20.a_XB=1620000"}).biomarkers;
  CalibrationSpec spec;
  for (const char* k : {"SV_LV", "ESV_LV", "pmax_LV", "Qmax_AV"}) {
    BiomarkerTarget t;
    t.name = k;
    t.value = truth.at(k);
    t.tolerance = 1e-3 * std::abs(truth.at(k));
    spec.targets.push_back(t);
  }
  spec.parameters = {"lumped.rdq20.Koff", "lumped.rdq20.a_XB"};
  spec.starts = 1;
  spec.max_evaluations = 80;
  spec.tolerance = 1e-10;
  std::ostringstream progress;
  const CalibrationResult r = calibrate(e, spec, progress);
  EXPECT_NEAR(r.parameters.at("lumped.rdq20.Koff"), koff, 0.02 * koff);
  EXPECT_NEAR(r.parameters.at("lumped.rdq20.a_XB"), axb, 0.01 * axb);
  EXPECT_NEAR(r.biomarkers.at("SV_LV"), truth.at("SV_LV"), 0.005 * truth.at("SV_LV"));
}
