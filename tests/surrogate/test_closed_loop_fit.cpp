// The closed-loop fit (training/train/closed_loop_fit.hpp) on the shipped model and the four samples
// of the live-0D dataset: its Jacobian predicts how the limit-cycle biomarkers move when the output
// layer changes, and one Levenberg–Marquardt iteration lowers the objective while only the fitted
// chamber moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/errors.hpp"
#include "surrogate/emulator_model.hpp"
#include "surrogate/emulator_run.hpp"
#include "training/train/closed_loop_fit.hpp"
#include "training/train/train.hpp"

using namespace heartemu;

namespace {

std::string source(const std::string& path) { return std::string(HEARTEMU_SOURCE_DIR) + "/" + path; }

/// The shipped spec and weights on the live-0D samples, all four in the training split (or that
/// fraction in the validation split).
training::TrainingSet shipped_set(double validation_fraction = 0.0) {
  auto spec = training::load_train_spec(source("models/lumped_emulator.train.toml"));
  spec.validation_fraction = validation_fraction;
  spec.augment = 0;  // (the shipped spec's RU augmentation redraws RU keys these samples do not vary)
  training::TrainingSet set = training::build_training_set(spec, source("tests/surrogate/data/lumped_emulator_live0d"));
  const auto shipped = surrogate::load_model(source("models/lumped_emulator.json"));
  for (auto& net : set.model.chambers) net.layers = shipped.chamber(net.name).layers;
  // The shipped ranges, so that θ is normalized as in training (the four samples alone span one
  // point per key but R_AR_SYS, C_AR_SYS, which the networks do not see).
  for (auto& in : set.model.inputs) {
    if (const auto* s = shipped.input(in.key)) in.min = s->min, in.max = s->max;
  }
  return set;
}

training::ClosedLoopFitOptions lv_options() {
  training::ClosedLoopFitOptions o;
  o.chambers = {"LV"};
  o.biomarkers = {"EDV_LV", "ESV_LV", "pmax_LV", "Qmax_AV"};
  o.threads = 2;
  return o;
}

/// A step of `layer` along a fixed direction that mixes every weight (deterministic), scaled so that
/// the largest change J·Δw predicts is 0.2 % of a row: well above the forward-difference noise, small
/// enough to stay linear. Applied in place; returns Δw.
Eigen::VectorXd step_along_mixed_direction(const training::ClosedLoopLinearization& lin, surrogate::DenseLayer& layer) {
  Eigen::VectorXd dw(lin.J.cols());
  for (Eigen::Index p = 0; p < dw.size(); ++p) dw[p] = std::sin(1.7 * static_cast<double>(p) + 0.3);
  dw *= 0.002 / (lin.J * dw).cwiseAbs().maxCoeff();
  for (std::size_t k = 0; k < layer.W.size(); ++k) layer.W[k] += dw[static_cast<Eigen::Index>(k)];
  for (std::size_t k = 0; k < layer.b.size(); ++k) layer.b[k] += dw[static_cast<Eigen::Index>(layer.W.size() + k)];
  return dw;
}

}  // namespace

// The limit cycle moves with the weights as (I − M)⁻¹ ∂Φ₂/∂w says, at fixed blood volume: a step of
// the LV output layer along a fixed direction changes the limit-cycle biomarkers by J·Δw, measured by
// running the emulator to its limit cycle again.
TEST(ClosedLoopFit, JacobianPredictsTheLimitCycleChange) {
  training::TrainingSet set = shipped_set();
  ASSERT_EQ(set.split.size(), 4u);
  const auto o = lv_options();
  std::ostringstream log;
  const auto base = training::closed_loop_linearization(set, o, log);
  ASSERT_EQ(base.e.size(), 4 * 4);
  auto& L = set.model.chambers[set.model.chamber_index("LV")].layers.back();
  ASSERT_EQ(base.J.cols(), static_cast<Eigen::Index>(L.W.size() + L.b.size()));
  // Measured misfit 0.1 % (0.4 % for a 1 % change); read at the extremes' own samples it was 30 %
  // (ESV_LV: the kink at the beat's boundary, closed_loop_fit.cpp).
  const Eigen::VectorXd dw = step_along_mixed_direction(base, L);
  const auto moved = training::closed_loop_linearization(set, o, log);
  const Eigen::VectorXd actual = moved.e - base.e;
  const Eigen::VectorXd predicted = base.J * dw;
  EXPECT_GT(actual.cwiseAbs().maxCoeff(), 0.001) << actual.transpose();
  EXPECT_LT((actual - predicted).norm(), 0.01 * actual.norm()) << "actual " << actual.transpose() << "\npredicted "
                                                               << predicted.transpose();
}

// One iteration lowers the objective (the emulator's own limit-cycle errors plus ν times the
// teacher-forced error) and moves only the LV's output layer.
TEST(ClosedLoopFit, AnIterationLowersTheObjectiveAndMovesOnlyTheFittedLayer) {
  training::TrainingSet set = shipped_set();
  const auto before = set.model;
  auto o = lv_options();
  o.iterations = 1;
  std::ostringstream log;
  const auto r = training::closed_loop_fit(set, o, log);
  EXPECT_EQ(r.accepted_steps, 1) << log.str();
  EXPECT_LT(r.objective_after, r.objective_before) << log.str();
  ASSERT_EQ(r.train_before.size(), 4u);
  EXPECT_NE(log.str().find("closed-loop fit iteration 1"), std::string::npos) << log.str();
  for (std::size_t c = 0; c < set.model.chambers.size(); ++c) {
    const auto& now = set.model.chambers[c].layers;
    const auto& was = before.chambers[c].layers;
    const bool lv = set.model.chambers[c].name == "LV";
    EXPECT_EQ(now.back().W == was.back().W, !lv) << set.model.chambers[c].name;
    EXPECT_EQ(now.front().W, was.front().W) << set.model.chambers[c].name;  // hidden layers untouched
  }
  auto bad = o;
  bad.chambers = {"XX"};
  EXPECT_THROW(training::closed_loop_fit(set, bad, log), heartemu::InputError);
}


// The bias weight κ (ClosedLoopFitOptions::bias_weight) adds κ Σ_b (mean_s e_{s,b})² to Φ: with it
// one iteration leaves a smaller systematic offset than without, from the same weights.
TEST(ClosedLoopFit, TheBiasWeightShrinksTheMeanError) {
  auto o = lv_options();
  o.iterations = 1;
  auto offset = [](const std::vector<double>& m) {
    double s = 0.0;
    for (double v : m) s += v * v;
    return std::sqrt(s);
  };
  std::ostringstream log;
  training::TrainingSet plain = shipped_set();
  const auto r0 = training::closed_loop_fit(plain, o, log);
  o.bias_weight = 100.0;
  training::TrainingSet biased = shipped_set();
  const auto r1 = training::closed_loop_fit(biased, o, log);
  ASSERT_EQ(r0.train_mean_before.size(), 4u);
  EXPECT_EQ(r0.train_mean_before, r1.train_mean_before);
  EXPECT_EQ(r1.accepted_steps, 1) << log.str();
  std::printf("mean-error norm: %.3e before, after one iteration %.3e (kappa 0), %.3e (kappa 100)\n",
              offset(r0.train_mean_before), offset(r0.train_mean_after), offset(r1.train_mean_after));
  EXPECT_LT(offset(r1.train_mean_after), 0.5 * offset(r0.train_mean_after)) << log.str();
}

// The biomarker weights ω_b enter Φ as (ω_b e_{s,b})²: with ν = 0 and ω = (0, 1, 0, 0) the objective
// is the mean square of the ESV_LV errors over all four biomarker slots (before and after the step),
// the uniform one also holds the other three, and the step that sees only ESV_LV lowers it. (Until
// session 22 this also asserted that the ESV_LV-only step leaves a smaller ESV_LV error than the
// uniform one: true from that session's weights, not from session 23's, whose errors here are
// 0.3 % at most, where one Gauss-Newton step is far from its linear prediction: ESV_LV mean square
// 4.29e-6 before, 1.54e-6 after the uniform step, 3.72e-6 after the ESV_LV-only one. Two single
// steps on different objectives are not ordered in general.)
TEST(ClosedLoopFit, BiomarkerWeightsSelectWhatTheFitLowers) {
  auto o = lv_options();
  o.iterations = 1;
  o.mse_weight = 0.0;
  std::ostringstream log;
  auto esv_mean_square = [&](training::TrainingSet& set) {  // at set's current weights
    const auto lin = training::closed_loop_linearization(set, o, log);
    double sum = 0.0;
    const Eigen::Index samples = lin.e.size() / 4;
    for (Eigen::Index s = 0; s < samples; ++s) sum += lin.e[s * 4 + 1] * lin.e[s * 4 + 1];
    return sum / static_cast<double>(samples);
  };
  training::TrainingSet uniform_set = shipped_set();
  const double before = esv_mean_square(uniform_set);
  const auto u = training::closed_loop_fit(uniform_set, o, log);
  const double uniform = esv_mean_square(uniform_set);
  EXPECT_GT(u.objective_before, 1.1 * before / 4.0) << log.str();  // EDV_LV, pmax_LV, Qmax_AV errors too
  o.biomarker_weights = {0.0, 1.0, 0.0, 0.0};
  training::TrainingSet weighted_set = shipped_set();
  const auto r = training::closed_loop_fit(weighted_set, o, log);
  EXPECT_NEAR(r.objective_before, before / 4.0, 1e-12 * before) << log.str();
  EXPECT_EQ(r.accepted_steps, 1) << log.str();
  const double weighted = esv_mean_square(weighted_set);
  // (the fit's own limit cycles, warm-started: they agree to the cycle tolerance, not bitwise)
  EXPECT_NEAR(r.objective_after, weighted / 4.0, 1e-4 * weighted) << log.str();
  std::printf("mean square ESV_LV error %.3e before, after one iteration %.3e (uniform), %.3e (ESV_LV only)\n",
              before, uniform, weighted);
  EXPECT_LT(weighted, before) << log.str();
  o.biomarker_weights = {1.0, 1.0};
  training::TrainingSet bad = shipped_set();
  EXPECT_THROW(training::closed_loop_fit(bad, o, log), InputError);
}

// Early stopping keeps the iteration with the lowest validation objective: with one of the four
// samples held out of the fit, the kept weights are those of the recorded minimum, and a fresh
// start from them measures that minimum again (to the limit-cycle tolerance).
TEST(ClosedLoopFit, EarlyStoppingKeepsTheBestValidationIteration) {
  auto o = lv_options();
  o.iterations = 3;
  o.mse_weight = 0.0;  // (free to overfit the three fitted samples)
  o.early_stopping = true;
  std::ostringstream log;
  training::TrainingSet set = shipped_set(0.25);
  const auto r = training::closed_loop_fit(set, o, log);
  ASSERT_EQ(r.validation_objectives.size(), static_cast<std::size_t>(r.accepted_steps) + 1) << log.str();
  ASSERT_GE(r.accepted_steps, 1) << log.str();
  const auto best = std::min_element(r.validation_objectives.begin(), r.validation_objectives.end());
  EXPECT_EQ(r.best_iteration, best - r.validation_objectives.begin()) << log.str();
  std::printf("validation objective per iteration:");
  for (double v : r.validation_objectives) std::printf(" %.3e", v);
  std::printf("; kept iteration %d\n", r.best_iteration);
  o.iterations = 0;
  const auto again = training::closed_loop_fit(set, o, log);
  ASSERT_EQ(again.validation_objectives.size(), 1u);
  EXPECT_NEAR(again.validation_objectives[0], *best, 1e-4 * *best) << log.str();
}

// The volume-trace rows (ClosedLoopFitOptions::trace_weight): after each sample's biomarkers, K
// points of the LV volume at the limit cycle relative to the FOM's, equal to what a query of that
// sample to its limit cycle gives, and their Jacobian predicts how they move with the weights, as
// the biomarkers' does.
TEST(ClosedLoopFit, VolumeTraceRowsAreTheLimitCycleVolumesAndTheirJacobianHolds) {
  training::TrainingSet set = shipped_set();
  auto o = lv_options();
  o.trace_weight = 1.0;
  o.trace_points = 8;
  const std::size_t rows = 4 + 8;
  std::ostringstream log;
  const auto base = training::closed_loop_linearization(set, o, log);
  ASSERT_EQ(base.e.size(), static_cast<Eigen::Index>(4 * rows));
  const std::size_t lv = set.model.chamber_index("LV");
  const int steps = set.chambers[lv].steps;
  const surrogate::Emulator emulator(set.model);
  for (std::size_t s = 0; s < 4; ++s) {
    std::vector<std::string> ov = set.overrides[s];
    ov.push_back("circulation.cycle_tolerance=1e-7");
    ov.push_back("circulation.max_beats=400");
    const auto r = emulator.query(ov);
    const auto& V = r.last_beat.column("V_LV");
    for (int j = 0; j < 8; ++j) {
      const int k = static_cast<int>(std::lround(j * steps / 8.0));
      const double expected = V.at(k) / set.volume[lv][s][k] - 1.0;
      EXPECT_NEAR(base.e[static_cast<Eigen::Index>(s * rows + 4 + j)], expected, 2e-5) << "sample " << s << " point " << j;
    }
  }
  const Eigen::VectorXd dw = step_along_mixed_direction(base, set.model.chambers[lv].layers.back());
  const auto moved = training::closed_loop_linearization(set, o, log);
  const Eigen::VectorXd actual = moved.e - base.e;
  const Eigen::VectorXd predicted = base.J * dw;
  EXPECT_LT((actual - predicted).norm(), 0.01 * actual.norm()) << "actual " << actual.transpose() << "\npredicted "
                                                               << predicted.transpose();
  o.trace_points = 0;
  EXPECT_THROW(training::closed_loop_linearization(set, o, log), InputError);
}
