// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/kway_flows.h"

#include <algorithm>
#include <map>

#include "partitioner/bisection.h"
#include "partitioner/flow_refiner.h"

namespace hgp {

namespace {

constexpr PartId kMaxPairsPerNet = 8;  // a net in more parts adds every pair: cap the quadratic cost

// Cut cost between every pair of parts (a < b), from the nets touching both (under cut, from the
// nets touching only those two: the others cannot become uncut by a move between them).
std::vector<std::pair<Weight, std::pair<PartId, PartId>>> cutPairs(const Hypergraph& hg, PartId k,
                                                                   const std::vector<PartId>& parts,
                                                                   Objective objective) {
  std::map<std::pair<PartId, PartId>, Weight> cost;
  std::vector<NetId> stamp(k, kInvalidNet);
  std::vector<PartId> present;
  for (NetId e = 0; e < hg.numNets(); ++e) {
    present.clear();
    for (VertexId v : hg.pins(e))
      if (stamp[parts[v]] != e) {
        stamp[parts[v]] = e;
        present.push_back(parts[v]);
      }
    if (present.size() < 2 || static_cast<PartId>(present.size()) > kMaxPairsPerNet) continue;
    if (objective == Objective::Cut && present.size() > 2) continue;
    std::sort(present.begin(), present.end());
    for (std::size_t i = 0; i < present.size(); ++i)
      for (std::size_t j = i + 1; j < present.size(); ++j) cost[{present[i], present[j]}] += hg.netCost(e);
  }
  std::vector<std::pair<Weight, std::pair<PartId, PartId>>> pairs;
  for (const auto& [pair, c] : cost) pairs.push_back({c, pair});
  std::stable_sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  return pairs;
}

}  // namespace

Weight kwayFlowRefine(const Hypergraph& hg, PartId k, std::vector<PartId>& parts, Weight max_part_weight, int rounds,
                      Random& rng, Objective objective) {
  if (k < 2 || rounds <= 0) return 0;
  Weight total_gain = 0;
  std::vector<VertexId> local(hg.numVertices(), kInvalidVertex);
  std::vector<NetId> net_stamp(hg.numNets(), kInvalidNet);
  FlowOptions flow;
  flow.rounds = rounds;
  for (const auto& [pair_cost, pair] : cutPairs(hg, k, parts, objective)) {
    const auto [a, b] = pair;
    // Sub-hypergraph of a ∪ b: side 0 = a, side 1 = b; fixed vertices keep their side.
    std::vector<VertexId> vertices;
    for (VertexId v = 0; v < hg.numVertices(); ++v)
      if (parts[v] == a || parts[v] == b) {
        local[v] = static_cast<VertexId>(vertices.size());
        vertices.push_back(v);
      }
    const VertexId n = static_cast<VertexId>(vertices.size());
    std::vector<Weight> weights(n);
    std::vector<PartId> fixed(n, kInvalidPart);
    std::vector<Side> side(n);
    for (VertexId i = 0; i < n; ++i) {
      const VertexId v = vertices[i];
      weights[i] = hg.vertexWeight(v);
      side[i] = parts[v] == a ? 0 : 1;
      if (hg.isFixed(v)) fixed[i] = side[i];
    }
    std::vector<std::int64_t> offsets{0};
    std::vector<VertexId> pins;
    std::vector<Weight> costs;
    for (VertexId v : vertices)
      for (NetId e : hg.nets(v)) {
        if (net_stamp[e] == e) continue;
        net_stamp[e] = e;
        const std::size_t start = pins.size();
        for (VertexId u : hg.pins(e))
          if (local[u] != kInvalidVertex) pins.push_back(local[u]);
        const bool outside = pins.size() - start < static_cast<std::size_t>(hg.netSize(e));
        if (pins.size() - start < 2 || (objective == Objective::Cut && outside)) {
          pins.resize(start);
          continue;
        }
        offsets.push_back(static_cast<std::int64_t>(pins.size()));
        costs.push_back(hg.netCost(e));
      }
    for (VertexId v : vertices)
      for (NetId e : hg.nets(v)) net_stamp[e] = kInvalidNet;
    const Hypergraph sub(n, std::move(offsets), std::move(pins), std::move(weights), std::move(costs), std::move(fixed));
    BisectionBounds bounds;
    bounds.max_weight[0] = bounds.max_weight[1] = max_part_weight;
    bounds.split = 1;
    const Weight gain = flowRefine(sub, bounds, side, flow, rng);
    if (gain > 0) {
      total_gain += gain;
      for (VertexId i = 0; i < n; ++i) parts[vertices[i]] = side[i] == 0 ? a : b;
    }
    for (VertexId v : vertices) local[v] = kInvalidVertex;
  }
  return total_gain;
}

}  // namespace hgp
