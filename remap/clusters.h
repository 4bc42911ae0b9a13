// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// View-independent clustering (thesis §3.2, §6.1): every chunk is cut by METIS into about C
// clusters on its dual graph (cells joined by the faces they share inside the chunk), with one of
// the six weighting schemes of table 3.1 (vertex weight 1 / cell area / cell volume × edge weight 1
// / face area). Disconnected clusters are then eliminated: each is split into its face-connected
// components by BFS, the largest keeps the id, and all smaller components of one chunk are
// gathered into one new cluster of that chunk (so at most one cluster per chunk stays
// disconnected, which bounds the bounding-box error of the work-load schemes to it).
//
// Migration cost of a cluster (the net cost of the remapping hypergraph), in bytes:
//   bytes(C) = kNodeBytes · nodes(C) + kCellBytes · cells(C)
//   kNodeBytes = 32: position (3 × 8-byte double) + scalar (8-byte double)
//   kCellBytes = 52: 4 local node ids + 4 neighbour cell ids + 4 neighbour cluster ids (int32 each)
//                    + 4 neighbour face indices (1 byte each)
// nodes(C) counts every node of a cell of C once (shared nodes travel with each cluster).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "remap/chunks.h"
#include "remap/types.h"
#include "renderer/mesh/tet_mesh.h"

namespace remap {

inline constexpr std::int64_t kNodeBytes = 32;
inline constexpr std::int64_t kCellBytes = 52;
inline constexpr std::int64_t kCellValueBytes = 8;  // cell data rendered constant (TetMesh::cellValues)
inline std::int64_t migrationBytes(std::int64_t nodes, std::int64_t cells, bool cell_values) {
  return kNodeBytes * nodes + (kCellBytes + (cell_values ? kCellValueBytes : 0)) * cells;
}

enum class VertexWeighting { kUnit, kCellArea, kCellVolume };
enum class EdgeWeighting { kUnit, kFaceArea };

struct ClusterOptions {
  int clusters_per_chunk = 100;  // C; a chunk with fewer cells gets one cluster per cell
  // A chunk of more than C · max_cluster_cells cells gets ceil(cells / max_cluster_cells) clusters
  // instead of C, so that the cluster count follows the mesh size: a cluster is what a rank holds
  // or not as a whole, and clusters of millions of cells would make every rank hold most of a big
  // mesh. 0: always C. (4096 cells are about 250 KB to migrate.)
  int max_cluster_cells = 4096;
  VertexWeighting vertex = VertexWeighting::kUnit;
  EdgeWeighting edge = EdgeWeighting::kFaceArea;
  bool recursive = false;        // METIS_PartGraphRecursive instead of METIS_PartGraphKway
  bool split_disconnected = true;
  int seed = 1;
};

// "1", "CA", "CV" and "1", "FA" (the thesis's table 3.1 names); throw std::invalid_argument.
VertexWeighting parseVertexWeighting(const std::string& name);
EdgeWeighting parseEdgeWeighting(const std::string& name);
const char* vertexWeightingName(VertexWeighting w);
const char* edgeWeightingName(EdgeWeighting w);

struct Cluster {
  Rank chunk = kNoRank;              // the chunk (processor) the cells came from
  std::vector<pvr::CellId> cells;    // global cell ids, increasing
  std::int64_t nodes = 0;            // distinct nodes of those cells
  double face_area_sum = 0.0;        // Σ over cells of the four face areas (world units), for SCA
  std::int64_t bytes = 0;            // migrationBytes(nodes, cells, whether the mesh has cell values)
};

struct Clustering {
  std::vector<Cluster> clusters;
  std::vector<ClusterId> cluster_of_cell;  // the neighbour cluster across a face is cluster_of_cell[neighbor]
  int disconnected_found = 0;              // clusters that had more than one component
  int gathered_clusters = 0;               // new clusters made of the smaller components

  ClusterId numClusters() const { return static_cast<ClusterId>(clusters.size()); }
};

// Needs face adjacency. Throws std::invalid_argument on bad options or a METIS failure.
Clustering buildClusters(const pvr::TetMesh& mesh, const Chunks& chunks, const ClusterOptions& options);

// Builds a Clustering from a labelling that already respects the chunks (cluster_of_cell[c] in
// [0, n), each cluster inside one chunk); drops empty labels, renumbers in order of first cell,
// and, when `split_disconnected`, eliminates disconnected clusters as described above.
Clustering finishClustering(const pvr::TetMesh& mesh, const Chunks& chunks, std::vector<ClusterId> cluster_of_cell,
                            bool split_disconnected);

// Face-connected components of one cluster's cells (neighbours in the same cluster).
int componentCount(const pvr::TetMesh& mesh, const Clustering& clustering, ClusterId cluster);

// From-scratch check: every cell in exactly one cluster, the cluster lists agree with
// cluster_of_cell, a cluster's cells lie in its chunk, node counts and bytes match. Empty when fine.
std::string checkClustering(const pvr::TetMesh& mesh, const Chunks& chunks, const Clustering& clustering);

double triangleArea(const pvr::Vec3& a, const pvr::Vec3& b, const pvr::Vec3& c);

}  // namespace remap
