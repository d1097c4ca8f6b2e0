#include "fom/circulation/limit_cycle_extrapolation.hpp"

#include <algorithm>
#include <cmath>

namespace heartemu::circulation {

namespace {

using Vector = std::vector<double>;

double dot(const Vector& a, const Vector& b) {
  double v = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) v += a[i] * b[i];
  return v;
}

/// The scaled differences (s_{j+1} − s_j) / scale of the last `count` + 1 states, oldest first.
std::vector<Vector> scaled_differences(const std::vector<Vector>& states, std::size_t count, const Vector& scale) {
  const std::size_t n = scale.size(), first = states.size() - count - 1;
  std::vector<Vector> d(count, Vector(n));
  for (std::size_t j = 0; j < count; ++j) {
    for (std::size_t i = 0; i < n; ++i) d[j][i] = (states[first + j + 1][i] - states[first + j][i]) / std::max(scale[i], 1e-12);
  }
  return d;
}

/// The longest scaled step from `from` to `to`.
double scaled_distance(const Vector& from, const Vector& to, const Vector& scale) {
  double v = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) v = std::max(v, std::abs(to[i] - from[i]) / std::max(scale[i], 1e-12));
  return v;
}

}  // namespace

bool LimitCycleExtrapolation::observe(const std::vector<double>& s, const std::vector<double>& scale,
                                      std::vector<double>& extrapolated) {
  if (!states_.empty() && states_.back().size() != s.size()) states_.clear();
  states_.push_back(s);
  if (states_.size() > 5) states_.erase(states_.begin());
  if (states_.size() < 4) return false;
  // The scaled differences once for both tests (the newest last).
  const std::vector<Vector> d = scaled_differences(states_, states_.size() - 1, scale);
  const bool proposed = one_mode(d, scale, extrapolated) || (settings_.oscillating && two_modes(d, scale, extrapolated));
  if (proposed) states_.clear();
  return proposed;
}

bool LimitCycleExtrapolation::one_mode(const std::vector<Vector>& differences, const std::vector<double>& scale,
                                       std::vector<double>& extrapolated) {
  const Vector* d = &differences[differences.size() - 3];  // the last three, d[2] the newest
  const double n0 = dot(d[0], d[0]), n1 = dot(d[1], d[1]), n2 = dot(d[2], d[2]);
  if (!(n0 > 0.0 && n1 > 0.0 && n2 > 0.0)) return false;
  const double r1 = dot(d[1], d[0]) / n0, r2 = dot(d[2], d[1]) / n1;
  const double c1 = dot(d[1], d[0]) / std::sqrt(n0 * n1), c2 = dot(d[2], d[1]) / std::sqrt(n1 * n2);
  const auto& q = settings_;
  const bool monotone = r2 >= q.min_ratio && r2 <= q.max_ratio && c1 >= q.min_cosine && c2 >= q.min_cosine;
  const bool oscillating = q.oscillating && r2 <= -q.min_ratio && r2 >= -q.max_oscillating_ratio && c1 <= -q.min_cosine &&
                           c2 <= -q.min_cosine;
  // A period-2 orbit: both ratios near −1 (while it settles they drift by more than ratio_agreement).
  const bool period_two = q.oscillating && c1 <= -q.min_cosine && c2 <= -q.min_cosine &&
                          std::abs(r1 + 1.0) <= q.period_two_ratio && std::abs(r2 + 1.0) <= q.period_two_ratio &&
                          period_two_jumps_ < q.max_period_two_jumps;
  if (!((monotone || oscillating) && std::abs(r2 - r1) <= q.ratio_agreement) && !period_two) return false;
  const double gain = r2 / (1.0 - r2);
  const Vector& s = states_.back();
  const Vector& previous = states_[states_.size() - 2];
  extrapolated.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) extrapolated[i] = s[i] + gain * (s[i] - previous[i]);
  if (scaled_distance(s, extrapolated, scale) > q.max_jump) {
    if (!period_two) return false;
    ++period_two_jumps_;
  }
  last_ratio_ = r2;
  return true;
}

bool LimitCycleExtrapolation::two_modes(const std::vector<Vector>& d, const std::vector<double>& scale,
                                        std::vector<double>& extrapolated) {
  if (d.size() < 4) return false;
  // Least squares of d_{j+2} + c1 d_{j+1} + c0 d_j = 0 over j = 0, 1 (normal equations in c0, c1).
  double a00 = 0.0, a01 = 0.0, a11 = 0.0, b0 = 0.0, b1 = 0.0, newest = 0.0;
  for (int j = 0; j < 2; ++j) {
    a00 += dot(d[j], d[j]);
    a01 += dot(d[j], d[j + 1]);
    a11 += dot(d[j + 1], d[j + 1]);
    b0 -= dot(d[j], d[j + 2]);
    b1 -= dot(d[j + 1], d[j + 2]);
    newest += dot(d[j + 2], d[j + 2]);
  }
  const double det = a00 * a11 - a01 * a01;
  if (!(det > 1e-8 * a00 * a11 && newest > 0.0)) return false;  // the differences span one direction
  const double c0 = (b0 * a11 - b1 * a01) / det, c1 = (a00 * b1 - a01 * b0) / det;
  double residual = 0.0;
  for (int j = 0; j < 2; ++j) {
    for (std::size_t i = 0; i < scale.size(); ++i) {
      const double e = d[j + 2][i] + c1 * d[j + 1][i] + c0 * d[j][i];
      residual += e * e;
    }
  }
  const auto& q = settings_;
  if (residual > q.two_mode_residual * q.two_mode_residual * newest) return false;  // not two modes (or not linear)
  // The multipliers: the roots of λ² + c1 λ + c0.
  const double discriminant = c1 * c1 - 4.0 * c0;
  double dominant = 0.0;
  if (discriminant >= 0.0) {
    const double root = std::sqrt(discriminant);
    const double lo = 0.5 * (-c1 - root), hi = 0.5 * (-c1 + root);
    if (lo < -q.max_oscillating_ratio || hi > q.max_ratio) return false;
    dominant = std::abs(lo) > std::abs(hi) ? lo : hi;
  } else {
    const double modulus = std::sqrt(c0);
    if (modulus > q.max_oscillating_ratio) return false;
    dominant = c1 > 0.0 ? -modulus : modulus;  // the sign of the real part −c1/2
  }
  const double p1 = 1.0 + c1 + c0;  // (1 − λ1)(1 − λ2) > 0 for the roots allowed above
  const std::size_t k = states_.size() - 1;
  const Vector &s0 = states_[k - 2], &s1 = states_[k - 1], &s2 = states_[k];
  extrapolated.resize(s2.size());
  for (std::size_t i = 0; i < s2.size(); ++i) extrapolated[i] = (c0 * s0[i] + c1 * s1[i] + s2[i]) / p1;
  if (scaled_distance(s2, extrapolated, scale) > q.max_jump) return false;
  last_ratio_ = dominant;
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
