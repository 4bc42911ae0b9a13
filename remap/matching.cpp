// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The Hungarian algorithm itself lives in the partitioner (partitioner/assignment.h), which
// relabels parts with it too.
#include "remap/matching.h"

#include <cstddef>

#include "partitioner/assignment.h"

namespace remap {

std::vector<Rank> maxWeightMatching(const std::vector<std::vector<std::int64_t>>& weights) {
  const std::vector<hgp::PartId> processor_of_part = hgp::maxWeightAssignment(weights);
  return {processor_of_part.begin(), processor_of_part.end()};
}

std::int64_t matchingWeight(const std::vector<std::vector<std::int64_t>>& weights,
                            const std::vector<Rank>& processor_of_part) {
  std::int64_t sum = 0;
  for (std::size_t j = 0; j < processor_of_part.size(); ++j) sum += weights[processor_of_part[j]][j];
  return sum;
}

}  // namespace remap
