#include "surrogate/emulator_loop_batch.hpp"

#include <algorithm>
#include <cmath>

#include "surrogate/lane_lu.hpp"
#include "surrogate/simd_clones.hpp"

// One clone per vector width (HEARTEMU_CLONES_WIDE, simd_clones.hpp): every loop over lanes is one
// AVX-512 vector (two AVX2 ones); the helpers are inlined into each clone.

namespace heartemu::surrogate {
namespace {

constexpr int L = EmulatorLoopBatch::kLanes;

}  // namespace

EmulatorLoopBatch::EmulatorLoopBatch(const EmulatorLoopStepper& prototype) : prototype_(prototype) {
  const auto& P = prototype_;
  n_ = static_cast<int>(P.unknowns_.size());
  const std::size_t nc = P.chambers_.size(), nv = P.valve_branches_.size();
  walls_.resize(static_cast<int>(nc) * L);
  inverse_C_.assign(P.nodes_.size() * L, 1.0);
  for (auto* a : {&R_, &R_series_, &inverse_L_}) a->assign(P.branches_.size() * L, 0.0);
  for (auto* a : {&valve_log_min_, &valve_log_max_, &valve_dp_, &valve_R_, &valve_dR_}) a->assign(nv * L, 0.0);
  valves_.assign(nv * L, circulation::ValveLogResistances(circulation::ValveParameters{}));
  g_.assign(L, 0.0);
  for (auto* a : {&chamber_g_, &chamber_V_, &chamber_P_, &chamber_hV_, &chamber_hmu0_, &chamber_hmu1_, &chamber_p_,
                  &chamber_dpdV_, &chamber_mu0_, &chamber_mu1_, &chamber_lambda_}) {
    a->assign(nc * L, 0.0);
  }
  for (auto* a : {&history_, &x_, &F_}) a->assign(static_cast<std::size_t>(n_) * L, 0.0);
  J_.assign(static_cast<std::size_t>(n_) * n_ * L, 0.0);
  pressure_.assign(P.nodes_.size() * L, 0.0);
  dpdx_.assign(P.nodes_.size() * L, 0.0);
  for (int l = 0; l < L; ++l) load(l, prototype);
  lu_ = LuPattern(n_, P.jacobian_pattern());
}

bool EmulatorLoopBatch::compatible(const EmulatorLoopStepper& s) const {
  const auto& P = prototype_;
  if (s.unknowns_ != P.unknowns_ || s.valve_branches_ != P.valve_branches_ || s.valve_law_ != P.valve_law_ ||
      s.tolerance_ != P.tolerance_ || s.nodes_.size() != P.nodes_.size() || s.branches_.size() != P.branches_.size() ||
      s.chambers_.size() != P.chambers_.size() || s.slot_ != P.slot_) {
    return false;
  }
  for (std::size_t i = 0; i < P.nodes_.size(); ++i) {
    const auto &a = s.nodes_[i], &b = P.nodes_[i];
    if (a.kind != b.kind || a.state != b.state || a.chamber != b.chamber) return false;
  }
  for (std::size_t i = 0; i < P.branches_.size(); ++i) {
    const auto &a = s.branches_[i], &b = P.branches_[i];
    if (a.kind != b.kind || a.from != b.from || a.to != b.to || a.state != b.state || a.valve_slot != b.valve_slot) return false;
  }
  for (std::size_t c = 0; c < P.chambers_.size(); ++c) {
    const auto &a = s.chambers_[c], &b = P.chambers_[c];
    if (a.V != b.V || a.mu0 != b.mu0 || a.mu1 != b.mu1 || a.state != b.state) return false;
  }
  return true;
}

void EmulatorLoopBatch::load(int lane, const EmulatorLoopStepper& s) {
  for (std::size_t i = 0; i < s.nodes_.size(); ++i) {
    const auto& node = s.nodes_[i];
    inverse_C_[i * L + lane] = node.chamber >= 0 ? 1.0 : 1.0 / node.C;
  }
  for (std::size_t b = 0; b < s.branches_.size(); ++b) {
    const auto& br = s.branches_[b];
    R_[b * L + lane] = br.R;
    R_series_[b * L + lane] = br.R_series;
    inverse_L_[b * L + lane] = br.L > 0.0 ? 1.0 / br.L : 0.0;
    if (br.valve_slot >= 0) {
      const std::size_t v = static_cast<std::size_t>(br.valve_slot) * L + lane;
      valve_log_min_[v] = br.valve.log_min;
      valve_log_max_[v] = br.valve.log_max;
      valves_[v] = br.valve;
    }
  }
  const std::size_t nc = s.chambers_.size();
  // The walls of chambers_[c]: the scalar block holds them in the same order.
  for (std::size_t c = 0; c < nc; ++c) walls_.copy_entry(static_cast<int>(c) * L + lane, s.block_, static_cast<int>(c));
}

HEARTEMU_INLINE void EmulatorLoopBatch::evaluate_chambers(bool pressure) {
  const auto& chambers = prototype_.chambers_;
  for (std::size_t c = 0; c < chambers.size(); ++c) {
    const double* x = &x_[static_cast<std::size_t>(chambers[c].state) * L];
#pragma omp simd
    for (int l = 0; l < L; ++l) chamber_V_[c * L + l] = x[l];
  }
  evaluate_eliminated_chambers_wide(walls_, {chamber_V_.data(), chamber_P_.data(), chamber_hV_.data(),
                                             chamber_hmu0_.data(),
                                        chamber_hmu1_.data(), chamber_g_.data(), chamber_p_.data(), chamber_dpdV_.data(),
                                        chamber_mu0_.data(), chamber_mu1_.data(), chamber_lambda_.data()},
                                   pressure);
}

HEARTEMU_INLINE void EmulatorLoopBatch::residual_and_jacobian(bool with_jacobian) {
  const auto& P = prototype_;
  const int n = n_;
  evaluate_chambers(true);
  for (std::size_t i = 0; i < P.nodes_.size(); ++i) {
    const auto& node = P.nodes_[i];
    double* p = &pressure_[i * L];
    double* d = &dpdx_[i * L];
    if (node.chamber >= 0) {
      const double* cp = &chamber_p_[static_cast<std::size_t>(node.chamber) * L];
      const double* cd = &chamber_dpdV_[static_cast<std::size_t>(node.chamber) * L];
#pragma omp simd
      for (int l = 0; l < L; ++l) p[l] = cp[l], d[l] = cd[l];
    } else {
      const double* x = &x_[static_cast<std::size_t>(node.state) * L];
#pragma omp simd
      for (int l = 0; l < L; ++l) p[l] = x[l], d[l] = 1.0;
    }
  }
  const std::size_t nv = P.valve_branches_.size();
  for (std::size_t v = 0; v < nv; ++v) {
    const auto& br = P.branches_[P.valve_branches_[v]];
    const double* pf = &pressure_[static_cast<std::size_t>(br.from) * L];
    const double* pt = &pressure_[static_cast<std::size_t>(br.to) * L];
#pragma omp simd
    for (int l = 0; l < L; ++l) valve_dp_[v * L + l] = pf[l] - pt[l];
  }
  if (P.valve_law_ == circulation::ValveLaw::smooth) {
    smooth_valve_resistances_wide(static_cast<int>(nv) * L, valve_log_min_.data(), valve_log_max_.data(), valve_dp_.data(),
                             valve_R_.data(), valve_dR_.data());
  } else {
    for (std::size_t e = 0; e < nv * L; ++e) {
      circulation::valve_resistance_and_slope(valves_[e], P.valve_law_, valve_dp_[e], valve_R_[e], valve_dR_[e]);
    }
  }
  std::fill(F_.begin(), F_.end(), 0.0);
  if (with_jacobian) {  // (entries outside the pattern of the factors stay 0)
    for (int e : lu_.entries) std::fill_n(&J_[static_cast<std::size_t>(e) * L], L, 0.0);
  }
  const double zeros[L] = {};
  auto J = [&](int row, int col) { return &J_[(static_cast<std::size_t>(row) * n + col) * L]; };
  for (std::size_t b = 0; b < P.branches_.size(); ++b) {
    const auto& br = P.branches_[b];
    const bool valve = br.valve_slot >= 0;
    const double* R = valve ? &valve_R_[static_cast<std::size_t>(br.valve_slot) * L] : &R_[b * L];
    const double* dR = valve ? &valve_dR_[static_cast<std::size_t>(br.valve_slot) * L] : zeros;
    const double* Rs = &R_series_[b * L];
    const double* pf = &pressure_[static_cast<std::size_t>(br.from) * L];
    const double* pt = &pressure_[static_cast<std::size_t>(br.to) * L];
    const double* df = &dpdx_[static_cast<std::size_t>(br.from) * L];
    const double* dt = &dpdx_[static_cast<std::size_t>(br.to) * L];
    const double* wf = &inverse_C_[static_cast<std::size_t>(br.from) * L];
    const double* wt = &inverse_C_[static_cast<std::size_t>(br.to) * L];
    const int sf = P.nodes_[br.from].state, st = P.nodes_[br.to].state;
    double* Ff = &F_[static_cast<std::size_t>(sf) * L];
    double* Ft = &F_[static_cast<std::size_t>(st) * L];
    if (br.state >= 0) {  // inertial: Q is a state
      const double* Q = &x_[static_cast<std::size_t>(br.state) * L];
      const double* iL = &inverse_L_[b * L];
      double* FQ = &F_[static_cast<std::size_t>(br.state) * L];
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double Rt = R[l] + Rs[l];
        FQ[l] = (pf[l] - pt[l] - Rt * Q[l]) * iL[l];
        Ff[l] -= wf[l] * Q[l];
        Ft[l] += wt[l] * Q[l];
      }
      if (!with_jacobian) continue;
      double *Jqf = J(br.state, sf), *Jqt = J(br.state, st), *Jqq = J(br.state, br.state);
      double *Jfq = J(sf, br.state), *Jtq = J(st, br.state);
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double Rt = R[l] + Rs[l];
        const double k = (1.0 - dR[l] * Q[l]) * iL[l];  // ∂f_Q/∂dp
        Jqf[l] += k * df[l];
        Jqt[l] -= k * dt[l];
        Jqq[l] -= Rt * iL[l];
        Jfq[l] -= wf[l];
        Jtq[l] += wt[l];
      }
    } else {
      double *Jff = with_jacobian ? J(sf, sf) : nullptr, *Jft = with_jacobian ? J(sf, st) : nullptr;
      double *Jtf = with_jacobian ? J(st, sf) : nullptr, *Jtt = with_jacobian ? J(st, st) : nullptr;
      if (!with_jacobian) {
#pragma omp simd
        for (int l = 0; l < L; ++l) {
          const double Q = (pf[l] - pt[l]) / (R[l] + Rs[l]);
          Ff[l] -= wf[l] * Q;
          Ft[l] += wt[l] * Q;
        }
        continue;
      }
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double Rt = R[l] + Rs[l];
        const double dp = pf[l] - pt[l];
        const double Q = dp / Rt;
        const double dQ_ddp = 1.0 / Rt - dp * dR[l] / (Rt * Rt);
        Ff[l] -= wf[l] * Q;
        Ft[l] += wt[l] * Q;
        const double a = dQ_ddp * df[l], c = -dQ_ddp * dt[l];
        Jff[l] -= wf[l] * a;
        Jft[l] -= wf[l] * c;
        Jtf[l] += wt[l] * a;
        Jtt[l] += wt[l] * c;
      }
    }
  }
  const double* g = g_.data();
  for (int k = 0; k < n; ++k) {
#pragma omp simd
    for (int l = 0; l < L; ++l) F_[k * L + l] = x_[k * L + l] - history_[k * L + l] - g[l] * F_[k * L + l];
  }
  if (!with_jacobian) return;
  for (std::size_t k = 0; k < lu_.entries.size(); ++k) {
    double* a = &J_[static_cast<std::size_t>(lu_.entries[k]) * L];
    const double diagonal = lu_.entry_on_diagonal[k];
#pragma omp simd
    for (int l = 0; l < L; ++l) a[l] = diagonal - g[l] * a[l];
  }
}

HEARTEMU_CLONES_WIDE void EmulatorLoopBatch::step(double dt, EmulatorLoopStepper* const* s, std::vector<double>* const* y,
                                                  const bool* active, bool* ok, double* lambda) {
  const auto& P = prototype_;
  const int n = n_;
  const std::size_t nc = P.chambers_.size();
  // Gather: g, the history terms and the predictor of every active lane (as EmulatorLoopStepper::step).
  for (int l = 0; l < L; ++l) {
    ok[l] = false;
    if (!active[l]) continue;
    const EmulatorLoopStepper& st = *s[l];
    const std::vector<double>& yl = *y[l];
    const bool bdf2 = st.has_previous_ && st.previous_dt_ == dt;
    const bool quadratic = bdf2 && st.has_older_;
    g_[l] = (bdf2 ? 2.0 / 3.0 : 1.0) * dt;
    auto history = [&](int i) { return bdf2 ? (4.0 * yl[i] - st.previous_[i]) * (1.0 / 3.0) : yl[i]; };
    for (int k = 0; k < n; ++k) {
      const int i = P.unknowns_[k];
      history_[k * L + l] = history(i);
      x_[k * L + l] = quadratic ? 3.0 * (yl[i] - st.previous_[i]) + st.older_[i] : bdf2 ? 2.0 * yl[i] - st.previous_[i] : yl[i];
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& ch = P.chambers_[c];
      chamber_hV_[c * L + l] = history(ch.V);
      chamber_hmu0_[c * L + l] = history(ch.mu0);
      chamber_hmu1_[c * L + l] = history(ch.mu1);
      chamber_P_[c * L + l] = st.chamber_P_[c];
      chamber_g_[c * L + l] = g_[l];
    }
  }
  // Newton, all lanes together (see the header for what differs from the scalar stepper).
  bool running[L], good[L];
  double previous_update[L], rate[L], update[L];
  for (int l = 0; l < L; ++l) running[l] = active[l], previous_update[l] = 0.0, rate[l] = 1.0;
  const double tolerance = P.tolerance_;
  for (int iteration = 0; iteration < 12; ++iteration) {
    bool any = false, slow = false;
    for (int l = 0; l < L; ++l) any = any || running[l], slow = slow || (running[l] && rate[l] > 0.25);
    if (!any) break;
    const bool refresh = iteration == 0 || (iteration >= 2 && slow);
    residual_and_jacobian(refresh);
    for (int l = 0; l < L; ++l) {
      if (running[l]) ++s[l]->newton_iterations_;
    }
    if (refresh) {
      for (int l = 0; l < L; ++l) good[l] = true;
      lanes_lu_factor<L>(J_.data(), n, lu_, good);
      for (int l = 0; l < L; ++l) running[l] = running[l] && good[l];
    }
    for (int k = 0; k < n * L; ++k) F_[k] = -F_[k];
    lanes_lu_solve<L>(J_.data(), n, lu_, F_.data());
    double moving[L], not_finite[L];  // (as doubles: the lane loops vectorize)
#pragma omp simd
    for (int l = 0; l < L; ++l) update[l] = 0.0, not_finite[l] = 0.0, moving[l] = running[l] ? 1.0 : 0.0;
    for (int k = 0; k < n; ++k) {
      double* x = &x_[k * L];
      const double* d = &F_[k * L];
#pragma omp simd
      for (int l = 0; l < L; ++l) {
        const double xn = x[l] + d[l];
        update[l] = max_of(update[l], magnitude(d[l]) / max_of(magnitude(xn), 1.0));
        not_finite[l] = xn - xn == 0.0 ? not_finite[l] : 1.0;
        x[l] = moving[l] != 0.0 ? xn : x[l];
      }
    }
    for (int l = 0; l < L; ++l) {
      if (!running[l]) continue;
      if (not_finite[l] != 0.0 || !std::isfinite(update[l])) {
        running[l] = false;  // failed
        continue;
      }
      rate[l] = iteration > 0 ? update[l] / previous_update[l] : 1.0;
      if (update[l] < tolerance || (rate[l] < 0.25 && rate[l] / (1.0 - rate[l]) * update[l] < tolerance)) {
        ok[l] = true;
        running[l] = false;
      }
      previous_update[l] = update[l];
    }
  }
  for (int l = 0; l < L; ++l) {
    if (active[l] && !ok[l]) ++s[l]->failed_steps_;
  }
  // Scatter: the new circulation states and the moments at the new volumes.
  evaluate_chambers(false);
  for (int l = 0; l < L; ++l) {
    if (!ok[l]) continue;
    std::vector<double>& yl = *y[l];
    for (int k = 0; k < n; ++k) yl[P.unknowns_[k]] = x_[k * L + l];
    for (std::size_t c = 0; c < nc; ++c) {
      yl[P.chambers_[c].mu0] = chamber_mu0_[c * L + l];
      yl[P.chambers_[c].mu1] = chamber_mu1_[c * L + l];
    }
    for (std::size_t c = 0; c < nc; ++c) lambda[l * nc + c] = chamber_lambda_[static_cast<std::size_t>(P.slot_[c]) * L + l];
  }
}

}  // namespace heartemu::surrogate
