// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// partition(): checks, isolated vertices grouped, recursive bisection, direct K-way refinement,
// rebalancing when needed, and the final metrics, which are recomputed from scratch rather than trusted from the search.
#include "partitioner/partitioner.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "partitioner/assignment.h"
#include "partitioner/community_detection.h"
#include "partitioner/direct_kway.h"
#include "partitioner/isolated_vertices.h"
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

constexpr std::size_t kMaxPinCounts = std::size_t{1} << 27;

bool kwayStateFits(const Hypergraph& hg, PartId k) {
  return static_cast<std::size_t>(std::max<NetId>(1, hg.numNets())) * static_cast<std::size_t>(k) <= kMaxPinCounts;
}

// Rebalancing when needed, then multilevel K-way cycles (or plain label propagation), then
// pairwise flows, as the options say.
void refineKway(const Hypergraph& hg, const Options& options, const RecursionTargets& targets, Random& rng,
                std::vector<PartId>& parts) {
  const PartId k = options.k;
  if (!isFeasible(hg, parts, k, options.epsilon)) {
    PartitionedHypergraph phg(hg, k, std::move(parts));
    rebalance(phg, targets.max_part_weight, options.objective);
    parts = phg.parts();
  }
  if (options.kway_vcycles > 0) {
    for (int c = 0; c < options.kway_vcycles; ++c) kwayVcycle(hg, k, parts, targets.max_part_weight, options, rng);
  } else if (options.kway_passes > 0) {
    PartitionedHypergraph phg(hg, k, std::move(parts));
    kwayRefine(phg, targets.max_part_weight, options.kway_passes, rng, options.objective);
    parts = phg.parts();
  }
  if (options.kway_flow_rounds > 0)
    kwayFlowRefine(hg, k, parts, targets.max_part_weight, options.kway_flow_rounds, rng, options.objective);
}

// Recursive bisection, then the K-way refinement the options ask for.
std::vector<PartId> recursiveKway(const Hypergraph& hg, const Options& options, const RecursionTargets& targets,
                                  Random& rng) {
  const PartId k = options.k;
  std::vector<PartId> parts(hg.numVertices(), 0);
  std::vector<VertexId> identity(hg.numVertices());
  for (VertexId v = 0; v < hg.numVertices(); ++v) identity[v] = v;
  // Split first, so that the K-way refinement's generator does not depend on how many runs the
  // recursive bisection made.
  Random refine_rng = rng.split();
  std::vector<PartId> communities;
  if (options.communities > 0) communities = detectCommunities(hg, CommunityOptions{}, rng);
  recursiveBisection(hg, identity, communities, 0, k, targets, options, rng, parts);

  // K-way state holds a pin count per (net, part); past this size the recursive bisection's
  // partition is returned as it is (only for K far above |V|, where most parts stay empty).
  if (!kwayStateFits(hg, k)) return parts;
  refineKway(hg, options, targets, refine_rng, parts);
  return parts;
}

// The K-way search as options.mode says: recursive bisection of the input, or a direct
// multilevel K-way run with recursive bisection on its coarsest level (for K > 2 and an input
// above the direct contraction limit; else the two are the same), then the K-way refinement.
std::vector<PartId> partitionKway(const Hypergraph& hg, const Options& options, const RecursionTargets& targets,
                                  Random& rng) {
  // Direct refines K-way at every level, so it needs the K-way state (a pin count per net and part).
  if (options.mode != Mode::Direct || options.k <= 2 || hg.numVertices() <= directContractionLimit(options) ||
      !kwayStateFits(hg, options.k))
    return recursiveKway(hg, options, targets, rng);
  Random refine_rng = rng.split();
  std::vector<PartId> parts = directKway(
      hg, options, targets.max_part_weight,
      [&](const Hypergraph& coarsest, Random& coarse_rng) { return recursiveKway(coarsest, options, targets, coarse_rng); },
      rng);
  // The direct run's way up is a multilevel K-way cycle already: one fewer follows. It has no
  // flows, which recursive bisection runs at every level of every bisection: where the options
  // ask for those, at least one round of pairwise K-way flows takes their place.
  Options after = options;
  after.kway_vcycles = std::max(-1, options.kway_vcycles - 1);
  if (after.kway_vcycles == 0) after.kway_vcycles = -1;
  if (options.flow_rounds > 0) after.kway_flow_rounds = std::max(1, options.kway_flow_rounds);
  refineKway(hg, after, targets, refine_rng, parts);
  return parts;
}

// A second start for hypergraphs with fixed vertices. Recursive bisection must put the parts
// below ⌊K/2⌋ on one side, so which fixed labels share a side is decided by their numbers, not by
// the hypergraph. Here every vertex is first partitioned as if free; then each fixed label f is
// given the part j that maximizes W(f, j) = Σ c(n) over nets n of f's vertices that part j
// already touches (an exact maximum-weight assignment), the fixed vertices are moved home, and
// the K-way refinement repairs the rest. This is the two-phase model's matching, applied inside
// a one-phase partitioner.
std::vector<PartId> relabeledFreeStart(const Hypergraph& hg, const Options& options, const RecursionTargets& targets,
                                       Random& rng) {
  const PartId k = options.k;
  Hypergraph free = hg;
  free.setFixedParts({});
  std::vector<PartId> parts = partitionKway(free, options, targets, rng);
  const PartitionedHypergraph phg(free, k, parts);
  std::vector<std::vector<Weight>> affinity(k, std::vector<Weight>(k, 0));
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    const PartId f = hg.fixedPart(v);
    if (f == kInvalidPart) continue;
    for (NetId n : hg.nets(v))
      for (PartId j = 0; j < k; ++j)
        if (phg.pinCount(n, j) - (parts[v] == j ? 1 : 0) > 0) affinity[f][j] += hg.netCost(n);
  }
  const std::vector<PartId> label_of_part = maxWeightAssignment(affinity);
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    parts[v] = hg.isFixed(v) ? hg.fixedPart(v) : label_of_part[parts[v]];
  refineKway(hg, options, targets, rng, parts);
  return parts;
}

// The search: recursive bisection and K-way refinement, and for fixed vertices the relabeled
// free start when it does better.
std::vector<PartId> searchParts(const Hypergraph& hg, const Options& options, const RecursionTargets& targets) {
  const PartId k = options.k;
  Random rng(options.seed);
  std::vector<PartId> parts = partitionKway(hg, options, targets, rng);
  if (options.relabel_start > 0 && hg.hasFixedVertices() && kwayStateFits(hg, k)) {
    Random relabel_rng = rng.split();
    std::vector<PartId> candidate = relabeledFreeStart(hg, options, targets, relabel_rng);
    const bool feasible = isFeasible(hg, parts, k, options.epsilon);
    const bool candidate_feasible = isFeasible(hg, candidate, k, options.epsilon);
    if (candidate_feasible > feasible ||
        (candidate_feasible == feasible &&
         objectiveValue(hg, candidate, options.objective) < objectiveValue(hg, parts, options.objective)))
      parts = std::move(candidate);
  }
  return parts;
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
  if (k > 1 && worthGroupingIsolated(hg)) {
    const IsolatedGrouping grouping = groupFreeIsolated(hg, isolatedGroupBound(hg, k, targets.max_part_weight));
    result.parts = expandGrouping(grouping, searchParts(grouping.compact, options, targets));
    rebalanceWithIsolated(hg, k, targets.max_part_weight, result.parts);
  } else if (k > 1) {
    result.parts = searchParts(hg, options, targets);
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
