// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/direct_kway.h"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "partitioner/coarsening.h"
#include "partitioner/kway_vcycle.h"

namespace hgp {

VertexId directContractionLimit(const Options& options) {
  const std::int64_t limit = std::int64_t{std::max<VertexId>(1, options.contraction_limit / 2)} * options.k;
  return static_cast<VertexId>(std::min<std::int64_t>(limit, std::numeric_limits<VertexId>::max()));
}

std::vector<PartId> directKway(const Hypergraph& hg, const Options& options, Weight max_part_weight,
                               const CoarsestPartitioner& partition_coarsest, Random& rng) {
  const PartId k = options.k;
  const VertexId limit = directContractionLimit(options);
  // 1. coarsening, free
  const Hierarchy h = coarsenHierarchy(hg, limit, clusterWeightCap(hg.totalVertexWeight(), limit), nullptr, rng);
  // 2. initial K-way partition of the coarsest level
  std::vector<PartId> parts = partition_coarsest(h.coarsest(hg), rng);
  if (h.levels.empty()) return parts;
  // 3. uncoarsening with K-way refinement
  return kwayUncoarsen(hg, h, k, std::move(parts), max_part_weight, options, rng);
}

}  // namespace hgp
