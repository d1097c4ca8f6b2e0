#include "training/train/ru_response.hpp"

#include "fom/lumped/ru_implicit.hpp"

namespace heartemu::training {

std::vector<double> ru_permissivity(const surrogate::ChamberWall& wall, const surrogate::ChamberQuery& query,
                                    const std::vector<double>& lambda, double dt, int beats) {
  const cell::Rdq20Parameters& p = wall.rdq20;
  const std::size_t steps = lambda.size();
  const std::size_t total = static_cast<std::size_t>(beats) * steps;
  std::vector<double> P(steps, 0.0);
  for (double t_i : query.segment_times) {
    lumped::RuSegmentStepper segment(p, (*query.calcium)(-t_i), p.SL0 * lambda[0]);
    for (std::size_t n = 0; n < total; ++n) {
      const std::size_t k = n % steps;
      if (n + steps >= total) P[k] += segment.permissivity();  // the last beat, at t = k dt
      const double SL = p.SL0 * lambda[(k + 1) % steps];
      segment.step(dt, cell::rdq20_calcium_binding_rate(SL, p) * (*query.calcium)(static_cast<double>(n + 1) * dt - t_i));
    }
  }
  for (double& v : P) v /= static_cast<double>(query.segment_times.size());
  return P;
}

}  // namespace heartemu::training
