#include "fom/lumped/rdq20_chamber.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fom/lumped/series_segments.hpp"

namespace heartemu::lumped {

std::string rdq20_state_name(std::size_t index) {
  static const char* xb[] = {"mu0_P", "mu1_P", "mu0_N", "mu1_N"};
  if (index < cell::kRdq20NumRuStates) {
    std::string s = "x";
    s += static_cast<char>('0' + ((index >> 3) & 1));
    s += static_cast<char>('0' + ((index >> 2) & 1));
    s += static_cast<char>('0' + ((index >> 1) & 1));
    s += static_cast<char>('0' + (index & 1));
    return s;
  }
  if (index < cell::kRdq20NumStates) return xb[index - cell::kRdq20NumRuStates];
  throw std::out_of_range("rdq20_state_name");
}

Rdq20Chamber::Rdq20Chamber(Rdq20ChamberConfig config)
    : config_(std::move(config)), kinetics_(cell::make_rdq20_kinetics(config_.rdq20)) {
  if (config_.activation_times.empty()) throw std::invalid_argument("Rdq20Chamber: no segments");
  if (!config_.calcium) throw std::invalid_argument("Rdq20Chamber: no calcium transient");
  if (!(config_.geometry.V_wall > 0.0) || !(config_.geometry.V_cav0 > 0.0)) {
    throw std::invalid_argument("Rdq20Chamber: wall and reference cavity volumes must be positive");
  }
}

std::vector<std::string> Rdq20Chamber::state_names() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < segments(); ++i) {
    for (std::size_t j = 0; j < cell::kRdq20NumStates; ++j) {
      names.push_back("s" + std::to_string(i) + "." + rdq20_state_name(j));
    }
  }
  return names;
}

double Rdq20Chamber::segment_calcium(std::size_t i, double t) const {
  return (*config_.calcium)(t - config_.activation_times[i]);
}

void Rdq20Chamber::initial_state(double* x) const {
  const double SL = config_.rdq20.SL0 * fibre_stretch(config_.initial_volume, config_.geometry);
  for (std::size_t i = 0; i < segments(); ++i) {
    const cell::Rdq20State s = cell::rdq20_steady_state(segment_calcium(i, 0.0), SL, 0.0, config_.rdq20);
    std::copy(s.begin(), s.end(), x + i * cell::kRdq20NumStates);
  }
}

double Rdq20Chamber::mean_active_tension(double V, const double* x) const {
  if (config_.series && segments() > 1) {
    std::vector<double> lambda(segments());
    double sigma = 0.0;
    if (!segment_stretches(V, x, lambda.data(), sigma)) return std::numeric_limits<double>::quiet_NaN();
    double Ta = 0.0;
    for (double l : lambda) Ta += sigma - passive_fibre_stress(l, config_.passive);
    return Ta / static_cast<double>(segments());
  }
  const double SL = config_.rdq20.SL0 * fibre_stretch(V, config_.geometry);
  double mu1 = 0.0;
  for (std::size_t i = 0; i < segments(); ++i) {
    const double* xi = x + i * cell::kRdq20NumStates;
    mu1 += xi[cell::rdq20_index::mu1_P] + xi[cell::rdq20_index::mu1_N];
  }
  mu1 /= static_cast<double>(segments());
  return config_.rdq20.a_XB * mu1 * cell::rdq20_single_overlap(SL, config_.rdq20);
}

bool Rdq20Chamber::segment_stretches(double V, const double* x, double* lambda, double& sigma, bool guess_given) const {
  const double lambda_f = fibre_stretch(V, config_.geometry);
  const std::size_t n = segments();
  if (!config_.series || n == 1) {
    for (std::size_t i = 0; i < n; ++i) lambda[i] = lambda_f;
    sigma = passive_fibre_stress(lambda_f, config_.passive) + mean_active_tension(V, x);
    return true;
  }
  const auto& p = config_.rdq20;
  const auto law = [&](std::size_t i, double l, double& f, double& df) {
    const double* xi = x + i * cell::kRdq20NumStates;
    const double m1 = p.a_XB * (xi[cell::rdq20_index::mu1_P] + xi[cell::rdq20_index::mu1_N]);
    f = passive_fibre_stress(l, config_.passive) + m1 * cell::rdq20_single_overlap(p.SL0 * l, p);
    df = passive_fibre_stress_derivative(l, config_.passive) +
         m1 * p.SL0 * cell::rdq20_single_overlap_derivative(p.SL0 * l, p);
  };
  if (!guess_given) {
    for (std::size_t i = 0; i < n; ++i) lambda[i] = lambda_f;
  }
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double f = 0.0, df = 0.0;
    law(i, lambda[i], f, df);
    mean += f;
  }
  sigma = mean / static_cast<double>(n);
  return solve_series_segments(law, n, lambda_f, lambda, sigma);
}

double Rdq20Chamber::fibre_stress(double V, const double* x) const {
  if (config_.series && segments() > 1) {
    std::vector<double> lambda(segments());
    double sigma = 0.0;
    if (!segment_stretches(V, x, lambda.data(), sigma)) return std::numeric_limits<double>::quiet_NaN();
    return sigma;
  }
  const double lambda = fibre_stretch(V, config_.geometry);
  return passive_fibre_stress(lambda, config_.passive) + mean_active_tension(V, x);
}

double Rdq20Chamber::pressure(double /*t*/, double V, const double* x) const {
  return kMmHgPerKPa * cavity_pressure(fibre_stress(V, x), V, config_.geometry);
}

void Rdq20Chamber::rhs(double t, double V, double dVdt, const double* x, double* dxdt) const {
  const double lambda = fibre_stretch(V, config_.geometry);
  const double SL = config_.rdq20.SL0 * lambda;
  const double dSLdt = config_.rdq20.SL0 * fibre_stretch_rate(V, lambda, dVdt, config_.geometry);
  if (config_.series && segments() > 1) {
    // Not the series DAE (the segment rates are not known here): each segment at its static λ_i with
    // the cavity's relative rate. The driver refuses series with CVODE; this only keeps rhs defined.
    std::vector<double> l(segments());
    double sigma = 0.0;
    segment_stretches(V, x, l.data(), sigma);
    for (std::size_t i = 0; i < segments(); ++i) {
      const std::size_t o = i * cell::kRdq20NumStates;
      cell::rdq20_rhs(x + o, segment_calcium(i, t), config_.rdq20.SL0 * l[i], dSLdt * l[i] / lambda, kinetics_, dxdt + o);
    }
    return;
  }
  for (std::size_t i = 0; i < segments(); ++i) {
    const std::size_t o = i * cell::kRdq20NumStates;
    cell::rdq20_rhs(x + o, segment_calcium(i, t), SL, dSLdt, kinetics_, dxdt + o);
  }
}

void Rdq20Chamber::segment_rhs(std::size_t i, double t, double V, double dVdt, const double* x_segment,
                               double* dxdt) const {
  const double lambda = fibre_stretch(V, config_.geometry);
  const double SL = config_.rdq20.SL0 * lambda;
  const double dSLdt = config_.rdq20.SL0 * fibre_stretch_rate(V, lambda, dVdt, config_.geometry);
  cell::rdq20_rhs(x_segment, segment_calcium(i, t), SL, dSLdt, kinetics_, dxdt);
}

std::vector<std::string> Rdq20Chamber::output_names() const {
  const std::string& X = config_.name;
  std::vector<std::string> names = {"Ta_" + X, "lambda_" + X, "sigma_" + X, "Ca_" + X};
  if (segments() > 1) {
    for (std::size_t i = 0; i < segments(); ++i) names.push_back("Ta_" + X + "_s" + std::to_string(i));
  }
  if (config_.series && segments() > 1) {
    for (std::size_t i = 0; i < segments(); ++i) names.push_back("lambda_" + X + "_s" + std::to_string(i));
  }
  names.push_back("P_" + X);  // mean raw permissivity of the segments (what the emulator learns)
  return names;
}

void Rdq20Chamber::outputs(double t, double V, const double* x, double* values) const {
  const double lambda = fibre_stretch(V, config_.geometry);
  const double SL = config_.rdq20.SL0 * lambda;
  double ca = 0.0;
  for (std::size_t i = 0; i < segments(); ++i) ca += segment_calcium(i, t);
  values[3] = ca / static_cast<double>(segments());
  values[1] = lambda;
  {
    // Last output: the mean raw permissivity P of the segments (no f_SO), the regulatory-unit
    // output that drives the crossbridge moments (surrogate/latent_chamber.hpp learns it).
    double P = 0.0;
    for (std::size_t i = 0; i < segments(); ++i) {
      cell::Rdq20State xi;
      std::copy(x + i * cell::kRdq20NumStates, x + (i + 1) * cell::kRdq20NumStates, xi.begin());
      P += cell::rdq20_raw_permissivity(xi);
    }
    const std::size_t last = 4 + (segments() > 1 ? segments() : 0) + (config_.series && segments() > 1 ? segments() : 0);
    values[last] = P / static_cast<double>(segments());
  }
  if (config_.series && segments() > 1) {
    const std::size_t n = segments();
    std::vector<double> l(n);
    double sigma = 0.0;
    if (!segment_stretches(V, x, l.data(), sigma)) sigma = std::numeric_limits<double>::quiet_NaN();
    double Ta = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      values[4 + i] = sigma - passive_fibre_stress(l[i], config_.passive);
      values[4 + n + i] = l[i];
      Ta += values[4 + i];
    }
    values[0] = Ta / static_cast<double>(n);
    values[2] = sigma;
    return;
  }
  const double Ta = mean_active_tension(V, x);
  values[0] = Ta;
  values[2] = passive_fibre_stress(lambda, config_.passive) + Ta;
  if (segments() > 1) {
    const double f = cell::rdq20_single_overlap(SL, config_.rdq20);
    for (std::size_t i = 0; i < segments(); ++i) {
      const double* xi = x + i * cell::kRdq20NumStates;
      values[4 + i] = config_.rdq20.a_XB * (xi[cell::rdq20_index::mu1_P] + xi[cell::rdq20_index::mu1_N]) * f;
    }
  }
}

}  // namespace heartemu::lumped
