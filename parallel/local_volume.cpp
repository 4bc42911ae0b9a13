// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/local_volume.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace par {

LocalVolume assembleVolume(std::vector<const PackedCluster*> held, remap::ClusterId num_clusters,
                           const std::string& scalar_name) {
  std::sort(held.begin(), held.end(), [](const PackedCluster* a, const PackedCluster* b) { return a->id < b->id; });
  // Slot of every held cluster and the offsets of its nodes and cells in the volume.
  std::vector<std::int32_t> slot(static_cast<std::size_t>(num_clusters), -1);
  LocalVolume volume;
  volume.first_cell.assign(held.size() + 1, 0);
  std::vector<pvr::NodeId> first_node(held.size() + 1, 0);
  bool any_inverted = false;
  for (std::size_t i = 0; i < held.size(); ++i) {
    const remap::ClusterId id = held[i]->id;
    if (id < 0 || id >= num_clusters || slot[id] >= 0)
      throw std::invalid_argument("assembleVolume: cluster " + std::to_string(id) + " is out of range or held twice");
    slot[id] = static_cast<std::int32_t>(i);
    volume.first_cell[i + 1] = volume.first_cell[i] + static_cast<pvr::CellId>(held[i]->numCells());
    first_node[i + 1] = first_node[i] + static_cast<pvr::NodeId>(held[i]->numNodes());
    for (std::size_t c = 0; c < held[i]->cells.size(); ++c) any_inverted |= held[i]->inverted(c);
  }
  const auto cells_total = static_cast<std::size_t>(volume.first_cell.back());
  std::vector<pvr::Vec3> positions;
  std::vector<double> values;
  positions.reserve(static_cast<std::size_t>(first_node.back()));
  values.reserve(positions.capacity());
  std::vector<std::array<pvr::NodeId, 4>> cells(cells_total);
  // Cell data rendered constant: every packet of the mesh carries its cells' values.
  const bool cell_data = !held.empty() && !held.front()->cell_values.empty();
  std::vector<double> cell_values;
  if (cell_data) cell_values.reserve(cells_total);
  std::vector<std::array<pvr::CellId, 4>> neighbors(cells_total);
  std::vector<std::array<pvr::FaceId, 4>> neighbor_faces(cells_total);
  std::vector<pvr::CellFace> boundary;
  // Interior faces by their lower cell, in order: fold faces the packets knew, and faces to
  // another chunk, which the packer could not decide (tested once the nodes are all in place).
  struct FoldCandidate {
    pvr::CellFace face;
    bool known;
  };
  std::vector<FoldCandidate> fold_candidates;
  volume.cut_faces.assign(cells_total * 4, 0);
  if (any_inverted) volume.inverted.assign(cells_total, 0);

  // Raw pointers into the tables: the byte stores into cut_faces may alias anything, which can
  // make the compiler reload every vector's data pointer after each of them.
  const pvr::CellId* first = volume.first_cell.data();
  const std::int32_t* slot_of = slot.data();
  std::uint8_t* cut = volume.cut_faces.data();
  for (std::size_t i = 0; i < held.size(); ++i) {
    const PackedCluster& p = *held[i];
    positions.insert(positions.end(), p.positions.begin(), p.positions.end());
    values.insert(values.end(), p.values.begin(), p.values.end());
    if (p.cell_values.empty() == cell_data)
      throw std::invalid_argument("assembleVolume: cluster " + std::to_string(p.id) + (cell_data ? " lacks" : " has") +
                                  " cell values");
    cell_values.insert(cell_values.end(), p.cell_values.begin(), p.cell_values.end());
    const std::array<pvr::NodeId, 4>* p_cells = p.cells.data();
    const std::array<remap::ClusterId, 4>* p_cluster = p.neighbor_cluster.data();
    const std::array<std::int32_t, 4>* p_index = p.neighbor_index.data();
    const std::array<std::uint8_t, 4>* p_face = p.neighbor_face.data();
    const pvr::CellId base = first[i];
    const pvr::NodeId node_base = first_node[i];
    const std::size_t count = p.cells.size();
    for (std::size_t c = 0; c < count; ++c) {
      const std::size_t local = static_cast<std::size_t>(base) + c;
      std::array<pvr::CellId, 4>& neighbor = neighbors[local];
      std::array<pvr::FaceId, 4>& neighbor_face = neighbor_faces[local];
      for (int k = 0; k < 4; ++k) cells[local][k] = node_base + p_cells[c][k];
      if (any_inverted) volume.inverted[local] = p.inverted(c);
      for (int f = 0; f < 4; ++f) {
        const remap::ClusterId nc = p_cluster[c][f];
        const std::int32_t there = nc == p.id ? static_cast<std::int32_t>(i)
                                   : nc == remap::kNoCluster ? -1
                                   : (nc >= 0 && nc < num_clusters ? slot_of[nc] : -2);
        if (there == -2) throw std::invalid_argument("assembleVolume: a cell names cluster " + std::to_string(nc));
        if (there < 0) {
          neighbor[f] = pvr::kNoCell;
          neighbor_face[f] = pvr::kNoFace;
          boundary.push_back({static_cast<pvr::CellId>(local), static_cast<pvr::FaceId>(f)});
          cut[local * 4 + f] = nc != remap::kNoCluster;
          continue;
        }
        const std::int32_t index = p_index[c][f];
        if (index < 0 || index >= first[there + 1] - first[there])
          throw std::invalid_argument("assembleVolume: cluster " + std::to_string(p.id) + " links to cell " +
                                      std::to_string(index) + " of cluster " + std::to_string(nc));
        const std::uint8_t bits = p_face[c][f];
        neighbor[f] = first[there] + index;
        neighbor_face[f] = static_cast<pvr::FaceId>(bits & kFaceIndexMask);
        if (neighbor[f] > static_cast<pvr::CellId>(local) && (!(bits & kFoldKnown) || (bits & kFoldFlag)))
          fold_candidates.push_back({{static_cast<pvr::CellId>(local), static_cast<pvr::FaceId>(f)}, (bits & kFoldKnown) != 0});
      }
    }
  }
  std::vector<pvr::CellFace> folds;
  for (const FoldCandidate& fc : fold_candidates) {
    const pvr::CellFace& face = fc.face;
    const auto& cell = cells[face.cell];
    const auto& other = cells[neighbors[face.cell][face.face]];
    const auto& fn = pvr::kFaceNodes[face.face];
    if (fc.known || pvr::foldsAt(positions[cell[fn[0]]], positions[cell[fn[1]]], positions[cell[fn[2]]],
                                 positions[cell[face.face]], positions[other[neighbor_faces[face.cell][face.face]]]))
      folds.push_back(face);
  }
  // The packets' cells come oriented from their chunk's mesh, and unpacking checked their node
  // ids; the renumbering above keeps both.
  volume.mesh = pvr::TetMesh(pvr::TetMesh::CheckedCells{}, std::move(positions), std::move(cells), std::move(values),
                             scalar_name);
  if (cell_data) volume.mesh.setCellValues(std::move(cell_values));
  if (cells_total > 0)
    volume.mesh.setAdjacency(std::move(neighbors), std::move(neighbor_faces), std::move(boundary), std::move(folds));
  volume.held = std::move(held);
  return volume;
}

std::array<std::int32_t, 2> LocalVolume::cutNeighbor(const pvr::CellFace& face) const {
  const auto it = std::upper_bound(first_cell.begin(), first_cell.end(), face.cell);
  const std::size_t i = static_cast<std::size_t>(it - first_cell.begin()) - 1;
  const std::size_t c = static_cast<std::size_t>(face.cell - first_cell[i]);
  return {held[i]->neighbor_cluster[c][face.face], held[i]->neighbor_index[c][face.face]};
}

std::int64_t missingCells(const LocalVolume& volume, std::span<const pvr::CellFace> cut_crossings) {
  std::vector<std::array<std::int32_t, 2>> cells;
  cells.reserve(cut_crossings.size());
  for (const pvr::CellFace& face : cut_crossings) cells.push_back(volume.cutNeighbor(face));
  std::sort(cells.begin(), cells.end());
  return static_cast<std::int64_t>(std::unique(cells.begin(), cells.end()) - cells.begin());
}

}  // namespace par
