#pragma once
/// @file train.hpp
/// `heartemu train SPEC.toml --data DATASET --out MODEL` (docs/emulators.md §1): fits the latent
/// neural ODE chambers of surrogate/emulator_model.hpp to the last-beat trajectories of a snapshot
/// dataset of the lumped heart, by integrating the latent ODE through time with libtorch autograd.
///
/// Training is teacher-forced on the chamber volumes: each chamber's network is driven by the FOM's
/// own V(t) (hence the calcium drive c̄/K_d(SL0 λ_f)), the beat phase, activation features and θ, integrated from z = 0
/// over `warmup_beats` beats without gradient and then one beat whose permissivity P̄(t) is compared
/// with the FOM's (series P_<X>; mean squared error). The RU do not feel the crossbridges,
/// so this target does not depend on the crossbridge parameters, the load or the circulation, and
/// chambers are independent given their volumes: each is trained alone. Adam, then L-BFGS (strong Wolfe), early stopping on the validation loss (the best
/// parameters are kept), seeded (std::mt19937_64 split and torch::manual_seed), one thread.
/// The closed-loop errors (biomarkers of the emulator coupled to the live 0D circulation against
/// the FOM) of the validation split, the test split and an optional held-out dataset are stored in
/// the model file.

#include <chrono>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "surrogate/emulator_model.hpp"

namespace heartemu::training {

struct ChamberTrainSpec {
  std::vector<std::string> theta;
  std::vector<surrogate::ActivationTerm> activation;
  std::vector<surrogate::ActivationTerm> spread;
  std::string segments_key;
  int latent = 0;  ///< latent states of this chamber ([chambers.X] latent); 0 = TrainSpec::latent
  int hidden = 0;  ///< neurons per hidden layer of this chamber ([chambers.X] hidden); 0 = TrainSpec::hidden
  int steady_input = -1;  ///< [chambers.X] steady_input (1/0); −1 = TrainSpec::steady_input
  std::string drive_form;     ///< [chambers.X] drive_form; "" = TrainSpec::drive_form
  double drive_scale = -1.0;  ///< [chambers.X] drive_scale; < 0 = TrainSpec::drive_scale
  bool segment_states = false;  ///< [chambers.X] segment_states (ChamberNet::segment_states)
};

struct TrainSpec {
  std::string name = "emulator";
  std::string case_label;          ///< shown by query --describe (default: DATASET/case.toml)
  double dt = 1e-3;                ///< [s]
  int latent = 4;
  int hidden = 24;
  int hidden_layers = 2;
  int harmonics = 1;
  std::vector<double> decays{0.01, 0.03, 0.1, 0.3};  ///< [s] activation feature decay times
  double time_scale = 0.05;        ///< τ [s]
  /// d_s of every chamber's calcium drive min(c̄/K_d / d_s, 1.5) [-]; 0 = the training maximum of
  /// c̄/K_d (the default). The shipped model fixes 1.5 (docs/emulators.md §7).
  /// [emulator] steady_input: the quasi-steady RU permissivity mean_i P_ss(d_i) as a network input
  /// (surrogate/steady_permissivity.hpp; ChamberNet::steady_input), for every chamber unless its
  /// [chambers.X] table says otherwise.
  bool steady_input = false;
  /// [emulator] steady_input_stretch = "live" (default) or "reference": K_d of that input at the live
  /// stretch or at λ = 1 (ChamberNet::steady_reference).
  std::string steady_input_stretch = "live";
  double drive_scale = 0.0;
  /// [emulator] drive_form = "capped" (default: min(d/d_s, 1.5)) or "log" (log(1 + d/d_s);
  /// ChamberNet::log_drive).
  std::string drive_form = "capped";
  std::map<std::string, ChamberTrainSpec> chambers;  ///< LV RV LA RA
  unsigned long long seed = 1;  ///< of the network initialization and (without split_seed) the split
  /// [training] split_seed: of the train/validation/test split alone, so that runs with other seeds
  /// share one split (< 0 = the seed's).
  long long split_seed = -1;
  /// [training] screen_seeds, screen_iterations: the seed screen (docs/emulators.md §2). Each seed is
  /// trained with the validation samples held apart from the closed-loop fit, which stops after
  /// screen_iterations; the seed whose held-apart validation objective is lowest is then trained as the
  /// spec says (the split of split_seed, or of the spec's seed, for all). Empty = no screen.
  std::vector<long long> screen_seeds;
  int screen_iterations = 6;
  int warmup_beats = 1;
  int adam_iterations = 300;
  double learning_rate = 5e-3;
  /// Adam's learning rate of the first fit (the squared error of P̄) falls exponentially from
  /// learning_rate to learning_rate × learning_rate_decay over its adam_iterations (1 = constant;
  /// the later stages keep their own constant rates).
  double learning_rate_decay = 1.0;
  int lbfgs_iterations = 60;
  int patience = 100;              ///< Adam iterations without a better validation loss
  double validation_fraction = 0.125;
  double test_fraction = 0.0;
  int threads = 1;                 ///< chambers fitted in parallel (results do not depend on it)
  /// RU-response augmentation (ru_response.hpp): per training sample, this many extra trajectories
  /// with the augment_keys redrawn in their training ranges and the stretch history rescaled about
  /// its mean by (1 + a), a ∈ ±augment_stretch, and shifted by b ∈ ±augment_shift; targets from the
  /// FOM's own RU. 0 = none.
  int augment = 0;
  double augment_stretch = 0.3;
  double augment_shift = 0.02;     ///< b's bound [-] (augment_shift)
  /// The keys redrawn (augment_keys); empty: every learned key and the RDQ20 keys other than a_XB
  /// (Kd0 enters the calcium drive). Kd0 or a conduction key redrawn under a sample's stretch history
  /// pairs it with a drive level or a calcium timing that the loop would have answered with another
  /// stretch (docs/emulators.md §7 item 20: with Kd0 the LV got worse; Koff and Kbasic alone help the RV).
  std::vector<std::string> augment_keys;
  /// When the augmented trajectories join the training split (augment_stage): "fit" (built with the
  /// dataset's, every stage trains on them) or "closed_loop_fit" (added after the earlier stages, only
  /// the closed-loop fit's teacher-forced term sees them: they hold the network to the RU between
  /// the samples whose biomarkers it fits).
  std::string augment_stage = "fit";
  /// Relative fine-tuning: after the fit on the mean squared error of P̄, continue it for
  /// relative_iterations Adam iterations on the squared error of (P̂ − P)/(P + relative_floor) (times
  /// relative_floor², so the numbers stay comparable), which weighs the relaxed phases (P̄ → 0), where a
  /// small absolute error is a large share of the wall stress. (Fitted from the start, this loss
  /// falls into the trivial P̄ ≈ 0 minimum.) 0 = none.
  double relative_floor = 0.0;
  int relative_iterations = 100;
  /// Closed-loop rounds (DAgger, Ross, Gordon & Bagnell, AISTATS 2011): after the fit, run the
  /// emulator in closed loop on every training sample, add the FOM RU's response (ru_response.hpp)
  /// to the stretch history the emulator itself produced, and continue the fit from the current
  /// weights for closed_loop_iterations Adam iterations (L-BFGS as configured). Teacher forcing
  /// trains on the FOM's stretch histories only; these rounds train on the ones the loop visits.
  /// Train also on ok samples whose FOM did not reach a limit cycle (their last beat; left out by
  /// default). The shipped lumped model sets it: trained so before the alternans was found, it
  /// measured better in closed loop than every fit without them (docs/emulators.md §7).
  bool include_not_periodic = false;
  /// Biomarker term of the loss (permissivity_sensitivity.hpp): biomarker_weight times the mean over
  /// samples and sensitivity biomarkers of (Σ_j g_{c,b,j} mean_{t∈j} δ(t))², the relative closed-loop
  /// biomarker error that the teacher-forced P̄ error δ(t) of chamber c predicts to first order; for
  /// the sensitivity_chambers, on dataset samples that reached a limit cycle. 0 = none. The
  /// sensitivities (1 + J·chambers oracle runs per sample) are kept in MODEL.sensitivity.csv and reused.
  /// The term is added in a fine-tuning stage after the fit on the squared error of P̄ (from the start
  /// it stalls: the predicted biomarker errors of a random network are O(1)): biomarker_iterations
  /// Adam iterations at biomarker_learning_rate, then L-BFGS as configured.
  double biomarker_weight = 0.0;
  /// Diagonal part of the biomarker term, added in the same stage: biomarker_diagonal times the mean
  /// over samples and biomarkers of Σ_j g_{c,b,j}² mean_{t∈j} δ(t)², the squared biomarker error if the
  /// P̄ errors of the windows (and of the steps within a window) were independent. The first-order
  /// term alone lets window errors cancel each other; what they leave is the closed loop's quadratic
  /// response (docs/emulators.md §7, item 13), which this term keeps small. 0 = none.
  double biomarker_diagonal = 0.0;
  int biomarker_iterations = 200;
  double biomarker_learning_rate = 5e-3;
  int sensitivity_windows = 16;
  std::vector<std::string> sensitivity_chambers{"LV", "RV"};
  /// Rounds of the biomarker stage (>= 1). Round 1 linearizes the closed loop at the FOM, as above.
  /// Each later round relinearizes it at the current network (Gauss-Newton on the closed-loop
  /// biomarker errors of the training samples): the sensitivities are measured again with the
  /// network's teacher-forced P̄ errors δ₀ of every chamber added to the oracle, and the term
  /// becomes r = G·Aδ + [b is the chamber's own] (e_b − Σ_c G_c·Aδ₀_c), e_b the emulator's closed-
  /// loop error: the part the linear terms do not explain (the nonlinear response, about as large
  /// as the linear one at the shipped errors; docs/emulators.md §7, item 13) goes to the chamber
  /// whose biomarker it is (LV: *_LV and Qmax_AV, RV: *_RV and Qmax_PV). Then biomarker_iterations
  /// more of the fine-tuning at round_learning_rate (smaller: Adam's first steps from trained weights
  /// at biomarker_learning_rate undo more than a round gains), of the sensitivity chambers only.
  /// Not cached (they depend on the weights).
  int biomarker_rounds = 1;
  double round_learning_rate = 1e-3;
  /// Closed-loop fit (closed_loop_fit.hpp): after the stages above, this many Levenberg–Marquardt
  /// iterations on the output layers (closed_loop_fit_layers: the last few) of closed_loop_fit_chambers,
  /// on the emulator's own closed-loop biomarker errors of the training samples (closed_loop_fit_validation:
  /// and of the validation samples) plus closed_loop_fit_mse_weight times the teacher-forced squared
  /// error of P̄. 0 = none.
  int closed_loop_fit_iterations = 0;
  std::vector<std::string> closed_loop_fit_chambers{"LV", "RV"};
  double closed_loop_fit_mse_weight = 1.0;
  int closed_loop_fit_layers = 1;  ///< the last this many layers of each network move (1: the output layer)
  /// κ of the closed-loop fit: weight of each biomarker's squared mean error over the fitted samples
  /// (ClosedLoopFitOptions::bias_weight); 0 = off.
  double closed_loop_fit_bias_weight = 0.0;
  /// τ and K of the closed-loop fit's volume-trace residuals (ClosedLoopFitOptions::trace_weight,
  /// trace_points); 0 = off.
  double closed_loop_fit_trace_weight = 0.0;
  int closed_loop_fit_trace_points = 32;
  /// ω_b of the closed-loop fit by biomarker name ([training] closed_loop_fit_biomarker_weights =
  /// { Qmax_AV = 0.4, ... }; ClosedLoopFitOptions::biomarker_weights); a biomarker not named has 1.
  std::map<std::string, double> closed_loop_fit_biomarker_weights;
  bool closed_loop_fit_validation = false;
  /// Early stopping of the closed-loop fit on the validation samples (ClosedLoopFitOptions::
  /// early_stopping; needs closed_loop_fit_validation = false).
  bool closed_loop_fit_early_stopping = false;  ///< fit the validation samples too (ClosedLoopFitOptions::include_validation)
  int closed_loop_rounds = 0;
  int closed_loop_iterations = 100;
  /// A model file whose chamber weights start the fit (same chambers, inputs and layer shapes, e.g.
  /// an earlier fit on the same dataset; path as given, relative to the working directory). "" = random.
  std::string initial_weights;
  int checkpoint_every = 50;       ///< write MODEL.checkpoint every this many iterations (0 = never)
  std::string spec_text;           ///< the spec file as written
  // Set by the command line (`heartemu train --resume`, `--time-limit`), not by the spec file:
  /// Continue from MODEL.resume/ (the state of an interrupted run of the same spec and dataset):
  /// finished chamber fits are taken as they ended, an unfinished one continues from its last
  /// checkpoint with its optimizer state, so the model is the one an uninterrupted run writes.
  bool resume = false;
  /// Wall-clock budget [s] (< 0 = none), counted from `started`: at the first checkpoint after it
  /// the teacher-forced fits save their state and the training stops with TrainingStopped (also
  /// before the closed-loop fit). Needs checkpoint_every > 0.
  double time_limit_seconds = -1.0;
  /// A MODEL.before_closed_loop of this spec's earlier stages (`--closed-loop-from`): its weights
  /// replace those stages, so only the closed-loop fit (and what follows it) runs. Checked against
  /// the identity the file stores of the spec without its [training] closed_loop_* keys and of the
  /// dataset; the model file records the path and its SHA-256. "" = run every stage.
  std::string closed_loop_from;
  /// When the command began (the spec is read first; copies, e.g. the seed screen's, keep it).
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  bool past_time_limit() const {
    return time_limit_seconds >= 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >= time_limit_seconds;
  }
};

/// The training stopped at TrainSpec::time_limit_seconds with its state in MODEL.resume/
/// (`heartemu train` exit status 5; rerun with --resume).
class TrainingStopped : public std::runtime_error {
 public:
  explicit TrainingStopped(const std::string& message) : std::runtime_error(message) {}
};

/// Reads a spec TOML ([emulator], [chambers.X], [training]). InputError naming the key.
TrainSpec load_train_spec(const std::string& path);
TrainSpec parse_train_spec(const std::string& text, const std::string& label);

/// One chamber's training trajectories (built from the dataset, no torch).
struct ChamberTrajectories {
  int steps = 0;                                 ///< per beat
  int features = 0;                              ///< exogenous inputs (input_size - latent)
  /// Latent states per trajectory: the wall segments with ChamberNet::segment_states (the same for
  /// every sample), else 1; the target is the mean of their permissivities.
  int instances = 1;
  std::vector<double> exogenous;                 ///< [sample][step][instance][feature]
  std::vector<double> target;                    ///< [sample][step] P̄ [-]
  /// g of permissivity_sensitivity.hpp, [sample][biomarker][window]; samples past its end and rows of
  /// zeros have no biomarker term. Empty: none for this chamber.
  std::vector<double> sensitivity;
  /// The constant part of the biomarker term, [sample][biomarker] (TrainSpec::biomarker_rounds;
  /// empty or zeros in round 1).
  std::vector<double> sensitivity_offset;
  int sensitivity_biomarkers = 0;
  int sensitivity_windows = 0;
};

struct TrainingSet {
  surrogate::EmulatorModel model;   ///< metadata, normalization, inputs; weights empty
  std::vector<long long> sample_index;  ///< dataset indices of the ok samples used (-1: added trajectories)
  std::vector<long long> not_periodic;  ///< ok samples left out: the FOM did not reach a limit cycle
  std::vector<std::vector<std::string>> overrides;  ///< per sample
  std::vector<std::map<std::string, double>> biomarkers;  ///< FOM biomarkers per sample
  std::vector<int> split;           ///< 0 train, 1 validation, 2 test
  std::vector<ChamberTrajectories> chambers;  ///< model.chambers order
  /// The dataset samples' fibre stretch λ_f at t = k dt of the recorded beat, [chamber][sample][step]
  /// (the augmentation's stretch histories).
  std::vector<std::vector<std::vector<double>>> stretch;
  /// The dataset samples' cavity volume V [mL] at the same steps, [chamber][sample][step] (the
  /// closed-loop fit's trace residuals, ClosedLoopFitOptions::trace_weight).
  std::vector<std::vector<std::vector<double>>> volume;
  double beat_period = 0.0;         ///< T_HB [s]
  // Resumable state of the teacher-forced fits (TrainSpec::resume): one file per fit call and
  // chamber, resume_dir/stage<K>_<chamber>.{state,done}.pt; K counts fit_chambers calls in order.
  std::string resume_dir;           ///< "" = no state kept (read it with TrainSpec::resume)
  int fit_stage = 0;                ///< fit_chambers calls so far
  bool stopped = false;             ///< a fit stopped at TrainSpec::time_limit_seconds
};

/// Appends spec.augment RU-response trajectories per dataset sample of the training split
/// (TrainSpec::augment; ru_response.hpp), split 0, sample index -1. Returns how many.
int augment_training_set(const TrainSpec& spec, TrainingSet& set);

/// Reads the dataset's ok samples and builds the normalized trajectories. InputError when the
/// dataset is unusable (no ok samples, missing series).
TrainingSet build_training_set(const TrainSpec& spec, const std::string& dataset_dir);

struct TrainReport {
  std::map<std::string, double> final_loss;  ///< "<chamber>.train", "<chamber>.validation"
  double wall_seconds = 0.0;
};

/// The P̄ error of `net` on sample s's FOM trajectory (tr), per step of the beat, as the fit's rollout
/// forms it (train_torch.cpp): z from 0, `warmup` beats, then the beat scored. Eigen, no torch.
std::vector<double> teacher_forced_error(const surrogate::ChamberNet& net, const ChamberTrajectories& tr, std::size_t s,
                                         int warmup, double dt);

/// Fits the weights of set.model in place (libtorch, train_torch.cpp); with sensitivity_chambers_only
/// the chambers without sensitivities keep their weights (and have no entry in the report).
TrainReport fit_chambers(const TrainSpec& spec, TrainingSet& set, std::ostream& progress,
                         const std::string& checkpoint_path, bool sensitivity_chambers_only = false);

/// The whole command: build, fit, closed-loop errors (validation, test split, `test_dataset` if
/// given), save; with TrainSpec::screen_seeds, the seed screen first (each candidate written to
/// out_path.screen_SEED). Returns the model.
surrogate::EmulatorModel train_emulator(const TrainSpec& spec, const std::string& dataset_dir,
                                        const std::string& out_path, const std::string& test_dataset,
                                        std::ostream& progress);

}  // namespace heartemu::training
