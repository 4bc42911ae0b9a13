// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// From-scratch metrics; deliberately simple (a marker array per net), never incremental.
#include "partitioner/metrics.h"

#include <algorithm>
#include <cmath>

namespace hgp {

namespace {
// λ(n) for every net, computed with a per-part stamp.
template <typename F>
void forEachConnectivity(const Hypergraph& hg, std::span<const PartId> parts, F&& f) {
  PartId k = 0;
  for (PartId p : parts) k = std::max(k, p + 1);
  std::vector<NetId> stamp(static_cast<size_t>(k), kInvalidNet);
  for (NetId n = 0; n < hg.numNets(); ++n) {
    int lambda = 0;
    for (VertexId v : hg.pins(n)) {
      const PartId p = parts[v];
      if (stamp[p] != n) {
        stamp[p] = n;
        ++lambda;
      }
    }
    f(n, lambda);
  }
}
}  // namespace

Weight km1(const Hypergraph& hg, std::span<const PartId> parts) {
  Weight total = 0;
  forEachConnectivity(hg, parts, [&](NetId n, int lambda) { total += hg.netCost(n) * (lambda - 1); });
  return total;
}

Weight cutNets(const Hypergraph& hg, std::span<const PartId> parts) {
  Weight total = 0;
  forEachConnectivity(hg, parts, [&](NetId n, int lambda) {
    if (lambda > 1) total += hg.netCost(n);
  });
  return total;
}

Weight objectiveValue(const Hypergraph& hg, std::span<const PartId> parts, Objective objective) {
  return objective == Objective::Cut ? cutNets(hg, parts) : km1(hg, parts);
}

std::vector<Weight> partWeights(const Hypergraph& hg, std::span<const PartId> parts, PartId k) {
  std::vector<Weight> weights(static_cast<size_t>(k), 0);
  for (VertexId v = 0; v < hg.numVertices(); ++v) weights[parts[v]] += hg.vertexWeight(v);
  return weights;
}

Weight perfectPartWeight(Weight total, PartId k) { return total / k + (total % k != 0); }

Weight maxPartWeight(Weight total, PartId k, double epsilon) {
  const long double bound = (1.0L + epsilon) * static_cast<long double>(perfectPartWeight(total, k));
  // No part can weigh more than the total, which is at most kMaxTotalWeight: a larger bound (a
  // huge epsilon) is clamped there instead of overflowing.
  return static_cast<Weight>(std::min(std::floor(bound + 1e-9L), static_cast<long double>(kMaxTotalWeight)));
}

double imbalance(const Hypergraph& hg, std::span<const PartId> parts, PartId k) {
  const Weight perfect = perfectPartWeight(hg.totalVertexWeight(), k);
  if (perfect == 0) return 0.0;
  const auto weights = partWeights(hg, parts, k);
  const Weight heaviest = *std::max_element(weights.begin(), weights.end());
  return static_cast<double>(heaviest) / static_cast<double>(perfect) - 1.0;
}

bool isFeasible(const Hypergraph& hg, std::span<const PartId> parts, PartId k, double epsilon) {
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), k, epsilon);
  for (Weight w : partWeights(hg, parts, k))
    if (w > bound) return false;
  return true;
}

std::string validatePartition(const Hypergraph& hg, std::span<const PartId> parts, PartId k) {
  if (static_cast<VertexId>(parts.size()) != hg.numVertices())
    return std::to_string(parts.size()) + " parts for " + std::to_string(hg.numVertices()) + " vertices";
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (parts[v] < 0 || parts[v] >= k)
      return "vertex " + std::to_string(v) + " in part " + std::to_string(parts[v]) + ", outside [0, " +
             std::to_string(k) + ")";
    if (hg.isFixed(v) && hg.fixedPart(v) != parts[v])
      return "vertex " + std::to_string(v) + " fixed to part " + std::to_string(hg.fixedPart(v)) +
             " but placed in part " + std::to_string(parts[v]);
  }
  return {};
}

}  // namespace hgp
