// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Network of one region (Lawler's construction): nodes s, t, one per region vertex and two per
// net touching the region, e_in → e_out with capacity c(n); a region pin v gets v → e_in and
// e_out → v of infinite capacity; a net with a pin outside the region on side 0 gets s → e_in,
// one with such a pin on side 1 gets e_out → t. A finite s-t cut then cuts exactly the nets
// e_in → e_out whose pins end up on both sides, so max flow = least cut of the touched nets.
// Region budgets: side s may give away at most max_weight[1 − s] − w(1 − s), so whatever the
// cut puts where, both sides stay within their bounds.
//
// Max flow costs more than linear time in the network's size, so a region is bounded in pins as
// well as vertices. When the boundary has more vertices than one region, the round covers it
// with pieces: each grows along the cut from a boundary vertex not yet covered (through boundary
// vertices only, up to half a region per side), then thickens into its sides; each piece is a
// compact stretch of the cut that a flow can reshape, and the cost grows linearly with the cut.
#include "partitioner/flow_refiner.h"

#include <algorithm>

#include "partitioner/max_flow.h"

namespace hgp {

namespace {

constexpr VertexId kNotInRegion = -1;

struct RegionLimits {
  Weight budget[2];       // weight each side's region may hold
  VertexId vertices;      // per side
  std::int64_t pins;      // per side
};

// Scratch of one flowRefine call: vertex and net stamps, the region and the boundary.
class FlowRegions {
 public:
  FlowRegions(const Hypergraph& hg)
      : _region_id(hg.numVertices(), kNotInRegion), _visited(hg.numVertices(), 0),
        _boundary(hg.numVertices(), 0), _net_stamp(hg.numNets(), 0), _net_seen(hg.numNets(), 0) {}

  // Boundary vertices (free pins of cut nets), each once, in random order.
  std::vector<VertexId> boundary(const Hypergraph& hg, const std::vector<Side>& side, Random& rng) {
    ++_boundary_stamp;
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
        if (!hg.isFixed(v) && _boundary[v] != _boundary_stamp) {
          _boundary[v] = _boundary_stamp;
          seeds.push_back(v);
        }
    }
    rng.shuffle(std::span<VertexId>(seeds));
    return seeds;
  }
  bool isBoundary(VertexId v) const { return _boundary[v] == _boundary_stamp; }

  // Along the cut from `start`: boundary vertices in BFS order, up to half the limits per side.
  std::vector<VertexId> stretchOfCut(const Hypergraph& hg, const std::vector<Side>& side, VertexId start,
                                     const RegionLimits& limits, VertexId large_net) {
    ++_visit_stamp;
    std::vector<VertexId> stretch;
    VertexId taken[2] = {0, 0};
    std::int64_t pins[2] = {0, 0};
    auto take = [&](VertexId u) {
      _visited[u] = _visit_stamp;
      ++taken[side[u]];
      pins[side[u]] += static_cast<std::int64_t>(hg.nets(u).size());
      stretch.push_back(u);
    };
    take(start);
    for (std::size_t head = 0; head < stretch.size(); ++head)
      for (NetId e : hg.nets(stretch[head])) {
        if (hg.netSize(e) > large_net || !firstScan(e)) continue;
        for (VertexId u : hg.pins(e))
          if (_visited[u] != _visit_stamp && isBoundary(u) && _region_id[u] == kNotInRegion &&
              2 * taken[side[u]] < limits.vertices && 2 * pins[side[u]] < limits.pins)
            take(u);
      }
    return stretch;
  }

  // Grows the region of side s by BFS from `seeds` (those on side s), within the limits.
  void grow(const Hypergraph& hg, const std::vector<Side>& side, Side s, const RegionLimits& limits,
            VertexId large_net, const std::vector<VertexId>& seeds) {
    ++_visit_stamp;
    std::vector<VertexId> queue;
    for (VertexId v : seeds)
      if (side[v] == s && _visited[v] != _visit_stamp && _region_id[v] == kNotInRegion) {
        _visited[v] = _visit_stamp;
        queue.push_back(v);
      }
    Weight budget = limits.budget[s];
    std::int64_t pins = 0;
    VertexId taken = 0;
    for (std::size_t head = 0; head < queue.size() && taken < limits.vertices && pins < limits.pins; ++head) {
      const VertexId v = queue[head];
      if (hg.vertexWeight(v) > budget) continue;
      budget -= hg.vertexWeight(v);
      _region_id[v] = static_cast<VertexId>(_region.size());
      _region.push_back(v);
      ++taken;
      pins += static_cast<std::int64_t>(hg.nets(v).size());
      for (NetId e : hg.nets(v)) {
        if (hg.netSize(e) > large_net || !firstScan(e)) continue;
        for (VertexId u : hg.pins(e))
          if (_visited[u] != _visit_stamp && side[u] == s && !hg.isFixed(u) && _region_id[u] == kNotInRegion) {
            _visited[u] = _visit_stamp;
            queue.push_back(u);
          }
      }
    }
  }

  // A search scans each net's pins once: what a second scan could add, the first already added
  // or will never add (the limits only tighten). Without this a net of p pins in the region
  // costs p² pin visits, which made the searches most of the time on SAT formulas.
  bool firstScan(NetId e) {
    if (_net_seen[e] == _visit_stamp) return false;
    _net_seen[e] = _visit_stamp;
    return true;
  }

  const std::vector<VertexId>& region() const { return _region; }
  VertexId regionId(VertexId v) const { return _region_id[v]; }
  void clearRegion() {
    for (VertexId v : _region) _region_id[v] = kNotInRegion;
    _region.clear();
  }
  // True the first time net e is met since the last call of newNetStamp().
  bool firstVisit(NetId e) {
    if (_net_stamp[e] == _net_stamp_value) return false;
    _net_stamp[e] = _net_stamp_value;
    return true;
  }
  void newNetStamp() { ++_net_stamp_value; }

 private:
  std::vector<VertexId> _region_id;
  std::vector<VertexId> _region;
  std::vector<std::int32_t> _visited, _boundary;
  std::vector<std::int32_t> _net_stamp, _net_seen;  // _net_seen: the _visit_stamp of a net's last scan
  std::int32_t _visit_stamp = 0, _boundary_stamp = 0, _net_stamp_value = 0;
};

// Among the minimum cuts of the solved network, picks the one that evens out the sides best:
// the source side must contain everything reachable from s and nothing that reaches t; the
// residual components in between are added in reverse topological order (each prefix is a
// minimum cut) and the most balanced prefix within the bounds is kept. Writes the region's sides.
void mostBalancedMinimumCut(const Hypergraph& hg, const MaxFlow& flow, const std::vector<VertexId>& region,
                            const BisectionBounds& bounds, const Weight weight[2], std::vector<Side>& region_side) {
  const auto from_source = flow.reachableFromSource(0);
  const auto to_sink = flow.reachingSink(1);
  const auto component = flow.residualComponents();
  std::int32_t components = 0;
  for (std::int32_t c : component) components = std::max(components, c + 1);
  std::vector<Weight> component_weight(components, 0);
  Weight side0 = weight[0];  // weight of side 0 with the region at the minimal source side
  for (std::size_t i = 0; i < region.size(); ++i) {
    const MaxFlow::Node node = 2 + static_cast<MaxFlow::Node>(i);
    if (region_side[i] == 0) side0 -= hg.vertexWeight(region[i]);
    if (from_source[node]) side0 += hg.vertexWeight(region[i]);
    else if (!to_sink[node]) component_weight[component[node]] += hg.vertexWeight(region[i]);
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
    region_side[i] = source ? 0 : 1;
  }
}

// Builds the region's network, solves it and, when the most balanced minimum cut is a better
// bisection, applies it. Updates `weight` and `cut`; returns the cut reduction (0 if none).
Weight improveRegion(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side, FlowRegions& regions,
                     Weight weight[2], Weight& cut) {
  const std::vector<VertexId>& region = regions.region();
  MaxFlow flow(2 + static_cast<MaxFlow::Node>(region.size()));
  const MaxFlow::Node source = 0, sink = 1;
  auto node = [&](VertexId u) {
    return regions.regionId(u) != kNotInRegion ? 2 + regions.regionId(u) : (side[u] == 0 ? source : sink);
  };
  Weight old_cut = 0, always_cut = 0;
  regions.newNetStamp();
  for (VertexId v : region) {
    for (NetId e : hg.nets(v)) {
      if (!regions.firstVisit(e)) continue;
      bool pins_on[2] = {false, false}, outside_on[2] = {false, false};
      VertexId region_pins = 0, last_region_pin = 0;
      for (VertexId u : hg.pins(e)) {
        pins_on[side[u]] = true;
        if (regions.regionId(u) == kNotInRegion) {
          outside_on[side[u]] = true;
        } else {
          ++region_pins;
          last_region_pin = u;
        }
      }
      const Weight c = hg.netCost(e);
      if (pins_on[0] && pins_on[1]) old_cut += c;
      if (outside_on[0] && outside_on[1]) {
        // Pins outside on both sides: cut by every bisection of the region, the same c(n) in
        // every s-t cut, so it changes no minimum cut and needs no nodes.
        always_cut += c;
        continue;
      }
      if (region_pins == 1) {
        // One pin u in the region: the net is cut iff u leaves the side of the others, an
        // arc s → u (or u → t) of capacity c(n) instead of two net nodes.
        if (outside_on[0]) flow.addArc(source, node(last_region_pin), c);
        if (outside_on[1]) flow.addArc(node(last_region_pin), sink, c);
        continue;
      }
      if (hg.netSize(e) == 2) {
        // A two-pin net is an undirected edge of capacity c(n): no net nodes needed.
        const auto pins = hg.pins(e);
        flow.addArc(node(pins[0]), node(pins[1]), c);
        flow.addArc(node(pins[1]), node(pins[0]), c);
        continue;
      }
      const MaxFlow::Node in = flow.addNode(), out = flow.addNode();
      flow.addArc(in, out, c);
      for (VertexId u : hg.pins(e))
        if (regions.regionId(u) != kNotInRegion) {
          flow.addArc(node(u), in, MaxFlow::kInfinity);
          flow.addArc(out, node(u), MaxFlow::kInfinity);
        }
      if (outside_on[0]) flow.addArc(source, in, MaxFlow::kInfinity);
      if (outside_on[1]) flow.addArc(out, sink, MaxFlow::kInfinity);
    }
  }
  if (old_cut <= always_cut) return 0;
  const Weight min_cut = always_cut + flow.solve(source, sink, old_cut - always_cut);
  if (min_cut >= old_cut) return 0;

  std::vector<Side> region_side(region.size());
  for (std::size_t i = 0; i < region.size(); ++i) region_side[i] = side[region[i]];
  mostBalancedMinimumCut(hg, flow, region, bounds, weight, region_side);
  Weight w[2] = {weight[0], weight[1]};
  for (std::size_t i = 0; i < region.size(); ++i)
    if (region_side[i] != side[region[i]]) {
      w[side[region[i]]] -= hg.vertexWeight(region[i]);
      w[region_side[i]] += hg.vertexWeight(region[i]);
    }
  // Every minimum cut cuts exactly min_cut of the touched nets; the others keep their state.
  const Weight new_cut = cut - (old_cut - min_cut);
  if (!(bisectionQuality(new_cut, w, bounds) < bisectionQuality(cut, weight, bounds))) return 0;
  for (std::size_t i = 0; i < region.size(); ++i) side[region[i]] = region_side[i];
  weight[0] = w[0];
  weight[1] = w[1];
  cut = new_cut;
  return old_cut - min_cut;
}

}  // namespace

Weight flowRefine(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side,
                  const FlowOptions& options, Random& rng) {
  FlowRegions regions(hg);
  Weight weight[2];
  sideWeights(hg, side, weight);
  Weight cut = bisectionCut(hg, side);
  Weight total_gain = 0;
  for (int round = 0; round < options.rounds; ++round) {
    const std::vector<VertexId> seeds = regions.boundary(hg, side, rng);
    VertexId on_side[2] = {0, 0};
    std::int64_t pins_on_side[2] = {0, 0};
    for (VertexId v : seeds) {
      ++on_side[side[v]];
      pins_on_side[side[v]] += static_cast<std::int64_t>(hg.nets(v).size());
    }
    // One region grown from the whole boundary when its vertices fit (the incidence bound then
    // only stops it early, as on the coarse levels of a mesh, where vertices have many nets, or
    // around variables of thousands of clauses: one network, not many), else pieces along the cut.
    const bool one_region = std::max(on_side[0], on_side[1]) <= options.max_region;
    std::vector<std::uint8_t> covered;
    if (!one_region) covered.assign(static_cast<std::size_t>(hg.numVertices()), 0);
    // Pieces overlap little, so together they hold about the boundary and as much again of
    // thickening; stopping beyond three times that keeps a round linear in the boundary even
    // where heavy-degree vertices make pieces small and many.
    const std::int64_t piece_budget = 3 * (pins_on_side[0] + pins_on_side[1]);
    std::int64_t spent = 0;
    Weight round_gain = 0;
    for (std::size_t next = 0; next < seeds.size() && spent <= piece_budget; ++next) {
      if (!one_region && covered[seeds[next]]) continue;
      // Beyond what the other side can absorb, a region may take `region_scale` times the
      // slack of the bounds; cuts that then break a bound are rejected.
      const Weight slack =
          std::max<Weight>(0, (bounds.max_weight[0] + bounds.max_weight[1] - weight[0] - weight[1]) / 2);
      RegionLimits limits{{0, 0}, options.max_region, options.max_region_pins};
      for (Side s = 0; s < 2; ++s)
        limits.budget[s] = std::max<Weight>(0, bounds.max_weight[1 - s] - weight[1 - s]) +
                           static_cast<Weight>(options.region_scale * static_cast<double>(slack));
      const std::vector<VertexId> stretch =
          one_region ? seeds : regions.stretchOfCut(hg, side, seeds[next], limits, options.large_net);
      for (Side s = 0; s < 2; ++s) regions.grow(hg, side, s, limits, options.large_net, stretch);
      if (!one_region) {
        for (VertexId v : stretch) covered[v] = 1;
        for (VertexId v : regions.region()) {
          covered[v] = 1;
          spent += static_cast<std::int64_t>(hg.nets(v).size());
        }
      }
      if (!regions.region().empty()) round_gain += improveRegion(hg, bounds, side, regions, weight, cut);
      regions.clearRegion();
      if (one_region) break;
    }
    total_gain += round_gain;
    if (round_gain == 0) break;
  }
  return total_gain;
}

}  // namespace hgp
