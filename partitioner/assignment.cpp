// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Row by row of the cost matrix a = −W (transposed: the sweep's rows are our columns), a
// Dijkstra-like sweep with reduced costs a − u − v finds the cheapest augmenting path; the
// potentials u, v keep every reduced cost >= 0 and tight on the matching.
#include "partitioner/assignment.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace hgp {

std::vector<PartId> maxWeightAssignment(const std::vector<std::vector<Weight>>& weights) {
  const int n = static_cast<int>(weights.size());
  for (const auto& row : weights)
    if (static_cast<int>(row.size()) != n)
      throw std::invalid_argument("maxWeightAssignment: expected a square matrix, a row has " +
                                  std::to_string(row.size()) + " entries for " + std::to_string(n) + " rows");
  if (n == 0) return {};
  constexpr Weight kInf = std::numeric_limits<Weight>::max() / 4;
  // The sweep reads, for one of its rows, the cost to every column: −W transposed into one
  // contiguous block, so that its inner loop streams instead of jumping between n row vectors
  // (at K = 2048 the strided reads were most of the time).
  std::vector<Weight> cost(static_cast<size_t>(n) * n);
  for (int row = 0; row < n; ++row)
    for (int column = 0; column < n; ++column) cost[static_cast<size_t>(column) * n + row] = -weights[row][column];
  // 1-based with a virtual column 0, as in the classic formulation.
  std::vector<Weight> u(n + 1, 0), v(n + 1, 0), min_to(n + 1);
  std::vector<int> row_of_col(n + 1, 0), way(n + 1, 0);
  std::vector<char> used(n + 1);
  for (int row = 1; row <= n; ++row) {
    row_of_col[0] = row;
    int col0 = 0;
    std::fill(min_to.begin(), min_to.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[col0] = 1;
      const int r = row_of_col[col0];
      const Weight* cost_r = cost.data() + static_cast<size_t>(r - 1) * n;  // cost_r[col - 1], col in 1..n
      const Weight u_r = u[r];
      Weight delta = kInf;
      int col1 = 0;
      for (int col = 1; col <= n; ++col) {
        if (used[col]) continue;
        const Weight reduced = cost_r[col - 1] - u_r - v[col];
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
  // The sweep above matches columns (cost's first argument) to rows; report row_of_column.
  std::vector<PartId> row_of_column(n, kInvalidPart);
  for (int col = 1; col <= n; ++col) row_of_column[row_of_col[col] - 1] = col - 1;
  return row_of_column;
}

}  // namespace hgp
