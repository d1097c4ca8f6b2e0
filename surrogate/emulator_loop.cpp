#include "surrogate/emulator_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/small_lu.hpp"

namespace heartemu::surrogate {

namespace {

/// The moments of an implicit step eliminated at the new volume V, with what the pressure needs:
/// λ_f, dλ/dV and the derivatives of μ0, μ1 in V.
struct EliminatedMoments {
  double ve = 0.0, s = 1.0;     ///< effective cavity volume and dve/dV
  double lambda = 1.0, a = 0.0;  ///< λ_f and dλ/dV
  double mu0 = 0.0, dmu0 = 0.0, mu1 = 0.0, dmu1 = 0.0;
};

EliminatedMoments eliminated_moments(const ChamberWall& w, double V, double P, double g, double h_V, double h_mu0,
                                     double h_mu1) {
  const auto& geo = w.geometry;
  const auto& rdq = w.rdq20;
  EliminatedMoments m;
  // Effective cavity volume (one_fibre.hpp) and its first two derivatives in V.
  m.ve = lumped::safe_cavity_volume(V);
  const bool soft = V < lumped::kSoftCavityVolume;
  m.s = soft ? m.ve / lumped::kSoftCavityVolume : 1.0;            // dve/dV
  const double ds = soft ? m.s / lumped::kSoftCavityVolume : 0.0;  // d²ve/dV²
  m.lambda = lumped::fibre_stretch(V, geo);
  const double l2 = m.lambda * m.lambda;
  const double K = 1.0 / (geo.V_wall + 3.0 * geo.V_cav0);
  m.a = m.s * K / l2;                                              // dλ/dV
  const double da = K * (ds / l2 - 2.0 * m.s * m.a / (l2 * m.lambda));
  // Shortening velocity from the discrete volume rate of the step.
  const double Vdot = (V - h_V) / g;
  const double v = -m.a * Vdot;
  const double dv = -(da * Vdot + m.a / g);
  double r = rdq.r0, dr = 0.0;
  if (w.lengthening_detachment) {
    r += rdq.alpha * std::abs(v);
    dr = rdq.alpha * (v >= 0.0 ? dv : -dv);
  } else if (v > 0.0) {
    r += rdq.alpha * v;
    dr = rdq.alpha * dv;
  }
  const double D = 1.0 + g * r;
  m.mu0 = (g * P * rdq.mu0_fP + h_mu0) / D;
  m.dmu0 = -m.mu0 * g * dr / D;
  m.mu1 = (g * (P * rdq.mu1_fP - v * m.mu0) + h_mu1) / D;
  m.dmu1 = (-g * (dv * m.mu0 + v * m.dmu0) - m.mu1 * g * dr) / D;
  return m;
}

}  // namespace

ChamberPressureDerivative eliminated_chamber_pressure(const ChamberWall& w, double V, double P, double g, double h_V,
                                                      double h_mu0, double h_mu1) {
  const auto& geo = w.geometry;
  const auto& rdq = w.rdq20;
  const EliminatedMoments m = eliminated_moments(w, V, P, g, h_V, h_mu0, h_mu1);
  const double SL = rdq.SL0 * m.lambda;
  const double f = cell::rdq20_single_overlap(SL, rdq);
  const double df = cell::rdq20_single_overlap_derivative(SL, rdq) * rdq.SL0 * m.a;
  const double Ta = rdq.a_XB * m.mu1 * f;
  const double dTa = rdq.a_XB * (m.dmu1 * f + m.mu1 * df);
  const double sigma = lumped::passive_fibre_stress(m.lambda, w.passive) + Ta;
  const double dsigma = lumped::passive_fibre_stress_derivative(m.lambda, w.passive) * m.a + dTa;
  const double G = std::log1p(geo.V_wall / m.ve) / 3.0;
  const double dG = -geo.V_wall * m.s / (3.0 * m.ve * (m.ve + geo.V_wall));
  ChamberPressureDerivative out;
  out.p = lumped::kMmHgPerKPa * sigma * G;
  out.dpdV = lumped::kMmHgPerKPa * (dsigma * G + sigma * dG);
  out.mu0 = m.mu0;
  out.mu1 = m.mu1;
  return out;
}

std::string EmulatorLoopStepper::unsupported_reason(const circulation::NetworkDescription& description,
                                                    const std::vector<std::string>& emulated_chambers) {
  for (const auto& node : description.nodes) {
    if (node.kind == circulation::NodeKind::interface) return "node " + node.name + " is a 3D interface";
    if (node.kind == circulation::NodeKind::chamber &&
        std::find(emulated_chambers.begin(), emulated_chambers.end(), node.name) == emulated_chambers.end()) {
      return "chamber " + node.name + " is not emulated";
    }
  }
  for (const auto& b : description.branches) {
    if (b.kind == circulation::BranchKind::prescribed) return "branch " + b.name + " is prescribed";
  }
  return "";
}

EmulatorLoopStepper::EmulatorLoopStepper(const circulation::Network& network,
                                         const circulation::CirculationParameters& p,
                                         const std::vector<std::string>& chambers,
                                         const std::vector<ChamberWall>& walls)
    : valve_law_(p.valve_law == "ideal" ? circulation::ValveLaw::ideal : circulation::ValveLaw::smooth) {
  const auto& d = network.description();
  const std::string why = unsupported_reason(d, chambers);
  if (!why.empty()) throw std::invalid_argument("EmulatorLoopStepper: " + why);
  // The circulation unknowns x (index into y for each): node states in node order, then inertial flows.
  auto unknown = [&](const std::string& state) {
    const int i = network.state_index(state);
    if (i < 0) throw std::logic_error("EmulatorLoopStepper: no state " + state);
    unknowns_.push_back(i);
    return static_cast<int>(unknowns_.size()) - 1;
  };
  nodes_.resize(d.nodes.size());
  slot_.assign(chambers.size(), -1);
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    Node& n = nodes_[i];
    n.kind = d.nodes[i].kind;
    if (n.kind == circulation::NodeKind::chamber) {
      const auto it = std::find(chambers.begin(), chambers.end(), d.nodes[i].name);
      Chamber c;
      c.wall = walls[static_cast<std::size_t>(it - chambers.begin())];
      n.state = unknown("V_" + d.nodes[i].name);
      c.V = unknowns_.back();  // index into y
      c.mu0 = network.state_index(d.nodes[i].name + ".mu0");
      c.mu1 = network.state_index(d.nodes[i].name + ".mu1");
      if (c.mu0 < 0 || c.mu1 < 0) throw std::logic_error("EmulatorLoopStepper: chamber " + d.nodes[i].name + " has no moments");
      n.chamber = static_cast<int>(chambers_.size());
      slot_[static_cast<std::size_t>(it - chambers.begin())] = n.chamber;
      chambers_.push_back(c);
    } else {
      n.state = unknown("p_" + d.nodes[i].name);
      n.C = p.nodes[i].C;
      n.R_upstream = p.nodes[i].R_upstream;
    }
  }
  for (std::size_t b = 0; b < d.branches.size(); ++b) {
    Branch br;
    br.kind = d.branches[b].kind;
    br.from = network.node_index(d.branches[b].from);
    br.to = network.node_index(d.branches[b].to);
    br.R = p.branches[b].R;
    br.L = p.branches[b].L;
    br.R_series = nodes_[br.to].kind == circulation::NodeKind::compliance ? nodes_[br.to].R_upstream : 0.0;
    br.valve = circulation::ValveLogResistances(p.branches[b].valve);
    if (br.L > 0.0) br.state = unknown("Q_" + d.branches[b].name);
    branches_.push_back(br);
  }
  for (std::size_t c = 0; c < chambers.size(); ++c) {
    if (slot_[c] < 0) throw std::invalid_argument("EmulatorLoopStepper: chamber " + chambers[c] + " is not in the network");
  }
  const std::size_t n = unknowns_.size();
  x_.resize(n);
  F_.resize(n);
  J_.resize(n * n);
  pivots_.resize(n);
  pressure_.resize(nodes_.size());
  dpdx_.resize(nodes_.size());
}

void EmulatorLoopStepper::residual_and_jacobian(const double* x, double g, const double* h_full, bool with_jacobian) {
  const std::size_t n = unknowns_.size();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& node = nodes_[i];
    if (node.chamber >= 0) {
      const Chamber& c = chambers_[node.chamber];
      const ChamberPressureDerivative pc =
          eliminated_chamber_pressure(c.wall, x[node.state], c.P, g, h_full[unknowns_[node.state]], h_full[c.mu0], h_full[c.mu1]);
      pressure_[i] = pc.p;
      dpdx_[i] = pc.dpdV;
    } else {
      pressure_[i] = x[node.state];
      dpdx_[i] = 1.0;
    }
  }
  // f into F_, ∂f/∂x into J_.
  std::fill(F_.begin(), F_.end(), 0.0);
  if (with_jacobian) std::fill(J_.begin(), J_.end(), 0.0);
  for (const Branch& br : branches_) {
    const double dp = pressure_[br.from] - pressure_[br.to];
    double Rt = br.R + br.R_series, dR = 0.0;
    if (br.kind == circulation::BranchKind::valve) {
      double Rv;
      circulation::valve_resistance_and_slope(br.valve, valve_law_, dp, Rv, dR);
      Rt = Rv + br.R_series;
    }
    const int sf = nodes_[br.from].state, st = nodes_[br.to].state;
    double Q, dQ_ddp = 0.0;
    if (br.state >= 0) {
      Q = x[br.state];
      F_[br.state] = (dp - Rt * Q) / br.L;
      if (with_jacobian) {
        const double k = (1.0 - dR * Q) / br.L;  // ∂f_Q/∂dp
        J_[br.state * n + sf] += k * dpdx_[br.from];
        J_[br.state * n + st] -= k * dpdx_[br.to];
        J_[br.state * n + br.state] -= Rt / br.L;
      }
    } else {
      Q = dp / Rt;
      dQ_ddp = 1.0 / Rt - dp * dR / (Rt * Rt);
    }
    // Outflow of `from`, inflow of `to` (compliances divide by C).
    const double w_from = nodes_[br.from].chamber >= 0 ? 1.0 : 1.0 / nodes_[br.from].C;
    const double w_to = nodes_[br.to].chamber >= 0 ? 1.0 : 1.0 / nodes_[br.to].C;
    F_[sf] -= w_from * Q;
    F_[st] += w_to * Q;
    if (!with_jacobian) continue;
    if (br.state >= 0) {
      J_[sf * n + br.state] -= w_from;
      J_[st * n + br.state] += w_to;
    } else {
      const double a = dQ_ddp * dpdx_[br.from], b = -dQ_ddp * dpdx_[br.to];
      J_[sf * n + sf] -= w_from * a;
      J_[sf * n + st] -= w_from * b;
      J_[st * n + sf] += w_to * a;
      J_[st * n + st] += w_to * b;
    }
  }
  for (std::size_t i = 0; i < n; ++i) F_[i] = x[i] - h_full[unknowns_[i]] - g * F_[i];
  if (!with_jacobian) return;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) J_[i * n + j] = (i == j ? 1.0 : 0.0) - g * J_[i * n + j];
  }
}

bool EmulatorLoopStepper::step(double dt, std::vector<double>& y) {
  const std::size_t n = unknowns_.size();
  const bool bdf2 = has_previous_ && previous_dt_ == dt;
  const double g = (bdf2 ? 2.0 / 3.0 : 1.0) * dt;
  history_.resize(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) history_[i] = bdf2 ? (4.0 * y[i] - previous_[i]) / 3.0 : y[i];
  // Predictor: quadratic extrapolation 3yₙ − 3yₙ₋₁ + yₙ₋₂ after two steps of this dt, else linear.
  const bool quadratic = bdf2 && has_older_;
  for (std::size_t k = 0; k < n; ++k) {
    const int i = unknowns_[k];
    x_[k] = quadratic ? 3.0 * (y[i] - previous_[i]) + older_[i] : bdf2 ? 2.0 * y[i] - previous_[i] : y[i];
  }
  // Full Newton (the exact Jacobian is cheap; keeping a factorised one across steps, as FixedStepper
  // does, was measured slower: 3.9 iterations per step instead of 2.4, 3.45 vs 2.79 ms per beat).
  // Stop when the update, or its estimated remainder ρ/(1 − ρ)·|δ| (ρ the contraction rate of the
  // last two updates, the bound CVODE uses), is below the tolerance.
  // The Jacobian is factorised at the predictor and again only when an iteration contracts by less
  // than 1/4 (within a step it changes by O(|δ|), so the reused factors keep the convergence
  // near-quadratic: one LU per step instead of two).
  bool converged = false;
  double previous_update = 0.0, rate = 1.0;
  for (int iteration = 0; iteration < 12 && !converged; ++iteration) {
    const bool refresh = iteration == 0 || (iteration >= 2 && rate > 0.25);
    residual_and_jacobian(x_.data(), g, history_.data(), refresh);
    ++newton_iterations_;
    if (refresh && !small_lu_factor(J_.data(), pivots_.data(), n)) break;
    for (double& f : F_) f = -f;
    small_lu_solve(J_.data(), pivots_.data(), F_.data(), n);
    const double update = apply_newton_update(x_.data(), F_.data(), n);
    if (!std::isfinite(update)) break;
    rate = iteration > 0 ? update / previous_update : 1.0;
    converged = update < tolerance_ || (rate < 0.25 && rate / (1.0 - rate) * update < tolerance_);
    previous_update = update;
  }
  if (!converged) {
    ++failed_steps_;
    return false;
  }
  shift_history(y, dt);
  for (std::size_t k = 0; k < n; ++k) y[unknowns_[k]] = x_[k];
  for (Chamber& c : chambers_) {  // the moments at the new volumes (no pressure needed)
    const EliminatedMoments m = eliminated_moments(c.wall, y[c.V], c.P, g, history_[c.V], history_[c.mu0], history_[c.mu1]);
    y[c.mu0] = m.mu0;
    y[c.mu1] = m.mu1;
    c.lambda = m.lambda;
  }
  return true;
}

void EmulatorLoopStepper::shift_history(const std::vector<double>& y_before, double dt) {
  has_older_ = has_previous_ && previous_dt_ == dt;
  if (has_older_) older_.swap(previous_);
  previous_ = y_before;
  previous_dt_ = dt;
  has_previous_ = true;
}

void EmulatorLoopStepper::accept_external_step(const std::vector<double>& y_before, double dt) { shift_history(y_before, dt); }

}  // namespace heartemu::surrogate
