// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Rating: a free vertex u rates each neighbouring cluster C by
//   r(u, C) = Σ_{n ∋ u, n ∩ C ≠ ∅} c(n) / (|n| − 1) / max(1, w(C)),
// the heavy-connectivity score (a net of size s spreads its cost over its s − 1 partners) per
// unit of the cluster's weight, and joins the best cluster it may join (weight cap, fixed parts,
// sides). Only singleton vertices look for a cluster, in random order; a vertex may join a
// cluster that already has members, which coarsens stars and high-degree vertices far better
// than pairwise matching. Without the division a growing cluster outrates its neighbours (it
// touches more of u's nets) and swallows its surroundings up to the weight cap, wherever the
// hypergraph's natural cuts run; dividing by w(C) keeps clusters of similar weight, so that the
// coarse levels keep the cuts of the input (w(u) is the same for all of u's candidates, so this
// is the usual penalty 1 / (w(u)·w(C))).
#include "partitioner/coarsening.h"

#include <algorithm>
#include <unordered_map>

namespace hgp {

VertexId clusterVertices(const Hypergraph& fine, const CoarseningOptions& options, const std::vector<PartId>* keep_parts,
                         Random& rng, std::vector<VertexId>& cluster_of) {
  const VertexId n = fine.numVertices();
  cluster_of.resize(n);
  std::vector<Weight> cluster_weight(n);
  std::vector<PartId> cluster_fixed(n);
  std::vector<VertexId> cluster_size(n, 1);
  for (VertexId v = 0; v < n; ++v) {
    cluster_of[v] = v;
    cluster_weight[v] = fine.vertexWeight(v);
    cluster_fixed[v] = fine.fixedPart(v);
  }
  std::vector<VertexId> order(n);
  for (VertexId v = 0; v < n; ++v) order[v] = v;
  rng.shuffle(std::span<VertexId>(order));

  std::vector<double> rating(n, 0.0);
  std::vector<VertexId> rated;
  VertexId clusters = n;
  const VertexId min_clusters = static_cast<VertexId>(static_cast<double>(n) / options.max_shrink);
  for (VertexId u : order) {
    if (clusters <= min_clusters) break;
    if (cluster_size[u] != 1 || cluster_of[u] != u) continue;
    for (NetId e : fine.nets(u)) {
      const VertexId size = fine.netSize(e);
      if (size > options.large_net) continue;
      const double r = static_cast<double>(fine.netCost(e)) / (size - 1);
      for (VertexId v : fine.pins(e)) {
        if (v == u) continue;
        const VertexId c = cluster_of[v];
        if (rating[c] == 0.0) rated.push_back(c);
        rating[c] += r;
      }
    }
    VertexId best = kInvalidVertex;
    double best_rating = 0.0;
    const PartId fixed_u = cluster_fixed[u];
    for (VertexId c : rated) {
      const double r = rating[c] / static_cast<double>(std::max<Weight>(1, cluster_weight[c]));
      rating[c] = 0.0;
      if (r <= best_rating) continue;
      if (cluster_weight[c] + cluster_weight[u] > options.max_cluster_weight) continue;
      if (fixed_u != kInvalidPart && cluster_fixed[c] != kInvalidPart && cluster_fixed[c] != fixed_u) continue;
      if (keep_parts && (*keep_parts)[c] != (*keep_parts)[u]) continue;
      best = c;
      best_rating = r;
    }
    rated.clear();
    if (best == kInvalidVertex) continue;
    cluster_of[u] = best;
    cluster_weight[best] += cluster_weight[u];
    if (cluster_fixed[best] == kInvalidPart) cluster_fixed[best] = fixed_u;
    ++cluster_size[best];
    --clusters;
  }

  // Representatives → dense ids in vertex order (deterministic, cache friendly).
  std::vector<VertexId> dense(n, kInvalidVertex);
  VertexId next = 0;
  for (VertexId v = 0; v < n; ++v)
    if (cluster_of[v] == v) dense[v] = next++;
  for (VertexId v = 0; v < n; ++v) cluster_of[v] = dense[cluster_of[v]];
  return next;
}

Hypergraph contract(const Hypergraph& fine, const std::vector<VertexId>& cluster_of, VertexId num_clusters) {
  std::vector<Weight> weights(num_clusters, 0);
  std::vector<PartId> fixed;
  if (fine.hasFixedVertices()) fixed.assign(num_clusters, kInvalidPart);
  for (VertexId v = 0; v < fine.numVertices(); ++v) {
    weights[cluster_of[v]] += fine.vertexWeight(v);
    if (fine.isFixed(v)) fixed[cluster_of[v]] = fine.fixedPart(v);
  }

  // Map pins, drop repeats and single-pin nets, sort pins so identical nets compare equal.
  std::vector<std::int64_t> offsets{0};
  std::vector<VertexId> pins;
  std::vector<Weight> costs;
  std::vector<NetId> stamp(num_clusters, kInvalidNet);
  std::unordered_map<std::uint64_t, NetId> first_with_hash;
  std::vector<NetId> next_with_hash;  // chain of nets sharing a hash
  first_with_hash.reserve(static_cast<size_t>(fine.numNets()));
  for (NetId e = 0; e < fine.numNets(); ++e) {
    const std::size_t start = pins.size();
    for (VertexId v : fine.pins(e)) {
      const VertexId c = cluster_of[v];
      if (stamp[c] == e) continue;
      stamp[c] = e;
      pins.push_back(c);
    }
    if (pins.size() - start < 2) {
      pins.resize(start);
      continue;
    }
    std::sort(pins.begin() + start, pins.end());
    std::uint64_t hash = pins.size() - start;
    for (std::size_t i = start; i < pins.size(); ++i)
      hash = (hash ^ static_cast<std::uint64_t>(pins[i])) * 0x100000001b3ULL + 0x9e3779b97f4a7c15ULL;
    const NetId candidate_id = static_cast<NetId>(costs.size());
    auto [it, inserted] = first_with_hash.try_emplace(hash, candidate_id);
    bool merged = false;
    if (!inserted) {
      for (NetId other = it->second; other != kInvalidNet; other = next_with_hash[other]) {
        const auto a = std::span<const VertexId>(pins.data() + offsets[other], pins.data() + offsets[other + 1]);
        const auto b = std::span<const VertexId>(pins.data() + start, pins.data() + pins.size());
        if (std::equal(a.begin(), a.end(), b.begin(), b.end())) {
          costs[other] += fine.netCost(e);
          merged = true;
          break;
        }
      }
    }
    if (merged) {
      pins.resize(start);
      continue;
    }
    if (!inserted) {  // new net with a colliding hash: push it at the head of the chain
      next_with_hash.push_back(it->second);
      it->second = candidate_id;
    } else {
      next_with_hash.push_back(kInvalidNet);
    }
    costs.push_back(fine.netCost(e));
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
  }
  return Hypergraph(num_clusters, std::move(offsets), std::move(pins), std::move(weights), std::move(costs),
                    std::move(fixed));
}

}  // namespace hgp

namespace hgp {

Hierarchy coarsenHierarchy(const Hypergraph& hg, VertexId contraction_limit, Weight max_cluster_weight,
                           const std::vector<PartId>* parts, Random& rng, bool soft_parts) {
  Hierarchy h;
  CoarseningOptions co;
  co.max_cluster_weight = max_cluster_weight;
  const Hypergraph* current = &hg;
  const std::vector<PartId>* current_parts = parts;
  while (current->numVertices() > contraction_limit) {
    std::vector<VertexId> cluster_of;
    const VertexId clusters = clusterVertices(*current, co, current_parts, rng, cluster_of);
    if (clusters > current->numVertices() * 0.97) {  // no real progress
      if (soft_parts && current_parts) {
        current_parts = nullptr;  // communities exhausted: coarsen across them from here on
        continue;
      }
      break;
    }
    if (current_parts) {
      std::vector<PartId> coarse_parts(clusters);
      for (VertexId v = 0; v < current->numVertices(); ++v) coarse_parts[cluster_of[v]] = (*current_parts)[v];
      h.level_parts.push_back(std::move(coarse_parts));
      current_parts = &h.level_parts.back();
    }
    h.levels.push_back(contract(*current, cluster_of, clusters));
    h.fine_to_coarse.push_back(std::move(cluster_of));
    current = &h.levels.back();
  }
  return h;
}

Weight clusterWeightCap(Weight total, VertexId contraction_limit) {
  return std::max<Weight>(1, total / std::max<VertexId>(1, contraction_limit / 2));
}

std::vector<PartId> projectToFiner(const Hierarchy& h, std::size_t i, const std::vector<PartId>& coarse_parts) {
  const auto& map = h.fine_to_coarse[i];
  std::vector<PartId> fine(map.size());
  for (std::size_t v = 0; v < map.size(); ++v) fine[v] = coarse_parts[map[v]];
  return fine;
}

}  // namespace hgp
