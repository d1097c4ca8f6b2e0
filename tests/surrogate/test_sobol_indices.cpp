// Saltelli/Jansen Sobol indices (surrogate/sobol_indices.hpp) on the Ishigami function, whose
// indices are known in closed form (Ishigami & Homma 1990; Saltelli et al. 2010, §4):
//   f = sin x1 + a sin² x2 + b x3⁴ sin x1,  x_i ~ U(−π, π),  a = 7, b = 0.1
//   V1 = (1 + b π⁴/5)²/2, V2 = a²/8, V3 = 0, V13 = b² π⁸ (1/18 − 1/50), V = V1 + V2 + V13.
#include <gtest/gtest.h>

#include <cmath>

#include "surrogate/sobol_indices.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(SobolIndices, IshigamiWithinTwoHundredthsOfTheExactValues) {
  const double a = 7.0, b = 0.1;
  const double V1 = 0.5 * std::pow(1.0 + b * std::pow(kPi, 4) / 5.0, 2);
  const double V2 = a * a / 8.0;
  const double V13 = b * b * std::pow(kPi, 8) * (1.0 / 18.0 - 1.0 / 50.0);
  const double V = V1 + V2 + V13;
  const double S[3] = {V1 / V, V2 / V, 0.0};
  const double ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  EXPECT_NEAR(S[0], 0.3139, 1e-4);  // published values
  EXPECT_NEAR(ST[2], 0.2437, 1e-4);

  const std::size_t n = 8192, d = 3;
  const auto pts = heartemu::surrogate::saltelli_points(n, d);
  ASSERT_EQ(pts.size(), n * (d + 2));
  std::vector<double> f;
  for (const auto& p : pts) {
    const double x1 = -kPi + 2 * kPi * p[0], x2 = -kPi + 2 * kPi * p[1], x3 = -kPi + 2 * kPi * p[2];
    f.push_back(std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1));
  }
  const auto idx = heartemu::surrogate::sobol_indices(f, n, d, 100, 0.95, 7);
  for (std::size_t i = 0; i < d; ++i) {
    EXPECT_NEAR(idx[i].first, S[i], 0.02) << "S" << i + 1;
    EXPECT_NEAR(idx[i].total, ST[i], 0.02) << "ST" << i + 1;
    EXPECT_LE(idx[i].first_low, idx[i].first);
    EXPECT_GE(idx[i].first_high, idx[i].first);
    EXPECT_LE(idx[i].total_low, idx[i].total);
    EXPECT_GE(idx[i].total_high, idx[i].total);
    EXPECT_LT(idx[i].total_high - idx[i].total_low, 0.1);
  }
}

TEST(SobolIndices, AdditiveLinearFunctionHasIndicesProportionalToSquaredCoefficients) {
  // f = Σ c_i x_i, x_i ~ U(0,1): S_i = ST_i = c_i² / Σ c_j².
  const double c[3] = {1.0, 2.0, 3.0};
  const std::size_t n = 4096, d = 3;
  const auto pts = heartemu::surrogate::saltelli_points(n, d);
  std::vector<double> f;
  for (const auto& p : pts) f.push_back(c[0] * p[0] + c[1] * p[1] + c[2] * p[2]);
  const auto idx = heartemu::surrogate::sobol_indices(f, n, d, 0);
  for (std::size_t i = 0; i < d; ++i) {
    EXPECT_NEAR(idx[i].first, c[i] * c[i] / 14.0, 0.01);
    EXPECT_NEAR(idx[i].total, c[i] * c[i] / 14.0, 0.01);
  }
}

TEST(SobolIndices, UnchangedByAConstantAddedToTheOutput) {
  // Sobol indices are ratios of variances, so f + c has those of f. A biomarker's mean is often far
  // above its spread over the box (Qmax_AV about 220 mL/s with a standard deviation of a few): the
  // estimator must centre f, else f(B)·(f(A_B^i) − f(A)) carries c² times the variance of the
  // difference (Saltelli 2010's eq. (b) as printed; SALib standardizes its outputs first). Ishigami
  // at n = 512 with a shift of 1000 (about 270 of its standard deviations): the same indices as
  // unshifted, and both near the exact ones.
  const double a = 7.0, b = 0.1;
  const std::size_t n = 512, d = 3;
  const auto pts = heartemu::surrogate::saltelli_points(n, d);
  std::vector<double> f, shifted;
  for (const auto& p : pts) {
    const double x1 = -kPi + 2 * kPi * p[0], x2 = -kPi + 2 * kPi * p[1], x3 = -kPi + 2 * kPi * p[2];
    f.push_back(std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1));
    shifted.push_back(f.back() + 1000.0);
  }
  const auto plain = heartemu::surrogate::sobol_indices(f, n, d, 50, 0.95, 7);
  const auto moved = heartemu::surrogate::sobol_indices(shifted, n, d, 50, 0.95, 7);
  const double S[3] = {0.3139, 0.4424, 0.0};  // exact (first test)
  for (std::size_t i = 0; i < d; ++i) {
    EXPECT_NEAR(moved[i].first, plain[i].first, 1e-9) << "S" << i + 1;
    EXPECT_NEAR(moved[i].total, plain[i].total, 1e-9) << "ST" << i + 1;
    EXPECT_NEAR(moved[i].first_low, plain[i].first_low, 1e-9) << "S" << i + 1 << " interval";
    EXPECT_NEAR(moved[i].first_high, plain[i].first_high, 1e-9) << "S" << i + 1 << " interval";
    EXPECT_NEAR(moved[i].first, S[i], 0.06) << "S" << i + 1;
  }
}
