// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Ray traversal through a tetrahedral mesh, Koyamada style (orthographic or perspective camera):
//
//  1. ProjectedMesh: every node once in the camera frame, (u, v) on the view plane, t along the
//     rays, and its scalar s. All later tests use these doubles, so a shared edge or face is
//     decided identically by every cell that has it. For a perspective camera the node holds
//     t = -D/z and s·D/z instead (both affine in (u, v)), and perspectiveSegment converts each
//     segment back to distance from the eye and scalar.
//  2. EntryTable: the front-facing boundary faces are scan-converted; each pixel whose ray
//     centre falls inside one gets an EntryHit (cell, face, t). A non-convex mesh can give a pixel
//     several hits, kept sorted by t: the ray leaves and re-enters and every entry starts a walk.
//     One slot per pixel holds a single hit (all a convex boundary ever gives, and most pixels of
//     a non-convex one); the few pixels with several point into a side list.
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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "renderer/camera.h"
#include "renderer/fma.h"
#include "renderer/predicates.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

struct Segment {
  CellId cell = kNoCell;
  double t_in = 0.0, t_out = 0.0;
  double s_in = 0.0, s_out = 0.0;
};

struct ProjectedNode {
  double u, v, t, s;
};

// WalkCell (tet_mesh.h) is what the walk reads of a cell; the mesh keeps the table.

// Cells whose node order disagrees with their neighbours' (each shared face must be listed in
// opposite directions by its two cells), which the walk then reads the other way round; decided
// as renderer/orientation.h explains. Empty when no cell needs it.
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
  const WalkCell* cells() const { return _mesh->walkCells().data(); }

 private:
  const TetMesh* _mesh;
  const Camera* _camera;
  std::vector<ProjectedNode> _nodes;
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

// The hits of one pixel in depth order: a view into the general table, or the one hit of the
// dense table held by value.
class EntryHits {
 public:
  EntryHits() = default;
  explicit EntryHits(const EntryHit& one) : _one(one), _n(1) {}
  EntryHits(const EntryHit* first, size_t n) : _first(first), _n(n) {}
  const EntryHit* begin() const { return _first ? _first : &_one; }
  const EntryHit* end() const { return begin() + _n; }
  bool empty() const { return _n == 0; }
  size_t size() const { return _n; }

 private:
  EntryHit _one{};
  const EntryHit* _first = nullptr;
  size_t _n = 0;
};

class EntryTable {
 public:
  // mask: width * height bytes of the camera's image, non-zero for the pixels to render. Convex or
  // not, one slot per pixel, and a side list for the pixels with several entries.
  void build(const ProjectedMesh& projected, std::span<const std::uint8_t> mask);
  // A pixel with one hit keeps cell * 4 + face only (a quarter of the memory of a full hit, which
  // a frame pays for in page faults); its hit has t = 0, as CellWalker recomputes t and s at the
  // entry anyway. A pixel with several holds -3 - i, i its list in the side table, in depth order.
  EntryHits at(std::int64_t pixel) const {
    const std::int32_t packed = _packed[pixel];
    if (packed >= 0) [[likely]]
      return EntryHits(EntryHit{packed >> 2, static_cast<FaceId>(packed & 3), 0.0});
    if (packed == kNoHit) return EntryHits();
    const std::int64_t list = kFirstList - packed;
    return {_hits.data() + _offsets[list], static_cast<size_t>(_offsets[list + 1] - _offsets[list])};
  }
  std::int64_t hits() const { return _count; }
  std::int64_t pixelsWithSeveral() const { return static_cast<std::int64_t>(_offsets.size()) - 1; }

 private:
  static constexpr std::int32_t kNoHit = -1;
  static constexpr std::int32_t kCollecting = -2;  // marks a pixel while building
  static constexpr std::int32_t kFirstList = -3;
  std::int64_t _count = 0;
  std::vector<std::int32_t> _packed;   // per pixel: cell * 4 + face, -1 for none, kFirstList - i for list i
  std::vector<EntryHit> _hits;         // the lists of the pixels with several hits, each by depth
  std::vector<std::int64_t> _offsets;  // list i is [_offsets[i], _offsets[i + 1])
};

// t at the ray through q where it crosses the given boundary face (as the entry scan computes it).
double entryDepth(const ProjectedMesh& projected, ScreenPoint q, const EntryHit& entry);

class CellWalker {
 public:
  CellWalker() = default;  // an ended walk; assign a real one
  CellWalker(const ProjectedMesh& projected, ScreenPoint q, const EntryHit& entry, std::int64_t max_steps);

  // The next cell's segment; false once the ray has left the mesh or is lost.
  bool next(Segment& segment);
  bool lost() const { return _lost; }
  // A cell's exit came before its entry, by more than rounding (a ray through an edge can come
  // out a few ulps early): the ray went back through a fold of the mesh.
  bool backward() const { return _back > 1e-9 * std::fabs(_t); }
  // How far the walk got: the t where it left its last cell (walk units).
  double depth() const { return _t; }
  std::int64_t steps() const { return _steps; }
  // After the walk ended normally: the boundary face the ray left through.
  CellFace exitFace() const { return _exit; }

 private:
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
  double _back = 0.0;  // the most a cell's exit came before its entry
  CellFace _exit;
};

// A segment of a perspective walk in true units: t as distance from the eye along the ray through
// q (length_scale = camera.rayLengthScale(q) · eye distance), s as the scalar.
inline void perspectiveSegment(Segment& segment, double length_scale) {
  const double in = -1.0 / segment.t_in, out = -1.0 / segment.t_out;
  segment.s_in *= in;
  segment.s_out *= out;
  segment.t_in = length_scale * in;
  segment.t_out = length_scale * out;
}

// ---- the walk's inner step, inline so that the render loop keeps the walker in registers ----

namespace detail {

// For a cell entered through face `apex` (opposite node `apex`), each other face f contains the
// apex; listed counter-clockwise from outside it reads (..., prev, apex, next, ...).
struct SideNodes {
  int prev, next;
};
constexpr std::array<std::array<SideNodes, 4>, 4> makeSideTable() {
  std::array<std::array<SideNodes, 4>, 4> table{};
  for (int apex = 0; apex < 4; ++apex) {
    for (int f = 0; f < 4; ++f) {
      if (f == apex) continue;
      const auto& fn = kFaceNodes[f];
      const int p = fn[0] == apex ? 0 : (fn[1] == apex ? 1 : 2);
      table[apex][f] = {fn[(p + 2) % 3], fn[(p + 1) % 3]};
    }
  }
  return table;
}
inline constexpr auto kSide = makeSideTable();

// The exit face from the signs of the three edges apex -> j, as a table instead of a loop of
// data-dependent branches (which mispredicted about once a step): indexed by the apex, the mask of
// nodes j with a positive sign and the mask with a negative one; -1 when no face qualifies. For a
// cell read clockwise (inverted), swap the two masks: prev and next trade places, which is the
// same as negating every sign.
constexpr std::array<std::array<std::array<std::int8_t, 16>, 16>, 4> makeExitTable() {
  std::array<std::array<std::array<std::int8_t, 16>, 16>, 4> table{};
  for (int apex = 0; apex < 4; ++apex) {
    for (int pos = 0; pos < 16; ++pos) {
      for (int neg = 0; neg < 16; ++neg) {
        std::int8_t exit = -1;
        for (int f = 0; f < 4 && exit < 0; ++f) {
          if (f == apex) continue;
          const SideNodes side = kSide[apex][f];
          if ((neg >> side.next & 1) && (pos >> side.prev & 1)) exit = static_cast<std::int8_t>(f);
        }
        table[apex][pos][neg] = exit;
      }
    }
  }
  return table;
}
inline constexpr auto kExitFace = makeExitTable();

// t and s at q inside a projected face from three non-negative barycentric weights.
inline void interpolate(const ProjectedNode& a, const ProjectedNode& b, const ProjectedNode& c, double wa, double wb,
                        double wc, double* t, double* s) {
  wa = std::max(wa, 0.0);
  wb = std::max(wb, 0.0);
  wc = std::max(wc, 0.0);
  const double sum = wa + wb + wc;
  if (sum > 0.0) {
    const double inv = 1.0 / sum;
    *t = mulAdd(wc, c.t, mulAdd(wb, b.t, wa * a.t)) * inv;
    *s = mulAdd(wc, c.s, mulAdd(wb, b.s, wa * a.s)) * inv;
  } else {  // q on a face of (numerically) zero projected area
    *t = (a.t + b.t + c.t) / 3.0;
    *s = (a.s + b.s + c.s) / 3.0;
  }
}

}  // namespace detail

// Forced inline: the walk's loop is this and the integrator's step, and with a larger integrator
// (exact, adaptive) the compiler otherwise calls it, and the walker's state leaves the registers.
[[gnu::always_inline]] inline bool CellWalker::next(Segment& segment) {
  if (_done) return false;
  if (_steps >= _max_steps) {
    _lost = _done = true;
    return false;
  }
  ++_steps;
  // Step 1: the three edges from the node opposite the entry face; the entry face's own edges
  // are known to hold the ray, so these three signs alone pick the exit face.
  const WalkCell& cell = _cells[_cell];
  const auto& cn = cell.nodes;
  const int apex = _face;
  const ProjectedNode& A = _nodes[cn[apex]];
  double value[4] = {0, 0, 0, 0};
  unsigned pos = 0, neg = 0;
  for (int j = 0; j < 4; ++j) {
    if (j == apex) continue;
    const ProjectedNode& P = _nodes[cn[j]];
    const int sign = orient2dSign(A.u, A.v, P.u, P.v, _qu, _qv, &value[j]);
    pos |= static_cast<unsigned>(sign > 0) << j;
    neg |= static_cast<unsigned>(sign < 0) << j;
  }
  // Step 2: the exit face is clockwise on screen: orient(prev, apex) < 0 and orient(apex, next) < 0.
  // A cell marked inverted lists its faces clockwise: swap prev and next.
  const bool flip = _inverted && _inverted[_cell];
  if (flip) std::swap(pos, neg);
  const int exit = detail::kExitFace[apex][pos][neg];
  if (exit < 0) {  // impossible for a conforming mesh with exact signs; counted by the caller
    _lost = _done = true;
    return false;
  }
  detail::SideNodes side = detail::kSide[apex][exit];
  if (flip) std::swap(side.prev, side.next);
  // Step 3: t and s where the ray leaves, from the exit face's barycentric weights.
  const ProjectedNode& P = _nodes[cn[side.prev]];
  const ProjectedNode& N = _nodes[cn[side.next]];
  double t_out, s_out;
  detail::interpolate(P, A, N, -value[side.next], -orient2dValue(N.u, N.v, P.u, P.v, _qu, _qv), value[side.prev], &t_out,
              &s_out);
  _back = std::max(_back, _t - t_out);
  t_out = std::max(t_out, _t);
  segment = {_cell, _t, t_out, _s, s_out};
  // Step 4: cross the exit face.
  const std::int32_t link = cell.links[exit];
  _t = t_out;
  _s = s_out;
  if (link < 0) {  // the boundary, or a fold face
    _exit = {_cell, static_cast<FaceId>(exit)};
    _done = true;
  } else {
    _face = link & 3;
    _cell = link >> 2;
  }
  return true;
}

// Every cell the ray crosses with positive length, by clipping against each cell (slow; tests).
std::vector<Segment> bruteForceSegments(const TetMesh& mesh, const Ray& ray);

}  // namespace pvr
