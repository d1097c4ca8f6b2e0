#pragma once
/// @file emulator_model.hpp
/// The emulator model file (docs/emulators.md §2, format version 2): per heart chamber, a latent
/// neural ODE standing for the regulatory units (RU) of the FOM's RDQ20-MF segments, and the
/// metadata that make the model usable and checkable on its own.
///
/// Why this split. In RDQ20-MF the 16 RU states (calcium binding, tropomyosin cooperativity: the
/// stiff, nonlinear, costly part) feel the sarcomere only through K_d(SL) and drive the crossbridges
/// only through the raw permissivity P(t); the total crossbridge moments μ0 = μ0_P + μ0_N and
/// μ1 = μ1_P + μ1_N obey two linear ODEs (the P↔N transfer terms cancel in the sums, r being the
/// same in both zones), and the tension is linear in μ1:
///   dμ0/dt = P μ0_fP − r μ0,   dμ1/dt = P μ1_fP − r μ1 − v μ0,   r = r0 + α|v|,   v = −dλ_f/dt
///   T_a = a_XB μ1 f_SO(SL0 λ_f)                                        [kPa]
/// (rdq20_model.hpp; the mean over wall segments is exact too, since all segments of a chamber share
/// λ_f). The emulator learns P̄(t) (the mean over the segments) and keeps these two ODEs, f_SO and the
/// one-fibre wall exactly, with the case's own crossbridge parameters (a_XB, r0, α, μ0_fP, μ1_fP,
/// SL0): the force-length and force-velocity feedback that stabilises the closed loop is the FOM's,
/// and those parameters are exact inputs that need no training. Same split as the ANN-emulated RU
/// of Regazzoni, Dedè, Quarteroni, CMAME 370:113268 (2020).
///
/// The learned part, per chamber, on the fixed step dt:
///   [o_a, o_k] = N(z_n, u_n),   u_n = [z_n, min(d_n/d_s, 1.5) (or log(1 + d_n/d_s)), sin/cos(2πk φ_n), e_j(t_n), θ̂]
///   z_{n+1,i} = z_{n,i} + (1 − exp(−k_i dt)) (a_i − z_{n,i}),  a = σ(o_a),  k = softplus(o_k)/τ
///   P̄_n = z_{n,0}
/// a gated (continuous-time GRU-like) update: each latent state relaxes toward a target a_i ∈ (0, 1)
/// at a positive rate k_i, exactly integrated over the step, so z stays in [0, 1]^m, the update is
/// stable at any step and any input, and the permissivity is bounded like the FOM's. (Format 2's
/// first trial, z += (dt/τ) N with a linear readout, fitted the teacher-forced permissivity to 3–13 %
/// but left the closed loop in spurious states: an atrium stuck at P = 0, dilated to 200 mL.)
/// with the calcium drive d_n = c̄(t_n)/K_d(SL0 λ_f(V_n)): in RDQ20-MF the RU see calcium and the
/// sarcomere only through the binding rate k_on c = Koff c/K_d(SL), K_d(SL) = Kd0 + αKd (SL − 2.15),
/// so this one input carries the calcium transient (c̄ the mean [Ca2+]_i of the segments: the FOM's
/// own ionic transient shifted by the segment activation times), the length-dependent activation
/// and the parameters Kd0, αKd exactly; its variation over a design in Kd0 teaches N the length
/// sensitivity that pins the chamber's operating volume. φ_n is the beat phase since the chamber's
/// activation (t_act = Σ w_j θ_j over the conduction keys), k = 1..K, e_j = mean_i exp(−s_i/τ_j)
/// activation features over the wall segments (s_i the time since the activation of segment i),
/// and θ̂ the chamber's other RU parameters (Koff, Kbasic, ...) and conduction keys mapped to
/// [−1, 1] over their training ranges. N is an MLP (tanh hidden layers, linear output).

#include <map>
#include <string>
#include <vector>

namespace heartemu::surrogate {

inline constexpr const char* kModelFormat = "heartemu-emulator";
inline constexpr int kModelFormatVersion = 2;

/// One dense layer: y = W x + b, W stored row-major (rows = outputs).
struct DenseLayer {
  int rows = 0;
  int cols = 0;
  std::vector<double> W;  ///< rows x cols, row-major
  std::vector<double> b;  ///< rows
};

/// A model input: a registry key of the emulated case kind with its training range.
struct ModelInput {
  std::string key;
  std::string unit;
  double min = 0.0;  ///< training range (smallest and largest training value)
  double max = 0.0;
  double reference = 0.0;  ///< value of the base case
  std::string meaning;
  /// true: fed to a chamber network (θ, activation times); false: a key the training design varied
  /// that no network reads as θ: it enters the exact part (crossbridge parameters such as a_XB, the
  /// circulation) or, for Kd0 and alphaKd, the calcium drive c/K_d(SL) whose effect is learned.
  bool learned = true;
};

struct ActivationTerm {
  std::string key;
  double weight = 1.0;
};

/// The latent ODE of one chamber.
struct ChamberNet {
  std::string name;                      ///< LV RV LA RA
  std::vector<std::string> theta;        ///< input keys fed to N (normalized over their training range)
  std::vector<ActivationTerm> activation;  ///< t_act = Σ weight·value [s]
  /// Activation spread over `segments` wall segments: t_i = t_act + (Σ w_j θ_j)(i + ½)/N (the FOM's
  /// LV segments); N is the value of segments_key ("" = one segment).
  std::vector<ActivationTerm> spread;
  std::string segments_key;
  int latent = 4;
  int harmonics = 1;
  std::vector<double> decays;            ///< [s] activation features mean_i exp(−s_i/τ_j)
  /// true: u also holds, after d, the quasi-steady permissivity mean_i P_ss(c_i/K_d(SL)) over the
  /// segments (steady_permissivity.hpp); false in models written before it (absent in the file).
  bool steady_input = false;
  /// true: that input takes K_d at the reference length (λ = 1) instead of the live stretch, so it is
  /// a known function of time and the stretch reaches the network through d alone.
  bool steady_reference = false;
  double drive_scale = 1.0;              ///< d_s, the largest c̄/K_d of the training set [-]
  /// true: the drive input is log(1 + d/d_s), no cap (keeps the calcium peak, where the RU are
  /// near saturation, visible without squeezing the steep range d ≈ 0.5–1); false: min(d/d_s, 1.5)
  /// (models written before it: absent in the file).
  bool log_drive = false;
  /// true: one latent state z_i (latent entries) per wall segment i, each advanced by N from its own
  /// segment's drive d_i = c_i/K_d(SL) (c_i = [Ca2+]_i(t − t_i)) with the same weights, and P̄ =
  /// mean_i z_{i,0}: the FOM's own structure (every segment's RU see only their own calcium and the
  /// shared stretch), so the activation spread needs no learning through θ. false: one z driven by
  /// the mean calcium c̄ (models written before it: absent in the file).
  bool segment_states = false;
  double permissivity_scale = 1.0;       ///< largest P̄ of the training set [-] (diagnostic)
  double time_scale = 0.05;              ///< τ [s]
  std::vector<DenseLayer> layers;        ///< hidden (tanh) ..., output (linear, 2·latent rows: o_a, o_k)
  /// Entries of u after z, d and the quasi-steady permissivity (harmonics, activation features, θ̂):
  /// the inputs known ahead.
  /// Whether the known inputs change along the beat (phase harmonics, activation features); else
  /// they are θ̂ alone, the same at every step.
  bool known_inputs_vary() const { return harmonics > 0 || !decays.empty(); }
  int known_size() const { return 2 * harmonics + static_cast<int>(decays.size()) + static_cast<int>(theta.size()); }
  /// Entries of u that depend on the stretch of the step: d, and P_ss when steady_input.
  int drive_size() const { return steady_input ? 2 : 1; }
  int input_size() const { return latent + drive_size() + known_size(); }
};

struct EmulatorModel {
  std::string name;
  std::string kind = "lumped";           ///< case kind it emulates
  std::string case_label;                ///< e.g. "cases/lumped/rdq20_E.toml"
  std::string base_case;                 ///< the emulated case text
  double dt = 1e-3;                      ///< latent and circulation step [s]
  std::vector<ModelInput> inputs;        ///< every learned key the chambers read (theta, activation, spread)
  std::vector<ChamberNet> chambers;
  std::map<std::string, std::string> dataset;   ///< identity of the training dataset
  std::map<std::string, std::string> training;  ///< spec, seed, iterations, wall time, ...
  /// errors[split][metric] (e.g. errors["validation"]["EDV_LV.max_rel"]).
  std::map<std::string, std::map<std::string, double>> errors;

  const ModelInput* input(const std::string& key) const;
  const ChamberNet& chamber(const std::string& name) const;
  /// Position of chamber `name` in `chambers`. InputError when there is none.
  std::size_t chamber_index(const std::string& name) const;
};

/// Writes the model as JSON (numbers exact to the bit), atomically.
void save_model(const std::string& path, const EmulatorModel& model);
std::string model_json(const EmulatorModel& model);
/// Reads a model file. InputError naming the file when it is missing or malformed.
EmulatorModel load_model(const std::string& path);
EmulatorModel parse_model(const std::string& text, const std::string& label);

/// The network output N(u) of one chamber (Eigen path, no allocation after construction).
class LatentRate {
 public:
  virtual ~LatentRate() = default;
  /// out = N(u); u has ChamberNet::input_size() entries, out has 2·latent (gate targets, rates).
  virtual void evaluate(const double* u, double* dz) const = 0;
};

}  // namespace heartemu::surrogate
