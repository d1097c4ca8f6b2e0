#include "surrogate/sobol_indices.hpp"

#include <algorithm>
#include <cmath>

#include "training/samplers.hpp"

namespace heartemu::surrogate {

std::vector<std::vector<double>> saltelli_points(std::size_t n, std::size_t d, std::size_t skip) {
  const training::UnitPoints base = training::sobol_points(n, 2 * d, skip);
  std::vector<std::vector<double>> pts;
  pts.reserve(n * (d + 2));
  for (std::size_t j = 0; j < n; ++j) pts.emplace_back(base[j].begin(), base[j].begin() + d);
  for (std::size_t j = 0; j < n; ++j) pts.emplace_back(base[j].begin() + d, base[j].end());
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<double> p(base[j].begin(), base[j].begin() + d);
      p[i] = base[j][d + i];
      pts.push_back(std::move(p));
    }
  }
  return pts;
}

namespace {
/// First-order (Saltelli et al. 2010, Table 2 (b)) and total (Jansen, (f)) indices over `rows` of the
/// A and B blocks. The first-order sum uses f(B) − f̄ instead of f(B): the same expectation (the
/// mean of f(A_B^i) − f(A) is zero), without the f̄² Var(f(A_B^i) − f(A)) that an uncentred f(B)
/// adds to its variance (a biomarker's mean is often hundreds of its standard deviations; SALib
/// standardizes the outputs for the same reason). Test SobolIndices.UnchangedByAConstantAddedToTheOutput.
void estimate(const std::vector<double>& f, std::size_t n, std::size_t d, const std::vector<std::size_t>& rows,
              std::vector<double>& first, std::vector<double>& total) {
  double mean = 0.0;
  for (std::size_t r : rows) mean += f[r] + f[n + r];
  mean /= 2.0 * rows.size();
  double var = 0.0;
  for (std::size_t r : rows) var += (f[r] - mean) * (f[r] - mean) + (f[n + r] - mean) * (f[n + r] - mean);
  var /= 2.0 * rows.size();
  first.assign(d, 0.0);
  total.assign(d, 0.0);
  if (var <= 0.0) return;
  for (std::size_t i = 0; i < d; ++i) {
    double s = 0.0, st = 0.0;
    for (std::size_t r : rows) {
      const double fa = f[r], fb = f[n + r], fab = f[(2 + i) * n + r];
      s += (fb - mean) * (fab - fa);  // centred: see below
      st += (fa - fab) * (fa - fab);
    }
    first[i] = s / rows.size() / var;
    total[i] = 0.5 * st / rows.size() / var;
  }
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(pos);
  const double a = pos - k;
  return k + 1 < v.size() ? (1 - a) * v[k] + a * v[k + 1] : v[k];
}
}  // namespace

std::vector<SobolIndex> sobol_indices(const std::vector<double>& values, std::size_t n, std::size_t d, int bootstrap,
                                      double confidence, std::uint64_t seed) {
  std::vector<std::size_t> rows(n);
  for (std::size_t j = 0; j < n; ++j) rows[j] = j;
  std::vector<double> first, total;
  estimate(values, n, d, rows, first, total);
  std::vector<SobolIndex> out(d);
  for (std::size_t i = 0; i < d; ++i) {
    out[i].first = first[i];
    out[i].total = total[i];
  }
  if (bootstrap > 0) {
    training::RandomStream rng(seed);
    std::vector<std::vector<double>> bf(d), bt(d);
    std::vector<std::size_t> sample(n);
    for (int b = 0; b < bootstrap; ++b) {
      for (auto& s : sample) s = static_cast<std::size_t>(rng.below(n));
      estimate(values, n, d, sample, first, total);
      for (std::size_t i = 0; i < d; ++i) bf[i].push_back(first[i]), bt[i].push_back(total[i]);
    }
    const double lo = 0.5 * (1 - confidence), hi = 1 - lo;
    for (std::size_t i = 0; i < d; ++i) {
      out[i].first_low = quantile(bf[i], lo);
      out[i].first_high = quantile(bf[i], hi);
      out[i].total_low = quantile(bt[i], lo);
      out[i].total_high = quantile(bt[i], hi);
    }
  }
  return out;
}

}  // namespace heartemu::surrogate
