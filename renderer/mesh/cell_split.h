// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// How volume cells become tetrahedra without new nodes, so that neighbouring cells agree on every
// shared face.
//
// Unstructured cells (VTK hexahedron, voxel, wedge, pyramid) use one rule: every quad face is cut
// along the diagonal through its smallest global node id, a choice both cells sharing the quad
// make alike. The cell is then coned from its smallest node v: each face not touching v, cut as
// above, forms tets with v. The faces that touch v get their diagonal through v, which is also
// the smallest-id diagonal because v is the smallest of the cell, so the split honours the rule on
// all faces: 6 tets per hexahedron, 3 per wedge, 2 per pyramid. Coning needs the cell to be star
// shaped from v, which fails for warped cells, so other splits with the same face diagonals are
// tried too (see splitVtkCell). Tets are not oriented here, TetMesh orients them.
//
// Structured grids (PLOT3D, generators) use fixed patterns instead: 5 tets per hex, alternating
// two mirror-image variants by the parity of i+j+k so the diagonals of neighbouring hexes match,
// or 6 tets around the c0-c7 diagonal (the Kuhn split, the same in every cell).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// VTK cell type ids the readers know about (vtkCellType.h numbering).
enum class VtkCellKind {
  kSkipped,      // 0-D, 1-D, 2-D: no volume, counted and skipped
  kLinear,       // tetra, voxel, hexahedron, wedge, pyramid: split
  kQuadratic,    // higher order volume cell with linear corners first: linearised, then split
  kUnsupported,  // volume cell without a conforming split here (prisms of 5/6 sides, polyhedra)
  kUnknown,      // not a VTK cell type
};
struct VtkCellInfo {
  VtkCellKind kind = VtkCellKind::kUnknown;
  std::string_view name = "unknown";
  int nodes = 0;          // node count in the file (0 = variable / unchecked)
  int linear_type = 0;    // for kLinear it is the type itself, for kQuadratic the corner cell type
};
VtkCellInfo vtkCellInfo(int type);

// Appends the tets of one linear cell (type 10, 11, 12, 13 or 14, `nodes` in VTK order and
// already range-checked against `positions`) to `out`. Among the splits that honour the
// smallest-id diagonals (cones from every corner that all its quad diagonals touch, and the 5-tet
// split of a hex whose diagonals alternate) it keeps the one whose smallest tet is largest, so
// warped cells still split into positive tets where the face diagonals allow it. Tets that would
// repeat a node id (cells collapsed by repeating ids) are dropped and counted in the return value.
int splitVtkCell(int type, std::span<const NodeId> nodes, std::span<const Vec3> positions,
                 std::vector<std::array<NodeId, 4>>& out);

enum class HexSplit { kFive, kSix };

// Tets of an (ni-1) x (nj-1) x (nk-1) grid of hexes; node_of(i, j, k) gives the node id of grid
// point (i, j, k). keep_hex(i, j, k), when set, drops the hexes it rejects (whole hexes, so the
// remaining ones still conform).
std::vector<std::array<NodeId, 4>> splitStructuredGrid(int ni, int nj, int nk, HexSplit split,
                                                       const std::function<NodeId(int, int, int)>& node_of,
                                                       const std::function<bool(int, int, int)>& keep_hex = {});

}  // namespace pvr
