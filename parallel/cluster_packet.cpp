// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Packing walks each cluster once with a scratch global-node -> local-node table (reset after the
// cluster, so the cost is the cluster's size, not the mesh's). The wire layout is the arrays one
// after the other (positions, values, cells, neighbour indices, clusters, faces): memcpy both ways.
#include "parallel/cluster_packet.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "renderer/traversal.h"

namespace par {

std::vector<PackedCluster> packClusters(const pvr::TetMesh& mesh, const remap::Clustering& clustering) {
  if (!mesh.hasAdjacency()) throw std::invalid_argument("packClusters: the mesh has no face adjacency");
  // Where every cell sits inside its cluster: the neighbour index a packet stores.
  std::vector<std::int32_t> index_in_cluster(static_cast<std::size_t>(mesh.numCells()), -1);
  for (const remap::Cluster& cluster : clustering.clusters) {
    for (std::size_t i = 0; i < cluster.cells.size(); ++i) index_in_cluster[cluster.cells[i]] = static_cast<std::int32_t>(i);
  }
  const std::vector<std::uint8_t> inverted = pvr::invertedCells(mesh);
  std::vector<pvr::NodeId> local_node(static_cast<std::size_t>(mesh.numNodes()), pvr::kNoNode);
  std::vector<pvr::NodeId> nodes;
  std::vector<PackedCluster> packets(clustering.clusters.size());
  for (remap::ClusterId c = 0; c < clustering.numClusters(); ++c) {
    const auto& cells = clustering.clusters[c].cells;
    PackedCluster& p = packets[c];
    p.id = c;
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
    p.neighbor_index.resize(cells.size());
    p.neighbor_cluster.resize(cells.size());
    p.neighbor_face.resize(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const pvr::CellId cell = cells[i];
      for (int k = 0; k < 4; ++k) p.cells[i][k] = local_node[mesh.cellNodes(cell)[k]];
      for (int f = 0; f < 4; ++f) {
        const pvr::CellId nb = mesh.neighbor(cell, f);
        p.neighbor_index[i][f] = nb == pvr::kNoCell ? -1 : index_in_cluster[nb];
        p.neighbor_cluster[i][f] = nb == pvr::kNoCell ? remap::kNoCluster : clustering.cluster_of_cell[nb];
        p.neighbor_face[i][f] = nb == pvr::kNoCell ? 0 : static_cast<std::uint8_t>(mesh.neighborFace(cell, f));
      }
      if (!inverted.empty() && inverted[cell]) p.neighbor_face[i][0] |= kInvertedFlag;
    }
    for (pvr::NodeId n : nodes) local_node[n] = pvr::kNoNode;
  }
  return packets;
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
  const std::int32_t header[3] = {p.id, static_cast<std::int32_t>(p.numNodes()), static_cast<std::int32_t>(p.numCells())};
  buffer.resize(start + sizeof header);
  std::memcpy(buffer.data() + start, header, sizeof header);
  appendArray(buffer, p.positions);
  appendArray(buffer, p.values);
  appendArray(buffer, p.cells);
  appendArray(buffer, p.neighbor_index);
  appendArray(buffer, p.neighbor_cluster);
  appendArray(buffer, p.neighbor_face);
  return static_cast<std::int64_t>(buffer.size() - start);
}

PackedCluster readPacket(std::span<const std::byte> buffer, std::size_t& offset) {
  std::int32_t header[3];
  if (offset + sizeof header > buffer.size()) throw std::runtime_error("cluster packet: message ends inside a header");
  std::memcpy(header, buffer.data() + offset, sizeof header);
  offset += sizeof header;
  if (header[0] < 0 || header[1] < 0 || header[2] < 0)
    throw std::runtime_error("cluster packet: negative id or size in a header");
  PackedCluster p;
  p.id = header[0];
  const auto nodes = static_cast<std::size_t>(header[1]), cells = static_cast<std::size_t>(header[2]);
  readArray(buffer, offset, nodes, p.positions);
  readArray(buffer, offset, nodes, p.values);
  readArray(buffer, offset, cells, p.cells);
  readArray(buffer, offset, cells, p.neighbor_index);
  readArray(buffer, offset, cells, p.neighbor_cluster);
  readArray(buffer, offset, cells, p.neighbor_face);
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
