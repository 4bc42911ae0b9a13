// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// One coarsening step: heavy-connectivity clustering of the vertices, then contraction into a
// new, smaller hypergraph plus the fine → coarse vertex map. Clusters never exceed a weight cap
// and never hold vertices fixed to different parts; a cluster with a fixed vertex is fixed to its
// part. Contraction drops nets left with one pin and merges identical nets, adding their costs.
#pragma once

#include <deque>
#include <vector>

#include "partitioner/bisection.h"
#include "partitioner/large_nets.h"
#include "partitioner/random.h"

namespace hgp {

struct CoarseningOptions {
  Weight max_cluster_weight = kMaxWeight;
  VertexId large_net = kLargeNetFloor;  // nets with more pins are ignored when rating neighbours
  double max_shrink = 2.5;    // stop clustering a level once |V| shrank by this factor
};

struct CoarseLevel {
  Hypergraph hypergraph;
  std::vector<VertexId> fine_to_coarse;
};

// Clusters `fine`; when `keep_parts` is given, only vertices of the same part merge (used by
// V-cycles so the current partition survives coarsening). Returns the number of clusters.
VertexId clusterVertices(const Hypergraph& fine, const CoarseningOptions& options, const std::vector<PartId>* keep_parts,
                         Random& rng, std::vector<VertexId>& cluster_of);

// Builds the coarse hypergraph of a clustering with ids in [0, num_clusters).
Hypergraph contract(const Hypergraph& fine, const std::vector<VertexId>& cluster_of, VertexId num_clusters);

// All levels of one coarsening run. Deques keep the addresses of levels stable while it grows.
struct Hierarchy {
  std::deque<Hypergraph> levels;                      // levels[0] is the first coarse level
  std::vector<std::vector<VertexId>> fine_to_coarse;  // [i]: level i − 1 (or the input) → level i
  std::deque<std::vector<PartId>> level_parts;        // the kept partition at each level, if any
  const Hypergraph& coarsest(const Hypergraph& input) const { return levels.empty() ? input : levels.back(); }
};

// Coarsens until at most `contraction_limit` vertices remain or a level shrinks by less than 3%.
// Clusters weigh at most `max_cluster_weight`. With `parts`, clusters never cross parts and
// level_parts holds the induced partition of every level. With `soft_parts` the restriction is
// a preference (communities): once it stops coarsening from progressing it is dropped.
Hierarchy coarsenHierarchy(const Hypergraph& hg, VertexId contraction_limit, Weight max_cluster_weight,
                           const std::vector<PartId>* parts, Random& rng, bool soft_parts = false);

// The weight a cluster may reach when coarsening a hypergraph of total weight `total` towards
// `contraction_limit` vertices: twice the mean weight at the limit. With a cap of exactly the
// mean, the last levels cannot reach the limit without filling every cluster, so vertices join
// whichever cluster still has room instead of the one they are connected to, and the coarsest
// level loses the natural cuts (on netlists with giant nets, most runs then end far from the best).
Weight clusterWeightCap(Weight total, VertexId contraction_limit);

// Maps a partition of level i of `h` to level i − 1 (or to the input, for i = 0).
std::vector<PartId> projectToFiner(const Hierarchy& h, std::size_t i, const std::vector<PartId>& coarse_parts);

}  // namespace hgp
