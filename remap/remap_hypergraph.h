// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The remapping hypergraph of one frame (thesis §5.1, §6.2.3):
//   vertices = loaded screen cells, weight w(v) = max(1, round(kLoadScale · Load(v)));
//   nets     = clusters whose footprint touches a loaded screen cell, cost = migration bytes;
//   pins     = the loaded screen cells the cluster's footprint touches.
// One-phase model (§5.1.2): K extra vertices of weight 0, processor vertex p fixed to part p and
// pinned to the net of every cluster p owns. Then λ(n) − 1 counts exactly the processors outside
// the owner that need the cluster, so km1 = TVoC (Σ cost × processors the cluster is sent to).
#pragma once

#include <span>
#include <vector>

#include "partitioner/hypergraph.h"
#include "remap/metrics.h"
#include "remap/screen_grid.h"
#include "remap/workload.h"

namespace remap {

// Load(v) is in pixels (≈ ray-cell intersections); ×4 keeps quarter-pixel resolution in integers.
inline constexpr double kLoadScale = 4.0;

struct RemapHypergraph {
  ScreenGrid grid;
  std::vector<ScreenCellId> vertex_cell;    // vertex → screen cell
  std::vector<hgp::VertexId> cell_vertex;   // screen cell → vertex, hgp::kInvalidVertex when unloaded
  std::vector<hgp::Weight> vertex_weights;
  std::vector<ClusterId> net_cluster;       // net → cluster
  std::vector<hgp::Weight> net_costs;
  std::vector<std::int64_t> net_offsets{0};  // pins of net n: pins[net_offsets[n] .. [n+1]), screen vertices only
  std::vector<hgp::VertexId> pins;

  hgp::VertexId numScreenVertices() const { return static_cast<hgp::VertexId>(vertex_cell.size()); }
  hgp::NetId numNets() const { return static_cast<hgp::NetId>(net_cluster.size()); }
  std::span<const hgp::VertexId> netPins(hgp::NetId n) const {
    return {pins.data() + net_offsets[n], static_cast<size_t>(net_offsets[n + 1] - net_offsets[n])};
  }
};

RemapHypergraph buildRemapHypergraph(const Workload& workload, const ScreenGrid& grid, const Clustering& clustering);

// Two-phase hypergraph: the screen vertices only.
hgp::Hypergraph toHypergraph(const RemapHypergraph& rh);
// One-phase hypergraph: vertices [0, V) are the screen cells, V + p is processor p (weight 0,
// fixed to part p), pinned to the nets of the clusters p holds (holders: metrics.h). With one
// holder per cluster km1 is the TVoC of the partition; with several it is TVoC + holderOffset:
// each fixed processor vertex of a net adds one part to its connectivity whatever the partition.
hgp::Hypergraph toOnePhaseHypergraph(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k);
// Σ over the nets of cost · (holders − 1), the constant the one-phase km1 exceeds TVoC by.
hgp::Weight holderOffset(const RemapHypergraph& rh, const ClusterRanks& holders);

}  // namespace remap
