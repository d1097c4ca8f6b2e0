// `heartemu train` (training/train/train.hpp) at toy size on the shipped 4-sample lumped dataset
// (tests/surrogate/data/lumped_emulator_live0d, FOM runs of column E with R_AR_SYS and C_AR_SYS
// changed): trajectories and normalization are built as documented, a few Adam and L-BFGS
// iterations lower the loss, the fit is reproducible bit for bit with the same seed, and the model
// it writes loads and answers a query.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "fom/lumped/one_fibre.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "synthetic_model.hpp"
#include "training/sample_file.hpp"
#include "training/train/ru_response.hpp"
#include "training/train/train.hpp"

using namespace heartemu;

namespace {
const char* kSpec = R"(
[emulator]
name = "toy"
latent = 2
hidden = 4
hidden_layers = 1
harmonics = 1
decays = [0.05]
[chambers.LV]
theta = ["lumped.rdq20.Koff"]
activation = { "lumped.AV_delay" = 1.0, "lumped.LV_delay" = 1.0 }
spread = { "lumped.LV_spread" = 1.0 }
segments_key = "lumped.LV_segments"
[chambers.RV]
activation = { "lumped.AV_delay" = 1.0, "lumped.RV_delay" = 1.0 }
[chambers.LA]
activation = { "lumped.t_LA" = 1.0 }
[chambers.RA]
activation = { "lumped.t_RA" = 1.0 }
[training]
seed = 3
adam_iterations = 4
learning_rate = 0.02
lbfgs_iterations = 2
validation_fraction = 0.25
checkpoint_every = 0
)";
std::string dataset() { return std::string(HEARTEMU_SOURCE_DIR) + "/tests/surrogate/data/lumped_emulator_live0d"; }
/// kSpec with `line` added after the header `table` (e.g. "[emulator]").
std::string spec_with(const std::string& table, const std::string& line) {
  std::string text(kSpec);
  text.replace(text.find(table), table.size(), table + "\n" + line);
  return text;
}
training::TrainingSet training_set(const std::string& spec_text) {
  return training::build_training_set(training::parse_train_spec(spec_text, "toy.toml"), dataset());
}
}  // namespace

TEST(Train, BuildsNormalizedTrajectories) {
  const auto spec = training::parse_train_spec(kSpec, "toy.toml");
  const auto set = training::build_training_set(spec, dataset());
  ASSERT_EQ(set.sample_index.size(), 4u);
  EXPECT_EQ(std::count(set.split.begin(), set.split.end(), 1), 1);
  ASSERT_EQ(set.chambers.size(), 4u);
  const auto& lv = set.model.chamber("LV");
  EXPECT_EQ(set.chambers[1].steps, 800);  // 0.8 s at 1 ms (chambers in LA LV RA RV order)
  EXPECT_EQ(set.chambers[1].features, lv.input_size() - lv.latent);
  double tmax = 0.0;
  for (double v : set.chambers[1].target) tmax = std::max(tmax, std::abs(v));
  EXPECT_DOUBLE_EQ(tmax, lv.permissivity_scale);  // the target is P itself
  EXPECT_GT(lv.permissivity_scale, 0.05);  // peak raw permissivity of the LV segments
  EXPECT_LE(lv.permissivity_scale, 1.0);
  EXPECT_GT(lv.drive_scale, 1.5);  // peak c̄/K_d: the TTP06 peak (~0.8 µM) over K_d (~0.3 µM), not the 1.5 cap
  const auto* koff = set.model.input("lumped.rdq20.Koff");
  ASSERT_NE(koff, nullptr);
  EXPECT_EQ(koff->unit, "1/s");
  // A fixed drive scale from the spec ([emulator] drive_scale) replaces the training maximum.
  auto fixed = spec;
  fixed.drive_scale = 1.5;
  const auto fixed_set = training::build_training_set(fixed, dataset());
  for (const auto& net : fixed_set.model.chambers) EXPECT_DOUBLE_EQ(net.drive_scale, 1.5) << net.name;
  std::string negative(kSpec);
  negative.replace(negative.find("[emulator]"), 10, "[emulator]\ndrive_scale = -1.0");
  EXPECT_THROW(training::parse_train_spec(negative, "toy.toml"), heartemu::InputError);
  // A chamber's own latent size ([chambers.X] latent) replaces [emulator] latent for that chamber only.
  std::string own(kSpec);
  own.replace(own.find("[chambers.RV]"), 13, "[chambers.RV]\nlatent = 3");
  const auto own_set = training::build_training_set(training::parse_train_spec(own, "toy.toml"), dataset());
  for (const auto& net : own_set.model.chambers) EXPECT_EQ(net.latent, net.name == "RV" ? 3 : 2) << net.name;
  EXPECT_EQ(own_set.chambers[3].features, set.chambers[3].features);  // the same exogenous inputs
  std::string bad_latent(kSpec);
  bad_latent.replace(bad_latent.find("[chambers.RV]"), 13, "[chambers.RV]\nlatent = -1");
  EXPECT_THROW(training::parse_train_spec(bad_latent, "toy.toml"), heartemu::InputError);
}

TEST(Train, TrainingRangeIsTheDesignBox) {
  // The samples span R_AR_SYS 0.384-0.576; a design that declares a wider box gives the model that
  // box (the base case's 0.48 is inside either way; a key of the design outside the box keeps its span).
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_train_box_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::copy(dataset(), dir, std::filesystem::copy_options::recursive);
  std::ofstream(dir / "design.toml", std::ios::app) << "\n[[parameters]]\nkey = \"circulation.R_AR_SYS\"\nmin = 0.3\nmax = 0.7\n"
                                                    << "\n[[parameters]]\nkey = \"circulation.C_AR_SYS\"\nmin = 1.3\nmax = 1.6\n";
  const auto spec = training::parse_train_spec(kSpec, "toy.toml");
  const auto span = training::build_training_set(spec, dataset());
  const auto boxed = training::build_training_set(spec, dir.string());
  const auto* r0 = span.model.input("circulation.R_AR_SYS");
  const auto* r1 = boxed.model.input("circulation.R_AR_SYS");
  const auto* c1 = boxed.model.input("circulation.C_AR_SYS");
  ASSERT_TRUE(r0 && r1 && c1);
  EXPECT_DOUBLE_EQ(r0->min, 0.384);
  EXPECT_DOUBLE_EQ(r0->max, 0.576);
  EXPECT_DOUBLE_EQ(r1->min, 0.3);
  EXPECT_DOUBLE_EQ(r1->max, 0.7);
  EXPECT_DOUBLE_EQ(c1->min, 1.2);  // the samples' 1.2 and 1.8 lie outside the declared 1.3-1.6
  EXPECT_DOUBLE_EQ(c1->max, 1.8);
  std::filesystem::remove_all(dir);
}

TEST(Train, RelativeLossFitsToo) {
  auto spec = training::parse_train_spec(std::string(kSpec) + "relative_floor = 0.02\n", "toy.toml");
  ASSERT_DOUBLE_EQ(spec.relative_floor, 0.02);
  auto set = training::build_training_set(spec, dataset());
  std::ostringstream log;
  const auto r = training::fit_chambers(spec, set, log, "");
  for (const auto& [k, v] : r.final_loss) EXPECT_TRUE(std::isfinite(v) && v > 0.0) << k;
}

TEST(Train, FitIsReproducibleAndTheModelQueries) {
  const auto spec = training::parse_train_spec(kSpec, "toy.toml");
  std::ostringstream log1, log2;
  auto set1 = training::build_training_set(spec, dataset());
  auto set2 = training::build_training_set(spec, dataset());
  const auto r1 = training::fit_chambers(spec, set1, log1, "");
  training::fit_chambers(spec, set2, log2, "");
  for (std::size_t c = 0; c < set1.model.chambers.size(); ++c) {
    EXPECT_EQ(set1.model.chambers[c].layers[0].W, set2.model.chambers[c].layers[0].W);  // bitwise
    EXPECT_EQ(set1.model.chambers[c].layers.back().b, set2.model.chambers[c].layers.back().b);
  }
  EXPECT_NE(log1.str().find("l-bfgs loss"), std::string::npos) << log1.str();
  for (const auto& [k, v] : r1.final_loss) EXPECT_TRUE(std::isfinite(v)) << k;
  const auto path = (std::filesystem::temp_directory_path() / ("heartemu_toy_" + std::to_string(::getpid()) + ".json")).string();
  surrogate::save_model(path, set1.model);
  const surrogate::Emulator e(surrogate::load_model(path));
  surrogate::QueryOptions o;
  o.max_beats = 2;
  const auto q = e.query({}, o);
  EXPECT_TRUE(std::isfinite(q.biomarkers.at("EDV_LV")));
  std::filesystem::remove(path);
}

// [chambers.X] hidden: one chamber's hidden layers wider than the others' ([emulator] hidden); the
// exported path (rows padded to 8) queries such a model.
TEST(Train, ChamberHiddenSizeGivesThatChamberItsOwnLayers) {
  const auto spec = training::parse_train_spec(spec_with("[chambers.RV]", "hidden = 6"), "toy.toml");
  EXPECT_EQ(spec.chambers.at("RV").hidden, 6);
  EXPECT_EQ(spec.chambers.at("LV").hidden, 0);
  auto set = training::build_training_set(spec, dataset());
  std::ostringstream log;
  training::fit_chambers(spec, set, log, "");
  for (const auto& net : set.model.chambers) {
    EXPECT_EQ(net.layers[0].rows, net.name == "RV" ? 6 : 4) << net.name;
    EXPECT_EQ(net.layers[1].cols, net.name == "RV" ? 6 : 4) << net.name;
  }
  const surrogate::Emulator e(set.model);
  surrogate::QueryOptions o;
  o.max_beats = 2;
  EXPECT_TRUE(std::isfinite(e.query({}, o).biomarkers.at("ESV_RV")));
  EXPECT_THROW(training::parse_train_spec(spec_with("[chambers.RV]", "hidden = -1"), "toy.toml"), heartemu::InputError);
}

// The RU response used for augmentation (training/train/ru_response.hpp) is the FOM's: driven by the
// FOM's own stretch history and parameters it reproduces the FOM's permissivity series P_<X>.
TEST(Train, RegulatoryUnitResponseReproducesTheFomPermissivity) {
  const auto sample = training::read_sample(dataset() + "/samples/sample_000000.h5", true);
  const auto model = surrogate::synthetic::synthetic_model();
  const auto ec = surrogate::emulated_case(model, sample.record.overrides);
  const auto& t = sample.series.column("t");
  for (std::size_t c = 0; c < model.chambers.size(); ++c) {
    const std::string X = model.chambers[c].name;
    const auto& V = sample.series.column("V_" + X);
    const auto& P = sample.series.column("P_" + X);
    std::vector<double> lambda;
    for (std::size_t k = 0; k + 1 < t.size(); ++k) lambda.push_back(lumped::fibre_stretch(V[k], ec.walls[c].geometry));
    const auto R = training::ru_permissivity(ec.walls[c], ec.queries[c], lambda, 1e-3, 3);
    double worst = 0.0;
    for (std::size_t k = 0; k < R.size(); ++k) worst = std::max(worst, std::abs(R[k] - P[k]));
    std::printf("%s: max |P_RU - P_FOM| = %.2e\n", X.c_str(), worst);
    EXPECT_LT(worst, 2e-4) << X;  // measured 5e-6 .. 5e-5 (BDF2 at 1 ms on both sides)
  }
}

// At the shipped emulator step (2.5 ms) the response in 1 ms-or-finer substeps (as the augmentation
// computes it) stays near the FOM's permissivity (BDF2 at 1 ms); one BDF2 step of 2.5 ms is further off.
TEST(Train, RegulatoryUnitResponseInSubstepsAtACoarseStep) {
  const auto sample = training::read_sample(dataset() + "/samples/sample_000000.h5", true);
  const auto model = surrogate::synthetic::synthetic_model();
  const auto ec = surrogate::emulated_case(model, sample.record.overrides);
  const auto& t = sample.series.column("t");
  const double dt = 2.5e-3;
  const int steps = static_cast<int>(std::lround(0.8 / dt));
  auto at = [&](const std::vector<double>& y, double tk) {
    const auto i = std::min<std::size_t>(static_cast<std::size_t>(tk / 1e-3), t.size() - 2);
    const double w = (tk - t[i]) / (t[i + 1] - t[i]);
    return (1.0 - w) * y[i] + w * y[i + 1];
  };
  for (std::size_t c = 0; c < 2; ++c) {  // the ventricles
    const std::string X = model.chambers[c].name;
    std::vector<double> lambda, P;
    for (int k = 0; k < steps; ++k) {
      lambda.push_back(lumped::fibre_stretch(at(sample.series.column("V_" + X), k * dt), ec.walls[c].geometry));
      P.push_back(at(sample.series.column("P_" + X), k * dt));
    }
    double worst[2] = {0.0, 0.0};
    for (int j = 0; j < 2; ++j) {
      const auto R = training::ru_permissivity(ec.walls[c], ec.queries[c], lambda, dt, 3, j == 0 ? 1 : 3);
      for (int k = 0; k < steps; ++k) worst[j] = std::max(worst[j], std::abs(R[k] - P[k]));
    }
    std::printf("%s at 2.5 ms: max |P_RU - P_FOM| one step %.2e, 3 substeps %.2e\n", X.c_str(), worst[0], worst[1]);
    EXPECT_LT(worst[1], 3e-4) << X;  // measured 8.5e-5 (LV), 1.4e-4 (RV); one step 5.3e-4, 8.6e-4
    EXPECT_LT(worst[1], 0.5 * worst[0]) << X;
  }
}

TEST(Train, AugmentationAddsTrainingTrajectoriesOnly) {
  auto spec = training::parse_train_spec(kSpec, "toy.toml");
  spec.augment = 1;
  const auto set = training::build_training_set(spec, dataset());
  ASSERT_EQ(set.split.size(), 7u);  // 4 samples (3 train, 1 validation) + 3 augmented
  EXPECT_EQ(std::count(set.split.begin(), set.split.end(), 0), 6);
  EXPECT_EQ(std::count(set.sample_index.begin(), set.sample_index.end(), -1LL), 3);
  for (const auto& tr : set.chambers) {
    EXPECT_EQ(tr.target.size(), 7u * tr.steps);
    EXPECT_EQ(tr.exogenous.size(), 7u * tr.steps * tr.features);
    for (double v : tr.target) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
  }
}

// augment_keys redraws only the named keys (the toy dataset varies R_AR_SYS and C_AR_SYS, so those
// are the keys it can redraw); augment_stage = "closed_loop_fit" adds nothing at build time, and
// augment_training_set then appends the trajectories to the training split; bad keys and stages
// are input errors.
TEST(Train, AugmentKeysAndStage) {
  auto spec = training::parse_train_spec(std::string(kSpec) +
                                             "augment = 1\naugment_stretch = 0.0\naugment_shift = 0.0\n"
                                             "augment_keys = [\"circulation.R_AR_SYS\"]\naugment_stage = \"closed_loop_fit\"\n",
                                         "toy.toml");
  ASSERT_EQ(spec.augment_keys.size(), 1u);
  auto set = training::build_training_set(spec, dataset());
  ASSERT_EQ(set.split.size(), 4u);  // nothing added yet
  ASSERT_EQ(set.stretch.size(), set.chambers.size());
  EXPECT_EQ(training::augment_training_set(spec, set), 3);  // one per training sample
  ASSERT_EQ(set.split.size(), 7u);
  for (std::size_t s = 4; s < 7; ++s) {
    EXPECT_EQ(set.split[s], 0);
    EXPECT_EQ(set.sample_index[s], -1);
    ASSERT_FALSE(set.overrides[s].empty());
    EXPECT_EQ(set.overrides[s].back().rfind("circulation.R_AR_SYS=", 0), 0u) << set.overrides[s].back();
    std::size_t base = 0;
    while (base < 4 && !(set.split[base] == 0 && set.overrides[base].size() + 1 == set.overrides[s].size() &&
                         std::equal(set.overrides[base].begin(), set.overrides[base].end(), set.overrides[s].begin()))) {
      ++base;
    }
    ASSERT_LT(base, 4u) << "an augmented entry is its sample's overrides plus the one redrawn key";
    // The stretch history is the sample's own (scale 1, shift 0) and the load is no RU input: the
    // network inputs are the sample's, the target the RU's response to them (the FOM's to 2e-4, the
    // RU-response test above).
    for (const auto& tr : set.chambers) {
      ASSERT_EQ(tr.target.size(), 7u * tr.steps);
      const auto n = static_cast<std::ptrdiff_t>(tr.steps) * tr.features;
      EXPECT_TRUE(std::equal(tr.exogenous.begin() + s * n, tr.exogenous.begin() + (s + 1) * n, tr.exogenous.begin() + base * n));
      double worst = 0.0;
      for (int k = 0; k < tr.steps; ++k) worst = std::max(worst, std::abs(tr.target[s * tr.steps + k] - tr.target[base * tr.steps + k]));
      EXPECT_LT(worst, 2e-4);
    }
  }
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "augment_stage = \"later\"\n", "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "augment_shift = -0.1\n", "toy.toml"), heartemu::InputError);
  auto bad = training::parse_train_spec(std::string(kSpec) + "augment = 1\naugment_keys = [\"lumped.rdq20.a_XB\"]\n", "toy.toml");
  EXPECT_THROW(training::build_training_set(bad, dataset()), heartemu::InputError);  // not varied by the toy dataset
}

TEST(Train, ClosedLoopRoundsContinueTheFitOnTheEmulatorsOwnTrajectories) {
  auto spec = training::parse_train_spec(kSpec, "toy.toml");
  spec.closed_loop_rounds = 1;
  spec.closed_loop_iterations = 2;
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_toy_cl_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ostringstream log;
  const auto m = training::train_emulator(spec, dataset(), (dir / "m.json").string(), "", log);
  // One trajectory per training and validation sample whose closed-loop query ran (3 + 1).
  EXPECT_EQ(m.training.at("closed_loop_rounds"), "1");
  EXPECT_EQ(m.training.at("closed_loop_trajectories"), "4") << log.str();
  EXPECT_NE(log.str().find("closed-loop round 1/1: 4 trajectories"), std::string::npos) << log.str();
  // The continued fit starts from the first fit's weights: without rounds the first layer differs.
  spec.closed_loop_rounds = 0;
  std::ostringstream log0;
  const auto m0 = training::train_emulator(spec, dataset(), (dir / "m0.json").string(), "", log0);
  EXPECT_NE(m.chambers[1].layers[0].W, m0.chambers[1].layers[0].W);
  // Not a dataset sample: the closed-loop validation still compares the one validation sample.
  EXPECT_NE(log.str().find("closed-loop validation: 1 pairs"), std::string::npos) << log.str();
  std::filesystem::remove_all(dir);
  auto bad = std::string(kSpec) + "closed_loop_iterations = 0\n";
  EXPECT_THROW(training::parse_train_spec(bad, "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "relative_floor = -0.1\n", "toy.toml"), heartemu::InputError);
}

// The biomarker term (TrainSpec::biomarker_weight, permissivity_sensitivity.hpp): the sensitivities
// are measured once per dataset sample, kept beside the model and reused; their LV profile has the
// physical sign and shape (more LV permissivity → smaller ESV_LV, most of all in the first half of
// the beat, which holds the LV's filling: docs/emulators.md §7); a second round (biomarker_rounds)
// relinearizes and fine-tunes the sensitivity chambers only; initial_weights restarts from a fit.
TEST(Train, BiomarkerTermMeasuresSensitivitiesOnceRelinearizesInRoundsAndInitialWeightsRestartAFit) {
  auto spec = training::parse_train_spec(std::string(kSpec) +
                                             "biomarker_weight = 1.0\nbiomarker_iterations = 2\n"
                                             "sensitivity_windows = 2\nsensitivity_chambers = [\"LV\"]\nthreads = 2\n",
                                         "toy.toml");
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_toy_bm_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "m.json").string();
  std::ostringstream log;
  const auto m = training::train_emulator(spec, dataset(), out, "", log);
  EXPECT_NE(log.str().find("permissivity sensitivities of 4 samples"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("biomarker fine-tuning"), std::string::npos) << log.str();
  std::ifstream cache(out + ".sensitivity.csv");
  std::string key, row;
  ASSERT_TRUE(std::getline(cache, key));
  EXPECT_NE(key.find("windows 2"), std::string::npos) << key;
  int rows = 0;
  while (std::getline(cache, row)) {
    ++rows;
    std::vector<double> g;
    std::istringstream ls(row);
    double v = 0.0;
    char comma = 0;
    ls >> v;  // the sample index
    while (ls >> comma >> v) g.push_back(v);
    ASSERT_EQ(g.size(), 8u * 2u);  // the 8 default biomarkers × 2 windows
    const double first = g[1 * 2 + 0], second = g[1 * 2 + 1];  // ESV_LV
    EXPECT_LT(first, 0.0) << row;
    EXPECT_LT(second, 0.0) << row;
    EXPECT_GT(std::abs(first), 10.0 * std::abs(second)) << row;
  }
  EXPECT_EQ(rows, 4);
  // Same dataset and options: the kept sensitivities are reused.
  std::ostringstream again;
  training::train_emulator(spec, dataset(), out, "", again);
  EXPECT_EQ(again.str().find("permissivity sensitivities of"), std::string::npos) << again.str();
  // A second round relinearizes at the fitted network and fine-tunes the sensitivity chambers only:
  // the atria keep the weights of round 1 (the same seeded fit), the LV moves.
  auto rounds = spec;
  rounds.biomarker_rounds = 2;
  std::ostringstream round_log;
  const std::string out2 = (dir / "m2.json").string();
  std::filesystem::copy_file(out + ".sensitivity.csv", out2 + ".sensitivity.csv");  // round 1's, reused
  const auto m2 = training::train_emulator(rounds, dataset(), out2, "", round_log);
  EXPECT_EQ(round_log.str().find("permissivity sensitivities of"), std::string::npos) << round_log.str();
  EXPECT_NE(round_log.str().find("biomarker round 2/2: sensitivities of 4 samples"), std::string::npos) << round_log.str();
  EXPECT_NE(round_log.str().find("round 2: closed-loop errors of the training and validation samples"), std::string::npos);
  EXPECT_EQ(m2.training.at("biomarker_rounds"), "2");
  for (std::size_t c = 0; c < m.chambers.size(); ++c) {
    const bool lv = m.chambers[c].name == "LV";
    EXPECT_EQ(m2.chambers[c].layers[0].W == m.chambers[c].layers[0].W, !lv) << m.chambers[c].name;
  }
  // A fit of no iterations from these weights returns them unchanged.
  auto restart = training::parse_train_spec(std::string(kSpec) + "initial_weights = \"" + out + "\"\n", "toy.toml");
  restart.adam_iterations = 0;
  restart.lbfgs_iterations = 0;
  const auto r = training::train_emulator(restart, dataset(), (dir / "r.json").string(), "", log);
  for (std::size_t c = 0; c < m.chambers.size(); ++c) EXPECT_EQ(r.chambers[c].layers[0].W, m.chambers[c].layers[0].W);
  auto other = training::parse_train_spec(std::string(kSpec) + "initial_weights = \"" + (dir / "none.json").string() + "\"\n", "toy.toml");
  EXPECT_ANY_THROW(training::train_emulator(other, dataset(), (dir / "x.json").string(), "", log));
  auto unknown = training::parse_train_spec(std::string(kSpec) + "biomarker_weight = 1.0\nsensitivity_chambers = [\"XX\"]\n", "toy.toml");
  EXPECT_THROW(training::train_emulator(unknown, dataset(), (dir / "u.json").string(), "", log), heartemu::InputError);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "biomarker_weight = -1.0\n", "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "sensitivity_windows = 0\n", "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "biomarker_rounds = 0\n", "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "biomarker_diagonal = 1.0\n", "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "closed_loop_fit_iterations = -1\n", "toy.toml"), heartemu::InputError);
  const auto fit = training::parse_train_spec(std::string(kSpec) + "closed_loop_fit_iterations = 3\nclosed_loop_fit_chambers = [\"LV\"]\n"
                                              "closed_loop_fit_mse_weight = 0.01\nclosed_loop_fit_validation = true\n", "toy.toml");
  EXPECT_EQ(fit.closed_loop_fit_iterations, 3);
  EXPECT_EQ(fit.closed_loop_fit_chambers, std::vector<std::string>{"LV"});
  EXPECT_DOUBLE_EQ(fit.closed_loop_fit_mse_weight, 0.01);
  EXPECT_TRUE(fit.closed_loop_fit_validation);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "biomarker_weight = 1.0\nbiomarker_diagonal = -1.0\n", "toy.toml"),
               heartemu::InputError);
}

// [training] closed_loop_fit_biomarker_weights: a table by biomarker name; unknown names, negative
// or non-numeric weights are input errors.
TEST(Train, ClosedLoopBiomarkerWeightsFromTheSpec) {
  const auto spec = training::parse_train_spec(
      std::string(kSpec) + "closed_loop_fit_biomarker_weights = { Qmax_AV = 0.4, Qmax_PV = 0.4 }\n", "toy.toml");
  ASSERT_EQ(spec.closed_loop_fit_biomarker_weights.size(), 2u);
  EXPECT_DOUBLE_EQ(spec.closed_loop_fit_biomarker_weights.at("Qmax_AV"), 0.4);
  EXPECT_TRUE(training::parse_train_spec(kSpec, "toy.toml").closed_loop_fit_biomarker_weights.empty());
  for (const char* bad : {"{ Qmax_MV = 0.4 }", "{ Qmax_AV = -1.0 }", "{ Qmax_AV = \"x\" }", "[0.4]"}) {
    EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "closed_loop_fit_biomarker_weights = " + bad + "\n", "toy.toml"),
                 heartemu::InputError)
        << bad;
  }
}

// closed_loop_fit_trace_weight and _trace_points (ClosedLoopFitOptions::trace_weight): off by
// default, read from the spec, checked; and the training set keeps the FOM volumes they compare with.
TEST(Train, ClosedLoopTraceKeysFromTheSpec) {
  const auto plain = training::parse_train_spec(kSpec, "toy.toml");
  EXPECT_EQ(plain.closed_loop_fit_trace_weight, 0.0);
  const auto spec = training::parse_train_spec(
      std::string(kSpec) + "closed_loop_fit_trace_weight = 2.0\nclosed_loop_fit_trace_points = 16\n", "toy.toml");
  EXPECT_DOUBLE_EQ(spec.closed_loop_fit_trace_weight, 2.0);
  EXPECT_EQ(spec.closed_loop_fit_trace_points, 16);
  for (const char* bad : {"closed_loop_fit_trace_weight = -1.0", "closed_loop_fit_trace_points = 0"}) {
    EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + bad + "\n", "toy.toml"), heartemu::InputError) << bad;
  }
  const auto set = training_set(kSpec);
  ASSERT_EQ(set.volume.size(), set.model.chambers.size());
  for (std::size_t c = 0; c < set.volume.size(); ++c) {
    ASSERT_EQ(set.volume[c].size(), set.stretch[c].size());
    for (std::size_t s = 0; s < set.volume[c].size(); ++s) {
      ASSERT_EQ(set.volume[c][s].size(), set.stretch[c][s].size());
      for (double v : set.volume[c][s]) EXPECT_GT(v, 1.0) << set.model.chambers[c].name;  // mL
    }
  }
}

// learning_rate_decay: constant rate by default, a factor in (0, 1]; with it the first fit moves the
// weights differently from the constant rate (same seed, same iterations).
TEST(Train, LearningRateDecayFromTheSpec) {
  EXPECT_EQ(training::parse_train_spec(kSpec, "toy.toml").learning_rate_decay, 1.0);
  for (const char* bad : {"learning_rate_decay = 0.0", "learning_rate_decay = 1.5", "learning_rate_decay = -0.1"}) {
    EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + bad + "\n", "toy.toml"), heartemu::InputError) << bad;
  }
  auto spec = training::parse_train_spec(kSpec, "toy.toml");
  spec.adam_iterations = 10;
  spec.lbfgs_iterations = 0;
  spec.threads = 2;  // chambers in parallel; the result does not depend on it
  std::ostringstream log;
  training::TrainingSet constant = training::build_training_set(spec, dataset());
  training::TrainingSet decayed = constant;
  training::fit_chambers(spec, constant, log, "");
  spec.learning_rate_decay = 0.01;
  training::fit_chambers(spec, decayed, log, "");
  ASSERT_EQ(constant.model.chambers.size(), decayed.model.chambers.size());
  EXPECT_NE(constant.model.chambers[0].layers.front().W, decayed.model.chambers[0].layers.front().W);
}

// closed_loop_fit_early_stopping needs the validation samples out of the fit.
TEST(Train, ClosedLoopEarlyStoppingNeedsValidationOutOfTheFit) {
  const auto spec = training::parse_train_spec(std::string(kSpec) + "closed_loop_fit_early_stopping = true\n", "toy.toml");
  EXPECT_TRUE(spec.closed_loop_fit_early_stopping);
  EXPECT_THROW(training::parse_train_spec(
                   std::string(kSpec) + "closed_loop_fit_early_stopping = true\nclosed_loop_fit_validation = true\n", "toy.toml"),
               heartemu::InputError);
}

// [training] split_seed: the split alone, so that another seed keeps it.
TEST(Train, SplitSeedKeepsTheSplitOfItsOwnSeed) {
  auto split_with = [](const std::string& extra) { return training_set(std::string(kSpec) + extra).split; };
  const auto own = training::parse_train_spec(kSpec, "toy.toml");
  ASSERT_EQ(own.split_seed, -1);
  // seed 3 and no split_seed: the split of 3; seed 4 with split_seed 3: the same split.
  EXPECT_EQ(training_set(kSpec).split, split_with("split_seed = 3\n"));
  auto spec_with_seed = [](int seed) {
    std::string t(kSpec);
    return t.replace(t.find("seed = 3"), 8, "seed = " + std::to_string(seed));
  };
  EXPECT_EQ(training_set(spec_with_seed(4) + "split_seed = 3\n").split, training_set(kSpec).split);
  // Among seeds 4..11 one puts another sample in the validation split (1 of 4).
  bool moved = false;
  for (int seed = 4; seed < 12 && !moved; ++seed) moved = training_set(spec_with_seed(seed)).split != training_set(kSpec).split;
  EXPECT_TRUE(moved);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + "split_seed = -2\n", "toy.toml"), heartemu::InputError);
}

// [training] screen_seeds: each seed trained with the validation sample held apart from a short
// closed-loop fit; the one with the lowest held-apart objective is then trained as the spec says,
// with the first seed's split, and is the model (the same as training that seed directly).
TEST(Train, SeedScreenTrainsTheSeedWithTheLowestHeldApartObjective) {
  const std::string fit = "closed_loop_fit_iterations = 1\nclosed_loop_fit_chambers = [\"LV\"]\nclosed_loop_fit_layers = 1\n"
                          "closed_loop_fit_validation = true\n";
  auto spec = training::parse_train_spec(std::string(kSpec) + fit + "screen_seeds = [3, 5]\nscreen_iterations = 1\n", "toy.toml");
  ASSERT_EQ(spec.screen_seeds, (std::vector<long long>{3, 5}));
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_toy_screen_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ostringstream log;
  const auto m = training::train_emulator(spec, dataset(), (dir / "m.json").string(), "", log);
  EXPECT_TRUE(std::filesystem::exists(dir / "m.json.screen_3")) << log.str();
  EXPECT_TRUE(std::filesystem::exists(dir / "m.json.screen_5"));
  // "3:objective,5:objective"; the chosen seed has the lower one.
  const std::string ranking = m.training.at("screen");
  const auto comma = ranking.find(',');
  ASSERT_NE(comma, std::string::npos) << ranking;
  const double v3 = std::stod(ranking.substr(2, comma - 2)), v5 = std::stod(ranking.substr(comma + 3));
  EXPECT_GT(v3, 0.0);
  EXPECT_GT(v5, 0.0);
  EXPECT_NE(v3, v5);
  const std::string chosen = v3 <= v5 ? "3" : "5";
  EXPECT_EQ(m.training.at("seed"), chosen) << log.str();
  EXPECT_EQ(m.training.at("split_seed"), "3");
  EXPECT_NE(log.str().find("seed screen: seed " + chosen + " has the lowest held-apart objective"), std::string::npos) << log.str();
  // Screened with the validation sample held apart; the model itself fits it as the spec says.
  EXPECT_EQ(m.training.at("closed_loop_fit_samples"), "train+validation");
  auto direct = training::parse_train_spec(std::string(kSpec) + fit + "split_seed = 3\n", "toy.toml");
  direct.seed = std::stoull(chosen);
  std::ostringstream direct_log;
  const auto d = training::train_emulator(direct, dataset(), (dir / "d.json").string(), "", direct_log);
  for (std::size_t c = 0; c < m.chambers.size(); ++c) {
    for (std::size_t l = 0; l < m.chambers[c].layers.size(); ++l) {
      EXPECT_EQ(m.chambers[c].layers[l].W, d.chambers[c].layers[l].W) << "chamber " << c << " layer " << l;
    }
  }
  std::filesystem::remove_all(dir);
  // A screen needs the closed-loop fit and validation samples; screen_iterations >= 1, seeds >= 0.
  auto no_fit = training::parse_train_spec(std::string(kSpec) + "screen_seeds = [3, 5]\n", "toy.toml");
  EXPECT_THROW(training::train_emulator(no_fit, dataset(), (dir / "x.json").string(), "", log), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + fit + "screen_seeds = [3]\nscreen_iterations = 0\n", "toy.toml"),
               heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(std::string(kSpec) + fit + "screen_seeds = [3, \"a\"]\n", "toy.toml"),
               heartemu::InputError);
}

// `train --closed-loop-from MODEL.before_closed_loop` (TrainSpec::closed_loop_from): the closed-loop
// fit alone from the weights a whole run's earlier stages left gives that run's model bit for bit;
// the file is refused by a spec whose earlier stages differ, accepted by one that changes only the
// closed-loop fit, and the model records where its earlier stages came from.
TEST(Train, ClosedLoopFromTheEarlierStagesOfAWholeRunGivesItsModel) {
  const std::string fit = "closed_loop_fit_iterations = 1\nclosed_loop_fit_chambers = [\"LV\"]\nclosed_loop_fit_layers = 1\n";
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_toy_clfrom_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ostringstream log;
  const auto whole = training::train_emulator(training::parse_train_spec(std::string(kSpec) + fit, "toy.toml"), dataset(),
                                              (dir / "whole.json").string(), "", log);
  const std::string earlier = (dir / "whole.json.before_closed_loop").string();
  ASSERT_TRUE(std::filesystem::exists(earlier)) << log.str();
  auto from = training::parse_train_spec(std::string(kSpec) + fit, "toy.toml");
  from.closed_loop_from = earlier;
  const auto again = training::train_emulator(from, dataset(), (dir / "again.json").string(), "", log);
  ASSERT_EQ(again.chambers.size(), whole.chambers.size());
  for (std::size_t c = 0; c < whole.chambers.size(); ++c) {
    for (std::size_t l = 0; l < whole.chambers[c].layers.size(); ++l) {
      EXPECT_EQ(again.chambers[c].layers[l].W, whole.chambers[c].layers[l].W) << "chamber " << c << " layer " << l;
      EXPECT_EQ(again.chambers[c].layers[l].b, whole.chambers[c].layers[l].b) << "chamber " << c << " layer " << l;
    }
  }
  EXPECT_EQ(again.training.at("closed_loop_from"), earlier);
  EXPECT_EQ(again.training.at("closed_loop_from_checked"), "yes");
  EXPECT_EQ(again.training.at("closed_loop_from_sha256").size(), 64u);
  EXPECT_EQ(whole.training.count("closed_loop_from"), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "again.json.before_closed_loop"));  // it would repeat the file given
  // Another closed-loop fit from the same earlier stages: accepted (two iterations move the weights on).
  auto longer = training::parse_train_spec(spec_with("[training]", "closed_loop_fit_iterations = 2") +
                                               "closed_loop_fit_chambers = [\"LV\"]\nclosed_loop_fit_layers = 1\n", "toy.toml");
  longer.closed_loop_from = earlier;
  const auto two = training::train_emulator(longer, dataset(), (dir / "two.json").string(), "", log);
  EXPECT_NE(two.chamber("LV").layers.back().W, whole.chamber("LV").layers.back().W) << log.str();
  // Other earlier stages (one more Adam iteration), no closed-loop fit, or with a seed screen: refused.
  std::string more_adam(kSpec);
  more_adam.replace(more_adam.find("adam_iterations = 4"), 19, "adam_iterations = 5");
  auto other = training::parse_train_spec(more_adam + fit, "toy.toml");
  other.closed_loop_from = earlier;
  EXPECT_THROW(training::train_emulator(other, dataset(), (dir / "x.json").string(), "", log), heartemu::InputError);
  auto no_fit = training::parse_train_spec(kSpec, "toy.toml");
  no_fit.closed_loop_from = earlier;
  EXPECT_THROW(training::train_emulator(no_fit, dataset(), (dir / "x.json").string(), "", log), heartemu::InputError);
  auto screen = training::parse_train_spec(std::string(kSpec) + fit + "screen_seeds = [3]\n", "toy.toml");
  screen.closed_loop_from = earlier;
  EXPECT_THROW(training::train_emulator(screen, dataset(), (dir / "x.json").string(), "", log), heartemu::InputError);
  std::filesystem::remove_all(dir);
}

// [emulator] steady_input (every chamber, unless [chambers.X] steady_input says otherwise) and
// steady_input_stretch: the networks get one more exogenous input, the quasi-steady RU permissivity
// (surrogate/steady_permissivity.hpp), between the drive and the known inputs; it is in (0, 1).
TEST(Train, SteadyInputFromTheSpec) {
  std::string text = spec_with("[emulator]", "steady_input = true\nsteady_input_stretch = \"reference\"");
  text.replace(text.find("[chambers.RA]"), 13, "[chambers.RA]\nsteady_input = false");
  const auto set = training_set(text);
  const auto plain = training_set(kSpec);
  for (std::size_t c = 0; c < set.model.chambers.size(); ++c) {
    const auto& net = set.model.chambers[c];
    const bool on = net.name != "RA";
    EXPECT_EQ(net.steady_input, on) << net.name;
    EXPECT_EQ(net.steady_reference, on) << net.name;
    EXPECT_EQ(set.chambers[c].features, plain.chambers[c].features + (on ? 1 : 0)) << net.name;
    if (!on) continue;
    const auto& tr = set.chambers[c];
    double lo = 1.0, hi = 0.0;
    for (int k = 0; k < tr.steps; ++k) {
      const double P = tr.exogenous[static_cast<std::size_t>(k) * tr.features + 1];  // after d
      lo = std::min(lo, P), hi = std::max(hi, P);
      EXPECT_DOUBLE_EQ(tr.exogenous[static_cast<std::size_t>(k) * tr.features],
                       plain.chambers[c].exogenous[static_cast<std::size_t>(k) * plain.chambers[c].features]);  // d unchanged
    }
    EXPECT_GT(lo, 0.0) << net.name;
    EXPECT_LT(hi, 1.0) << net.name;
    EXPECT_GT(hi - lo, 0.3) << net.name;  // it follows the beat
  }
  EXPECT_THROW(training::parse_train_spec(spec_with("[emulator]", "steady_input_stretch = \"instant\""), "toy.toml"),
               heartemu::InputError);
}

// The drive's form and scale from the spec, per chamber ([chambers.X] drive_form, drive_scale over
// [emulator]): the log form's input is exactly log(1 + d/d_s) of the same drive d that the capped
// form at the training maximum (the default, d_s = max d, so no cap) gives as d/d_s.
TEST(Train, DriveFormFromTheSpec) {
  std::string text = spec_with("[emulator]", "drive_scale = 1.5");
  text.replace(text.find("[chambers.RA]"), 13, "[chambers.RA]\ndrive_form = \"log\"\ndrive_scale = 1.0");
  const auto set = training_set(text);
  const auto plain = training_set(kSpec);
  for (std::size_t c = 0; c < set.model.chambers.size(); ++c) {
    const auto& net = set.model.chambers[c];
    const bool log = net.name == "RA";
    EXPECT_EQ(net.log_drive, log) << net.name;
    EXPECT_EQ(net.drive_scale, log ? 1.0 : 1.5) << net.name;
    EXPECT_FALSE(plain.model.chambers[c].log_drive);
    if (!log) continue;
    const double d_max = plain.model.chambers[c].drive_scale;
    const auto& tr = set.chambers[c];
    const auto& pl = plain.chambers[c];
    double hi = 0.0;
    for (int k = 0; k < tr.steps; ++k) {
      const double x = pl.exogenous[static_cast<std::size_t>(k) * pl.features];  // d / d_max ≤ 1
      EXPECT_NEAR(tr.exogenous[static_cast<std::size_t>(k) * tr.features], std::log1p(x * d_max), 1e-12);
      hi = std::max(hi, x);
    }
    EXPECT_NEAR(hi, 1.0, 1e-12);  // (the default scale is the training maximum)
  }
  EXPECT_THROW(training::parse_train_spec(spec_with("[chambers.RA]", "drive_form = \"tanh\""), "toy.toml"), heartemu::InputError);
  EXPECT_THROW(training::parse_train_spec(spec_with("[emulator]", "drive_form = \"exp\""), "toy.toml"), heartemu::InputError);
}

// [chambers.X] segment_states (ChamberNet::segment_states): the LV's trajectories hold one row of
// inputs per wall segment and step, each with that segment's own calcium drive c_i/K_d(SL); the
// fit's torch rollout (the mean of the segments' P̄) and the Eigen teacher-forced error agree; the
// model it writes carries the flag and queries.
TEST(Train, SegmentStatesGiveEverySegmentItsOwnDrive) {
  std::string text = spec_with("[chambers.LV]", "segment_states = true");
  auto spec = training::parse_train_spec(text, "toy.toml");
  auto set = training::build_training_set(spec, dataset());
  const auto plain = training_set(kSpec);
  const std::size_t lv = set.model.chamber_index("LV"), rv = set.model.chamber_index("RV");
  const auto& net = set.model.chambers[lv];
  ASSERT_TRUE(net.segment_states);
  const auto& tr = set.chambers[lv];
  EXPECT_EQ(tr.instances, 4);
  EXPECT_EQ(set.chambers[rv].instances, 1);
  EXPECT_EQ(tr.features, plain.chambers[lv].features);
  const std::size_t n = set.sample_index.size(), F = static_cast<std::size_t>(tr.features);
  ASSERT_EQ(tr.exogenous.size(), n * tr.steps * 4 * F);
  EXPECT_EQ(set.chambers[rv].exogenous, plain.chambers[rv].exogenous);
  const auto ec = surrogate::emulated_case(set.model, set.overrides[1]);
  const auto& q = ec.queries[lv];
  ASSERT_EQ(q.segment_times.size(), 4u);
  double spread = 0.0;
  for (int k = 0; k < tr.steps; k += 7) {
    const double t = k * set.model.dt, lambda = set.stretch[lv][1][k];
    for (std::size_t i = 0; i < 4; ++i) {
      const double d = surrogate::calcium_drive(net, q, (*q.calcium)(t - q.segment_times[i]), lambda);
      EXPECT_NEAR(tr.exogenous[((1 * tr.steps + k) * 4 + i) * F], d, 1e-14) << k << " " << i;
      spread = std::max(spread, std::abs(d - tr.exogenous[((1 * tr.steps + k) * 4) * F]));
    }
  }
  EXPECT_GT(spread, 0.1);  // the segments' drives differ (40 ms of activation spread)
  std::ostringstream log;
  const auto report = training::fit_chambers(spec, set, log, "");
  double sum = 0.0, count = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    if (set.split[s] != 0) continue;
    for (double e : training::teacher_forced_error(set.model.chambers[lv], tr, s, spec.warmup_beats, set.model.dt)) sum += e * e, ++count;
  }
  EXPECT_NEAR(sum / count, report.final_loss.at("LV.train"), 1e-9 * report.final_loss.at("LV.train"));
  const surrogate::Emulator emulator(set.model);
  EXPECT_TRUE(std::isfinite(emulator.query(set.overrides[0]).biomarkers.at("ESV_LV")));
}

// `heartemu train --time-limit` / `--resume` (TrainSpec::time_limit_seconds, TrainSpec::resume): a
// training stopped at its checkpoints (here at every one: a time limit of 0 s) and resumed each time,
// over two fits (the first and the relative fine-tuning), writes the model of the uninterrupted run bit
// for bit (weights, Adam's moments, early-stopping state restored), also when the resumed runs fit
// the chambers on two threads; a state of another spec is refused.
TEST(Train, ResumedAfterEveryCheckpointGivesTheUninterruptedModel) {
  auto text = std::string(kSpec);
  text.replace(text.find("adam_iterations = 4"), 19, "adam_iterations = 7");
  text.replace(text.find("checkpoint_every = 0"), 20, "checkpoint_every = 3\nrelative_floor = 0.1\nrelative_iterations = 4");
  const auto spec = training::parse_train_spec(text, "toy.toml");
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_toy_resume_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ostringstream log;
  const std::string whole = (dir / "whole.json").string(), parts = (dir / "parts.json").string();
  const auto a = training::train_emulator(spec, dataset(), whole, "", log);
  EXPECT_FALSE(std::filesystem::exists(whole + ".resume"));  // removed once the model is written
  auto stopping = spec;
  stopping.time_limit_seconds = 0.0;
  stopping.threads = 2;  // and on two threads (the uninterrupted run: one): the schedule does not matter either
  int stops = 0;
  surrogate::EmulatorModel b;
  for (bool done = false; !done && stops < 20;) {
    try {
      b = training::train_emulator(stopping, dataset(), parts, "", log);
      done = true;
    } catch (const training::TrainingStopped&) {
      ++stops;
      EXPECT_TRUE(std::filesystem::exists(parts + ".resume/identity"));
      stopping.resume = true;
    }
  }
  // First fit: stops after iterations 3 and 6 of 7; the relative fine-tuning (4 iterations): after 3.
  EXPECT_EQ(stops, 3) << log.str();
  EXPECT_NE(log.str().find("resumed fit 2 at adam iteration 3/4"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("(resumed: fit 1 as it ended)"), std::string::npos) << log.str();
  ASSERT_EQ(a.chambers.size(), b.chambers.size());
  for (std::size_t c = 0; c < a.chambers.size(); ++c) {
    ASSERT_EQ(a.chambers[c].layers.size(), b.chambers[c].layers.size());
    for (std::size_t l = 0; l < a.chambers[c].layers.size(); ++l) {
      EXPECT_EQ(a.chambers[c].layers[l].W, b.chambers[c].layers[l].W) << a.chambers[c].name << " layer " << l;
      EXPECT_EQ(a.chambers[c].layers[l].b, b.chambers[c].layers[l].b) << a.chambers[c].name << " layer " << l;
    }
  }
  EXPECT_EQ(a.errors, b.errors);
  // A state of another spec, or none, is refused.
  stopping.resume = false;
  EXPECT_THROW(training::train_emulator(stopping, dataset(), parts, "", log), training::TrainingStopped);
  auto other = training::parse_train_spec(spec_with("[training]", "learning_rate_decay = 0.5"), "toy.toml");
  other.checkpoint_every = 3;
  other.resume = true;
  EXPECT_THROW(training::train_emulator(other, dataset(), parts, "", log), heartemu::InputError);
  auto fresh = spec;
  fresh.resume = true;
  EXPECT_THROW(training::train_emulator(fresh, dataset(), (dir / "none.json").string(), "", log), heartemu::InputError);
  std::filesystem::remove_all(dir);
}
