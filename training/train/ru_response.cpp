#include "training/train/ru_response.hpp"

#include "fom/lumped/ru_implicit.hpp"

namespace heartemu::training {

std::vector<double> ru_permissivity(const surrogate::ChamberWall& wall, const surrogate::ChamberQuery& query,
                                    const std::vector<double>& lambda, double dt, int beats, int substeps) {
  const cell::Rdq20Parameters& p = wall.rdq20;
  const std::size_t steps = lambda.size();
  const std::size_t total = static_cast<std::size_t>(beats) * steps;
  std::vector<double> P(steps, 0.0);
  const double h = dt / substeps;
  for (double t_i : query.segment_times) {
    lumped::RuSegmentStepper segment(p, (*query.calcium)(-t_i), p.SL0 * lambda[0]);
    for (std::size_t n = 0; n < total; ++n) {
      const std::size_t k = n % steps;
      if (n + steps >= total) P[k] += segment.permissivity();  // the last beat, at t = k dt
      for (int j = 1; j <= substeps; ++j) {  // λ linear over the step
        const double w = static_cast<double>(j) / substeps;
        const double SL = p.SL0 * ((1.0 - w) * lambda[k] + w * lambda[(k + 1) % steps]);
        const double t = static_cast<double>(n) * dt + j * h;
        segment.step(h, cell::rdq20_calcium_binding_rate(SL, p) * (*query.calcium)(t - t_i));
      }
    }
  }
  for (double& v : P) v /= static_cast<double>(query.segment_times.size());
  return P;
}

}  // namespace heartemu::training
