// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Exact maximum-weight assignment (the Hungarian algorithm with potentials, O(n³)) on a square
// matrix: choose one row per column, each row once, maximizing the sum of the chosen weights.
// The partitioner uses it to relabel parts so that vertices fixed to a label land in the part that
// already suits them; the remap layer uses it to give screen parts to processors.
#pragma once

#include <vector>

#include "partitioner/types.h"

namespace hgp {

// weights[row][column], n × n. Returns row_of_column (a permutation of 0..n-1).
// Throws std::invalid_argument when the matrix is not square.
std::vector<PartId> maxWeightAssignment(const std::vector<std::vector<Weight>>& weights);

}  // namespace hgp
