#include "surrogate/latent_chamber.hpp"

#include <algorithm>
#include <cmath>

namespace heartemu::surrogate {

double mean_calcium(const ChamberQuery& q, double t) {
  double c = 0.0;
  for (double ti : q.segment_times) c += (*q.calcium)(t - ti);
  return c / static_cast<double>(q.segment_times.size());
}

void segment_calcium(const ChamberQuery& q, double t, double* c) {
  for (std::size_t i = 0; i < q.segment_times.size(); ++i) c[i] = (*q.calcium)(t - q.segment_times[i]);
}

double quasi_steady_permissivity(const ChamberQuery& q, const double* segment_calcium, double lambda) {
  const double inverse_Kd = 1.0 / cell::rdq20_calcium_dissociation(q.rdq20.SL0 * lambda, q.rdq20);
  const std::size_t n = q.segment_times.size();
  double P = 0.0;
  for (std::size_t i = 0; i < n; ++i) P += (*q.steady)(segment_calcium[i] * inverse_Kd);
  return P / static_cast<double>(n);
}

void chamber_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double lambda, double* u) {
  u[net.latent] = calcium_drive(net, q, mean_calcium(q, t), lambda);
  if (net.steady_input) {
    std::vector<double> c(q.segment_times.size());
    segment_calcium(q, t, c.data());
    u[net.latent + 1] = steady_input(net, q, c.data(), lambda);
  }
  known_inputs(net, q, t, T_HB, u + net.latent + net.drive_size());
}

void segment_inputs(const ChamberNet& net, const ChamberQuery& q, double t, double T_HB, double lambda, std::size_t i, double* u) {
  segment_drive_inputs(net, q, (*q.calcium)(t - q.segment_times[i]), lambda, u);
  known_inputs(net, q, t, T_HB, u + net.latent + net.drive_size());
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

ExportedLatentRate::ExportedLatentRate(const ChamberNet& net) {
  for (const auto& L : net.layers) {
    Layer l;
    l.rows = L.rows;
    l.cols = L.cols;
    l.padded_rows = (L.rows + 7) / 8 * 8;
    l.W.assign(static_cast<std::size_t>(l.padded_rows) * L.cols, 0.0);
    l.b.assign(l.padded_rows, 0.0);
    for (int i = 0; i < L.rows; ++i) {
      for (int j = 0; j < L.cols; ++j) l.W[j * l.padded_rows + i] = L.W[i * L.cols + j];
      l.b[i] = L.b[i];
    }
    layers_.push_back(std::move(l));
    h_.emplace_back(layers_.back().padded_rows, 0.0);
  }
}

void ExportedLatentRate::evaluate(const double* u, double* dz) const {
  const double* x = u;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& L = layers_[l];
    if (l > 0) tanh_in_place(h_[l - 1].data(), layers_[l - 1].padded_rows);
    dense_layer(L.padded_rows, L.cols, L.W.data(), L.b.data(), x, h_[l].data());
    x = h_[l].data();
  }
  std::copy(h_.back().begin(), h_.back().begin() + layers_.back().rows, dz);
}

LaneLatentRate::LaneLatentRate(const ChamberNet& net) {
  for (const auto& L : net.layers) {
    layers_.push_back({L.rows, L.cols, L.W, L.b});
    h_.emplace_back(static_cast<std::size_t>(L.rows) * kLanes, 0.0);
  }
}

void LaneLatentRate::evaluate(const double* U, double* DZ) const {
  const double* X = U;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& L = layers_[l];
    if (l > 0) tanh_in_place(h_[l - 1].data(), layers_[l - 1].rows * kLanes);
    double* Y = l + 1 == layers_.size() ? DZ : h_[l].data();
    dense_layer_lanes(L.rows, L.cols, L.W.data(), L.b.data(), X, Y);
    X = Y;
  }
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
