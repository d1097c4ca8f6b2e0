#include "surrogate/emulator_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/small_lu.hpp"
#include "surrogate/eliminated_chambers.hpp"
#include "surrogate/lane_lu.hpp"

namespace heartemu::surrogate {

ChamberPressureDerivative eliminated_chamber_pressure(const ChamberWall& w, double V, double P, double g, double h_V,
                                                      double h_mu0, double h_mu1) {
  const EliminatedChamberBlock block({w});
  ChamberPressureDerivative out;
  double lambda = 0.0;
  evaluate_eliminated_chambers(block, {&V, &P, &h_V, &h_mu0, &h_mu1, &g, &out.p, &out.dpdV, &out.mu0, &out.mu1, &lambda});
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
  std::vector<ChamberWall> ordered_walls;
  slot_.assign(chambers.size(), -1);
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    Node& n = nodes_[i];
    n.kind = d.nodes[i].kind;
    if (n.kind == circulation::NodeKind::chamber) {
      const auto it = std::find(chambers.begin(), chambers.end(), d.nodes[i].name);
      Chamber c;
      ordered_walls.push_back(walls[static_cast<std::size_t>(it - chambers.begin())]);
      n.state = unknown("V_" + d.nodes[i].name);
      c.V = unknowns_.back();  // index into y
      c.state = n.state;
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
    if (br.kind == circulation::BranchKind::valve) {
      br.valve_slot = static_cast<int>(valve_branches_.size());
      valve_branches_.push_back(static_cast<int>(b));
      valve_log_min_.push_back(br.valve.log_min);
      valve_log_max_.push_back(br.valve.log_max);
    }
    branches_.push_back(br);
  }
  for (std::size_t c = 0; c < chambers.size(); ++c) {
    if (slot_[c] < 0) throw std::invalid_argument("EmulatorLoopStepper: chamber " + chambers[c] + " is not in the network");
  }
  block_ = EliminatedChamberBlock(ordered_walls);
  const std::size_t nc = chambers_.size(), nv = valve_branches_.size();
  for (auto* a : {&chamber_P_, &chamber_V_, &chamber_g_, &chamber_hV_, &chamber_hmu0_, &chamber_hmu1_, &chamber_p_, &chamber_dpdV_,
                  &chamber_mu0_, &chamber_mu1_, &chamber_lambda_}) {
    a->assign(nc, 0.0);
  }
  stretch_.assign(nc, 1.0);
  for (auto* a : {&valve_dp_, &valve_R_, &valve_dR_}) a->assign(nv, 0.0);
  const std::size_t n = unknowns_.size();
  x_.resize(n);
  F_.resize(n);
  J_.resize(n * n);
  pressure_.resize(nodes_.size());
  dpdx_.resize(nodes_.size());
  lu_ = LuPattern(static_cast<int>(n), jacobian_pattern());
}

std::vector<char> EmulatorLoopStepper::jacobian_pattern() const {
  const std::size_t n = unknowns_.size();
  std::vector<char> nz(n * n, 0);
  auto mark = [&](int i, int j) { nz[static_cast<std::size_t>(i) * n + j] = 1; };
  for (std::size_t i = 0; i < n; ++i) mark(static_cast<int>(i), static_cast<int>(i));
  for (const Branch& br : branches_) {
    const int sf = nodes_[br.from].state, st = nodes_[br.to].state;
    if (br.state >= 0) {
      for (int j : {sf, st, br.state}) mark(br.state, j);
      mark(sf, br.state);
      mark(st, br.state);
    } else {
      for (int i : {sf, st}) {
        for (int j : {sf, st}) mark(i, j);
      }
    }
  }
  return nz;
}

void EmulatorLoopStepper::evaluate_chambers(const double* x, double g, bool pressure) {
  for (std::size_t c = 0; c < chambers_.size(); ++c) {
    chamber_V_[c] = x[chambers_[c].state];
    chamber_g_[c] = g;
  }
  evaluate_eliminated_chambers(block_,
                               {chamber_V_.data(), chamber_P_.data(), chamber_hV_.data(), chamber_hmu0_.data(),
                                chamber_hmu1_.data(), chamber_g_.data(), chamber_p_.data(), chamber_dpdV_.data(), chamber_mu0_.data(),
                                chamber_mu1_.data(), chamber_lambda_.data()},
                               pressure);
}

void EmulatorLoopStepper::residual_and_jacobian(const double* x, double g, const double* h_full, bool with_jacobian) {
  const std::size_t n = unknowns_.size();
  evaluate_chambers(x, g);
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& node = nodes_[i];
    pressure_[i] = node.chamber >= 0 ? chamber_p_[node.chamber] : x[node.state];
    dpdx_[i] = node.chamber >= 0 ? chamber_dpdV_[node.chamber] : 1.0;
  }
  // The valves' resistances, all at once.
  for (std::size_t k = 0; k < valve_branches_.size(); ++k) {
    const Branch& br = branches_[valve_branches_[k]];
    valve_dp_[k] = pressure_[br.from] - pressure_[br.to];
  }
  if (valve_law_ == circulation::ValveLaw::smooth) {
    smooth_valve_resistances(static_cast<int>(valve_dp_.size()), valve_log_min_.data(), valve_log_max_.data(),
                             valve_dp_.data(), valve_R_.data(), valve_dR_.data());
  } else {
    for (std::size_t k = 0; k < valve_branches_.size(); ++k) {
      circulation::valve_resistance_and_slope(branches_[valve_branches_[k]].valve, valve_law_, valve_dp_[k], valve_R_[k],
                                              valve_dR_[k]);
    }
  }
  // f into F_, ∂f/∂x into J_.
  std::fill(F_.begin(), F_.end(), 0.0);
  if (with_jacobian) {  // (entries outside the pattern of the factors stay 0)
    for (int e : lu_.entries) J_[e] = 0.0;
  }
  for (const Branch& br : branches_) {
    const double dp = pressure_[br.from] - pressure_[br.to];
    double Rt = br.R + br.R_series, dR = 0.0;
    if (br.valve_slot >= 0) {
      Rt = valve_R_[br.valve_slot] + br.R_series;
      dR = valve_dR_[br.valve_slot];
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
  for (std::size_t k = 0; k < lu_.entries.size(); ++k) J_[lu_.entries[k]] = lu_.entry_on_diagonal[k] - g * J_[lu_.entries[k]];
}

bool EmulatorLoopStepper::step(double dt, std::vector<double>& y) {
  const std::size_t n = unknowns_.size();
  const bool bdf2 = has_previous_ && previous_dt_ == dt;
  const double g = (bdf2 ? 2.0 / 3.0 : 1.0) * dt;
  history_.resize(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) history_[i] = bdf2 ? (4.0 * y[i] - previous_[i]) * (1.0 / 3.0) : y[i];
  for (std::size_t c = 0; c < chambers_.size(); ++c) {
    chamber_hV_[c] = history_[chambers_[c].V];
    chamber_hmu0_[c] = history_[chambers_[c].mu0];
    chamber_hmu1_[c] = history_[chambers_[c].mu1];
  }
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
    if (refresh) {
      bool good = true;
      lanes_lu_factor<1>(J_.data(), static_cast<int>(n), lu_, &good);
      if (!good) break;
    }
    for (double& f : F_) f = -f;
    lanes_lu_solve<1>(J_.data(), static_cast<int>(n), lu_, F_.data());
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
  evaluate_chambers(x_.data(), g, false);  // the moments at the new volumes
  for (std::size_t c = 0; c < chambers_.size(); ++c) {
    y[chambers_[c].mu0] = chamber_mu0_[c];
    y[chambers_[c].mu1] = chamber_mu1_[c];
    stretch_[c] = chamber_lambda_[c];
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
