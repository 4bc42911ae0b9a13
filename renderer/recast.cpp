// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/recast.h"

#include <algorithm>
#include <cmath>

#include "renderer/predicates.h"

namespace pvr {
namespace {

// The pixels whose centres a cell's projection can hold: [x0, x1] x [y0, y1], padded by one
// pixel against rounding; empty (x0 > x1) when it misses the image.
struct PixelBox {
  int x0, x1, y0, y1;
};

PixelBox pixelBox(const ProjectedMesh& pm, const WalkCell& cell) {
  const Camera& camera = pm.camera();
  double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
  for (NodeId n : cell.nodes) {
    const ProjectedNode& p = pm.node(n);
    u0 = std::min(u0, p.u);
    u1 = std::max(u1, p.u);
    v0 = std::min(v0, p.v);
    v1 = std::max(v1, p.v);
  }
  // pixelY grows downwards: v1 gives the top row.
  const double fx0 = camera.pixelX(u0) - 1.5, fx1 = camera.pixelX(u1) + 0.5;
  const double fy0 = camera.pixelY(v1) - 1.5, fy1 = camera.pixelY(v0) + 0.5;
  if (!(fx1 >= 0.0 && fy1 >= 0.0 && fx0 < camera.width() && fy0 < camera.height())) return {1, 0, 1, 0};
  return {std::max(0, static_cast<int>(std::ceil(fx0))), std::min(camera.width() - 1, static_cast<int>(fx1)),
          std::max(0, static_cast<int>(std::ceil(fy0))), std::min(camera.height() - 1, static_cast<int>(fy1))};
}

// The barycentric weights of q in the projected triangle (a, b, c), unnormalised (their sum is
// twice its signed area), and whether q is inside (on an edge counts) or strictly inside.
struct Weights {
  double a, b, c;
  bool inside() const { return (a >= 0.0 && b >= 0.0 && c >= 0.0) || (a <= 0.0 && b <= 0.0 && c <= 0.0); }
  bool strictlyInside() const { return (a > 0.0 && b > 0.0 && c > 0.0) || (a < 0.0 && b < 0.0 && c < 0.0); }
};
Weights weightsAt(const ProjectedNode& a, const ProjectedNode& b, const ProjectedNode& c, ScreenPoint q) {
  return {orient2dValue(b.u, b.v, c.u, c.v, q.u, q.v), orient2dValue(c.u, c.v, a.u, a.v, q.u, q.v),
          orient2dValue(a.u, a.v, b.u, b.v, q.u, q.v)};
}

}  // namespace

std::vector<std::uint8_t> foldPixels(const ProjectedMesh& projected) {
  const TetMesh& mesh = projected.mesh();
  if (mesh.foldFaces().empty()) return {};
  const Camera& camera = projected.camera();
  std::vector<std::uint8_t> out(static_cast<size_t>(camera.width()) * camera.height(), 0);
  for (const CellFace& face : mesh.foldFaces()) {
    const auto nodes = mesh.faceNodes(face.cell, face.face);
    const ProjectedNode &a = projected.node(nodes[0]), &b = projected.node(nodes[1]), &c = projected.node(nodes[2]);
    const double x0 = std::min({camera.pixelX(a.u), camera.pixelX(b.u), camera.pixelX(c.u)}) - 1.5;
    const double x1 = std::max({camera.pixelX(a.u), camera.pixelX(b.u), camera.pixelX(c.u)}) + 0.5;
    const double y0 = std::min({camera.pixelY(a.v), camera.pixelY(b.v), camera.pixelY(c.v)}) - 1.5;
    const double y1 = std::max({camera.pixelY(a.v), camera.pixelY(b.v), camera.pixelY(c.v)}) + 0.5;
    if (!(x1 >= 0.0 && y1 >= 0.0 && x0 < camera.width() && y0 < camera.height())) continue;
    const int first_x = std::max(0, static_cast<int>(std::ceil(x0))), last_x = std::min(camera.width() - 1, static_cast<int>(x1));
    const int first_y = std::max(0, static_cast<int>(std::ceil(y0))), last_y = std::min(camera.height() - 1, static_cast<int>(y1));
    for (int y = first_y; y <= last_y; ++y)
      for (int x = first_x; x <= last_x; ++x) {
        if (weightsAt(a, b, c, camera.pixelCenter(x, y)).inside()) out[static_cast<size_t>(y) * camera.width() + x] = 1;
      }
  }
  return out;
}

RecastGrid::RecastGrid(const ProjectedMesh& projected) : _projected(&projected) {
  const Camera& camera = projected.camera();
  _bins_x = (camera.width() + kBin - 1) / kBin;
  _bins_y = (camera.height() + kBin - 1) / kBin;
  const WalkCell* cells = projected.cells();
  const CellId n = projected.mesh().numCells();
  // Two passes (count, fill) into one contiguous array of cells per bin.
  _offsets.assign(static_cast<size_t>(_bins_x) * _bins_y + 1, 0);
  std::vector<PixelBox> boxes(static_cast<size_t>(n));
  for (CellId c = 0; c < n; ++c) {
    const PixelBox b = boxes[c] = pixelBox(projected, cells[c]);
    if (b.x0 > b.x1 || b.y0 > b.y1) continue;
    for (int by = b.y0 / kBin; by <= b.y1 / kBin; ++by)
      for (int bx = b.x0 / kBin; bx <= b.x1 / kBin; ++bx) ++_offsets[static_cast<size_t>(by) * _bins_x + bx + 1];
  }
  for (size_t b = 1; b < _offsets.size(); ++b) _offsets[b] += _offsets[b - 1];
  _cells.resize(static_cast<size_t>(_offsets.back()));
  std::vector<std::int64_t> fill(_offsets.begin(), _offsets.end() - 1);
  for (CellId c = 0; c < n; ++c) {
    const PixelBox b = boxes[c];
    if (b.x0 > b.x1 || b.y0 > b.y1) continue;
    for (int by = b.y0 / kBin; by <= b.y1 / kBin; ++by)
      for (int bx = b.x0 / kBin; bx <= b.x1 / kBin; ++bx) _cells[fill[static_cast<size_t>(by) * _bins_x + bx]++] = c;
  }
}

void RecastGrid::segments(ScreenPoint q, int x, int y, std::vector<Segment>& out) const {
  out.clear();
  const size_t bin = static_cast<size_t>(y / kBin) * _bins_x + x / kBin;
  const WalkCell* cells = _projected->cells();
  for (std::int64_t i = _offsets[bin]; i < _offsets[bin + 1]; ++i) {
    const CellId c = _cells[i];
    const auto& cn = cells[c].nodes;
    // Each face whose projection holds q: t and s there by its barycentric weights. The line
    // meets a tet's boundary where it enters and where it leaves: the least and the greatest.
    Segment seg{c, INFINITY, -INFINITY, 0.0, 0.0};
    for (const auto& fn : kFaceNodes) {
      const ProjectedNode &a = _projected->node(cn[fn[0]]), &b = _projected->node(cn[fn[1]]),
                          &d = _projected->node(cn[fn[2]]);
      const Weights w = weightsAt(a, b, d, q);
      const double sum = w.a + w.b + w.c;
      if (!w.inside() || sum == 0.0) continue;  // outside, or a face seen edge-on
      const double t = (w.a * a.t + w.b * b.t + w.c * d.t) / sum, s = (w.a * a.s + w.b * b.s + w.c * d.s) / sum;
      if (t < seg.t_in) {
        seg.t_in = t;
        seg.s_in = s;
      }
      if (t > seg.t_out) {
        seg.t_out = t;
        seg.s_out = s;
      }
    }
    if (seg.t_out > seg.t_in) out.push_back(seg);
  }
  sortDepthOrder(out);
}

void RecastGrid::cutCrossings(ScreenPoint q, int x, int y, const std::uint8_t* cut_faces,
                              std::vector<CellFace>& out) const {
  const size_t bin = static_cast<size_t>(y / kBin) * _bins_x + x / kBin;
  const WalkCell* cells = _projected->cells();
  for (std::int64_t i = _offsets[bin]; i < _offsets[bin + 1]; ++i) {
    const CellId c = _cells[i];
    for (int f = 0; f < 4; ++f) {
      if (!cut_faces[static_cast<size_t>(c) * 4 + f]) continue;
      const auto& fn = kFaceNodes[f];
      const ProjectedNode &a = _projected->node(cells[c].nodes[fn[0]]), &b = _projected->node(cells[c].nodes[fn[1]]),
                          &d = _projected->node(cells[c].nodes[fn[2]]);
      if (weightsAt(a, b, d, q).strictlyInside()) out.push_back({c, static_cast<FaceId>(f)});
    }
  }
}

void sortDepthOrder(std::vector<Segment>& segments) {
  std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    return a.t_in != b.t_in ? a.t_in < b.t_in : a.cell < b.cell;
  });
  double scale = 0.0;
  for (const Segment& s : segments) scale = std::max({scale, std::fabs(s.t_in), std::fabs(s.t_out)});
  const double tie = 1e-9 * scale;
  // Runs of entries closer than `tie` to the one before, each put in its tie order.
  for (size_t i = 0; i < segments.size();) {
    size_t j = i + 1;
    while (j < segments.size() && segments[j].t_in - segments[j - 1].t_in <= tie) ++j;
    if (j - i > 1) {
      std::sort(segments.begin() + static_cast<std::ptrdiff_t>(i), segments.begin() + static_cast<std::ptrdiff_t>(j),
                [](const Segment& a, const Segment& b) {
                  if (a.t_out != b.t_out) return a.t_out < b.t_out;
                  if (a.s_in != b.s_in) return a.s_in < b.s_in;
                  if (a.s_out != b.s_out) return a.s_out < b.s_out;
                  return a.cell < b.cell;
                });
    }
    i = j;
  }
}

}  // namespace pvr
