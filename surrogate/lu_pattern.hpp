#pragma once
/// @file lu_pattern.hpp
/// The symbolic LU factorisation (no pivoting) of a small sparse matrix: which entries of the factors
/// are nonzero, as index lists for the numeric kernels of lane_lu.hpp.

#include <cstddef>
#include <vector>

namespace heartemu::surrogate {

/// The structure of the LU factors (no pivoting) of an n×n matrix with structural nonzeros nz
/// (row-major n×n flags; the diagonal is taken as nonzero).
struct LuPattern {
  LuPattern() = default;
  LuPattern(int n, std::vector<char> nz) {
    auto at = [&](int i, int j) -> char& { return nz[static_cast<std::size_t>(i) * n + j]; };
    for (int i = 0; i < n; ++i) at(i, i) = 1;
    for (int k = 0; k < n; ++k) {  // fill-in: row k is final once the rows above it are eliminated
      for (int i = k + 1; i < n; ++i) {
        if (!at(i, k)) continue;
        for (int j = k + 1; j < n; ++j) at(i, j) |= at(k, j);
      }
    }
    below.assign(n, {});
    upper.assign(n, {});
    lower.assign(n, {});
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (!at(i, j)) continue;
        entries.push_back(i * n + j);
        entry_on_diagonal.push_back(i == j ? 1.0 : 0.0);
        if (j > i) upper[i].push_back(j);
        if (j < i) lower[i].push_back(j), below[j].push_back(i);
      }
    }
  }
  std::vector<std::vector<int>> below;  ///< per column k: the rows i > k with L_ik ≠ 0
  std::vector<std::vector<int>> upper;  ///< per row k: the columns j > k with U_kj ≠ 0
  std::vector<std::vector<int>> lower;  ///< per row i: the columns j < i with L_ij ≠ 0
  std::vector<int> entries;             ///< i n + j of every entry of the matrix or of its factors
  std::vector<double> entry_on_diagonal;  ///< per entry of `entries`: 1 on the diagonal, else 0
};

}  // namespace heartemu::surrogate
