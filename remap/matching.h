// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The second phase of the two-phase models (thesis §5.1.1): parts of a screen partition are
// assigned to processors by an exact maximum-weight perfect bipartite matching on
//   W(i, j) = Σ cost of the clusters stored on processor i whose footprint covers part j,
// so that as many bytes as possible are already where they are needed. Solved by the Hungarian
// algorithm with potentials (shortest augmenting paths), O(K³); maximizing W is minimizing −W.
#pragma once

#include <cstdint>
#include <vector>

#include "remap/types.h"

namespace remap {

// weights[i][j]: processor i, part j; a K × K matrix. Returns processor_of_part (a permutation).
// Throws std::invalid_argument when the matrix is not square.
std::vector<Rank> maxWeightMatching(const std::vector<std::vector<std::int64_t>>& weights);

std::int64_t matchingWeight(const std::vector<std::vector<std::int64_t>>& weights,
                            const std::vector<Rank>& processor_of_part);

}  // namespace remap
