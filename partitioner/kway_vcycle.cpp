// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/kway_vcycle.h"

#include <algorithm>

#include "partitioner/coarsening.h"
#include "partitioner/kway_refiner.h"
#include "partitioner/partitioned_hypergraph.h"

namespace hgp {

namespace {

void refineLevel(const Hypergraph& level, PartId k, std::vector<PartId>& parts, Weight max_part_weight,
                 const Options& options, Random& rng) {
  PartitionedHypergraph phg(level, k, std::move(parts));
  kwayRefine(phg, max_part_weight, options.kway_passes, rng, options.objective);
  kwayFm(phg, max_part_weight, options.kway_passes, options.fm_stop_moves, rng, options.objective);
  parts = phg.parts();
}

}  // namespace

std::vector<PartId> kwayUncoarsen(const Hypergraph& hg, const Hierarchy& h, PartId k, std::vector<PartId> parts,
                                  Weight max_part_weight, const Options& options, Random& rng) {
  for (std::size_t i = h.levels.size(); i-- > 0;) {
    refineLevel(h.levels[i], k, parts, max_part_weight, options, rng);
    parts = projectToFiner(h, i, parts);
  }
  refineLevel(hg, k, parts, max_part_weight, options, rng);
  return parts;
}

void kwayVcycle(const Hypergraph& hg, PartId k, std::vector<PartId>& parts, Weight max_part_weight,
                const Options& options, Random& rng) {
  // Coarse enough that whole regions move, fine enough that every part keeps many vertices.
  const VertexId limit = std::max<VertexId>(options.contraction_limit, 20 * k);
  const Weight max_cluster_weight = std::max<Weight>(1, hg.totalVertexWeight() / limit);
  const Hierarchy h = coarsenHierarchy(hg, limit, max_cluster_weight, &parts, rng);
  std::vector<PartId> coarsest = h.levels.empty() ? std::move(parts) : h.level_parts.back();
  parts = kwayUncoarsen(hg, h, k, std::move(coarsest), max_part_weight, options, rng);
}

}  // namespace hgp
