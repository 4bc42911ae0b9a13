// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Louvain local moving: a node v of volume vol(v) leaves its community and joins the neighbour
// community D of largest modularity gain
//   ΔQ(D) ∝ w(v, D) − vol(v)·vol(D) / 2m,
// where w(v, D) is the edge weight between v and D and 2m the total volume. After a level the
// communities are contracted into nodes (edge weights summed) and the next level moves those.
#include "partitioner/community_detection.h"

#include <algorithm>
#include <unordered_map>

namespace hgp {

namespace {

// Weighted undirected graph in CSR; self loops allowed (they add to volume only).
struct Graph {
  std::vector<std::int64_t> offsets{0};
  std::vector<VertexId> targets;
  std::vector<double> weights;
  std::vector<double> self_loop;  // per node
  VertexId nodes() const { return static_cast<VertexId>(offsets.size()) - 1; }
};

// Builds a CSR graph from (u, v, w) triples with u != v, merging parallel edges.
Graph fromEdges(VertexId n, std::vector<std::pair<std::uint64_t, double>>& edges, std::vector<double> self_loop) {
  std::sort(edges.begin(), edges.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Graph g;
  g.self_loop = std::move(self_loop);
  std::vector<std::int64_t> degree(n + 1, 0);
  std::vector<std::pair<std::uint64_t, double>> merged;
  merged.reserve(edges.size());
  for (const auto& e : edges) {
    if (!merged.empty() && merged.back().first == e.first) merged.back().second += e.second;
    else merged.push_back(e);
  }
  for (const auto& e : merged) {
    ++degree[(e.first >> 32) + 1];
    ++degree[(e.first & 0xffffffffULL) + 1];
  }
  for (VertexId v = 0; v < n; ++v) degree[v + 1] += degree[v];
  g.offsets = degree;
  g.targets.resize(degree[n]);
  g.weights.resize(degree[n]);
  std::vector<std::int64_t> next(degree.begin(), degree.end() - 1);
  for (const auto& e : merged) {
    const VertexId u = static_cast<VertexId>(e.first >> 32), v = static_cast<VertexId>(e.first & 0xffffffffULL);
    g.targets[next[u]] = v;
    g.weights[next[u]++] = e.second;
    g.targets[next[v]] = u;
    g.weights[next[v]++] = e.second;
  }
  return g;
}

std::uint64_t edgeKey(VertexId u, VertexId v) {
  if (u > v) std::swap(u, v);
  return (static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v);
}

// One level of local moving; returns community ids in [0, count) and sets `count`.
std::vector<VertexId> localMoving(const Graph& g, int rounds, Random& rng, VertexId& count) {
  const VertexId n = g.nodes();
  std::vector<double> volume(n, 0.0);
  double total = 0.0;
  for (VertexId v = 0; v < n; ++v) {
    volume[v] = 2.0 * g.self_loop[v];
    for (std::int64_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) volume[v] += g.weights[i];
    total += volume[v];
  }
  std::vector<VertexId> community(n);
  std::vector<double> community_volume(volume);
  for (VertexId v = 0; v < n; ++v) community[v] = v;
  if (total <= 0.0) {
    count = n;
    return community;
  }
  std::vector<VertexId> order(n);
  for (VertexId v = 0; v < n; ++v) order[v] = v;
  std::vector<double> link(n, 0.0);
  std::vector<VertexId> touched;
  for (int round = 0; round < rounds; ++round) {
    rng.shuffle(std::span<VertexId>(order));
    VertexId moves = 0;
    for (VertexId v : order) {
      const VertexId own = community[v];
      for (std::int64_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) {
        const VertexId c = community[g.targets[i]];
        if (link[c] == 0.0) touched.push_back(c);
        link[c] += g.weights[i];
      }
      community_volume[own] -= volume[v];
      VertexId best = own;
      double best_gain = link[own] - volume[v] * community_volume[own] / total;
      for (VertexId c : touched) {
        const double gain = link[c] - volume[v] * community_volume[c] / total;
        if (gain > best_gain + 1e-12) {
          best_gain = gain;
          best = c;
        }
      }
      for (VertexId c : touched) link[c] = 0.0;
      link[own] = 0.0;
      touched.clear();
      community_volume[best] += volume[v];
      if (best != own) {
        community[v] = best;
        ++moves;
      }
    }
    if (moves < n / 100 + 1) break;
  }
  // Dense ids in order of first appearance.
  std::vector<VertexId> dense(n, kInvalidVertex);
  count = 0;
  for (VertexId v = 0; v < n; ++v) {
    VertexId& d = dense[community[v]];
    if (d == kInvalidVertex) d = count++;
    community[v] = d;
  }
  return community;
}

Graph aggregate(const Graph& g, const std::vector<VertexId>& community, VertexId count) {
  std::vector<double> self(count, 0.0);
  std::vector<std::pair<std::uint64_t, double>> edges;
  for (VertexId v = 0; v < g.nodes(); ++v) {
    self[community[v]] += g.self_loop[v];
    for (std::int64_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) {
      const VertexId u = g.targets[i];
      if (u < v) continue;  // each undirected edge once
      const VertexId a = community[v], b = community[u];
      if (a == b) self[a] += g.weights[i];
      else edges.push_back({edgeKey(a, b), g.weights[i]});
    }
  }
  return fromEdges(count, edges, std::move(self));
}

}  // namespace

std::vector<PartId> detectCommunities(const Hypergraph& hg, const CommunityOptions& options, Random& rng) {
  const VertexId n = hg.numVertices();
  std::vector<std::pair<std::uint64_t, double>> edges;
  for (NetId e = 0; e < hg.numNets(); ++e) {
    const auto pins = hg.pins(e);
    if (static_cast<VertexId>(pins.size()) > options.max_net_size) continue;
    const double w = static_cast<double>(hg.netCost(e)) / static_cast<double>(pins.size() - 1);
    for (std::size_t i = 0; i < pins.size(); ++i)
      for (std::size_t j = i + 1; j < pins.size(); ++j) edges.push_back({edgeKey(pins[i], pins[j]), w});
  }
  Graph g = fromEdges(n, edges, std::vector<double>(n, 0.0));
  edges = {};
  std::vector<PartId> community(n);
  for (VertexId v = 0; v < n; ++v) community[v] = v;
  for (int level = 0; level < options.levels; ++level) {
    VertexId count = 0;
    const std::vector<VertexId> moved = localMoving(g, options.rounds, rng, count);
    for (VertexId v = 0; v < n; ++v) community[v] = moved[community[v]];
    if (count == g.nodes()) break;  // nothing merged: converged
    g = aggregate(g, moved, count);
  }
  return community;
}

}  // namespace hgp
