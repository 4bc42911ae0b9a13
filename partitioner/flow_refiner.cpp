// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Network of one round (Lawler's construction): nodes s, t, one per region vertex and two per
// net touching the region, e_in → e_out with capacity c(n); a region pin v gets v → e_in and
// e_out → v of infinite capacity; a net with a pin outside the region on side 0 gets s → e_in,
// one with such a pin on side 1 gets e_out → t. A finite s-t cut then cuts exactly the nets
// e_in → e_out whose pins end up on both sides, so max flow = least cut of the touched nets.
// Region budgets: side s may give away at most max_weight[1 − s] − w(1 − s), so whatever the
// cut puts where, both sides stay within their bounds.
#include "partitioner/flow_refiner.h"

#include <algorithm>

#include "partitioner/max_flow.h"

namespace hgp {

namespace {

constexpr VertexId kNotInRegion = -1;

// Grows the region of side s by BFS from its boundary vertices, within `budget` weight.
void growRegion(const Hypergraph& hg, const std::vector<Side>& side, Side s, Weight budget, const FlowOptions& options,
                const std::vector<VertexId>& seeds, std::vector<VertexId>& region_id, std::vector<VertexId>& region,
                std::vector<int>& visited, int stamp) {
  std::vector<VertexId> queue;
  for (VertexId v : seeds)
    if (side[v] == s && visited[v] != stamp) {
      visited[v] = stamp;
      queue.push_back(v);
    }
  VertexId taken = 0;
  for (std::size_t head = 0; head < queue.size() && taken < options.max_region; ++head) {
    const VertexId v = queue[head];
    if (hg.vertexWeight(v) > budget) continue;
    budget -= hg.vertexWeight(v);
    region_id[v] = static_cast<VertexId>(region.size());
    region.push_back(v);
    ++taken;
    for (NetId e : hg.nets(v)) {
      if (hg.netSize(e) > options.large_net) continue;
      for (VertexId u : hg.pins(e))
        if (visited[u] != stamp && side[u] == s && !hg.isFixed(u)) {
          visited[u] = stamp;
          queue.push_back(u);
        }
    }
  }
}

// Among the minimum cuts of the solved network, picks the one that evens out the sides best:
// the source side must contain everything reachable from s and nothing that reaches t; the
// residual components in between are added in reverse topological order (each prefix is a
// minimum cut) and the most balanced prefix within the bounds is kept. Writes the region's sides.
void mostBalancedMinimumCut(const Hypergraph& hg, const MaxFlow& flow, const std::vector<VertexId>& region,
                            const BisectionBounds& bounds, const Weight weight[2], std::vector<Side>& side) {
  const auto from_source = flow.reachableFromSource(0);
  const auto to_sink = flow.reachingSink(1);
  const auto component = flow.residualComponents();
  std::int32_t components = 0;
  for (std::int32_t c : component) components = std::max(components, c + 1);
  std::vector<Weight> component_weight(components, 0);
  Weight side0 = weight[0];  // weight of side 0 with the region at the minimal source side
  for (std::size_t i = 0; i < region.size(); ++i) {
    const VertexId v = region[i];
    const MaxFlow::Node node = 2 + static_cast<MaxFlow::Node>(i);
    if (side[v] == 0) side0 -= hg.vertexWeight(v);
    if (from_source[node]) side0 += hg.vertexWeight(v);
    else if (!to_sink[node]) component_weight[component[node]] += hg.vertexWeight(v);
  }
  const Weight total = weight[0] + weight[1];
  auto quality = [&](Weight w0) {
    const Weight w[2] = {w0, total - w0};
    return bisectionQuality(0, w, bounds);
  };
  std::int32_t best_prefix = -1;  // components 0..best_prefix join the source side
  BisectionQuality best = quality(side0);
  for (std::int32_t c = 0; c < components; ++c) {
    if (component_weight[c] == 0) continue;
    side0 += component_weight[c];
    const BisectionQuality q = quality(side0);
    if (q < best) {
      best = q;
      best_prefix = c;
    }
  }
  for (std::size_t i = 0; i < region.size(); ++i) {
    const MaxFlow::Node node = 2 + static_cast<MaxFlow::Node>(i);
    const bool source = from_source[node] || (!to_sink[node] && component[node] <= best_prefix);
    side[region[i]] = source ? 0 : 1;
  }
}

}  // namespace

Weight flowRefine(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side,
                  const FlowOptions& options, Random& rng) {
  const VertexId n = hg.numVertices();
  Weight total_gain = 0;
  std::vector<VertexId> region_id(n, kNotInRegion);
  std::vector<int> visited(n, -1);  // == round: seen by this round's region growing
  std::vector<NetId> net_stamp(hg.numNets(), kInvalidNet);
  for (int round = 0; round < options.rounds; ++round) {
    Weight weight[2];
    sideWeights(hg, side, weight);

    // Boundary vertices (pins of cut nets), in random order, seed both regions.
    std::vector<VertexId> seeds;
    for (NetId e = 0; e < hg.numNets(); ++e) {
      const auto pins = hg.pins(e);
      bool cut = false;
      for (VertexId v : pins)
        if (side[v] != side[pins[0]]) {
          cut = true;
          break;
        }
      if (!cut) continue;
      for (VertexId v : pins)
        if (!hg.isFixed(v)) seeds.push_back(v);
    }
    rng.shuffle(std::span<VertexId>(seeds));
    std::vector<VertexId> region;
    // Beyond what the other side can absorb, a region may take `region_scale` times the slack
    // of the bounds; cuts that then break a bound are rejected below.
    const Weight slack = std::max<Weight>(0, (bounds.max_weight[0] + bounds.max_weight[1] - weight[0] - weight[1]) / 2);
    for (Side s = 0; s < 2; ++s) {
      const Weight budget = std::max<Weight>(0, bounds.max_weight[1 - s] - weight[1 - s]) +
                            static_cast<Weight>(options.region_scale * static_cast<double>(slack));
      growRegion(hg, side, s, budget, options, seeds, region_id, region, visited, round);
    }
    if (region.empty()) break;

    // Lawler network over the nets touching the region.
    MaxFlow flow(2 + static_cast<MaxFlow::Node>(region.size()));
    const MaxFlow::Node source = 0, sink = 1;
    Weight old_cut = 0;
    for (VertexId v : region) {
      for (NetId e : hg.nets(v)) {
        if (net_stamp[e] == e) continue;
        net_stamp[e] = e;
        bool pins_on[2] = {false, false}, outside_on[2] = {false, false};
        for (VertexId u : hg.pins(e)) {
          pins_on[side[u]] = true;
          if (region_id[u] == kNotInRegion) outside_on[side[u]] = true;
        }
        if (pins_on[0] && pins_on[1]) old_cut += hg.netCost(e);
        if (hg.netSize(e) == 2) {
          // A two-pin net is an undirected edge of capacity c(n): no net nodes needed.
          const auto pins = hg.pins(e);
          auto node = [&](VertexId u) {
            return region_id[u] != kNotInRegion ? 2 + region_id[u] : (side[u] == 0 ? source : sink);
          };
          const MaxFlow::Node a = node(pins[0]), b = node(pins[1]);
          if (a != b) {
            flow.addArc(a, b, hg.netCost(e));
            flow.addArc(b, a, hg.netCost(e));
          }
          continue;
        }
        const MaxFlow::Node in = flow.addNode(), out = flow.addNode();
        flow.addArc(in, out, hg.netCost(e));
        for (VertexId u : hg.pins(e))
          if (region_id[u] != kNotInRegion) {
            flow.addArc(2 + region_id[u], in, MaxFlow::kInfinity);
            flow.addArc(out, 2 + region_id[u], MaxFlow::kInfinity);
          }
        if (outside_on[0]) flow.addArc(source, in, MaxFlow::kInfinity);
        if (outside_on[1]) flow.addArc(out, sink, MaxFlow::kInfinity);
      }
    }
    const Weight min_cut = flow.solve(source, sink, old_cut);
    bool improved = false;
    if (min_cut < old_cut) {
      std::vector<Side> candidate = side;
      mostBalancedMinimumCut(hg, flow, region, bounds, weight, candidate);
      Weight w[2];
      sideWeights(hg, candidate, w);
      const BisectionQuality q = bisectionQuality(bisectionCut(hg, candidate), w, bounds);
      if (q < bisectionQuality(bisectionCut(hg, side), weight, bounds)) {
        total_gain += old_cut - min_cut;
        side = std::move(candidate);
        improved = true;
      }
    }
    for (VertexId v : region) region_id[v] = kNotInRegion;
    for (VertexId v : region)
      for (NetId e : hg.nets(v)) net_stamp[e] = kInvalidNet;
    if (!improved) break;
  }
  return total_gain;
}

}  // namespace hgp
