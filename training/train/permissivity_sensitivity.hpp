#pragma once
/// @file permissivity_sensitivity.hpp
/// How the closed loop answers to an error of a chamber's permissivity P̄, per window of the beat:
///   g_{c,b,j} = ∂(b / b_0) / ∂P̄_{c,j},
/// the relative change of biomarker b at the limit cycle per unit of P̄ added to chamber c during
/// window j of every beat (the beat split into `windows` equal windows of steps). Measured by forward
/// differences on the emulator's exact part driven by the FOM's own RU (ru_oracle.hpp), so the
/// RU's answer to the changed stretch is in it: the linear response a perfectly trained network would
/// show. Used by the biomarker term of the training loss (TrainSpec::biomarker_weight): the
/// teacher-forced P̄ error δ(t) predicts the closed-loop biomarker error Σ_j g_{c,b,j} mean_{t∈j} δ(t).
///
/// Why (docs/emulators.md §7, item 10): at column E an error of 0.005 in the LV's diastolic P̄ (P̄ ≈
/// 0.01 there) moves ESV_LV by about 4 %, an error of the same size in systole by 0.05 %: the
/// squared error of P̄ alone weighs them alike.

#include <functional>
#include <string>
#include <vector>

#include "surrogate/emulator_run.hpp"
#include "training/train/ru_oracle.hpp"

namespace heartemu::training {

struct SensitivityOptions {
  int windows = 16;                 ///< J
  double step = 2e-3;               ///< added P̄ [-] (clamped to [0, 1])
  double cycle_tolerance = 1e-5;    ///< circulation.cycle_tolerance of every run
  int max_beats = 400;
  std::vector<std::string> chambers{"LV", "RV"};
  std::vector<std::string> biomarkers{"EDV_LV", "ESV_LV", "pmax_LV", "EDV_RV", "ESV_RV", "pmax_RV", "Qmax_AV", "Qmax_PV"};
};

/// Window of the step whose P̄ is the one at time t = k dt of the beat (k = 0 .. steps−1).
inline int sensitivity_window(int k, int steps, int windows) { return static_cast<int>((static_cast<long>(k) * windows) / steps); }

/// The mean of values[k] (k = 0 .. values.size()−1, the steps of a beat) over each of `windows`
/// windows: what the first-order model Σ_j g_j mean_j(δ) multiplies g with.
std::vector<double> window_means(const std::vector<double>& values, int windows);

struct PermissivitySensitivity {
  std::vector<double> g;  ///< [chamber (options order)][biomarker][window]; empty: no limit cycle
  int base_beats = 0;     ///< beats of the cold run to the limit cycle
  double wall_seconds = 0.0;
  bool ok() const { return !g.empty(); }
};

/// A query of `emulator`'s exact part driven by `oracle`, with P̄ of chamber `chamber` (model order;
/// −1: none) raised by added(k) at the beat's step k = round(t/dt) mod steps (steps per beat of the
/// case; clamped to [0, 1]), warm-started from `initial` (a QueryResult::final_state; empty: cold).
/// `overrides` as for a query.
surrogate::QueryResult perturbed_oracle_query(const surrogate::Emulator& emulator, const std::vector<std::string>& overrides,
                                              RuPermissivityOracle& oracle, int chamber, int steps,
                                              const std::function<double(int k)>& added, const std::vector<double>& initial);

/// As perturbed_oracle_query, with added(c, k) for every chamber c (model order).
surrogate::QueryResult perturbed_oracle_query(const surrogate::Emulator& emulator, const std::vector<std::string>& overrides,
                                              RuPermissivityOracle& oracle, int steps,
                                              const std::function<double(std::size_t c, int k)>& added,
                                              const std::vector<double>& initial);

/// The overrides of every run of permissivity_sensitivity: `overrides` with the options' cycle
/// tolerance and beat limit.
std::vector<std::string> sensitivity_overrides(const std::vector<std::string>& overrides, const SensitivityOptions& options);

/// The sensitivities of one sample of `emulator`'s case (its weights are not used). SolverError
/// from a run that fails; an empty result when the oracle's run does not reach a limit cycle.
/// `base` (per model chamber, per step of the beat; empty: none) is a P̄ error added in every run,
/// the reference included: the sensitivities at the closed loop of an imperfect network instead of
/// the FOM's (the relinearization of TrainSpec::biomarker_rounds). g stays relative to that
/// reference's biomarkers.
PermissivitySensitivity permissivity_sensitivity(const surrogate::Emulator& emulator,
                                                 const std::vector<std::string>& overrides,
                                                 const SensitivityOptions& options,
                                                 const std::vector<std::vector<double>>& base = {});

}  // namespace heartemu::training
