// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Ray traversal through a tetrahedral mesh, Koyamada style, for the orthographic camera:
//
//  1. ProjectedMesh: every node once in the camera frame, (u, v) on the view plane, t along the
//     rays, and its scalar s. All later tests use these doubles, so a shared edge or face is
//     decided identically by every cell that has it.
//  2. EntryTable: the front-facing boundary faces are scan-converted; each pixel whose ray
//     centre falls inside one gets an EntryHit (cell, face, t). A non-convex mesh can give a pixel
//     several hits, kept sorted by t: the ray leaves and re-enters and every entry starts a walk.
//     When the boundary is convex (boundaryIsConvex, decided once per mesh) a pixel has at most one
//     hit and a dense one-slot-per-pixel table is used.
//  3. CellWalker, the iterator the integrator consumes: from the entry face it yields one Segment
//     (cell, t_in, t_out, s_in, s_out) per cell, crossing to neighbor(c, f) through
//     neighborFace(c, f). Each cell costs one exit-face test: the entry face is known, only the
//     three edges from the opposite node to the entry face's nodes are new, and their signs pick
//     the exit face (see predicates.h for why this never leaks or loops). t and s at the exit come
//     from the barycentric weights of the exit face, so the exit of one cell is bit for bit the entry
//     of the next. Zero-volume cells are crossed like any other, with t_out == t_in.
//     A step bound (the cell count) guards against inconsistent meshes; a walk that hits it, or
//     finds no exit face, is lost.
//
// bruteForceSegments is the slow twin: it clips the ray against every cell's four planes.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "renderer/camera.h"
#include "renderer/tet_mesh.h"

namespace pvr {

struct Segment {
  CellId cell = kNoCell;
  double t_in = 0.0, t_out = 0.0;
  double s_in = 0.0, s_out = 0.0;
};

struct ProjectedNode {
  double u, v, t, s;
};

// What the walk reads of a cell, in one 32-byte record (half a cache line) instead of three
// arrays: its nodes and, per face, the neighbour and the face's index in it packed as
// neighbour * 4 + face (kNoLink on the boundary).
struct WalkCell {
  static constexpr std::int32_t kNoLink = -1;
  std::array<NodeId, 4> nodes;
  std::array<std::int32_t, 4> links;
};
static_assert(sizeof(WalkCell) == 32);

// Cells whose node order disagrees with their neighbours' (each shared face must be listed in
// opposite directions by its two cells). TetMesh orients cells by the sign of their volume, which
// says nothing for a flat cell (det = 0) and may be wrong for a nearly flat one (det rounded to
// the wrong sign); such a cell is marked when most of its interior faces disagree, and the walk
// then reads its faces the other way round. Empty when no cell needs it.
std::vector<std::uint8_t> invertedCells(const TetMesh& mesh);

class ProjectedMesh {
 public:
  // inverted: invertedCells(mesh), or empty.
  ProjectedMesh(const TetMesh& mesh, const Camera& camera, std::vector<std::uint8_t> inverted = {});
  const TetMesh& mesh() const { return *_mesh; }
  const Camera& camera() const { return *_camera; }
  const ProjectedNode& node(NodeId n) const { return _nodes[n]; }
  std::span<const ProjectedNode> nodes() const { return _nodes; }
  const std::uint8_t* inverted() const { return _inverted.empty() ? nullptr : _inverted.data(); }
  const WalkCell* cells() const { return _cells.data(); }

 private:
  const TetMesh* _mesh;
  const Camera* _camera;
  std::vector<ProjectedNode> _nodes;
  std::vector<WalkCell> _cells;
  std::vector<std::uint8_t> _inverted;
};

// Closed, connected boundary surface with no reflex edge (adjacent boundary faces never fold
// outwards by more than 1e-9 of the bounding-box diagonal): then no ray enters twice.
bool boundaryIsConvex(const TetMesh& mesh);

struct EntryHit {
  CellId cell = kNoCell;
  FaceId face = kNoFace;
  double t = 0.0;
};

class EntryTable {
 public:
  // mask: width * height bytes of the camera's image, non-zero for the pixels to render.
  void build(const ProjectedMesh& projected, std::span<const std::uint8_t> mask, bool convex);
  std::span<const EntryHit> at(std::int64_t pixel) const {
    if (_dense)
      return _hits[pixel].cell == kNoCell ? std::span<const EntryHit>() : std::span<const EntryHit>(&_hits[pixel], 1);
    return {_hits.data() + _offsets[pixel], _hits.data() + _offsets[pixel + 1]};
  }
  bool dense() const { return _dense; }
  std::int64_t hits() const { return _count; }

 private:
  bool _dense = false;
  std::int64_t _count = 0;
  std::vector<EntryHit> _hits;
  std::vector<std::int64_t> _offsets;  // general table: hits of pixel p are [_offsets[p], _offsets[p+1])
};

class CellWalker {
 public:
  CellWalker() = default;  // an ended walk; assign a real one
  CellWalker(const ProjectedMesh& projected, ScreenPoint q, const EntryHit& entry, std::int64_t max_steps);

  // The next cell's segment; false once the ray has left the mesh or is lost.
  bool next(Segment& segment);
  bool lost() const { return _lost; }
  std::int64_t steps() const { return _steps; }
  // After the walk ended normally: the boundary face the ray left through.
  CellFace exitFace() const { return _exit; }

 private:
  const TetMesh* _mesh = nullptr;
  const ProjectedNode* _nodes = nullptr;
  const WalkCell* _cells = nullptr;
  const std::uint8_t* _inverted = nullptr;
  double _qu = 0.0, _qv = 0.0;
  CellId _cell = kNoCell;
  int _face = 0;  // entry face of _cell
  double _t = 0.0, _s = 0.0;
  std::int64_t _steps = 0;
  std::int64_t _max_steps = 0;
  bool _done = true;
  bool _lost = false;
  CellFace _exit;
};

// Every cell the ray crosses with positive length, by clipping against each cell (slow; tests).
std::vector<Segment> bruteForceSegments(const TetMesh& mesh, const Ray& ray);

}  // namespace pvr
