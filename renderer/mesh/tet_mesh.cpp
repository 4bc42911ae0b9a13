// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// TetMesh construction (validation, orientation, bounds, value range) and sub-mesh extraction.
#include "renderer/mesh/tet_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "renderer/mesh/face_adjacency.h"
#include "renderer/thread_ranges.h"

namespace pvr {

void Bounds::extend(const Vec3& p) {
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
}

TetMesh::TetMesh(CheckedCells, std::vector<Vec3> positions, std::vector<std::array<NodeId, 4>> cells,
                 std::vector<double> values, std::string scalar_name)
    : _positions(std::move(positions)) {
  if (_positions.size() > static_cast<size_t>(std::numeric_limits<NodeId>::max()) ||
      cells.size() > static_cast<size_t>(std::numeric_limits<CellId>::max())) {
    throw std::invalid_argument("TetMesh: more nodes or cells than 32-bit ids can hold");
  }
  setCells(std::move(cells));
  for (size_t n = 0; n < _positions.size(); ++n) {
    if (!isMeshPosition(_positions[n]))
      throw std::invalid_argument("TetMesh: position of node " + std::to_string(n) + " is not finite or beyond +-1e50");
    _bounds.extend(_positions[n]);
  }
  setScalar(std::move(values), std::move(scalar_name));
}

TetMesh::TetMesh(std::vector<Vec3> positions, std::vector<std::array<NodeId, 4>> cells, std::vector<double> values,
                 std::string scalar_name)
    : TetMesh(CheckedCells{}, std::move(positions), std::move(cells), std::move(values), std::move(scalar_name)) {
  // The cell pass the checked constructor leaves out.
  const NodeId num_nodes = numNodes();
  for (size_t c = 0; c < _walk_cells.size(); ++c) {
    auto& nodes = _walk_cells[c].nodes;
    for (int i = 0; i < 4; ++i) {
      if (nodes[i] < 0 || nodes[i] >= num_nodes) {
        throw std::invalid_argument("TetMesh: cell " + std::to_string(c) + " has node id " + std::to_string(nodes[i]) +
                                    " outside [0, " + std::to_string(num_nodes) + ")");
      }
      for (int j = 0; j < i; ++j) {
        if (nodes[i] == nodes[j]) {
          throw std::invalid_argument("TetMesh: cell " + std::to_string(c) + " uses node " + std::to_string(nodes[i]) + " twice");
        }
      }
    }
    // Swapping two nodes reverses the orientation; faces 2 and 3 trade places with them.
    if (signedVolume(static_cast<CellId>(c)) < 0.0) {
      std::swap(nodes[2], nodes[3]);
      ++_flipped_cells;
    }
  }
}

void TetMesh::setCells(std::vector<std::array<NodeId, 4>> cells) {
  _walk_cells.resize(cells.size());
  for (size_t c = 0; c < cells.size(); ++c) {
    _walk_cells[c].nodes = cells[c];
    _walk_cells[c].links = WalkCell::kUnlinked;
  }
}

double TetMesh::signedVolume(CellId c) const {
  const auto& n = _walk_cells[c].nodes;
  return orient3d(_positions[n[0]], _positions[n[1]], _positions[n[2]], _positions[n[3]]) / 6.0;
}

namespace {

ValueRange finiteRange(std::span<const double> values, const char* what) {
  ValueRange range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(std::string("TetMesh: scalar at ") + what + " " + std::to_string(i) + " is not finite");
    range.min = std::min(range.min, values[i]);
    range.max = std::max(range.max, values[i]);
  }
  return values.empty() ? ValueRange{} : range;
}

}  // namespace

void TetMesh::setScalar(std::vector<double> values, std::string name) {
  if (values.size() != _positions.size()) {
    throw std::invalid_argument("TetMesh: " + std::to_string(values.size()) + " scalar values for " +
                                std::to_string(_positions.size()) + " nodes");
  }
  _value_range = finiteRange(values, "node");
  _values = std::move(values);
  _scalar_name = std::move(name);
  _cell_values.clear();
}


void TetMesh::setCellValues(std::vector<double> values) {
  if (values.size() != _walk_cells.size()) {
    throw std::invalid_argument("TetMesh: " + std::to_string(values.size()) + " cell values for " +
                                std::to_string(_walk_cells.size()) + " cells");
  }
  _value_range = finiteRange(values, "cell");
  _cell_values = std::move(values);
}

namespace {

// The side of plane (a, b, c) that d lies on: +1 or -1, 0 within rounding (relative 1e-12), so
// that a flat cell (collapsed hexahedra) never counts as folded.
int planeSide(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 n = cross(b - a, c - a), r = d - a;
  const double det = dot(n, r);
  if (det * det <= 1e-24 * dot(n, n) * dot(r, r)) return 0;
  return det > 0.0 ? 1 : -1;
}

}  // namespace

std::vector<std::uint8_t> TetMesh::foldFaceFlags() const {
  std::vector<std::uint8_t> flags(_fold_faces.empty() ? 0 : _walk_cells.size() * 4, 0);
  for (const CellFace& face : _fold_faces) {
    flags[static_cast<size_t>(face.cell) * 4 + face.face] = 1;
    flags[static_cast<size_t>(neighbor(face.cell, face.face)) * 4 + neighborFace(face.cell, face.face)] = 1;
  }
  return flags;
}

bool foldsAt(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& apex, const Vec3& other_apex) {
  const int own = planeSide(a, b, c, apex);
  return own != 0 && own == planeSide(a, b, c, other_apex);
}

void TetMesh::clearLinks() {
  if (_walk_cells.size() > static_cast<size_t>(std::numeric_limits<std::int32_t>::max() >> 2)) {
    throw std::invalid_argument("TetMesh: too many cells to pack neighbour links in 32 bits");
  }
  for (WalkCell& w : _walk_cells) w.links = WalkCell::kUnlinked;
  _boundary_faces.clear();
  _fold_faces.clear();
  _has_adjacency = false;
}

std::vector<CellFace> TetMesh::findFoldFaces() const {
  // By cell ranges on the machine's cores, concatenated in cell order.
  const std::vector<std::int64_t> bounds = evenRanges(numCells(), threadsFor(numCells()));
  std::vector<std::vector<CellFace>> found(bounds.size() - 1);
  runRanges(bounds, [&](int t, std::int64_t begin, std::int64_t end) {
    for (auto c = static_cast<CellId>(begin); c < end; ++c) {
      for (int f = 0; f < 4; ++f) {
        const std::int32_t link = _walk_cells[c].links[f];
        if (link < 0 || (link >> 2) <= c) continue;
        const CellId d = link >> 2;
        const auto face = faceNodes(c, f);
        if (foldsAt(_positions[face[0]], _positions[face[1]], _positions[face[2]], _positions[cellNodes(c)[f]],
                    _positions[cellNodes(d)[link & 3]]))
          found[t].push_back({c, static_cast<FaceId>(f)});
      }
    }
  });
  std::vector<CellFace> folds;
  for (const auto& part : found) folds.insert(folds.end(), part.begin(), part.end());
  return folds;
}

void TetMesh::finishLinks(std::optional<std::vector<CellFace>> boundary_faces, std::optional<std::vector<CellFace>> fold_faces) {
  if (boundary_faces) _boundary_faces = std::move(*boundary_faces);
  else listBoundaryFaces();
  _fold_faces = fold_faces ? std::move(*fold_faces) : findFoldFaces();
  for (const CellFace& face : _fold_faces) {
    if (face.cell < 0 || face.cell >= numCells() || face.face < 0 || face.face > 3 || _walk_cells[face.cell].links[face.face] < 0)
      throw std::invalid_argument("TetMesh::setAdjacency: a fold face that is not an interior face");
  }
  // The walk stops at a fold face, from either side.
  for (const CellFace& face : _fold_faces) {
    const std::int32_t link = _walk_cells[face.cell].links[face.face];
    _walk_cells[face.cell].links[face.face] = WalkCell::foldLink(link >> 2, link & 3);
    _walk_cells[link >> 2].links[link & 3] = WalkCell::foldLink(face.cell, face.face);
  }
  _has_adjacency = !_walk_cells.empty();
}

void TetMesh::listBoundaryFaces() {
  _boundary_faces.clear();
  for (CellId c = 0; c < numCells(); ++c)
    for (int f = 0; f < 4; ++f)
      if (_walk_cells[c].links[f] == WalkCell::kNoLink) _boundary_faces.push_back({c, static_cast<FaceId>(f)});
}

void TetMesh::linkFromTables(const std::vector<std::array<CellId, 4>>& neighbors,
                             const std::vector<std::array<FaceId, 4>>& neighbor_faces) {
  if (neighbors.size() != _walk_cells.size() || neighbor_faces.size() != _walk_cells.size()) {
    throw std::invalid_argument("TetMesh::setAdjacency: tables do not match the cell count");
  }
  clearLinks();
  for (size_t c = 0; c < _walk_cells.size(); ++c)
    for (int f = 0; f < 4; ++f)
      if (neighbors[c][f] != kNoCell) setLink(static_cast<CellId>(c), f, neighbors[c][f], neighbor_faces[c][f]);
}

void TetMesh::setAdjacency(std::vector<std::array<CellId, 4>> neighbors, std::vector<std::array<FaceId, 4>> neighbor_faces,
                           std::vector<CellFace> boundary_faces) {
  linkFromTables(neighbors, neighbor_faces);
  finishLinks(std::move(boundary_faces), std::nullopt);
}

void TetMesh::setAdjacency(std::vector<std::array<CellId, 4>> neighbors, std::vector<std::array<FaceId, 4>> neighbor_faces,
                           std::vector<CellFace> boundary_faces, std::vector<CellFace> fold_faces) {
  linkFromTables(neighbors, neighbor_faces);
  finishLinks(std::move(boundary_faces), std::move(fold_faces));
}

namespace {

template <class Id>
void requirePermutation(std::span<const Id> map, const char* what) {
  std::vector<char> seen(map.size(), 0);
  for (Id v : map) {
    if (v < 0 || static_cast<size_t>(v) >= map.size() || seen[v])
      throw std::invalid_argument(std::string("TetMesh::renumber: the ") + what + " map is not a permutation");
    seen[v] = 1;
  }
}

}  // namespace

void TetMesh::renumber(std::span<const CellId> new_cell, std::span<const NodeId> new_node) {
  if (new_cell.size() != _walk_cells.size() || new_node.size() != _positions.size())
    throw std::invalid_argument("TetMesh::renumber: maps do not match the cell and node counts");
  requirePermutation<CellId>(new_cell, "cell");
  requirePermutation(new_node, "node");
  // Fold faces as (new cell, face) from both sides, the lower new cell keeping it.
  for (CellFace& face : _fold_faces) {
    const CellId d = neighbor(face.cell, face.face);
    const FaceId g = neighborFace(face.cell, face.face);
    face = new_cell[face.cell] < new_cell[d] ? CellFace{new_cell[face.cell], face.face} : CellFace{new_cell[d], g};
  }
  std::sort(_fold_faces.begin(), _fold_faces.end(),
            [](const CellFace& a, const CellFace& b) { return a.cell != b.cell ? a.cell < b.cell : a.face < b.face; });
  for (WalkCell& w : _walk_cells) {
    for (NodeId& n : w.nodes) n = new_node[n];
    for (std::int32_t& link : w.links) {
      if (link == WalkCell::kNoLink) continue;
      const std::int32_t to = WalkCell::across(link);
      link = link >= 0 ? WalkCell::link(new_cell[to >> 2], to & 3) : WalkCell::foldLink(new_cell[to >> 2], to & 3);
    }
  }
  std::vector<WalkCell> walk_cells(_walk_cells.size());
  for (size_t c = 0; c < _walk_cells.size(); ++c) walk_cells[new_cell[c]] = _walk_cells[c];
  _walk_cells = std::move(walk_cells);
  std::vector<Vec3> positions(_positions.size());
  std::vector<double> values(_values.size());
  for (size_t n = 0; n < new_node.size(); ++n) {
    positions[new_node[n]] = _positions[n];
    values[new_node[n]] = _values[n];
  }
  _positions = std::move(positions);
  _values = std::move(values);
  if (!_cell_values.empty()) {
    std::vector<double> cell_values(_cell_values.size());
    for (size_t c = 0; c < _cell_values.size(); ++c) cell_values[new_cell[c]] = _cell_values[c];
    _cell_values = std::move(cell_values);
  }
  if (_has_adjacency) listBoundaryFaces();
}

SubMesh extractSubMesh(const TetMesh& mesh, std::span<const CellId> cells) {
  // Step 1: global -> local cell map; rejects repeats and out-of-range ids.
  std::vector<CellId> local_cell(static_cast<size_t>(mesh.numCells()), kNoCell);
  for (size_t i = 0; i < cells.size(); ++i) {
    const CellId c = cells[i];
    if (c < 0 || c >= mesh.numCells()) throw std::invalid_argument("extractSubMesh: cell id " + std::to_string(c) + " out of range");
    if (local_cell[c] != kNoCell) throw std::invalid_argument("extractSubMesh: cell id " + std::to_string(c) + " listed twice");
    local_cell[c] = static_cast<CellId>(i);
  }

  // Step 2: used nodes, numbered in increasing global order so that id-based rules (diagonal
  // choices, tie breaks) give the same answer on the chunk as on the whole mesh.
  std::vector<NodeId> local_node(static_cast<size_t>(mesh.numNodes()), kNoNode);
  for (CellId c : cells) {
    for (NodeId n : mesh.cellNodes(c)) local_node[n] = 0;
  }
  SubMesh sub;
  for (NodeId n = 0; n < mesh.numNodes(); ++n) {
    if (local_node[n] == kNoNode) continue;
    local_node[n] = static_cast<NodeId>(sub.global_nodes.size());
    sub.global_nodes.push_back(n);
  }

  // Step 3: copy positions, values and renumbered cells (already positive, so no flips).
  std::vector<Vec3> positions(sub.global_nodes.size());
  std::vector<double> values(sub.global_nodes.size());
  for (size_t i = 0; i < sub.global_nodes.size(); ++i) {
    positions[i] = mesh.position(sub.global_nodes[i]);
    values[i] = mesh.value(sub.global_nodes[i]);
  }
  std::vector<std::array<NodeId, 4>> local_cells(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    for (int k = 0; k < 4; ++k) local_cells[i][k] = local_node[mesh.cellNodes(cells[i])[k]];
  }
  sub.global_cells.assign(cells.begin(), cells.end());
  sub.mesh = TetMesh(std::move(positions), std::move(local_cells), std::move(values), mesh.scalarName());
  if (!mesh.cellValues().empty()) {
    std::vector<double> cell_values(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) cell_values[i] = mesh.cellValues()[cells[i]];
    sub.mesh.setCellValues(std::move(cell_values));
  }
  sub.cut_neighbors.assign(cells.size(), {kNoCell, kNoCell, kNoCell, kNoCell});

  // Step 4: adjacency. From the parent's table when it has one (cheap, and it keeps the
  // parent's decisions on non-manifold faces); otherwise from scratch.
  if (!mesh.hasAdjacency()) {
    if (!cells.empty()) buildFaceAdjacency(sub.mesh);
    return sub;
  }
  std::vector<std::array<CellId, 4>> neighbors(cells.size());
  std::vector<std::array<FaceId, 4>> neighbor_faces(cells.size());
  std::vector<CellFace> boundary;
  for (size_t i = 0; i < cells.size(); ++i) {
    for (int f = 0; f < 4; ++f) {
      const CellId g = mesh.neighbor(cells[i], f);
      const CellId local = g == kNoCell ? kNoCell : local_cell[g];
      neighbors[i][f] = local;
      neighbor_faces[i][f] = local == kNoCell ? kNoFace : mesh.neighborFace(cells[i], f);
      if (local == kNoCell) {
        boundary.push_back({static_cast<CellId>(i), static_cast<FaceId>(f)});
        sub.cut_neighbors[i][f] = g;
      }
    }
  }
  sub.mesh.setAdjacency(std::move(neighbors), std::move(neighbor_faces), std::move(boundary));
  return sub;
}

}  // namespace pvr
