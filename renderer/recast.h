// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The fallback for rays the cell walk loses. The walk crosses from cell to cell through shared
// faces and trusts that neighbours agree on which side of a face is inside; in a mesh that folds
// over itself (the crushed can of can.vtu: warped hexahedra whose split leaves some tets inside
// out, walls pressed through each other) they do not, and a walk finds no exit face and stops
// with part of its ray unseen. Such a pixel is recast cell by cell: every cell whose projection
// holds the pixel centre gives the segment between the two faces the ray crosses there (t and s
// interpolated on each face exactly as the walk does), and the segments are composited in depth
// order. Where the walk does not get lost this is the same set of segments; where the mesh
// overlaps itself, every layer is counted, as a cell-projection renderer would.
//
// The candidates come from a grid of screen bins over the projected cells, built the first time a
// frame needs it: a frame whose walks all succeed (every conforming mesh) pays nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "renderer/camera.h"
#include "renderer/traversal.h"

namespace pvr {

// Per pixel of the camera's image (width * height), non-zero where the ray crosses a fold face
// of the mesh (TetMesh::foldFaces): there the two cells of the face lie on the ray's same side,
// so the ray enters (or leaves) both at once and the walk, which only ever follows one cell,
// cannot be right. Empty when the mesh does not fold.
std::vector<std::uint8_t> foldPixels(const ProjectedMesh& projected);

// Depth order for a recast ray: by t_in, except that segments entered at one point (t_in within
// 1e-9 of the ray's depth scale, as the two cells of a fold face are) go by t_out, s_in, s_out and
// only then cell id. Ordering such ties by t_in alone would let the last bit of a pixel
// centre's rounding decide which of two overlapping cells comes first; cell ids last, so that a
// cut-out volume holding the same cells under other ids rarely (only for cells that coincide)
// depends on them.
void sortDepthOrder(std::vector<Segment>& segments);

class RecastGrid {
 public:
  explicit RecastGrid(const ProjectedMesh& projected);

  // The segments of positive length of the ray through q (the centre of pixel (x, y)) in depth
  // order (sortDepthOrder). Perspective segments are still in the walk's projected units
  // (perspectiveSegment converts them).
  void segments(ScreenPoint q, int x, int y, std::vector<Segment>& out) const;
  // For a cut-out volume (RenderOptions::cut_faces): appends every cut face the ray through q
  // passes strictly inside, i.e. a cell across it that the recast ray needed and the volume lacks.
  void cutCrossings(ScreenPoint q, int x, int y, const std::uint8_t* cut_faces, std::vector<CellFace>& out) const;

 private:
  static constexpr int kBin = 8;  // pixels per bin side
  const ProjectedMesh* _projected;
  int _bins_x = 0, _bins_y = 0;
  std::vector<std::int64_t> _offsets;  // bin b's cells are _cells[_offsets[b], _offsets[b + 1])
  std::vector<CellId> _cells;
};

}  // namespace pvr
