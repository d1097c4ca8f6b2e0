#include "surrogate/steady_permissivity.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include "fom/cell/rdq20_model.hpp"

namespace heartemu::surrogate {

SteadyPermissivity::SteadyPermissivity(const cell::Rdq20Parameters& p, int nodes, double w_max) : w_max_(w_max) {
  const double h = w_max / (nodes - 1);
  inverse_h_ = 1.0 / h;
  P_.resize(static_cast<std::size_t>(nodes) + 2);
  for (int i = 0; i < nodes; ++i) {
    const double w = i * h, d = w / (1.0 - w);
    const cell::Rdq20State x = cell::rdq20_steady_state(d * cell::rdq20_calcium_dissociation(p.SL_Kd_ref, p), p.SL_Kd_ref, 0.0, p);
    P_[static_cast<std::size_t>(i) + 1] = cell::rdq20_raw_permissivity(x);
  }
  P_.front() = 2.0 * P_[1] - P_[2];
  P_.back() = 2.0 * P_[P_.size() - 2] - P_[P_.size() - 3];
}

double SteadyPermissivity::operator()(double d) const {
  const double w = std::clamp(d / (1.0 + std::max(d, 0.0)), 0.0, w_max_);
  const double s = w * inverse_h_;
  const int last = static_cast<int>(P_.size()) - 4;  // the last interval's left node (nodes − 2)
  const int i = std::min(static_cast<int>(s), last);
  const double t = s - i;
  const double* q = &P_[static_cast<std::size_t>(i)];  // q[1] = P(node i)
  // Catmull–Rom: the cubic through q[1], q[2] with slopes (q[2] − q[0])/2 and (q[3] − q[1])/2.
  const double a = q[1], b = 0.5 * (q[2] - q[0]);
  const double c = q[0] - 2.5 * q[1] + 2.0 * q[2] - 0.5 * q[3];
  const double e = 0.5 * (q[3] - q[0]) + 1.5 * (q[1] - q[2]);
  return a + t * (b + t * (c + t * e));
}

std::shared_ptr<const SteadyPermissivity> steady_permissivity_table(const cell::Rdq20Parameters& p) {
  static std::mutex mutex;
  static std::map<std::tuple<double, double, double>, std::shared_ptr<const SteadyPermissivity>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& table = tables[{p.Q, p.mu, p.gamma}];
  if (!table) table = std::make_shared<const SteadyPermissivity>(p);
  return table;
}

}  // namespace heartemu::surrogate
