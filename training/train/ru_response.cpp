#include "training/train/ru_response.hpp"

#include <array>
#include <memory>

#include "core/errors.hpp"
#include "fom/lumped/ru_implicit.hpp"

namespace heartemu::training {

std::vector<double> ru_permissivity(const surrogate::ChamberWall& wall, const surrogate::ChamberQuery& query,
                                    const std::vector<double>& lambda, double dt, int beats) {
  const cell::Rdq20Parameters& p = wall.rdq20;
  const std::size_t steps = lambda.size();
  std::vector<double> P(steps, 0.0);
  const lumped::RuImplicit solver(cell::make_rdq20_kinetics(p));
  for (double t_i : query.segment_times) {
    const cell::Rdq20State x0 = cell::rdq20_steady_state((*query.calcium)(-t_i), p.SL0 * lambda[0], 0.0, p);
    std::array<double, 16> x{}, previous{}, history{};
    std::copy(x0.begin(), x0.begin() + 16, x.begin());
    bool has_previous = false;
    const std::size_t total = static_cast<std::size_t>(beats) * steps;
    for (std::size_t n = 0; n < total; ++n) {
      const std::size_t k = n % steps;
      if (n + steps >= total) {  // the last beat: record P̄ at t = k dt
        double Pk = 0.0;
        for (int a = 0; a < 2; ++a) {
          for (int r = 0; r < 2; ++r) {
            for (int B = 0; B < 2; ++B) Pk += x[cell::rdq20_index::ru(a, 1, r, B)];
          }
        }
        P[k] += Pk;
      }
      const double t_next = static_cast<double>(n + 1) * dt;
      const double SL = p.SL0 * lambda[(k + 1) % steps];
      const double binding = cell::rdq20_calcium_binding_rate(SL, p) * (*query.calcium)(t_next - t_i);
      double a0 = 1.0;
      history = x;
      if (has_previous) {
        for (int j = 0; j < 16; ++j) history[j] = 2.0 * x[j] - 0.5 * previous[j];
        a0 = 1.5;
      }
      previous = x;
      has_previous = true;
      if (!solver.solve(x.data(), history.data(), dt, a0, binding)) {
        throw SolverError("regulatory units: Newton did not converge at t = " + std::to_string(t_next) + " s");
      }
    }
  }
  for (double& v : P) v /= static_cast<double>(query.segment_times.size());
  return P;
}

}  // namespace heartemu::training
