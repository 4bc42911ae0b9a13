// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// partition(): checks, recursive bisection, direct K-way refinement, rebalancing when needed,
// and the final metrics, which are recomputed from scratch rather than trusted from the search.
#include "partitioner/partitioner.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "partitioner/community_detection.h"
#include "partitioner/kway_flows.h"
#include "partitioner/kway_refiner.h"
#include "partitioner/kway_vcycle.h"
#include "partitioner/metrics.h"
#include "partitioner/partitioned_hypergraph.h"
#include "partitioner/recursive_bisection.h"

namespace hgp {

namespace {

// Why no partition can meet the bound, when that can be told without searching.
std::string provablyInfeasible(const Hypergraph& hg, PartId k, Weight bound) {
  std::vector<Weight> fixed_weight(k, 0);
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (hg.vertexWeight(v) > bound)
      return "vertex " + std::to_string(v + 1) + " weighs " + std::to_string(hg.vertexWeight(v)) +
             ", more than the part bound (1+eps)*ceil(W/k) = " + std::to_string(bound);
    if (hg.isFixed(v)) fixed_weight[hg.fixedPart(v)] += hg.vertexWeight(v);
  }
  for (PartId p = 0; p < k; ++p)
    if (fixed_weight[p] > bound)
      return "the vertices fixed to part " + std::to_string(p) + " weigh " + std::to_string(fixed_weight[p]) +
             ", more than the part bound " + std::to_string(bound);
  return {};
}

}  // namespace

Result partition(const Hypergraph& hg, Options options) {
  options.applyPreset();
  options.validate();
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    if (hg.fixedPart(v) >= options.k)
      throw std::invalid_argument("vertex " + std::to_string(v + 1) + " is fixed to part " +
                                  std::to_string(hg.fixedPart(v)) + ", outside [0, " + std::to_string(options.k) + ")");

  const PartId k = options.k;
  RecursionTargets targets;
  targets.epsilon = options.epsilon;
  targets.perfect_part_weight = perfectPartWeight(hg.totalVertexWeight(), k);
  targets.max_part_weight = maxPartWeight(hg.totalVertexWeight(), k, options.epsilon);

  Result result;
  result.parts.assign(hg.numVertices(), 0);
  if (k > 1) {
    Random rng(options.seed);
    std::vector<VertexId> identity(hg.numVertices());
    for (VertexId v = 0; v < hg.numVertices(); ++v) identity[v] = v;
    std::vector<PartId> communities;
    if (options.communities > 0) communities = detectCommunities(hg, CommunityOptions{}, rng);
    recursiveBisection(hg, identity, communities, 0, k, targets, options, rng, result.parts);

    // K-way state holds a pin count per (net, part); past this size the recursive bisection's
    // partition is returned as it is (only for K far above |V|, where most parts stay empty).
    constexpr std::size_t kMaxPinCounts = std::size_t{1} << 27;
    if (static_cast<std::size_t>(std::max<NetId>(1, hg.numNets())) * static_cast<std::size_t>(k) > kMaxPinCounts) {
      options.kway_vcycles = options.kway_passes = options.kway_flow_rounds = -1;
    } else if (!isFeasible(hg, result.parts, k, options.epsilon)) {
      PartitionedHypergraph phg(hg, k, std::move(result.parts));
      rebalance(phg, targets.max_part_weight);
      result.parts = phg.parts();
    }
    if (options.kway_vcycles > 0) {
      for (int c = 0; c < options.kway_vcycles; ++c)
        kwayVcycle(hg, k, result.parts, targets.max_part_weight, options, rng);
    } else if (options.kway_passes > 0) {
      PartitionedHypergraph phg(hg, k, std::move(result.parts));
      kwayRefine(phg, targets.max_part_weight, options.kway_passes, rng);
      result.parts = phg.parts();
    }
    if (options.kway_flow_rounds > 0)
      kwayFlowRefine(hg, k, result.parts, targets.max_part_weight, options.kway_flow_rounds, rng);
  }

  if (const std::string problem = validatePartition(hg, result.parts, k); !problem.empty())
    throw std::logic_error("partitioner produced an invalid partition: " + problem);
  result.km1 = km1(hg, result.parts);
  result.cut = cutNets(hg, result.parts);
  result.imbalance = imbalance(hg, result.parts, k);
  result.feasible = isFeasible(hg, result.parts, k, options.epsilon);
  if (!result.feasible) {
    result.infeasible_reason = provablyInfeasible(hg, k, targets.max_part_weight);
    if (result.infeasible_reason.empty())
      result.infeasible_reason = "no partition within the bound (1+eps)*ceil(W/k) = " +
                                 std::to_string(targets.max_part_weight) + " was found";
  }
  return result;
}

}  // namespace hgp
