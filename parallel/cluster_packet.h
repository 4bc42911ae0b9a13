// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// A cluster as a rank stores it and as it travels between ranks (thesis §3.2.3, figure 3.3):
// local nodes and cells, and per cell face where the ray goes next, named by cluster and by the
// cell's index inside that cluster, so that a receiver can glue any set of clusters into one
// volume without global ids. The bytes that travel are exactly what remap::migrationBytes charges
// (clusters.h), which is why migrated_bytes can be checked against the model's TVoC:
//   per node  32 = position (3 doubles) + scalar (double)
//   per cell  52 = 4 local node ids + 4 neighbour indices + 4 neighbour clusters (int32 each)
//                  + 4 neighbour face bytes: bits 0-1 the face index in the neighbour; bit 6 a
//                  fold face of the whole mesh (pvr::TetMesh::foldFaces), bit 5 that bit 6 is
//                  known (the packer's mesh held both cells: always so inside a cluster, not for a
//                  face to another chunk); bit 7 of face 0's byte marks a cell whose faces read
//                  clockwise (pvr::invertedCells of the whole mesh, which a cut-out cannot decide
//                  alone)
// plus a 12-byte header per cluster (id, node count, cell count), which is protocol, not data.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "remap/clusters.h"
#include "renderer/mesh/tet_mesh.h"

namespace par {

inline constexpr std::int64_t kPacketHeaderBytes = 16;
inline constexpr std::uint8_t kFaceIndexMask = 0x03;
inline constexpr std::uint8_t kFoldKnown = 0x20;
inline constexpr std::uint8_t kFoldFlag = 0x40;
inline constexpr std::uint8_t kInvertedFlag = 0x80;

struct PackedCluster {
  remap::ClusterId id = remap::kNoCluster;
  std::vector<pvr::Vec3> positions;
  std::vector<double> values;
  std::vector<std::array<pvr::NodeId, 4>> cells;                // local node ids
  std::vector<std::array<std::int32_t, 4>> neighbor_index;      // cell index inside the neighbour cluster, -1 on the mesh boundary
  std::vector<std::array<remap::ClusterId, 4>> neighbor_cluster;  // kNoCluster on the mesh boundary; `id` inside
  std::vector<std::array<std::uint8_t, 4>> neighbor_face;
  std::vector<double> cell_values;  // one per cell for cell data rendered constant; else empty

  std::int64_t numNodes() const { return static_cast<std::int64_t>(positions.size()); }
  std::int64_t numCells() const { return static_cast<std::int64_t>(cells.size()); }
  // The data bytes of one copy on the wire: remap::migrationBytes(nodes, cells, cell values).
  std::int64_t payloadBytes() const { return remap::migrationBytes(numNodes(), numCells(), !cell_values.empty()); }
  bool inverted(std::size_t cell) const { return (neighbor_face[cell][0] & kInvertedFlag) != 0; }
  // 4 per cell, non-zero at the fold faces inside the cluster; empty when it has none
  // (remap::clusterWorkload's fold_faces).
  std::vector<std::uint8_t> foldFaces() const;
  // 1 per cell, non-zero where inverted(); empty when no cell is (remap::clusterWorkload's inverted).
  std::vector<std::uint8_t> invertedFlags() const;
};

// Every cluster of `clustering` cut out of `mesh` (which needs face adjacency), in cluster order.
// Nodes are numbered in increasing global order, cells in the cluster's (increasing) order.
std::vector<PackedCluster> packClusters(const pvr::TetMesh& mesh, const remap::Clustering& clustering);

// Where a face leads when its neighbour is in another chunk: cluster (kNoCluster on the mesh
// boundary), the cell's index inside it, and the face index in that cell.
struct NeighborRef {
  remap::ClusterId cluster = remap::kNoCluster;
  std::int32_t index = -1;
  std::uint8_t face = 0;
};

// The same for the clusters of one chunk: `clustering` is over the chunk's own cells, cluster k
// is named global_id[k], `outside` (4 per chunk cell) says where each chunk-boundary face leads,
// and `inverted` holds the whole mesh's flags per chunk cell (or is empty).
std::vector<PackedCluster> packChunkClusters(const pvr::TetMesh& chunk, const remap::Clustering& clustering,
                                             std::span<const remap::ClusterId> global_id,
                                             std::span<const std::uint8_t> inverted,
                                             std::span<const NeighborRef> outside);

// Appends header and payload; returns the bytes appended.
std::int64_t appendPacket(std::vector<std::byte>& buffer, const PackedCluster& cluster);
// Reads the packet at `offset` and advances it. Throws std::runtime_error when the buffer ends
// early or a field is out of range (a corrupted or mismatched message).
PackedCluster readPacket(std::span<const std::byte> buffer, std::size_t& offset);

}  // namespace par
