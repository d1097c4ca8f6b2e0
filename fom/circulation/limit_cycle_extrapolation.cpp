#include "fom/circulation/limit_cycle_extrapolation.hpp"

#include <algorithm>
#include <cmath>

namespace heartemu::circulation {

bool LimitCycleExtrapolation::observe(const std::vector<double>& s, const std::vector<double>& scale,
                                      std::vector<double>& extrapolated) {
  if (!states_.empty() && states_.back().size() != s.size()) states_.clear();
  states_.push_back(s);
  if (states_.size() > 4) states_.erase(states_.begin());
  if (states_.size() < 4) return false;
  const std::size_t n = s.size();
  // Scaled differences d_j = (s_j − s_{j−1}) / scale, j = 1..3 (3 the newest).
  std::vector<std::vector<double>> d(3, std::vector<double>(n));
  for (int j = 0; j < 3; ++j) {
    for (std::size_t i = 0; i < n; ++i) d[j][i] = (states_[j + 1][i] - states_[j][i]) / std::max(scale[i], 1e-12);
  }
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double v = 0.0;
    for (std::size_t i = 0; i < n; ++i) v += a[i] * b[i];
    return v;
  };
  const double n0 = dot(d[0], d[0]), n1 = dot(d[1], d[1]), n2 = dot(d[2], d[2]);
  if (!(n0 > 0.0 && n1 > 0.0 && n2 > 0.0)) return false;
  const double r1 = dot(d[1], d[0]) / n0, r2 = dot(d[2], d[1]) / n1;
  const double c1 = dot(d[1], d[0]) / std::sqrt(n0 * n1), c2 = dot(d[2], d[1]) / std::sqrt(n1 * n2);
  const auto& q = settings_;
  const bool monotone = r2 >= q.min_ratio && r2 <= q.max_ratio && c1 >= q.min_cosine && c2 >= q.min_cosine;
  const bool oscillating = q.oscillating && r2 <= -q.min_ratio && r2 >= -q.max_oscillating_ratio && c1 <= -q.min_cosine &&
                           c2 <= -q.min_cosine;
  if (!((monotone || oscillating) && std::abs(r2 - r1) <= q.ratio_agreement)) return false;
  const double gain = r2 / (1.0 - r2);
  double newest = 0.0;
  for (double v : d[2]) newest = std::max(newest, std::abs(v));
  if (std::abs(gain) * newest > q.max_jump) return false;
  extrapolated.resize(n);
  for (std::size_t i = 0; i < n; ++i) extrapolated[i] = s[i] + gain * (s[i] - states_[2][i]);
  last_ratio_ = r2;
  states_.clear();
  return true;
}

bool LimitCycleJumps::undo(double change, double tolerance) {
  if (!checking_ || ++beats_since_ < 2) return false;
  checking_ = false;
  const double r = extrapolation_.last_ratio();
  if (change < r * r * change_before_ || change < tolerance) return false;
  off_ = true;
  ++undone_;
  return true;
}

bool LimitCycleJumps::jump(const std::vector<double>& s, const std::vector<double>& scale, double change,
                           std::vector<double>& target) {
  if (off_ || !extrapolation_.observe(s, scale, target)) return false;
  before_ = s;
  change_before_ = change;
  checking_ = true;
  beats_since_ = 0;
  ++jumps_;
  return true;
}

}  // namespace heartemu::circulation
