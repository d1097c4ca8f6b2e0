#include "fom/lumped/partitioned_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/errors.hpp"
#include "core/text_format.hpp"
#include "fom/lumped/crossbridge_bdf.hpp"
#include "fom/lumped/ru_implicit.hpp"
#include "fom/lumped/series_segments.hpp"
#include "core/small_lu.hpp"

namespace heartemu::lumped {

namespace {
using cell::kRdq20NumRuStates;
using cell::kRdq20NumStates;
namespace ix = cell::rdq20_index;

using SegmentContext = CrossbridgeStepInput;
}  // namespace

struct PartitionedScheme::Chamber {
  const Rdq20Chamber* model = nullptr;
  int V_index = -1;   ///< state index of V (same in both networks)
  int offset = -1;    ///< first RDQ20 state in the full state
  std::vector<RuImplicit> ru;  ///< one per segment
  // Step context.
  double h = 1e-3, a0 = 1.0, lambda_history = 0.0;  ///< λ̇ = (a0 λ − lambda_history)/h
  std::vector<SegmentContext> segments;
  double SL_rate = 0.0;  ///< dSL/dt of the last step [µm/s] (extrapolation of SL for the RU)
  // Segments in series (model->config().series): per-segment stretches.
  bool series = false;
  std::vector<double> seg_lambda_n, seg_lambda_prev;  ///< λ_i at y_n and y_n−1 (valid if seg_valid)
  bool seg_valid = false;
  std::vector<double> seg_history;  ///< b1 λ_i,n + b2 λ_i,n−1: v_i = −(a0 λ_i − seg_history_i)/h
  std::vector<double> seg_SL_rate;  ///< dSL_i/dt of the last step [µm/s]
  mutable std::vector<double> seg_guess;  ///< warm start of the series solve (last solution)
  mutable double sigma_guess = 0.0;

  explicit Chamber(const Rdq20Chamber* m)
      : model(m), ru(m->segments(), RuImplicit(cell::make_rdq20_kinetics(m->config().rdq20))),
        segments(m->segments()), series(m->config().series && m->segments() > 1),
        seg_lambda_n(m->segments(), 1.0), seg_lambda_prev(m->segments(), 1.0), seg_history(m->segments(), 0.0),
        seg_SL_rate(m->segments(), 0.0), seg_guess(m->segments(), 1.0) {}

  const cell::Rdq20Parameters& p() const { return model->config().rdq20; }

  /// Fibre stretch rate and velocity v = −λ̇ at volume V.
  double velocity(double lambda) const { return -(a0 * lambda - lambda_history) / h; }

  /// Mean active tension [kPa] at volume V (the XB moments solved implicitly); writes the moments
  /// of every segment to `mu_out` (4 per segment) when given. Shared coupling only.
  double mean_tension(double V, double* mu_out = nullptr) const {
    const double lambda = fibre_stretch(V, model->config().geometry);
    const double v = velocity(lambda);
    double mu1 = 0.0, mu[4];
    for (std::size_t i = 0; i < segments.size(); ++i) {
      solve_crossbridges(segments[i], v, h, a0, p(), mu);
      mu1 += mu[1] + mu[3];
      if (mu_out) std::copy(mu, mu + 4, mu_out + 4 * i);
    }
    mu1 /= static_cast<double>(segments.size());
    return p().a_XB * mu1 * cell::rdq20_single_overlap(p().SL0 * lambda, p());
  }

  /// Series coupling: σ_i(λ) of segment i with its XB moments solved implicitly at
  /// v_i = −(a0 λ − seg_history_i)/h, and the analytic slope dσ_i/dλ.
  void segment_law(std::size_t i, double l, double& f, double& df) const {
    const auto& c = model->config();
    const double v = -(a0 * l - seg_history[i]) / h;
    double mu[4], dmu[4];
    solve_crossbridges_with_slope(segments[i], v, h, a0, p(), mu, dmu);
    const double m1 = mu[1] + mu[3], dm1 = -(a0 / h) * (dmu[1] + dmu[3]);
    const double SL = p().SL0 * l;
    const double fso = cell::rdq20_single_overlap(SL, p());
    f = passive_fibre_stress(l, c.passive) + p().a_XB * m1 * fso;
    df = passive_fibre_stress_derivative(l, c.passive) +
         p().a_XB * (dm1 * fso + m1 * p().SL0 * cell::rdq20_single_overlap_derivative(SL, p()));
  }

  /// Series coupling: solves the equilibrium at volume V (λ_i in seg_guess); σ or NaN.
  double series_stress(double V) const {
    const double lambda_f = fibre_stretch(V, model->config().geometry);
    const auto law = [this](std::size_t i, double l, double& f, double& df) { segment_law(i, l, f, df); };
    double sigma = sigma_guess;
    if (!solve_series_segments(law, segments.size(), lambda_f, seg_guess.data(), sigma)) {
      for (std::size_t i = 0; i < segments.size(); ++i) seg_guess[i] = lambda_f;  // reset the warm start
      return std::numeric_limits<double>::quiet_NaN();
    }
    sigma_guess = sigma;
    return sigma;
  }

  double pressure(double V) const {
    const auto& c = model->config();
    if (series) return kMmHgPerKPa * cavity_pressure(series_stress(V), V, c.geometry);
    const double lambda = fibre_stretch(V, c.geometry);
    const double sigma = passive_fibre_stress(lambda, c.passive) + mean_tension(V);
    return kMmHgPerKPa * cavity_pressure(sigma, V, c.geometry);
  }
};

namespace {
/// A stateless chamber whose pressure is that of the step context (the implicit XB solve).
class ImplicitChamber final : public circulation::ChamberModel {
 public:
  explicit ImplicitChamber(const PartitionedScheme::Chamber* c) : c_(c) {}
  std::vector<std::string> state_names() const override { return {}; }
  void initial_state(double*) const override {}
  double pressure(double, double V, const double*) const override;
  void rhs(double, double, double, const double*, double*) const override {}

 private:
  const PartitionedScheme::Chamber* c_;
};
}  // namespace

double ImplicitChamber::pressure(double, double V, const double*) const { return c_->pressure(V); }

PartitionedScheme::PartitionedScheme(const circulation::Network& full,
                                     const std::map<std::string, std::shared_ptr<const Rdq20Chamber>>& chambers,
                                     const NetworkFactory& make_network, PartitionedOptions options)
    : full_(full), options_(options) {
  std::map<std::string, std::shared_ptr<const circulation::ChamberModel>> adapters;
  for (const auto& [name, model] : chambers) {
    auto c = std::make_unique<Chamber>(model.get());
    c->V_index = full.state_index("V_" + name);
    c->offset = full.state_index(name + ".s0." + rdq20_state_name(0));
    if (c->V_index < 0 || c->offset < 0) throw std::invalid_argument("PartitionedScheme: chamber " + name + " not in the network");
    adapters[name] = std::make_shared<ImplicitChamber>(c.get());
    chambers_.push_back(std::move(c));
  }
  circulation_ = std::make_unique<circulation::Network>(make_network(adapters));
  n_c_ = circulation_->n_states();
  for (std::size_t i = 0; i < n_c_; ++i) {
    if (circulation_->state_names()[i] != full.state_names()[i]) {
      throw std::invalid_argument("PartitionedScheme: circulation state layouts differ at " + full.state_names()[i]);
    }
  }
  for (const auto& c : chambers_) {
    if (c->V_index >= static_cast<int>(n_c_)) throw std::invalid_argument("PartitionedScheme: volume not a circulation state");
  }
  z_.resize(n_c_);
  f_.resize(n_c_);
  fp_.resize(n_c_);
  zp_.resize(n_c_);
  history_c_.resize(n_c_);
  g_.resize(n_c_);
  g_try_.resize(n_c_);
  d_.resize(n_c_);
  matrix_.resize(n_c_ * n_c_);
  pivots_.resize(n_c_);
}

PartitionedScheme::~PartitionedScheme() = default;

PartitionedScheme::Statistics PartitionedScheme::statistics() const {
  Statistics s = stats_;
  for (const auto& c : chambers_) {
    for (const auto& r : c->ru) {
      s.ru_rhs_evaluations += r.rhs_evaluations();
      s.ru_jacobians += r.jacobians();
    }
  }
  return s;
}

void PartitionedScheme::refresh_matrix(double t_new, double h, double a0, const std::vector<double>& z) {
  const std::size_t n = n_c_;
  circulation_->rhs(t_new, z.data(), f_.data());
  zp_ = z;
  for (std::size_t j = 0; j < n; ++j) {
    const double d = 1e-7 * std::max(std::fabs(z[j]), 1.0);
    zp_[j] = z[j] + d;
    circulation_->rhs(t_new, zp_.data(), fp_.data());
    zp_[j] = z[j];
    for (std::size_t i = 0; i < n; ++i) matrix_[i * n + j] = (i == j ? a0 : 0.0) - h * (fp_[i] - f_[i]) / d;
  }
  matrix_valid_ = small_lu_factor(matrix_.data(), pivots_.data(), n);
  matrix_h_ = h;
  matrix_a0_ = a0;
  ++stats_.jacobians;
}

bool PartitionedScheme::try_step(double t, double h, std::vector<double>& y, int order) {
  const double a0 = order == 2 ? 1.5 : 1.0, b1 = order == 2 ? 2.0 : 1.0, b2 = order == 2 ? -0.5 : 0.0;
  const double t_new = t + h;
  y_new_ = y;
  // 1. Regulatory units, and the step context of the XB / circulation solve.
  for (auto& c : chambers_) {
    const auto& cfg = c->model->config();
    const auto& p = cfg.rdq20;
    c->h = h;
    c->a0 = a0;
    const double lambda_n = fibre_stretch(y[c->V_index], cfg.geometry);
    const double lambda_p = order == 2 ? fibre_stretch(y_prev_[c->V_index], cfg.geometry) : 0.0;
    c->lambda_history = b1 * lambda_n + b2 * lambda_p;
    if (c->series) {
      if (!c->seg_valid) {  // a fresh start: the segment stretches of the state (static equilibrium)
        double sigma = 0.0;
        if (!c->model->segment_stretches(y[c->V_index], y.data() + c->offset, c->seg_lambda_n.data(), sigma)) {
          return false;
        }
        c->seg_lambda_prev = c->seg_lambda_n;
        c->seg_valid = true;
        c->sigma_guess = sigma;
      }
      for (std::size_t i = 0; i < c->segments.size(); ++i) {
        c->seg_history[i] = b1 * c->seg_lambda_n[i] + (order == 2 ? b2 * c->seg_lambda_prev[i] : 0.0);
        c->seg_guess[i] = c->seg_lambda_n[i];
      }
    }
    // The RU see SL only through K_d(SL): SL at t_n+1 extrapolated with the last step's rate.
    const double SL_end = p.SL0 * lambda_n + h * c->SL_rate;
    const double kon_end = cell::rdq20_calcium_binding_rate(SL_end, p);
    const cell::Rdq20Kinetics& kin = c->ru.front().kinetics();
    for (std::size_t i = 0; i < c->segments.size(); ++i) {
      const double SL_i = c->series ? p.SL0 * c->seg_lambda_n[i] + h * c->seg_SL_rate[i] : SL_end;
      const double kon_i = c->series ? cell::rdq20_calcium_binding_rate(SL_i, p) : kon_end;
      double* x = y_new_.data() + c->offset + i * kRdq20NumStates;
      const double* xn = y.data() + c->offset + i * kRdq20NumStates;
      const double* xp = order == 2 ? y_prev_.data() + c->offset + i * kRdq20NumStates : xn;
      double history[kRdq20NumRuStates];
      for (std::size_t k = 0; k < kRdq20NumRuStates; ++k) {
        history[k] = b1 * xn[k] + b2 * xp[k];
        if (order == 2) x[k] = 2.0 * xn[k] - xp[k];  // initial guess: linear extrapolation
      }
      if (!c->ru[i].solve(x, history, h, a0, kon_i * c->model->segment_calcium(i, t_new))) return false;
      const cell::Rdq20RegulatoryRates rates = cell::rdq20_regulatory_rates(x, kin);
      SegmentContext& s = c->segments[i];
      s.lengthening_detachment = cfg.lengthening_detachment;
      s.P = rates.permissivity;
      s.k_PN = rates.k_PN;
      s.k_NP = rates.k_NP;
      for (std::size_t k = 0; k < 4; ++k) {
        s.history[k] = b1 * xn[kRdq20NumRuStates + k] + b2 * xp[kRdq20NumRuStates + k];
      }
    }
  }
  // 2. Circulation with the implicit XB pressures: Newton on a0 z − history − h f(t_new, z) = 0.
  for (std::size_t i = 0; i < n_c_; ++i) history_c_[i] = b1 * y[i] + (order == 2 ? b2 * y_prev_[i] : 0.0);
  // Newton with a backtracking line search on the scaled residual (the valve switches of the smooth
  // law are steep: an arctan over ~0.01 mmHg). Attempt 0 keeps the matrix of earlier steps
  // (modified Newton) and refreshes it when convergence is slow; attempt 1 starts from a fresh one.
  bool converged = false;
  std::vector<double>& g = g_;
  std::vector<double>& g_try = g_try_;
  std::vector<double>& d = d_;
  auto residual = [&](const std::vector<double>& z, std::vector<double>& out) {
    circulation_->rhs(t_new, z.data(), f_.data());
    ++stats_.newton_iterations;
    double norm = 0.0;
    for (std::size_t i = 0; i < n_c_; ++i) {
      out[i] = a0 * z[i] - history_c_[i] - h * f_[i];
      norm = std::max(norm, std::fabs(out[i]) / std::max(std::fabs(z[i]), 1.0));
    }
    return std::isfinite(norm) ? norm : HUGE_VAL;
  };
  for (int attempt = 0; attempt < 2 && !converged; ++attempt) {
    for (std::size_t i = 0; i < n_c_; ++i) {
      z_[i] = order == 2 && attempt == 0 ? 2.0 * y[i] - y_prev_[i] : y[i];
    }
    if (attempt == 1 || !matrix_valid_ || matrix_h_ != h || matrix_a0_ != a0) refresh_matrix(t_new, h, a0, z_);
    double norm = residual(z_, g);
    double previous_update = HUGE_VAL;
    for (int it = 0; it < 12 && !converged && matrix_valid_; ++it) {
      for (std::size_t i = 0; i < n_c_; ++i) d[i] = -g[i];
      small_lu_solve(matrix_.data(), pivots_.data(), d.data(), n_c_);
      double step = 1.0, norm_try = HUGE_VAL;
      for (int ls = 0; ls < 6; ++ls) {
        for (std::size_t i = 0; i < n_c_; ++i) zp_[i] = z_[i] + step * d[i];
        norm_try = residual(zp_, g_try);
        if (norm_try < norm || norm_try < 1e-12) break;
        step *= 0.5;
      }
      if (!std::isfinite(norm_try)) break;
      double update = 0.0;
      for (std::size_t i = 0; i < n_c_; ++i) {
        update = std::max(update, step * std::fabs(d[i]) / std::max(std::fabs(zp_[i]), 1.0));
      }
      z_.swap(zp_);
      g.swap(g_try);
      norm = norm_try;
      if (update < options_.newton_tolerance) {
        converged = true;
        break;
      }
      // Slow convergence or a damped step: a fresh matrix at the current iterate.
      if (step < 1.0 || update > 0.2 * previous_update) refresh_matrix(t_new, h, a0, z_);
      previous_update = update;
    }
    if (!converged) matrix_valid_ = false;
  }
  if (!converged) return false;
  // 3. Commit: circulation states, XB moments at the converged volumes.
  std::copy(z_.begin(), z_.end(), y_new_.begin());
  std::vector<double> mu;
  for (auto& c : chambers_) {
    const auto& cfg = c->model->config();
    const double V = z_[c->V_index];
    mu.resize(4 * c->segments.size());
    if (c->series) {
      if (!std::isfinite(c->series_stress(V))) return false;
      for (std::size_t i = 0; i < c->segments.size(); ++i) {
        const double l = c->seg_guess[i];
        solve_crossbridges(c->segments[i], -(a0 * l - c->seg_history[i]) / h, h, a0, cfg.rdq20, mu.data() + 4 * i);
      }
    } else {
      c->mean_tension(V, mu.data());
    }
    for (std::size_t i = 0; i < c->segments.size(); ++i) {
      double* x = y_new_.data() + c->offset + i * kRdq20NumStates;
      x[ix::mu0_P] = mu[4 * i + 0];
      x[ix::mu1_P] = mu[4 * i + 1];
      x[ix::mu0_N] = mu[4 * i + 2];
      x[ix::mu1_N] = mu[4 * i + 3];
    }
  }
  for (auto& c : chambers_) {  // nothing fails below: the per-chamber step memory
    const auto& cfg = c->model->config();
    const double V = z_[c->V_index];
    c->SL_rate = -cfg.rdq20.SL0 * c->velocity(fibre_stretch(V, cfg.geometry));
    if (c->series) {
      for (std::size_t i = 0; i < c->segments.size(); ++i) {
        const double l = c->seg_guess[i];
        c->seg_SL_rate[i] = cfg.rdq20.SL0 * (a0 * l - c->seg_history[i]) / h;
        c->seg_lambda_prev[i] = c->seg_lambda_n[i];
        c->seg_lambda_n[i] = l;
      }
    }
  }
  y_prev_ = y;
  y.swap(y_new_);
  return true;
}

void PartitionedScheme::step_recursive(double t, double h, std::vector<double>& y, int depth) {
  const int order = depth == 0 && has_history_ && options_.order == 2 && h == history_h_ &&
                            std::fabs(t - history_t_) <= 1e-9 * std::max(1.0, std::fabs(t)) && y == y_last_
                        ? 2
                        : 1;
  if (order == 1 && depth == 0 && !(has_history_ && y == y_last_)) {
    for (auto& c : chambers_) {  // a fresh start: no velocity history
      c->SL_rate = 0.0;
      c->seg_valid = false;
      std::fill(c->seg_SL_rate.begin(), c->seg_SL_rate.end(), 0.0);
    }
  }
  if (try_step(t, h, y, order)) {
    ++stats_.steps;
    return;
  }
  constexpr int kMaxDepth = 6;
  if (depth >= kMaxDepth) {
    std::ostringstream msg;
    msg << "lumped heart: the partitioned step did not converge at t = " << format_number(t)
        << " s even with dt = " << format_number(h) << " s";
    throw SolverError(msg.str());
  }
  ++stats_.substeps;
  step_recursive(t, 0.5 * h, y, depth + 1);
  step_recursive(t + 0.5 * h, 0.5 * h, y, depth + 1);
}

void PartitionedScheme::translate_history(const std::vector<double>& delta) {
  if (!has_history_) return;
  for (std::size_t i = 0; i < delta.size(); ++i) y_prev_[i] += delta[i], y_last_[i] += delta[i];
}

void PartitionedScheme::step(double t, double h, std::vector<double>& y) {
  if (y.size() != full_.n_states()) throw std::invalid_argument("PartitionedScheme::step: wrong state size");
  const long substeps_before = stats_.substeps;
  step_recursive(t, h, y, 0);
  // BDF2 continues only after a whole, unsplit step.
  has_history_ = stats_.substeps == substeps_before;
  history_t_ = t + h;
  history_h_ = h;
  y_last_ = y;
}

}  // namespace heartemu::lumped
