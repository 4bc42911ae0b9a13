// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// One coarsening step: heavy-connectivity clustering of the vertices, then contraction into a
// new, smaller hypergraph plus the fine → coarse vertex map. Clusters never exceed a weight cap
// and never hold vertices fixed to different parts; a cluster with a fixed vertex is fixed to its
// part. Contraction drops nets left with one pin and merges identical nets, adding their costs.
#pragma once

#include <vector>

#include "partitioner/bisection.h"
#include "partitioner/random.h"

namespace hgp {

struct CoarseningOptions {
  Weight max_cluster_weight = kMaxWeight;
  VertexId large_net = 1000;  // nets with more pins are ignored when rating neighbours
  double max_shrink = 2.5;    // stop clustering a level once |V| shrank by this factor
};

struct CoarseLevel {
  Hypergraph hypergraph;
  std::vector<VertexId> fine_to_coarse;
};

// Clusters `fine`; when `keep_sides` is given, only vertices on the same side merge (used by
// V-cycles so the current bisection survives coarsening). Returns the number of clusters.
VertexId clusterVertices(const Hypergraph& fine, const CoarseningOptions& options, const std::vector<Side>* keep_sides,
                         Random& rng, std::vector<VertexId>& cluster_of);

// Builds the coarse hypergraph of a clustering with ids in [0, num_clusters).
Hypergraph contract(const Hypergraph& fine, const std::vector<VertexId>& cluster_of, VertexId num_clusters);

}  // namespace hgp
