#pragma once
/// @file latent_chamber.hpp
/// Pointwise pieces of an emulated chamber (emulator_model.hpp): the network input u_n, the
/// permissivity readout, the one-fibre pressure; the evaluation of N from the exported weights; and the chamber as a
/// circulation::ChamberModel whose two internal states are the total crossbridge moments μ0, μ1 of
/// RDQ20-MF, driven by the learned permissivity of the current step (set by the stepper of
/// emulator_run.hpp between circulation steps) and by the live stretch rate of the cavity.

#include <memory>
#include <vector>


#include "fom/cell/rdq20_model.hpp"
#include "fom/circulation/network.hpp"
#include "fom/lumped/calcium_transients.hpp"
#include "fom/lumped/one_fibre.hpp"
#include "surrogate/emulator_model.hpp"
#include "surrogate/steady_permissivity.hpp"

namespace heartemu::surrogate {

/// The exact part of a chamber, from the emulated case: wall geometry and passive law, and the
/// crossbridge parameters of its RDQ20-MF set (a_XB already scaled, SL0 the lumped SL0).
struct ChamberWall {
  lumped::SphereGeometry geometry;
  lumped::PassiveLaw passive;
  cell::Rdq20Parameters rdq20;
  bool lengthening_detachment = true;  ///< r = r0 + α|v| (false: α max(v, 0), lumped.LV_lengthening_detachment)
};

/// Per-query inputs of a chamber's network: θ̂ (normalized), activation times, the calcium transient
/// and the RU's calcium sensitivity K_d(SL).
struct ChamberQuery {
  std::vector<double> theta_normalized;
  double activation_time = 0.0;          ///< t_act [s] (phase reference)
  std::vector<double> segment_times;     ///< t_i [s], at least one
  std::shared_ptr<const lumped::PeriodicCalcium> calcium;
  cell::Rdq20Parameters rdq20;           ///< Kd0, alphaKd, SL0 of the chamber's set
  std::shared_ptr<const SteadyPermissivity> steady;  ///< P_ss(d) of that set (ChamberNet::steady_input)
};

/// c̄(t) = mean_i [Ca2+]_i(t − t_i) over the segments [µM].
double mean_calcium(const ChamberQuery& q, double t);
/// d = c̄ / K_d(SL0 λ), the calcium drive of the RU [-].
inline double raw_calcium_drive(const ChamberQuery& q, double c_mean, double lambda) {
  return c_mean / cell::rdq20_calcium_dissociation(q.rdq20.SL0 * lambda, q.rdq20);
}
/// The network's drive input: min(d/d_s, 1.5), bounded half again above d_s (no extrapolation
/// beyond), or log(1 + d/d_s) with ChamberNet::log_drive.
inline double calcium_drive(const ChamberNet& net, const ChamberQuery& q, double c_mean, double lambda) {
  const double x = raw_calcium_drive(q, c_mean, lambda) / net.drive_scale;
  return net.log_drive ? std::log1p(x) : std::min(x, 1.5);
}
/// c_i = [Ca2+]_i(t − t_i) of every segment [µM] into c (segment_times.size() entries).
void segment_calcium(const ChamberQuery& q, double t, double* c);
/// mean_i P_ss(c_i / K_d(SL0 λ)) over the segments, c_i from segment_calcium (q.steady set).
double quasi_steady_permissivity(const ChamberQuery& q, const double* segment_calcium, double lambda);
/// The network's quasi-steady input: quasi_steady_permissivity at λ, or at λ = 1 for steady_reference.
inline double steady_input(const ChamberNet& net, const ChamberQuery& q, const double* segment_calcium, double lambda) {
  return quasi_steady_permissivity(q, segment_calcium, net.steady_reference ? 1.0 : lambda);
}
/// Fills x (known_size() entries: harmonics, activation features, θ̂) at time t.
void known_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double* x);
/// Fills u[latent ..] (d, P_ss when net.steady_input, then the known inputs x) at time t and fibre
/// stretch λ.
void chamber_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double lambda, double* u);
/// How many latent states z_i chamber `net` carries in query q: one per wall segment with
/// ChamberNet::segment_states, else one.
inline std::size_t latent_instances(const ChamberNet& net, const ChamberQuery& q) {
  return net.segment_states ? q.segment_times.size() : 1;
}
/// The drive entries of one wall segment's latent state (segment_states) from its calcium c [µM] at
/// fibre stretch λ: u[latent·stride] = the drive input of c/K_d(SL0 λ) and, with steady_input,
/// u[(latent + 1)·stride] = P_ss of it.
inline void segment_drive_inputs(const ChamberNet& net, const ChamberQuery& q, double c, double lambda, double* u, int stride = 1) {
  u[net.latent * stride] = calcium_drive(net, q, c, lambda);
  if (net.steady_input) u[(net.latent + 1) * stride] = (*q.steady)(raw_calcium_drive(q, c, net.steady_reference ? 1.0 : lambda));
}
/// u[latent ..] of wall segment i of a ChamberNet::segment_states chamber: the drive of that segment
/// alone, c_i/K_d(SL0 λ) (and P_ss of it when steady_input), then the known inputs x; chamber_inputs
/// with c_i for c̄.
void segment_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double lambda, std::size_t i, double* u);
/// The gated update of z (latent entries) over dt from the network output out (2·latent entries)
/// (simd_math.cpp).
void gated_update(const ChamberNet& net, const double* out, double dt, double* z);
/// y = W x + b with W column-major (rows × cols, leading dimension rows), in SIMD (simd_math.cpp).
void dense_layer(int rows, int cols, const double* W, const double* b, const double* x, double* y);
/// x_i = tanh(x_i), i < n, in SIMD (simd_math.cpp).
void tanh_in_place(double* x, int n);
/// P̄ = z_0.
inline double permissivity_readout(const double* z) { return z[0]; }
/// P̄ = mean_i z_{i,0} over `instances` latent states of `latent` entries each (segment_states).
inline double permissivity_readout(const double* z, std::size_t instances, int latent) {
  double P = 0.0;
  for (std::size_t i = 0; i < instances; ++i) P += z[i * static_cast<std::size_t>(latent)];
  return P / static_cast<double>(instances);
}
/// Cavity pressure [mmHg] at volume V [mL] with active tension T_a [kPa].
inline double wall_pressure(const ChamberWall& w, double V, double T_a) {
  const double lambda = lumped::fibre_stretch(V, w.geometry);
  const double sigma = lumped::passive_fibre_stress(lambda, w.passive) + T_a;
  return lumped::cavity_pressure(sigma, V, w.geometry) * lumped::kMmHgPerKPa;
}
/// θ_j mapped to [−1, 1] over [min, max].
inline double normalize_input(double value, double min, double max) {
  return max > min ? 2.0 * (value - min) / (max - min) - 1.0 : 0.0;
}

/// N(u) from the exported weights (no libtorch): column-major layers whose rows are padded to a
/// multiple of 8 (one AVX-512 vector), evaluated by dense_layer and tanh_in_place.
class ExportedLatentRate final : public LatentRate {
 public:
  explicit ExportedLatentRate(const ChamberNet& net);
  void evaluate(const double* u, double* dz) const override;

 private:
  struct Layer {
    int rows = 0, padded_rows = 0, cols = 0;
    std::vector<double> W, b;  ///< column-major padded_rows × cols (padding rows 0), padded_rows
  };
  std::vector<Layer> layers_;
  mutable std::vector<std::vector<double>> h_;
};

/// N for kLanes inputs at once (the lockstep batch, emulator_batch.cpp): U and DZ are [entry][lane],
/// so every layer is a small matrix product over the lanes (dense_layer_lanes).
class LaneLatentRate {
 public:
  static constexpr int kLanes = 8;
  explicit LaneLatentRate(const ChamberNet& net);
  /// U: input_size() × kLanes, DZ: 2·latent × kLanes.
  void evaluate(const double* U, double* DZ) const;

 private:
  struct Layer {
    int rows = 0, cols = 0;
    std::vector<double> W, b;  ///< row-major rows × cols, rows
  };
  std::vector<Layer> layers_;
  mutable std::vector<std::vector<double>> h_;
};
/// Y = W X + b for kLanes columns: W row-major rows × cols, X cols × kLanes, Y rows × kLanes
/// ([entry][lane]), in SIMD over the lanes (simd_math.cpp).
void dense_layer_lanes(int rows, int cols, const double* W, const double* b, const double* X, double* Y);

/// The gated update of kLanes latent states at once, in two parts: from DZ (2·latent × kLanes, the
/// lanes' network outputs) the gates A = σ(o_a) and the factors F = 1 − exp(−softplus(o_k) dt/τ)
/// (latent × kLanes each, [entry][lane]); then each lane's z_i += F_i (A_i − z_i), as gated_update.
void gated_update_factors_lanes(const ChamberNet& net, const double* DZ, double dt, double* A, double* F);

/// The crossbridge moments of a chamber (emulator_model.hpp), pointwise.
struct CrossbridgeMoments {
  double mu0 = 0.0, mu1 = 0.0;
};
/// Isometric steady state at permissivity P: μ0 = P μ0_fP/r0, μ1 = P μ1_fP/r0.
CrossbridgeMoments isometric_moments(double P, const cell::Rdq20Parameters& p);
/// Detachment rate r [1/s] at shortening velocity v [1/s].
inline double detachment_rate(double v, const ChamberWall& w) {
  const double speed = w.lengthening_detachment ? std::abs(v) : std::max(v, 0.0);
  return w.rdq20.r0 + w.rdq20.alpha * speed;
}
/// T_a = a_XB μ1 f_SO(SL0 λ) [kPa].
inline double active_tension(double mu1, double lambda, const ChamberWall& w) {
  return w.rdq20.a_XB * mu1 * cell::rdq20_single_overlap(w.rdq20.SL0 * lambda, w.rdq20);
}

/// A chamber of the closed loop: p = wall_pressure(V, a_XB μ1 f_SO), states (μ0, μ1) with the
/// permissivity of the current step and v = −dλ_f/dt from the network's dV/dt (implicit in the
/// circulation's step, as in the FOM).
class EmulatedChamber final : public circulation::ChamberModel {
 public:
  EmulatedChamber(std::string name, ChamberWall wall) : name_(std::move(name)), wall_(wall) {}
  std::vector<std::string> state_names() const override { return {"mu0", "mu1"}; }
  void initial_state(double* x) const override;
  double pressure(double, double V, const double* x) const override {
    return wall_pressure(wall_, V, active_tension(x[1], lumped::fibre_stretch(V, wall_.geometry), wall_));
  }
  void rhs(double t, double V, double dVdt, const double* x, double* dxdt) const override;
  /// Ta_<X> [kPa], lambda_<X> [-], P_<X> [-] (as the FOM's chamber).
  std::vector<std::string> output_names() const override { return {"Ta_" + name_, "lambda_" + name_, "P_" + name_}; }
  void outputs(double t, double V, const double* x, double* values) const override;
  /// The permissivity P̄ of the current step [-].
  void set_permissivity(double P) const { permissivity_ = P; }
  double permissivity() const { return permissivity_; }
  const ChamberWall& wall() const { return wall_; }

 private:
  std::string name_;
  ChamberWall wall_;
  mutable double permissivity_ = 0.0;
};

}  // namespace heartemu::surrogate
