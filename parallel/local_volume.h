// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The volume one rank renders: the clusters it holds this frame (its own and the replicas it
// received) glued into one pvr::TetMesh through the packets' neighbour links, so a ray crosses
// from cluster to cluster as it does in the whole mesh. Nodes shared by two clusters appear once
// per cluster; that is harmless because the walk decides everything from coordinates (exact
// predicates), never from node ids. A face whose neighbour cluster is not held becomes a
// boundary face marked as cut: if a ray of this rank's pixels crosses one, the rank lacked a
// cell it needed (missingCells), which the remap must never allow.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "parallel/cluster_packet.h"

namespace par {

struct LocalVolume {
  pvr::TetMesh mesh;                        // with face adjacency
  std::vector<std::uint8_t> cut_faces;      // 4 per cell: the neighbour exists but is not held
  std::vector<std::uint8_t> inverted;       // per cell, empty when no cell is inverted
  std::vector<const PackedCluster*> held;   // by increasing id
  std::vector<pvr::CellId> first_cell;      // local cells of held[i]: [first_cell[i], first_cell[i + 1])

  // The cell across a cut face, named by (cluster, index inside it).
  std::array<std::int32_t, 2> cutNeighbor(const pvr::CellFace& face) const;
};

// `held` must have distinct ids below num_clusters; it is sorted here. The packets must outlive
// the volume. Throws std::invalid_argument on inconsistent links.
LocalVolume assembleVolume(std::vector<const PackedCluster*> held, remap::ClusterId num_clusters,
                           const std::string& scalar_name);

// Distinct cells behind the cut faces rays crossed (pvr::RenderResult::cut_crossings).
std::int64_t missingCells(const LocalVolume& volume, std::span<const pvr::CellFace> cut_crossings);

}  // namespace par
