// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/refinement.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "partitioner/annealing.h"
#include "partitioner/kway_refiner.h"
#include "partitioner/partitioned_hypergraph.h"
#include "partitioner/random.h"

namespace hgp {
namespace {

void checkStart(const Hypergraph& hg, PartId k, const std::vector<PartId>& parts) {
  if (parts.size() != static_cast<size_t>(hg.numVertices()))
    throw std::invalid_argument("refine: a start of " + std::to_string(parts.size()) + " parts for " +
                                std::to_string(hg.numVertices()) + " vertices");
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (parts[v] < 0 || parts[v] >= k)
      throw std::invalid_argument("refine: vertex " + std::to_string(v) + " in part " + std::to_string(parts[v]) +
                                  ", outside [0, " + std::to_string(k) + ")");
    if (hg.isFixed(v) && hg.fixedPart(v) != parts[v])
      throw std::invalid_argument("refine: fixed vertex " + std::to_string(v) + " outside its part");
  }
}

}  // namespace

Refinement refine(const Hypergraph& hg, PartId k, std::span<const std::vector<PartId>> starts,
                  const RefinementOptions& options, std::optional<Incumbent> to_beat) {
  const std::vector<Weight>& bounds = options.max_part_weight;
  if (bounds.size() != 1 && bounds.size() != static_cast<size_t>(k))
    throw std::invalid_argument("refine: " + std::to_string(bounds.size()) + " part bounds for k = " + std::to_string(k));
  const PartCapacity capacity = bounds.size() == 1 ? PartCapacity(bounds.front()) : PartCapacity(std::span<const Weight>(bounds));
  Random rng(options.seed);
  Weight best_km1 = to_beat ? to_beat->km1 : -1;
  bool best_feasible = to_beat && to_beat->feasible;
  std::optional<PartitionedHypergraph> leader;
  for (const std::vector<PartId>& start : starts) {
    checkStart(hg, k, start);
    PartitionedHypergraph phg(hg, k, start);
    const bool feasible = rebalance(phg, capacity);
    if (options.start_passes > 0) kwayRefine(phg, capacity, options.start_passes, rng);
    const Weight km1 = phg.km1();
    if (best_km1 < 0 || (feasible && !best_feasible) || (feasible == best_feasible && km1 < best_km1)) {
      best_km1 = km1;
      best_feasible = feasible;
      leader.emplace(std::move(phg));
    }
  }
  Refinement out;
  if (!leader) return out;
  if (options.best_passes > 0) kwayRefine(*leader, capacity, options.best_passes, rng);
  if (options.fm_passes > 0) kwayFm(*leader, capacity, options.fm_passes, 250, rng);
  if (options.anneal_moves > 0) {
    anneal(*leader, capacity, options.anneal_moves, rng);
    if (options.start_passes > 0) kwayRefine(*leader, capacity, 1, rng);
  }
  out.parts = leader->parts();
  out.km1 = leader->km1();
  out.feasible = best_feasible;
  for (PartId p = 0; p < k && out.feasible; ++p) out.feasible = leader->partWeight(p) <= capacity.of(p);
  return out;
}

}  // namespace hgp
