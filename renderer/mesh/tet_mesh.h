// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The tetrahedral mesh every other renderer part reads: node positions, one scalar per node,
// four node ids per cell, and (once buildFaceAdjacency has run) the neighbour across each cell
// face plus the list of boundary faces. Everything is a flat array indexed by id (structure of
// arrays), so a cell walk touches only the neighbour table and the four nodes it needs.
//
// Conventions, relied on by traversal:
//  * Every cell is positively oriented: the constructor swaps nodes 2 and 3 of any cell with
//    det[n1-n0, n2-n0, n3-n0] < 0 and counts the swaps (flippedCells()).
//  * Face f of a cell is the triangle opposite its node f. kFaceNodes[f] lists that triangle's
//    local nodes counter-clockwise seen from outside, so for a positive cell
//    cross(p1 - p0, p2 - p0) of the face points out of the cell.
//  * neighbor(c, f) is the cell across face f, kNoCell on the boundary; neighborFace(c, f) is the
//    index of the same triangle inside that neighbour, so neighbor(neighbor(c,f), neighborFace(c,f)) == c.
//
// Memory: per cell the 32-byte WalkCell (nodes and face links, nothing else), and 8 bytes more
// for cell data rendered constant; per node its position (24 bytes) and value (8); boundary and
// fold faces 8 bytes each.
//
// A renderer of one chunk never needs the whole mesh: extractSubMesh copies a list of cells with
// local ids plus the maps back to the global ids and the global neighbours across cut faces.
#pragma once

#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "renderer/vec3.h"

namespace pvr {

using NodeId = std::int32_t;
using CellId = std::int32_t;
// Local face index inside a cell, 0..3.
using FaceId = std::int8_t;

inline constexpr CellId kNoCell = -1;  // neighbour across a boundary face
inline constexpr FaceId kNoFace = -1;
inline constexpr NodeId kNoNode = -1;

// Local node indices of face f (opposite node f), counter-clockwise seen from outside.
inline constexpr std::array<std::array<int, 3>, 4> kFaceNodes = {{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

struct CellFace {
  CellId cell = kNoCell;
  FaceId face = kNoFace;
  friend bool operator==(const CellFace&, const CellFace&) = default;
};

// A cell as the mesh stores it, in one 32-byte record (half a cache line), which is all the cell
// walk (traversal.h) reads of it: its nodes and, per face, a link to the neighbour across it,
// packed as neighbour * 4 + face-in-the-neighbour. Negative links end the walk: kNoLink on the
// boundary (and before the adjacency is built), foldLink() on a fold face (TetMesh::foldFaces),
// which keeps the neighbour for the mesh's own queries.
struct WalkCell {
  static constexpr std::int32_t kNoLink = -1;
  static constexpr std::array<std::int32_t, 4> kUnlinked = {kNoLink, kNoLink, kNoLink, kNoLink};
  std::array<NodeId, 4> nodes;
  std::array<std::int32_t, 4> links;

  static constexpr std::int32_t link(std::int32_t cell, int face) { return cell * 4 + face; }
  static constexpr std::int32_t foldLink(std::int32_t cell, int face) { return -2 - link(cell, face); }
  // The neighbour (cell * 4 + face) a link names, crossed or not; kNoLink on the boundary.
  static constexpr std::int32_t across(std::int32_t link) { return link >= -1 ? link : -2 - link; }
};
static_assert(sizeof(WalkCell) == 32);

// The node ids of a span of cell records, as a random-access range of std::array<NodeId, 4>
// (range-for, indexing, and the iterator pair a std::vector is built from).
class CellNodesView {
 public:
  class Iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = std::array<NodeId, 4>;
    using difference_type = std::ptrdiff_t;
    using pointer = const value_type*;
    using reference = const value_type&;
    Iterator() = default;
    explicit Iterator(const WalkCell* at) : _at(at) {}
    reference operator*() const { return _at->nodes; }
    pointer operator->() const { return &_at->nodes; }
    reference operator[](difference_type n) const { return _at[n].nodes; }
    Iterator& operator++() { ++_at; return *this; }
    Iterator operator++(int) { Iterator old = *this; ++_at; return old; }
    Iterator& operator--() { --_at; return *this; }
    Iterator operator--(int) { Iterator old = *this; --_at; return old; }
    Iterator& operator+=(difference_type n) { _at += n; return *this; }
    Iterator& operator-=(difference_type n) { _at -= n; return *this; }
    friend Iterator operator+(Iterator i, difference_type n) { return i += n; }
    friend Iterator operator+(difference_type n, Iterator i) { return i += n; }
    friend Iterator operator-(Iterator i, difference_type n) { return i -= n; }
    friend difference_type operator-(const Iterator& a, const Iterator& b) { return a._at - b._at; }
    friend bool operator==(const Iterator& a, const Iterator& b) { return a._at == b._at; }
    friend auto operator<=>(const Iterator& a, const Iterator& b) { return a._at <=> b._at; }

   private:
    const WalkCell* _at = nullptr;
  };
  explicit CellNodesView(std::span<const WalkCell> cells) : _cells(cells) {}
  Iterator begin() const { return Iterator(_cells.data()); }
  Iterator end() const { return Iterator(_cells.data() + _cells.size()); }
  size_t size() const { return _cells.size(); }
  const std::array<NodeId, 4>& operator[](size_t c) const { return _cells[c].nodes; }

 private:
  std::span<const WalkCell> _cells;
};

struct Bounds {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};

  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  void extend(const Vec3& p);
  Vec3 extent() const { return empty() ? Vec3{} : hi - lo; }
  double diagonal() const { return length(extent()); }
};

struct ValueRange {
  double min = 0.0;
  double max = 0.0;
};

class TetMesh {
 public:
  TetMesh() = default;
  // Takes ownership of the arrays and orients every cell positively. Throws
  // std::invalid_argument when values and positions differ in size, a position is not finite, or
  // a cell has a node id out of range or twice (readers check first and throw MeshError with the
  // file; this catches programming errors).
  TetMesh(std::vector<Vec3> positions, std::vector<std::array<NodeId, 4>> cells, std::vector<double> values,
          std::string scalar_name);
  // For cells taken from meshes the constructor above built (oriented, ids checked), renumbered
  // consistently: the cell pass (id checks and an orientation predicate per cell) is skipped;
  // positions and values are still checked. The MPI pipeline glues each frame's volume from such
  // parts, and that pass was a fifth of the gluing.
  struct CheckedCells {};
  TetMesh(CheckedCells, std::vector<Vec3> positions, std::vector<std::array<NodeId, 4>> cells,
          std::vector<double> values, std::string scalar_name);

  NodeId numNodes() const { return static_cast<NodeId>(_positions.size()); }
  CellId numCells() const { return static_cast<CellId>(_walk_cells.size()); }

  const Vec3& position(NodeId n) const { return _positions[n]; }
  std::span<const Vec3> positions() const { return _positions; }
  const std::array<NodeId, 4>& cellNodes(CellId c) const { return _walk_cells[c].nodes; }
  // The four node ids of every cell, in cell order (a view of the cell records).
  CellNodesView cells() const { return CellNodesView(_walk_cells); }
  std::array<NodeId, 3> faceNodes(CellId c, int f) const {
    const auto& n = _walk_cells[c].nodes;
    return {n[kFaceNodes[f][0]], n[kFaceNodes[f][1]], n[kFaceNodes[f][2]]};
  }
  // det/6 of the cell's four positions; >= 0 after construction (0 for flat cells).
  double signedVolume(CellId c) const;
  CellId flippedCells() const { return _flipped_cells; }

  double value(NodeId n) const { return _values[n]; }
  std::span<const double> values() const { return _values; }
  const std::string& scalarName() const { return _scalar_name; }
  // The range of the scalar the renderer integrates: the cell values when there are any.
  const ValueRange& valueRange() const { return _value_range; }
  // Replaces the scalar field (same size as positions; finite values); clears cell values.
  void setScalar(std::vector<double> values, std::string name);
  // Cell data rendered constant per cell: one finite value per cell, which the renderer takes
  // for the whole cell instead of interpolating the node values (those stay, e.g. the cell
  // data averaged to the nodes, for whoever reads nodes). Empty when the scalar is per node.
  std::span<const double> cellValues() const { return _cell_values; }
  void setCellValues(std::vector<double> values);

  const Bounds& bounds() const { return _bounds; }

  // ---- face connectivity (filled by buildFaceAdjacency or extractSubMesh) ----
  bool hasAdjacency() const { return _has_adjacency; }
  CellId neighbor(CellId c, int f) const {
    const std::int32_t link = WalkCell::across(_walk_cells[c].links[f]);
    return link < 0 ? kNoCell : link >> 2;
  }
  FaceId neighborFace(CellId c, int f) const {
    const std::int32_t link = WalkCell::across(_walk_cells[c].links[f]);
    return link < 0 ? kNoFace : static_cast<FaceId>(link & 3);
  }
  std::span<const CellFace> boundaryFaces() const { return _boundary_faces; }
  // Nodes and packed neighbour links per cell: the same for every view, so a frame does not copy
  // it. A fold face's link is negative (WalkCell::foldLink), so the walk stops there.
  std::span<const WalkCell> walkCells() const { return _walk_cells; }
  // Interior faces whose two cells lie on the same side of them (each once, by its lower cell): the
  // mesh folds over itself there, as where a node was pushed through the cells in front of it
  // (warped or crushed hexahedra). Empty for a mesh that does not fold. The walk stops at them,
  // and the renderer recasts every ray that crosses one (recast.h).
  std::span<const CellFace> foldFaces() const { return _fold_faces; }
  // The fold faces as flags seen from both cells: 4 per cell, non-zero on a fold face; empty
  // when the mesh does not fold.
  std::vector<std::uint8_t> foldFaceFlags() const;
  void setAdjacency(std::vector<std::array<CellId, 4>> neighbors, std::vector<std::array<FaceId, 4>> neighbor_faces,
                    std::vector<CellFace> boundary_faces);
  // The same with the fold faces given: exactly those the form above would find, in its order
  // (by cell, then face). For a caller that glues the mesh from parts that knew them already.
  void setAdjacency(std::vector<std::array<CellId, 4>> neighbors, std::vector<std::array<FaceId, 4>> neighbor_faces,
                    std::vector<CellFace> boundary_faces, std::vector<CellFace> fold_faces);

  // The adjacency link by link, for a builder that finds faces itself (buildFaceAdjacency) and
  // need not hold a neighbour table beside the mesh: clearLinks, then setLink on both sides of
  // every interior face, then finishLinks, which lists the boundary faces (the faces left
  // unlinked, by cell and face) and finds the fold faces.
  void clearLinks();
  void setLink(CellId c, int f, CellId d, int g) { _walk_cells[c].links[f] = WalkCell::link(d, g); }
  void finishLinks() { finishLinks(std::nullopt, std::nullopt); }

  // Renumbers in place: old cell c becomes new_cell[c], old node n becomes new_node[n] (both
  // permutations; else std::invalid_argument). Every cell keeps its node order, so orientation
  // and faces stay; links, boundary and fold faces are renumbered and listed in the new order.
  void renumber(std::span<const CellId> new_cell, std::span<const NodeId> new_node);

 private:
  void setCells(std::vector<std::array<NodeId, 4>> cells);
  void linkFromTables(const std::vector<std::array<CellId, 4>>& neighbors, const std::vector<std::array<FaceId, 4>>& neighbor_faces);
  // Given lists are taken as they are; absent ones are derived from the links.
  void finishLinks(std::optional<std::vector<CellFace>> boundary_faces, std::optional<std::vector<CellFace>> fold_faces);
  std::vector<CellFace> findFoldFaces() const;
  void listBoundaryFaces();  // the unlinked faces, by cell and face

  std::vector<Vec3> _positions;
  std::vector<WalkCell> _walk_cells;  // nodes and face links per cell
  std::vector<double> _values;
  std::vector<double> _cell_values;  // empty, or one per cell (cell data rendered constant)
  std::string _scalar_name;
  ValueRange _value_range;
  Bounds _bounds;
  CellId _flipped_cells = 0;

  bool _has_adjacency = false;
  std::vector<CellFace> _boundary_faces;
  std::vector<CellFace> _fold_faces;
};

// A set of cells cut out of a bigger mesh, renumbered locally (nodes in increasing global order,
// cells in the order given). Faces whose neighbour lies outside the set are boundary faces of
// `mesh`; cut_neighbors tells them apart from the outer boundary of the whole mesh.
// Whether the face (a, b, c) shared by two cells is a fold face: both cells' opposite nodes lie
// strictly on the same side of it (TetMesh::foldFaces).
bool foldsAt(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& apex, const Vec3& other_apex);

struct SubMesh {
  TetMesh mesh;
  std::vector<CellId> global_cells;  // local cell -> global cell
  std::vector<NodeId> global_nodes;  // local node -> global node
  // 4 per local cell: the global cell across a cut face, kNoCell elsewhere (interior or outer boundary).
  std::vector<std::array<CellId, 4>> cut_neighbors;
};

// Copies `cells` (distinct, in range; else std::invalid_argument) out of `mesh`. When `mesh` has
// face adjacency, the sub-mesh gets it too, derived from the parent's table without re-sorting faces.
SubMesh extractSubMesh(const TetMesh& mesh, std::span<const CellId> cells);

}  // namespace pvr
