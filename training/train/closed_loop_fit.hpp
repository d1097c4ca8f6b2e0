#pragma once
/// @file closed_loop_fit.hpp
/// The closed-loop fit of TrainSpec::closed_loop_fit_iterations (docs/emulators.md §2): Levenberg–
/// Marquardt on the output layers (or the last few layers) of some chambers' networks, with the residuals of the emulator's
/// own closed loop — the relative biomarker errors e_{s,b} = B_b/B_b^FOM − 1 of the training samples
/// at the emulator's limit cycle — plus ν times the teacher-forced squared error of P̄ (which keeps
/// the network's trajectory close to the RU's):
///   Φ(w) = mean_{s,b} (ω_b e_{s,b}(w))² + ν Σ_c mean_{s,t} δ_{c,s}(t; w)² [+ κ Σ_b (ω_b mean_s e_{s,b})²],
/// ω_b a weight per biomarker (ClosedLoopFitOptions::biomarker_weights; 1 by default). The mean of the
/// teacher-forced term runs over the fitted samples and the added trajectories of the training split
/// (RU-augmented or closed-loop rounds, train.hpp), which have no biomarkers of their own.
/// The first term holds each biomarker's offset over the samples only as much as the teacher-forced
/// term lets it; κ weighs that offset on its own (ClosedLoopFitOptions::bias_weight).
/// The biomarker term of the loss (permissivity_sensitivity.hpp) is a linear model of e in the
/// teacher-forced P̄ error; what it leaves is nonlinear (docs/emulators.md §7, item 13). Here e is the
/// closed loop itself, and a step is taken only when it lowers Φ.
///
/// The Jacobian of e at the limit cycle x*(w) (a fixed point of the map Φ₂ over two beats, the second
/// recorded), by forward differences of two-beat runs from x*:
///   dB/dw = ∂B/∂w + ∂B/∂x₀ · dx*/dw,   (I − M) dx*/dw = ∂Φ₂/∂w,  M = ∂Φ₂/∂x₀,
/// with the blood volume held: M has the eigenvalue 1 along the family of limit cycles of other
/// blood volumes, so dx*/dw is the least-squares solution of that system with the extra row
/// c·dx*/dw = 0, c the gradient of the total volume (circulation::Network::total_volume). One
/// Jacobian costs (1 + states + parameters) two-beat runs per sample; with the LV and RV output
/// layers (136 + 204 weights) and 32 samples about 12 000 runs.

#include <Eigen/Dense>

#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "training/train/train.hpp"

namespace heartemu::training {

struct ClosedLoopFitOptions {
  int iterations = 0;                        ///< Levenberg–Marquardt iterations (Jacobians)
  std::vector<std::string> chambers{"LV", "RV"};  ///< whose networks move
  int layers = 1;                            ///< the last this many layers move (1: the output layer)
  std::vector<std::string> biomarkers{"EDV_LV", "ESV_LV", "pmax_LV", "EDV_RV", "ESV_RV", "pmax_RV", "Qmax_AV", "Qmax_PV"};
  double mse_weight = 1.0;                   ///< ν
  /// ω_b per entry of `biomarkers` (empty: all 1). E.g. the requirement's tolerance of the volumes
  /// over each biomarker's own (2 % / 5 % = 0.4 for Qmax), so that Φ weighs every error in units of
  /// what it may be.
  std::vector<double> biomarker_weights;
  /// κ: weight of the squared mean error per biomarker over the fitted samples (the systematic
  /// offset), added to Φ as κ Σ_b (mean_s e_{s,b})²; 0 = off.
  double bias_weight = 0.0;
  /// τ: weight of the volume traces of the fitted chambers at the limit cycle, added to Φ's first
  /// term as rows √(τ/K) (V(t_k)/V^FOM(t_k) − 1) at K = trace_points evenly spaced steps of the beat
  /// (k = round(j·steps/K), j < K), so that τ = 1 weighs each chamber's whole trace like one
  /// biomarker. The biomarkers are 8 numbers per sample; the traces ask for the whole PV loop, which
  /// leaves the weights less freedom to meet the biomarkers in ways that do not carry over. 0 = off.
  double trace_weight = 0.0;
  int trace_points = 32;
  double cycle_tolerance = 1e-7;             ///< of the limit-cycle runs
  int max_beats = 400;
  double weight_step = 1e-4;                 ///< forward-difference step of a weight
  double state_step = 1e-5;                  ///< relative forward-difference step of a state (floor 1e-3)
  int warmup_beats = 1;                      ///< of the teacher-forced rollout (TrainSpec::warmup_beats)
  int threads = 1;
  /// Fit the validation split's samples too (they served the earlier stages' early stopping); the
  /// held-out test dataset stays the check. false: the validation samples are only reported.
  bool include_validation = false;
  /// Keep the weights of the iteration (0 = the start) with the lowest biomarker objective of the
  /// validation samples (needs them out of the fit: include_validation false).
  bool early_stopping = false;
  std::string checkpoint_path;               ///< the model is written here after each accepted step ("" = not)
};

struct ClosedLoopFitReport {
  int accepted_steps = 0;
  int best_iteration = 0;  ///< with early_stopping: the iteration kept (0: the start)
  /// With early_stopping: the validation objective at the start and after each accepted iteration.
  std::vector<double> validation_objectives;
  double objective_before = 0.0, objective_after = 0.0;
  /// The biomarker objective of the validation samples held apart (include_validation false) at the
  /// end; infinite when one has no emulator limit cycle, NaN without any (TrainSpec::screen_seeds).
  double validation_objective_after = std::numeric_limits<double>::quiet_NaN();
  /// max |e| per biomarker (options order) over the training / validation samples, before and after.
  std::vector<double> train_before, train_after, validation_before, validation_after;
  /// mean e per biomarker (signed: the systematic offset) over the training samples, before and after.
  std::vector<double> train_mean_before, train_mean_after;
  double wall_seconds = 0.0;
};

/// What an iteration linearizes: the closed-loop errors e (rows: training sample-major, then
/// options.biomarkers, then with trace_weight > 0 the trace points of each fitted chamber, unweighted) at the limit cycles of set.model, and J = de/dw, w the weights of the last
/// options.layers layers of options.chambers (in that order; per chamber and layer the W entries
/// row-major, then b).
struct ClosedLoopLinearization {
  Eigen::MatrixXd J;
  Eigen::VectorXd e;
};
ClosedLoopLinearization closed_loop_linearization(TrainingSet& set, const ClosedLoopFitOptions& options, std::ostream& progress);

/// Moves the last options.layers layers of options.chambers in set.model (in place). Samples: the training split's
/// dataset samples with a FOM limit cycle whose emulator reaches one (the others are said and left
/// out); the validation split is only reported. InputError for an unknown chamber or biomarker.
ClosedLoopFitReport closed_loop_fit(TrainingSet& set, const ClosedLoopFitOptions& options, std::ostream& progress);

}  // namespace heartemu::training
