// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Packing walks each cluster once with a scratch global-node -> local-node table (reset after the
// cluster, so the cost is the cluster's size, not the mesh's). The wire layout is the arrays one
// after the other (positions, values, cells, neighbour indices, clusters, faces, cell values):
// memcpy both ways.
#include "parallel/cluster_packet.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "renderer/traversal.h"

namespace par {

namespace {

// The packets of every cluster of `clustering` (over `mesh`'s cells). Cluster k is named
// global_id[k]; neighbour(cell, f) gives the cluster, index and face across a face whose
// neighbour is not in `mesh` (kNoCluster on the mesh boundary).
template <typename Outside>
std::vector<PackedCluster> packAll(const pvr::TetMesh& mesh, const remap::Clustering& clustering,
                                   std::span<const remap::ClusterId> global_id, std::span<const std::uint8_t> inverted,
                                   Outside&& outside) {
  if (!mesh.hasAdjacency()) throw std::invalid_argument("packClusters: the mesh has no face adjacency");
  // Where every cell sits inside its cluster: the neighbour index a packet stores.
  std::vector<std::int32_t> index_in_cluster(static_cast<std::size_t>(mesh.numCells()), -1);
  for (const remap::Cluster& cluster : clustering.clusters) {
    for (std::size_t i = 0; i < cluster.cells.size(); ++i) index_in_cluster[cluster.cells[i]] = static_cast<std::int32_t>(i);
  }
  // Both sides of every fold face: a fold is a property of the face, whichever cluster holds it.
  const std::vector<std::uint8_t> fold = mesh.foldFaceFlags();
  std::vector<pvr::NodeId> local_node(static_cast<std::size_t>(mesh.numNodes()), pvr::kNoNode);
  std::vector<pvr::NodeId> nodes;
  std::vector<PackedCluster> packets(clustering.clusters.size());
  for (remap::ClusterId c = 0; c < clustering.numClusters(); ++c) {
    const auto& cells = clustering.clusters[c].cells;
    PackedCluster& p = packets[c];
    p.id = global_id[c];
    nodes.clear();
    for (pvr::CellId cell : cells) {
      for (pvr::NodeId n : mesh.cellNodes(cell)) nodes.push_back(n);
    }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    p.positions.resize(nodes.size());
    p.values.resize(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      local_node[nodes[i]] = static_cast<pvr::NodeId>(i);
      p.positions[i] = mesh.position(nodes[i]);
      p.values[i] = mesh.value(nodes[i]);
    }
    p.cells.resize(cells.size());
    if (!mesh.cellValues().empty()) {
      p.cell_values.resize(cells.size());
      for (std::size_t i = 0; i < cells.size(); ++i) p.cell_values[i] = mesh.cellValues()[cells[i]];
    }
    p.neighbor_index.resize(cells.size());
    p.neighbor_cluster.resize(cells.size());
    p.neighbor_face.resize(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const pvr::CellId cell = cells[i];
      for (int k = 0; k < 4; ++k) p.cells[i][k] = local_node[mesh.cellNodes(cell)[k]];
      for (int f = 0; f < 4; ++f) {
        const pvr::CellId nb = mesh.neighbor(cell, f);
        if (nb != pvr::kNoCell) {
          p.neighbor_index[i][f] = index_in_cluster[nb];
          p.neighbor_cluster[i][f] = global_id[clustering.cluster_of_cell[nb]];
          const bool folds = !fold.empty() && fold[static_cast<std::size_t>(cell) * 4 + f] != 0;
          p.neighbor_face[i][f] = static_cast<std::uint8_t>(mesh.neighborFace(cell, f) | kFoldKnown | (folds ? kFoldFlag : 0));
        } else {
          const NeighborRef across = outside(cell, f);
          p.neighbor_index[i][f] = across.cluster == remap::kNoCluster ? -1 : across.index;
          p.neighbor_cluster[i][f] = across.cluster;
          p.neighbor_face[i][f] = across.cluster == remap::kNoCluster ? 0 : across.face;
        }
      }
      if (!inverted.empty() && inverted[cell]) p.neighbor_face[i][0] |= kInvertedFlag;
    }
    for (pvr::NodeId n : nodes) local_node[n] = pvr::kNoNode;
  }
  return packets;
}

}  // namespace

std::vector<std::uint8_t> PackedCluster::foldFaces() const {
  std::vector<std::uint8_t> out;
  for (std::size_t c = 0; c < neighbor_face.size(); ++c)
    for (int f = 0; f < 4; ++f)
      if ((neighbor_face[c][f] & kFoldFlag) && neighbor_cluster[c][f] == id) {
        if (out.empty()) out.assign(neighbor_face.size() * 4, 0);
        out[c * 4 + static_cast<std::size_t>(f)] = 1;
      }
  return out;
}

std::vector<std::uint8_t> PackedCluster::invertedFlags() const {
  std::vector<std::uint8_t> out;
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (inverted(c)) {
      if (out.empty()) out.assign(cells.size(), 0);
      out[c] = 1;
    }
  return out;
}

std::vector<PackedCluster> packClusters(const pvr::TetMesh& mesh, const remap::Clustering& clustering) {
  std::vector<remap::ClusterId> ids(clustering.clusters.size());
  for (std::size_t c = 0; c < ids.size(); ++c) ids[c] = static_cast<remap::ClusterId>(c);
  const std::vector<std::uint8_t> inverted = pvr::invertedCells(mesh);
  return packAll(mesh, clustering, ids, inverted,
                 [](pvr::CellId, int) { return NeighborRef{remap::kNoCluster, -1, 0}; });
}

std::vector<PackedCluster> packChunkClusters(const pvr::TetMesh& chunk, const remap::Clustering& clustering,
                                             std::span<const remap::ClusterId> global_id,
                                             std::span<const std::uint8_t> inverted,
                                             std::span<const NeighborRef> outside) {
  if (global_id.size() != clustering.clusters.size() ||
      outside.size() != static_cast<std::size_t>(chunk.numCells()) * 4 ||
      (!inverted.empty() && inverted.size() != static_cast<std::size_t>(chunk.numCells())))
    throw std::invalid_argument("packChunkClusters: tables do not match the chunk");
  return packAll(chunk, clustering, global_id, inverted,
                 [&](pvr::CellId cell, int f) { return outside[static_cast<std::size_t>(cell) * 4 + f]; });
}

namespace {

template <typename T>
void appendArray(std::vector<std::byte>& buffer, const std::vector<T>& values) {
  const std::size_t at = buffer.size();
  buffer.resize(at + values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(buffer.data() + at, values.data(), values.size() * sizeof(T));
}

template <typename T>
void readArray(std::span<const std::byte> buffer, std::size_t& offset, std::size_t count, std::vector<T>& out) {
  const std::size_t bytes = count * sizeof(T);
  if (offset + bytes > buffer.size()) throw std::runtime_error("cluster packet: message ends inside a cluster");
  out.resize(count);
  if (bytes > 0) std::memcpy(out.data(), buffer.data() + offset, bytes);
  offset += bytes;
}

static_assert(sizeof(pvr::Vec3) + sizeof(double) == remap::kNodeBytes);
static_assert(4 * sizeof(std::int32_t) * 3 + 4 == remap::kCellBytes);

}  // namespace

std::int64_t appendPacket(std::vector<std::byte>& buffer, const PackedCluster& p) {
  const std::size_t start = buffer.size();
  const std::int32_t header[4] = {p.id, static_cast<std::int32_t>(p.numNodes()), static_cast<std::int32_t>(p.numCells()),
                                  static_cast<std::int32_t>(p.cell_values.size())};
  static_assert(sizeof header == kPacketHeaderBytes);
  buffer.resize(start + sizeof header);
  std::memcpy(buffer.data() + start, header, sizeof header);
  appendArray(buffer, p.positions);
  appendArray(buffer, p.values);
  appendArray(buffer, p.cells);
  appendArray(buffer, p.neighbor_index);
  appendArray(buffer, p.neighbor_cluster);
  appendArray(buffer, p.neighbor_face);
  appendArray(buffer, p.cell_values);
  return static_cast<std::int64_t>(buffer.size() - start);
}

PackedCluster readPacket(std::span<const std::byte> buffer, std::size_t& offset) {
  std::int32_t header[4];
  if (offset + sizeof header > buffer.size()) throw std::runtime_error("cluster packet: message ends inside a header");
  std::memcpy(header, buffer.data() + offset, sizeof header);
  offset += sizeof header;
  if (header[0] < 0 || header[1] < 0 || header[2] < 0)
    throw std::runtime_error("cluster packet: negative id or size in a header");
  if (header[3] != 0 && header[3] != header[2])
    throw std::runtime_error("cluster packet: " + std::to_string(header[3]) + " cell values for " + std::to_string(header[2]) + " cells");
  PackedCluster p;
  p.id = header[0];
  const auto nodes = static_cast<std::size_t>(header[1]), cells = static_cast<std::size_t>(header[2]);
  readArray(buffer, offset, nodes, p.positions);
  readArray(buffer, offset, nodes, p.values);
  readArray(buffer, offset, cells, p.cells);
  readArray(buffer, offset, cells, p.neighbor_index);
  readArray(buffer, offset, cells, p.neighbor_cluster);
  readArray(buffer, offset, cells, p.neighbor_face);
  readArray(buffer, offset, static_cast<std::size_t>(header[3]), p.cell_values);
  for (const auto& cell : p.cells) {
    for (pvr::NodeId n : cell) {
      if (n < 0 || static_cast<std::size_t>(n) >= nodes)
        throw std::runtime_error("cluster packet: cluster " + std::to_string(p.id) + " names node " + std::to_string(n) +
                                 " of " + std::to_string(nodes));
    }
  }
  return p;
}

}  // namespace par
