#include "surrogate/latent_chamber.hpp"

#include <algorithm>
#include <cmath>

namespace heartemu::surrogate {

double mean_calcium(const ChamberQuery& q, double t) {
  double c = 0.0;
  for (double ti : q.segment_times) c += (*q.calcium)(t - ti);
  return c / static_cast<double>(q.segment_times.size());
}

void chamber_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double lambda, double* u) {
  u[net.latent] = calcium_drive(net, q, mean_calcium(q, t), lambda);
  known_inputs(net, q, t, T_HB, u + net.latent + 1);
}

void known_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double* x) {
  constexpr double two_pi = 6.283185307179586476925;
  const double phase = circulation::periodic_time(t - q.activation_time, T_HB) / T_HB;
  for (int k = 1; k <= net.harmonics; ++k) {
    *x++ = std::sin(two_pi * k * phase);
    *x++ = std::cos(two_pi * k * phase);
  }
  const double inv_n = 1.0 / static_cast<double>(q.segment_times.size());
  for (double tau : net.decays) {
    double e = 0.0;
    for (double ti : q.segment_times) e += std::exp(-circulation::periodic_time(t - ti, T_HB) / tau);
    *x++ = e * inv_n;
  }
  for (double th : q.theta_normalized) *x++ = th;
}

EigenLatentRate::EigenLatentRate(const ChamberNet& net) {
  for (const auto& L : net.layers) {
    W_.push_back(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(L.W.data(), L.rows, L.cols));
    b_.push_back(Eigen::Map<const Eigen::VectorXd>(L.b.data(), L.rows));
    h_.emplace_back(L.rows);
  }
}

void EigenLatentRate::evaluate(const double* u, double* dz) const {
  const std::size_t n = W_.size();
  Eigen::Map<const Eigen::VectorXd> x(u, W_[0].cols());
  h_[0].noalias() = W_[0] * x;
  h_[0] += b_[0];
  for (std::size_t l = 1; l < n; ++l) {
    tanh_in_place(h_[l - 1].data(), static_cast<int>(h_[l - 1].size()));
    h_[l].noalias() = W_[l] * h_[l - 1];
    h_[l] += b_[l];
  }
  Eigen::Map<Eigen::VectorXd>(dz, h_[n - 1].size()) = h_[n - 1];
}

CrossbridgeMoments isometric_moments(double P, const cell::Rdq20Parameters& p) {
  return {P * p.mu0_fP / p.r0, P * p.mu1_fP / p.r0};
}

void EmulatedChamber::initial_state(double* x) const {
  const CrossbridgeMoments m = isometric_moments(permissivity_, wall_.rdq20);
  x[0] = m.mu0;
  x[1] = m.mu1;
}

void EmulatedChamber::rhs(double, double V, double dVdt, const double* x, double* dxdt) const {
  const double lambda = lumped::fibre_stretch(V, wall_.geometry);
  const double v = -lumped::fibre_stretch_rate(V, lambda, dVdt, wall_.geometry);  // shortening > 0
  const double r = detachment_rate(v, wall_);
  const double P = permissivity_;
  dxdt[0] = P * wall_.rdq20.mu0_fP - r * x[0];
  dxdt[1] = P * wall_.rdq20.mu1_fP - r * x[1] - v * x[0];
}

void EmulatedChamber::outputs(double, double V, const double* x, double* values) const {
  const double lambda = lumped::fibre_stretch(V, wall_.geometry);
  values[0] = active_tension(x[1], lambda, wall_);
  values[1] = lambda;
  values[2] = permissivity_;
}

}  // namespace heartemu::surrogate
