// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Community detection for coarsening: Louvain modularity maximisation on a graph made from the
// hypergraph, each net of size s ≤ a bound contributing c(n)/(s − 1) to every pair of its pins.
// Coarsening that only merges vertices of the same community keeps densely connected regions
// together until late, which is what makes the coarse levels faithful on circuit-like inputs.
#pragma once

#include <vector>

#include "partitioner/hypergraph.h"
#include "partitioner/random.h"

namespace hgp {

struct CommunityOptions {
  VertexId max_net_size = 30;  // larger nets say little about locality and cost s² edges
  int levels = 3;              // Louvain aggregation levels
  int rounds = 6;              // local-moving rounds per level
};

// A community id per vertex, in [0, number of communities).
std::vector<PartId> detectCommunities(const Hypergraph& hg, const CommunityOptions& options, Random& rng);

}  // namespace hgp
