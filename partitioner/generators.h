// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Deterministic hypergraph generators for tests, benchmarks and the `hgpart --demo` run. They
// draw from their own splitmix64 stream and map to ranges with their own integer arithmetic
// (never std::uniform_int_distribution, whose output differs between standard libraries), so the
// same arguments give the same hypergraph on every platform and compiler.
#pragma once

#include <cstdint>

#include "partitioner/hypergraph.h"

namespace hgp {

// n vertices and exactly m nets; every net has between 2 and min(max_net_size, n) distinct pins,
// vertex weights are uniform in [1, max_vertex_weight], net costs uniform in [1, max_net_cost].
// Throws std::invalid_argument for negative sizes, weights < 1, or m > 0 with n < 2 or
// max_net_size < 2.
Hypergraph randomHypergraph(VertexId n, NetId m, VertexId max_net_size, std::uint64_t seed,
                            Weight max_vertex_weight = 1, Weight max_net_cost = 1);

// A small model of the renderer's one-phase remap problem. Vertices 0 .. grid_w·grid_h − 1 are
// screen cells (row-major), weighted by their rendering load; vertices grid_w·grid_h + p are the
// k processors, weight 0, processor p fixed to part p. Each net is a cluster of the volume: its
// pins are the screen cells of the cluster's footprint rectangle plus the processor that holds
// the cluster now, and its cost is the cluster's size in KiB (what moving it costs). Clusters are
// numbered top to bottom on the screen and held in contiguous blocks, like the previous frame's
// distribution. km1 of a partition is then the data volume the remap migrates.
// Throws std::invalid_argument for grid_w < 1, grid_h < 1 or k < 1.
Hypergraph remapDemoHypergraph(int grid_w, int grid_h, PartId k, std::uint64_t seed);

}  // namespace hgp
