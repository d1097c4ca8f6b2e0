#pragma once
/// @file rdq20_chamber.hpp
/// A chamber of the lumped heart: the one-fibre thick-walled sphere of one_fibre.hpp whose fibre
/// stress is passive + RDQ20-MF active tension, as a circulation::ChamberModel.
///
/// Segments. The wall is split into N segments that share the cavity: they have the same fibre
/// stretch λ_f(V) and stretch rate, but each has its own activation time t_i and its own RDQ20
/// state, driven by [Ca2+]_i(t − t_i) of the chamber's ionic model. The fibre stress is
///   σ_f = σ_pas(λ_f) + (1/N) Σ_i T_a,i,   T_a,i = a_XB (μ1_P + μ1_N)_i f_SO(SL0 λ_f),
/// so that a spread of activation times spreads and lowers the chamber's active stress (the
/// dyssynchrony of LBBB). Every segment sees SL = SL0 λ_f and dSL/dt = SL0 dλ_f/dt, so the
/// force-velocity feedback of RDQ20 acts through the volume rate the network supplies.
///
/// Segments in series (config.series = true, lumped.LV_segment_coupling = "series"): the segments
/// carry the same fibre stress and have separate stretches λ_i with Σ ln λ_i = N ln λ_f(V)
/// (series_segments.hpp). At a state (fixed XB moments) the λ_i are the static equilibrium
///   σ_pas(λ_i) + a_XB (μ1_P + μ1_N)_i f_SO(SL0 λ_i) = σ,
/// which is what the partitioned scheme's implicit step leaves, so pressure() and outputs() need no
/// extra states. rhs() (the CVODE path) would need a DAE and is refused by the driver for series.
///
/// Internal state: 20 RDQ20 states per segment ("s<i>.<name>"), nothing else.

#include <memory>
#include <string>
#include <vector>

#include "fom/cell/rdq20_model.hpp"
#include "fom/circulation/network.hpp"
#include "fom/lumped/calcium_transients.hpp"
#include "fom/lumped/one_fibre.hpp"

namespace heartemu::lumped {

struct Rdq20ChamberConfig {
  std::string name = "LV";                 ///< chamber name (output columns Ta_<name>, lambda_<name>)
  SphereGeometry geometry;
  PassiveLaw passive;
  cell::Rdq20Parameters rdq20;             ///< a_XB already scaled; SL0 = the lumped SL0
  std::vector<double> activation_times;    ///< [s] one per segment, from the SAN
  std::shared_ptr<const PeriodicCalcium> calcium;
  double initial_volume = 100.0;           ///< [mL] sets the SL of the initial RDQ20 steady state
  bool series = false;                     ///< segments in series (equal stress) instead of shared stretch
  bool lengthening_detachment = true;      ///< false: r = r0 + α max(v, 0) (partitioned scheme only)
};

class Rdq20Chamber final : public circulation::ChamberModel {
 public:
  explicit Rdq20Chamber(Rdq20ChamberConfig config);

  std::vector<std::string> state_names() const override;
  /// Each segment starts at the RDQ20 steady state for its calcium at t = 0 and the SL of
  /// initial_volume (a relaxed, isometric start).
  void initial_state(double* x) const override;
  double pressure(double t, double V, const double* x) const override;
  void rhs(double t, double V, double dVdt, const double* x, double* dxdt) const override;
  /// Ta_<X> (mean active tension [kPa]), lambda_<X> [-], sigma_<X> (fibre stress [kPa]),
  /// Ca_<X> (mean [Ca2+]_i of the segments [µM]), Ta_<X>_s<i> per segment when N > 1 (and lambda_<X>_s<i>
  /// in series), and last P_<X>, the mean raw permissivity of the segments [-].
  std::vector<std::string> output_names() const override;
  void outputs(double t, double V, const double* x, double* values) const override;

  std::size_t segments() const { return config_.activation_times.size(); }
  const Rdq20ChamberConfig& config() const { return config_; }
  /// Mean active tension [kPa] at volume V and state x (series: the mean of T_a,i at λ_i).
  double mean_active_tension(double V, const double* x) const;
  /// Series coupling: the segment stretches λ_i (segments() entries) and the common fibre stress σ
  /// [kPa] of the static equilibrium at volume V and fixed state x. `lambda` may hold a guess
  /// (guess_given). Shared coupling: λ_i = λ_f, σ = σ_pas + mean T_a. False if not solvable.
  bool segment_stretches(double V, const double* x, double* lambda, double& sigma, bool guess_given = false) const;
  /// Fibre stress [kPa] at volume V and state x.
  double fibre_stress(double V, const double* x) const;
  /// dx/dt of segment i alone (20 states at x_segment), as in rhs().
  void segment_rhs(std::size_t i, double t, double V, double dVdt, const double* x_segment, double* dxdt) const;
  /// [Ca2+]_i [µM] of segment i at time t.
  double segment_calcium(std::size_t i, double t) const;

 private:
  Rdq20ChamberConfig config_;
  cell::Rdq20Kinetics kinetics_;
};

/// RDQ20 state names ("x0000".."x1111" as x<a><b><c><B>, then mu0_P mu1_P mu0_N mu1_N).
std::string rdq20_state_name(std::size_t index);

}  // namespace heartemu::lumped
