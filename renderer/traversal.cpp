// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Projection, entry-face scan conversion, the cell walk, the convexity test and the brute-force twin.
//
// Sign conventions: a face's nodes are listed counter-clockwise seen from outside its cell
// (kFaceNodes), and (right, up, direction) is a left-handed screen frame looking along the rays,
// so a face the ray enters through is counter-clockwise on screen (all orient2d > 0 for a ray
// inside it) and a face it leaves through is clockwise (all < 0).
#include "renderer/traversal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "renderer/orientation.h"
#include "renderer/predicates.h"

namespace pvr {
namespace {

using detail::interpolate;
using detail::kSide;
using detail::SideNodes;

// t and s where the ray through q crosses the entry face (read backwards for an inverted cell),
// from the face's barycentric weights: what the entry scan sorts by and where a walk starts.
void atEntry(const ProjectedMesh& pm, ScreenPoint q, const EntryHit& entry, double* t, double* s) {
  const auto fn = pm.mesh().faceNodes(entry.cell, entry.face);
  const std::uint8_t* inverted = pm.inverted();
  const bool flip = inverted && inverted[entry.cell];
  const ProjectedNode& a = pm.node(fn[0]);
  const ProjectedNode& b = pm.node(fn[flip ? 2 : 1]);
  const ProjectedNode& c = pm.node(fn[flip ? 1 : 2]);
  interpolate(a, b, c, orient2dValue(b.u, b.v, c.u, c.v, q.u, q.v), orient2dValue(c.u, c.v, a.u, a.v, q.u, q.v),
              orient2dValue(a.u, a.v, b.u, b.v, q.u, q.v), t, s);
}

int clampPixel(double x, int n) { return x < 0.0 ? 0 : (x > n - 1 ? n - 1 : static_cast<int>(x)); }

constexpr double kCentreSlack = 1e-6;  // pixels

// Row-by-row candidates for faces whose box is at least this many pixels wide.
constexpr int kRowScanWidth = 4;

struct PixelCorner {
  double x, y;
};

// Narrows [*x0, *x1] to the pixels of row centre line py that can lie in triangle (a, b, c): the
// span between its edges' crossings of the line, each widened by a bound on its rounding. An edge
// less than kFlatEdge pixels high counts with its whole width (its crossing is ill-conditioned).
// Elsewhere the crossing p.x + (py - p.y) / (q.y - p.y) * (q.x - p.x) is off by at most some
// 2.2e-16 * m * (1 + |dx / dy|) pixels, m the largest magnitude involved (a vertex far off the
// screen makes it large); the widening is eight times that plus 1e-4 pixel. If no edge reaches the
// line (rounding at the box's edge rows) the range stays the box's.
void rowCandidates(const PixelCorner& a, const PixelCorner& b, const PixelCorner& c, double py, int* x0, int* x1) {
  constexpr double kFlatEdge = 1e-2, kRowSlack = 1e-6, kSpanSlack = 1e-4, kRoundingBound = 8 * 2.2e-16;
  double left = INFINITY, right = -INFINITY;
  auto cross = [&](const PixelCorner& p, const PixelCorner& q) {
    const double lo = std::min(p.y, q.y), hi = std::max(p.y, q.y);
    if (py < lo - kRowSlack || py > hi + kRowSlack) return;
    const double xmin = std::min(p.x, q.x), xmax = std::max(p.x, q.x);
    double from = xmin, to = xmax;
    if (hi - lo >= kFlatEdge) {
      const double dx = q.x - p.x, dy = q.y - p.y;
      const double x = p.x + (py - p.y) / dy * dx;
      const double m = std::max({std::abs(p.x), std::abs(q.x), std::abs(p.y), std::abs(q.y), std::abs(py)});
      const double pad = kSpanSlack + kRoundingBound * m * (1.0 + std::abs(dx / dy));
      from = std::clamp(x - pad, xmin, xmax);
      to = std::clamp(x + pad, xmin, xmax);
    }
    left = std::min(left, from);
    right = std::max(right, to);
  };
  cross(a, b);
  cross(b, c);
  cross(c, a);
  if (!(left <= right)) return;
  const double first = std::ceil(left - 0.5), last = std::floor(right - 0.5);
  if (first > *x0) *x0 = first > *x1 ? *x1 + 1 : static_cast<int>(first);
  if (last < *x1) *x1 = last < *x0 ? *x0 - 1 : static_cast<int>(last);
}

// Calls emit(pixel, hit) for every (pixel in mask, front-facing boundary face) pair whose ray
// passes inside the face, until emit returns false.
template <class Emit>
void scanBoundaryFaces(const ProjectedMesh& pm, std::span<const std::uint8_t> mask, Emit&& emit) {
  const TetMesh& mesh = pm.mesh();
  const Camera& cam = pm.camera();
  const int width = cam.width(), height = cam.height();
  const std::uint8_t* inverted = pm.inverted();
  for (const CellFace& bf : mesh.boundaryFaces()) {
    const auto fn = mesh.faceNodes(bf.cell, bf.face);
    const bool flip = inverted && inverted[bf.cell];  // clockwise listing: read it backwards
    const ProjectedNode& a = pm.node(fn[0]);
    const ProjectedNode& b = pm.node(fn[flip ? 2 : 1]);
    const ProjectedNode& c = pm.node(fn[flip ? 1 : 2]);
    double area;
    if (orient2dSign(a.u, a.v, b.u, b.v, c.u, c.v, &area) <= 0) continue;  // back-facing or edge-on
    // The corners in pixel coordinates (pixelX and pixelY are monotone, so their extremes are
    // those of u and v converted).
    const PixelCorner pa{cam.pixelX(a.u), cam.pixelY(a.v)}, pb{cam.pixelX(b.u), cam.pixelY(b.v)},
        pc{cam.pixelX(c.u), cam.pixelY(c.v)};
    // The pixels whose centres (x + 0.5, y + 0.5) can lie in the face's box. The predicates, not
    // this box, decide; kCentreSlack (pixels) only covers the rounding of pixelX against
    // pixelCenter, some 1e-13 pixels, so the box holds every centre inside the face. (A slack of
    // one pixel each way, as this once had, tested 2 rows and columns more than needed around
    // every face: most boundary faces cover a few pixels.)
    const double fx0 = std::ceil(std::min({pa.x, pb.x, pc.x}) - 0.5 - kCentreSlack);
    const double fx1 = std::floor(std::max({pa.x, pb.x, pc.x}) - 0.5 + kCentreSlack);
    const double fy0 = std::ceil(std::min({pa.y, pb.y, pc.y}) - 0.5 - kCentreSlack);
    const double fy1 = std::floor(std::max({pa.y, pb.y, pc.y}) - 0.5 + kCentreSlack);
    if (fx0 > fx1 || fy0 > fy1) continue;  // no pixel centre in the box
    if (fx1 < 0.0 || fy1 < 0.0 || fx0 > width - 1 || fy0 > height - 1) continue;
    const int x0 = clampPixel(fx0, width), x1 = clampPixel(fx1, width);
    const int y0 = clampPixel(fy0, height), y1 = clampPixel(fy1, height);
    // A wide face is scanned row by row between its edges' crossings of the row's centre line,
    // which skips the box's corners outside it (half the box, for a triangle). The crossings are
    // only candidates, padded for rounding; the predicates still decide every pixel.
    const bool by_rows = x1 - x0 >= kRowScanWidth;
    for (int y = y0; y <= y1; ++y) {
      int row_x0 = x0, row_x1 = x1;
      if (by_rows) rowCandidates(pa, pb, pc, y + 0.5, &row_x0, &row_x1);
      for (int x = row_x0; x <= row_x1; ++x) {
        const std::int64_t pixel = static_cast<std::int64_t>(y) * width + x;
        if (!mask[pixel]) continue;
        const ScreenPoint q = cam.pixelCenter(x, y);
        double wa, wb, wc;
        if (orient2dSign(b.u, b.v, c.u, c.v, q.u, q.v, &wa) <= 0) continue;
        if (orient2dSign(c.u, c.v, a.u, a.v, q.u, q.v, &wb) <= 0) continue;
        if (orient2dSign(a.u, a.v, b.u, b.v, q.u, q.v, &wc) <= 0) continue;
        double t, s;
        interpolate(a, b, c, wa, wb, wc, &t, &s);
        if (!emit(pixel, EntryHit{bf.cell, static_cast<FaceId>(bf.face), t})) return;
      }
    }
  }
}

}  // namespace

// ---- projection ----------------------------------------------------------------------------

std::vector<std::uint8_t> invertedCells(const TetMesh& mesh) {
  OrientationRounds rounds(mesh);
  while (!rounds.round().empty()) {
  }
  return rounds.finish();
}

ProjectedMesh::ProjectedMesh(const TetMesh& mesh, const Camera& camera, std::vector<std::uint8_t> inverted)
    : _mesh(&mesh), _camera(&camera), _inverted(std::move(inverted)) {
  if (mesh.walkCells().size() != static_cast<size_t>(mesh.numCells()))
    throw std::invalid_argument("ProjectedMesh: the mesh has no face adjacency");
  _nodes.resize(mesh.numNodes());
  if (!camera.perspective()) {
    for (NodeId n = 0; n < mesh.numNodes(); ++n) {
      const Vec3& p = mesh.position(n);
      const ScreenPoint q = camera.project(p);
      _nodes[n] = {q.u, q.v, camera.depth(p), mesh.value(n)};
    }
    return;
  }
  // Perspective: t = -D/z and s·D/z are affine on the screen (D = eye distance), so the walk's
  // barycentric interpolation stays exact; perspectiveSegment() turns them back into distance and
  // scalar. -D/z grows with depth, like t, so the walk's ordering and clamps hold as they are.
  const double d = camera.eyeDistance();
  for (NodeId n = 0; n < mesh.numNodes(); ++n) {
    const Vec3& p = mesh.position(n);
    const double z = camera.depth(p);
    if (!(z > 1e-12 * d))
      throw std::invalid_argument("perspective camera: node " + std::to_string(n) +
                                  " lies at or behind the eye; move the eye out of the mesh");
    const ScreenPoint q = camera.project(p);
    _nodes[n] = {q.u, q.v, -d / z, mesh.value(n) * d / z};
  }
}

// ---- convexity -----------------------------------------------------------------------------

bool boundaryIsConvex(const TetMesh& mesh) {
  const auto faces = mesh.boundaryFaces();
  if (faces.empty()) return false;
  struct EdgeUse {
    std::uint64_t key;
    std::int64_t face;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(faces.size() * 3);
  for (size_t i = 0; i < faces.size(); ++i) {
    const auto v = mesh.faceNodes(faces[i].cell, faces[i].face);
    for (int e = 0; e < 3; ++e) {
      const auto lo = static_cast<std::uint64_t>(std::min(v[e], v[(e + 1) % 3]));
      const auto hi = static_cast<std::uint64_t>(std::max(v[e], v[(e + 1) % 3]));
      uses.push_back({lo << 32 | hi, static_cast<std::int64_t>(i)});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& a, const EdgeUse& b) { return a.key < b.key; });

  std::vector<std::int64_t> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::int64_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const double tolerance = 1e-9 * mesh.bounds().diagonal();
  // d lies outside (in front of) the plane of face f by more than the tolerance.
  auto reflex = [&](std::int64_t f, NodeId d) {
    const auto v = mesh.faceNodes(faces[f].cell, faces[f].face);
    const Vec3& a = mesh.position(v[0]);
    const Vec3 n = cross(mesh.position(v[1]) - a, mesh.position(v[2]) - a);
    const double len = length(n);
    return len > 0.0 && dot(n, mesh.position(d) - a) > tolerance * len;
  };
  auto opposite = [&](std::int64_t f, std::uint64_t key) {
    const auto v = mesh.faceNodes(faces[f].cell, faces[f].face);
    for (NodeId n : v) {
      if (static_cast<std::uint64_t>(n) != (key >> 32) && static_cast<std::uint64_t>(n) != (key & 0xffffffffu))
        return n;
    }
    return kNoNode;
  };
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i != 2) return false;  // open or non-manifold boundary
    const std::int64_t f = uses[i].face, g = uses[i + 1].face;
    if (reflex(f, opposite(g, uses[i].key)) || reflex(g, opposite(f, uses[i].key))) return false;
    parent[root(f)] = root(g);
    i = j;
  }
  const std::int64_t first = root(0);
  for (size_t i = 1; i < faces.size(); ++i) {
    if (root(static_cast<std::int64_t>(i)) != first) return false;  // several pieces: rays may hop between them
  }
  return true;
}

// ---- entry faces ---------------------------------------------------------------------------

void EntryTable::build(const ProjectedMesh& pm, std::span<const std::uint8_t> mask) {
  const std::int64_t pixels = static_cast<std::int64_t>(pm.camera().width()) * pm.camera().height();
  // One scan into one slot per pixel. Many non-convex meshes (Blunt Fin, or the Combustion chamber
  // within boundaryIsConvex's tolerance) give only a few pixels two or more entries in a view;
  // those pixels move their hits to a side list, sorted by depth afterwards, and the slot points
  // there. (A second full scan into a general table, as this once did, cost a tenth of a frame.)
  _packed.assign(pixels, kNoHit);
  _count = 0;
  std::vector<std::pair<std::int64_t, EntryHit>> multi;
  const Camera& cam = pm.camera();
  scanBoundaryFaces(pm, mask, [&](std::int64_t pixel, const EntryHit& hit) {
    ++_count;
    std::int32_t& slot = _packed[pixel];
    if (slot == kNoHit) {
      slot = hit.cell * 4 + hit.face;
    } else {
      if (slot >= 0) {
        // The first hit kept no depth: recompute it exactly as the scan did.
        EntryHit first{slot >> 2, static_cast<FaceId>(slot & 3), 0.0};
        const ScreenPoint q = cam.pixelCenter(static_cast<int>(pixel % cam.width()), static_cast<int>(pixel / cam.width()));
        first.t = entryDepth(pm, q, first);
        multi.emplace_back(pixel, first);
        slot = kCollecting;
      }
      multi.emplace_back(pixel, hit);
    }
    return true;
  });
  // By pixel, then front to back (ties by cell and face, so the order never depends on the sort).
  std::sort(multi.begin(), multi.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    if (a.second.t != b.second.t) return a.second.t < b.second.t;
    return a.second.cell != b.second.cell ? a.second.cell < b.second.cell : a.second.face < b.second.face;
  });
  _hits.clear();
  _offsets.assign(1, 0);
  for (size_t i = 0; i < multi.size(); ++i) {
    if (i == 0 || multi[i].first != multi[i - 1].first) {  // a new pixel: its list starts here
      if (i > 0) _offsets.push_back(static_cast<std::int64_t>(_hits.size()));
      _packed[multi[i].first] = kFirstList - static_cast<std::int32_t>(_offsets.size() - 1);
    }
    _hits.push_back(multi[i].second);
  }
  if (!multi.empty()) _offsets.push_back(static_cast<std::int64_t>(_hits.size()));
}

double entryDepth(const ProjectedMesh& pm, ScreenPoint q, const EntryHit& entry) {
  double t, s;
  atEntry(pm, q, entry, &t, &s);
  return t;
}

// ---- the walk ------------------------------------------------------------------------------

CellWalker::CellWalker(const ProjectedMesh& pm, ScreenPoint q, const EntryHit& entry, std::int64_t max_steps)
    : _nodes(pm.nodes().data()),
      _cells(pm.cells()),
      _inverted(pm.inverted()),
      _qu(q.u),
      _qv(q.v),
      _cell(entry.cell),
      _face(entry.face),
      _max_steps(max_steps),
      _done(false) {
  atEntry(pm, q, entry, &_t, &_s);
}

// ---- slow twin -----------------------------------------------------------------------------

std::vector<Segment> bruteForceSegments(const TetMesh& mesh, const Ray& ray) {
  std::vector<Segment> out;
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    double t0 = -INFINITY, t1 = INFINITY;
    for (int f = 0; f < 4 && t0 < t1; ++f) {
      const auto v = mesh.faceNodes(c, f);
      const Vec3& a = mesh.position(v[0]);
      const Vec3 n = cross(mesh.position(v[1]) - a, mesh.position(v[2]) - a);
      const double num = -dot(n, ray.origin - a), den = dot(n, ray.direction);
      if (den > 0.0) {
        t1 = std::min(t1, num / den);
      } else if (den < 0.0) {
        t0 = std::max(t0, num / den);
      } else if (num < 0.0) {
        t1 = -INFINITY;
      }
    }
    if (!(t0 < t1)) continue;
    // Scalar by barycentric coordinates (signed sub-volumes).
    const auto& n = mesh.cellNodes(c);
    const Vec3 p[4] = {mesh.position(n[0]), mesh.position(n[1]), mesh.position(n[2]), mesh.position(n[3])};
    const double volume = orient3d(p[0], p[1], p[2], p[3]);
    auto scalarAt = [&](double t) {
      const Vec3 x = ray.origin + t * ray.direction;
      const double l1 = orient3d(p[0], x, p[2], p[3]) / volume, l2 = orient3d(p[0], p[1], x, p[3]) / volume,
                   l3 = orient3d(p[0], p[1], p[2], x) / volume;
      return (1.0 - l1 - l2 - l3) * mesh.value(n[0]) + l1 * mesh.value(n[1]) + l2 * mesh.value(n[2]) +
             l3 * mesh.value(n[3]);
    };
    out.push_back({c, t0, t1, scalarAt(t0), scalarAt(t1)});
  }
  std::sort(out.begin(), out.end(), [](const Segment& a, const Segment& b) { return a.t_in < b.t_in; });
  return out;
}

}  // namespace pvr
