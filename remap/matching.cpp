// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Hungarian algorithm: rows are parts, columns processors, cost a(j, i) = −W(i, j). Row by row,
// a Dijkstra-like sweep over the columns with reduced costs a − u − v finds the cheapest
// augmenting path; the potentials u, v keep every reduced cost >= 0 and tight on the matching.
#include "remap/matching.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace remap {

std::vector<Rank> maxWeightMatching(const std::vector<std::vector<std::int64_t>>& weights) {
  const int n = static_cast<int>(weights.size());
  for (const auto& row : weights)
    if (static_cast<int>(row.size()) != n)
      throw std::invalid_argument("maxWeightMatching: expected a square matrix, a row has " +
                                  std::to_string(row.size()) + " entries for " + std::to_string(n) + " rows");
  if (n == 0) return {};
  constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max() / 4;
  auto cost = [&](int part, int proc) { return -weights[proc][part]; };
  // 1-based with a virtual column 0, as in the classic formulation.
  std::vector<std::int64_t> u(n + 1, 0), v(n + 1, 0);
  std::vector<int> row_of_col(n + 1, 0), way(n + 1, 0);
  for (int row = 1; row <= n; ++row) {
    row_of_col[0] = row;
    int col0 = 0;
    std::vector<std::int64_t> min_to(n + 1, kInf);
    std::vector<char> used(n + 1, 0);
    do {
      used[col0] = 1;
      const int r = row_of_col[col0];
      std::int64_t delta = kInf;
      int col1 = 0;
      for (int col = 1; col <= n; ++col) {
        if (used[col]) continue;
        const std::int64_t reduced = cost(r - 1, col - 1) - u[r] - v[col];
        if (reduced < min_to[col]) {
          min_to[col] = reduced;
          way[col] = col0;
        }
        if (min_to[col] < delta) {
          delta = min_to[col];
          col1 = col;
        }
      }
      for (int col = 0; col <= n; ++col) {
        if (used[col]) {
          u[row_of_col[col]] += delta;
          v[col] -= delta;
        } else {
          min_to[col] -= delta;
        }
      }
      col0 = col1;
    } while (row_of_col[col0] != 0);
    do {  // flip the augmenting path
      const int col1 = way[col0];
      row_of_col[col0] = row_of_col[col1];
      col0 = col1;
    } while (col0 != 0);
  }
  std::vector<Rank> processor_of_part(n, kNoRank);
  for (int col = 1; col <= n; ++col) processor_of_part[row_of_col[col] - 1] = col - 1;
  return processor_of_part;
}

std::int64_t matchingWeight(const std::vector<std::vector<std::int64_t>>& weights,
                            const std::vector<Rank>& processor_of_part) {
  std::int64_t sum = 0;
  for (size_t j = 0; j < processor_of_part.size(); ++j) sum += weights[processor_of_part[j]][j];
  return sum;
}

}  // namespace remap
