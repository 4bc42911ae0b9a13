// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// VTK cell type table, the smallest-id cone split of unstructured cells and the structured-grid
// patterns. See cell_split.h for why these splits conform.
#include "renderer/mesh/cell_split.h"

#include <algorithm>
#include <limits>

namespace pvr {
namespace {

// Faces in VTK local node numbering, each listed cyclically and all turning the same way around
// the cell (so a cone over them gives tets of one orientation); n = 3 or 4 corners.
struct Face {
  int n;
  int v[4];
};
constexpr Face kHexFaces[6] = {{4, {0, 3, 2, 1}}, {4, {4, 5, 6, 7}}, {4, {0, 1, 5, 4}},
                               {4, {1, 2, 6, 5}}, {4, {2, 3, 7, 6}}, {4, {3, 0, 4, 7}}};
constexpr Face kWedgeFaces[5] = {{3, {0, 2, 1, 0}}, {3, {3, 4, 5, 0}}, {4, {0, 1, 4, 3}}, {4, {1, 2, 5, 4}}, {4, {2, 0, 3, 5}}};
constexpr Face kPyramidFaces[5] = {{4, {0, 3, 2, 1}}, {3, {0, 1, 4, 0}}, {3, {1, 2, 4, 0}}, {3, {2, 3, 4, 0}}, {3, {3, 0, 4, 0}}};
// The hex's two inscribed tets (corners of equal coordinate parity) and, for each, the corners
// cut off around it with their three neighbours.
constexpr int kHexCentre[2][4] = {{0, 2, 5, 7}, {1, 3, 4, 6}};
constexpr int kHexCorners[2][4][4] = {{{1, 0, 2, 5}, {3, 0, 2, 7}, {4, 0, 5, 7}, {6, 2, 5, 7}},
                                      {{0, 1, 3, 4}, {2, 1, 3, 6}, {5, 1, 4, 6}, {7, 3, 4, 6}}};

using LocalTet = std::array<int, 4>;
struct Candidate {
  LocalTet tets[6];
  int count = 0;
  void add(int a, int b, int c, int d) { tets[count++] = {a, b, c, d}; }
};

bool faceHas(const Face& f, int w) {
  for (int i = 0; i < f.n; ++i) {
    if (f.v[i] == w) return true;
  }
  return false;
}

// The quad's diagonal: 0 means v0-v2, 1 means v1-v3; the one through the smallest id.
int diagonal(const Face& f, std::span<const NodeId> ids) {
  return std::min(ids[f.v[0]], ids[f.v[2]]) <= std::min(ids[f.v[1]], ids[f.v[3]]) ? 0 : 1;
}

bool diagonalHas(const Face& f, int diag, int w) { return f.v[diag] == w || f.v[diag + 2] == w; }

// Cone from local corner w over the faces that do not contain it.
Candidate cone(std::span<const Face> faces, const int* diag, int w) {
  Candidate c;
  for (size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    if (faceHas(f, w)) continue;
    if (f.n == 3) {
      c.add(w, f.v[0], f.v[1], f.v[2]);
    } else if (diag[i] == 0) {
      c.add(w, f.v[0], f.v[1], f.v[2]);
      c.add(w, f.v[0], f.v[2], f.v[3]);
    } else {
      c.add(w, f.v[1], f.v[2], f.v[3]);
      c.add(w, f.v[1], f.v[3], f.v[0]);
    }
  }
  return c;
}

bool repeatsId(const LocalTet& t, std::span<const NodeId> ids) {
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      if (ids[t[i]] == ids[t[j]]) return true;
    }
  }
  return false;
}

}  // namespace

VtkCellInfo vtkCellInfo(int type) {
  using K = VtkCellKind;
  switch (type) {
    case 0: return {K::kSkipped, "EMPTY_CELL", 0, 0};
    case 1: return {K::kSkipped, "VERTEX", 0, 0};
    case 2: return {K::kSkipped, "POLY_VERTEX", 0, 0};
    case 3: return {K::kSkipped, "LINE", 0, 0};
    case 4: return {K::kSkipped, "POLY_LINE", 0, 0};
    case 5: return {K::kSkipped, "TRIANGLE", 0, 0};
    case 6: return {K::kSkipped, "TRIANGLE_STRIP", 0, 0};
    case 7: return {K::kSkipped, "POLYGON", 0, 0};
    case 8: return {K::kSkipped, "PIXEL", 0, 0};
    case 9: return {K::kSkipped, "QUAD", 0, 0};
    case 10: return {K::kLinear, "TETRA", 4, 10};
    case 11: return {K::kLinear, "VOXEL", 8, 11};
    case 12: return {K::kLinear, "HEXAHEDRON", 8, 12};
    case 13: return {K::kLinear, "WEDGE", 6, 13};
    case 14: return {K::kLinear, "PYRAMID", 5, 14};
    case 15: return {K::kUnsupported, "PENTAGONAL_PRISM", 10, 0};
    case 16: return {K::kUnsupported, "HEXAGONAL_PRISM", 12, 0};
    case 21: return {K::kSkipped, "QUADRATIC_EDGE", 0, 0};
    case 22: return {K::kSkipped, "QUADRATIC_TRIANGLE", 0, 0};
    case 23: return {K::kSkipped, "QUADRATIC_QUAD", 0, 0};
    case 24: return {K::kQuadratic, "QUADRATIC_TETRA", 10, 10};
    case 25: return {K::kQuadratic, "QUADRATIC_HEXAHEDRON", 20, 12};
    case 26: return {K::kQuadratic, "QUADRATIC_WEDGE", 15, 13};
    case 27: return {K::kQuadratic, "QUADRATIC_PYRAMID", 13, 14};
    case 28: return {K::kSkipped, "BIQUADRATIC_QUAD", 0, 0};
    case 29: return {K::kQuadratic, "TRIQUADRATIC_HEXAHEDRON", 27, 12};
    case 30: return {K::kSkipped, "QUADRATIC_LINEAR_QUAD", 0, 0};
    case 31: return {K::kQuadratic, "QUADRATIC_LINEAR_WEDGE", 12, 13};
    case 32: return {K::kQuadratic, "BIQUADRATIC_QUADRATIC_WEDGE", 18, 13};
    case 33: return {K::kQuadratic, "BIQUADRATIC_QUADRATIC_HEXAHEDRON", 24, 12};
    case 34: return {K::kSkipped, "BIQUADRATIC_TRIANGLE", 0, 0};
    case 35: return {K::kSkipped, "CUBIC_LINE", 0, 0};
    case 36: return {K::kSkipped, "QUADRATIC_POLYGON", 0, 0};
    case 37: return {K::kQuadratic, "TRIQUADRATIC_PYRAMID", 19, 14};
    case 41: return {K::kUnsupported, "CONVEX_POINT_SET", 0, 0};
    case 42: return {K::kUnsupported, "POLYHEDRON", 0, 0};
    case 51: return {K::kSkipped, "PARAMETRIC_CURVE", 0, 0};
    case 52: return {K::kSkipped, "PARAMETRIC_SURFACE", 0, 0};
    case 53: return {K::kSkipped, "PARAMETRIC_TRI_SURFACE", 0, 0};
    case 54: return {K::kSkipped, "PARAMETRIC_QUAD_SURFACE", 0, 0};
    case 55: return {K::kUnsupported, "PARAMETRIC_TETRA_REGION", 0, 0};
    case 56: return {K::kUnsupported, "PARAMETRIC_HEX_REGION", 0, 0};
    case 60: return {K::kSkipped, "HIGHER_ORDER_EDGE", 0, 0};
    case 61: return {K::kSkipped, "HIGHER_ORDER_TRIANGLE", 0, 0};
    case 62: return {K::kSkipped, "HIGHER_ORDER_QUAD", 0, 0};
    case 63: return {K::kSkipped, "HIGHER_ORDER_POLYGON", 0, 0};
    case 64: return {K::kUnsupported, "HIGHER_ORDER_TETRAHEDRON", 0, 0};
    case 65: return {K::kUnsupported, "HIGHER_ORDER_WEDGE", 0, 0};
    case 66: return {K::kUnsupported, "HIGHER_ORDER_PYRAMID", 0, 0};
    case 67: return {K::kUnsupported, "HIGHER_ORDER_HEXAHEDRON", 0, 0};
    // Lagrange and Bezier cells list their corner nodes first, like the quadratic ones.
    case 68: return {K::kSkipped, "LAGRANGE_CURVE", 0, 0};
    case 69: return {K::kSkipped, "LAGRANGE_TRIANGLE", 0, 0};
    case 70: return {K::kSkipped, "LAGRANGE_QUADRILATERAL", 0, 0};
    case 71: return {K::kQuadratic, "LAGRANGE_TETRAHEDRON", 0, 10};
    case 72: return {K::kQuadratic, "LAGRANGE_HEXAHEDRON", 0, 12};
    case 73: return {K::kQuadratic, "LAGRANGE_WEDGE", 0, 13};
    case 74: return {K::kQuadratic, "LAGRANGE_PYRAMID", 0, 14};
    case 75: return {K::kSkipped, "BEZIER_CURVE", 0, 0};
    case 76: return {K::kSkipped, "BEZIER_TRIANGLE", 0, 0};
    case 77: return {K::kSkipped, "BEZIER_QUADRILATERAL", 0, 0};
    case 78: return {K::kQuadratic, "BEZIER_TETRAHEDRON", 0, 10};
    case 79: return {K::kQuadratic, "BEZIER_HEXAHEDRON", 0, 12};
    case 80: return {K::kQuadratic, "BEZIER_WEDGE", 0, 13};
    case 81: return {K::kQuadratic, "BEZIER_PYRAMID", 0, 14};
    default: return {};
  }
}

int splitVtkCell(int type, std::span<const NodeId> nodes, std::span<const Vec3> positions,
                 std::vector<std::array<NodeId, 4>>& out) {
  std::array<NodeId, 8> n{};
  std::copy_n(nodes.begin(), std::min<size_t>(nodes.size(), 8), n.begin());
  if (type == 11) {
    // A voxel is a hexahedron whose nodes come in i, j, k order: swap into VTK hex order.
    n = {nodes[0], nodes[1], nodes[3], nodes[2], nodes[4], nodes[5], nodes[7], nodes[6]};
    type = 12;
  }
  std::span<const Face> faces;
  int corners = 4;
  switch (type) {
    case 12: faces = kHexFaces; corners = 8; break;
    case 13: faces = kWedgeFaces; corners = 6; break;
    case 14: faces = kPyramidFaces; corners = 5; break;
    default: break;
  }
  const std::span<const NodeId> ids(n.data(), static_cast<size_t>(corners));

  // Step 1: every split that honours the smallest-id diagonals. Cones from each corner all of
  // whose quad diagonals pass through it (always including the smallest corner), and for a hex
  // the 5-tet split when all diagonals run between corners of one parity.
  std::vector<Candidate> candidates;
  if (type == 10) {
    candidates.emplace_back().add(0, 1, 2, 3);
  } else {
    int diag[6] = {};
    for (size_t i = 0; i < faces.size(); ++i) diag[i] = faces[i].n == 4 ? diagonal(faces[i], ids) : 0;
    const int smallest = static_cast<int>(std::min_element(ids.begin(), ids.end()) - ids.begin());
    candidates.push_back(cone(faces, diag, smallest));
    for (int w = 0; w < corners; ++w) {
      if (w == smallest) continue;
      bool apex = true;
      for (size_t i = 0; i < faces.size() && apex; ++i) {
        if (faces[i].n == 4 && faceHas(faces[i], w)) apex = diagonalHas(faces[i], diag[i], w);
      }
      if (apex) candidates.push_back(cone(faces, diag, w));
    }
    if (type == 12) {
      for (int parity = 0; parity < 2; ++parity) {
        bool all = true;
        const int* centre = kHexCentre[parity];
        for (size_t i = 0; i < faces.size() && all; ++i) {
          all = std::find(centre, centre + 4, faces[i].v[diag[i]]) != centre + 4;
        }
        if (!all) continue;
        Candidate& c = candidates.emplace_back();
        for (const auto& t : kHexCorners[parity]) c.add(t[0], t[1], t[2], t[3]);
        c.add(centre[0], centre[1], centre[2], centre[3]);
      }
    }
  }

  // Step 2: keep the candidate whose worst tet is largest, measured in the cell's own
  // orientation (all candidates have the same signed total, so its sign is that orientation).
  // A warped cell (crushed can) may have only some valid splits; a flat one keeps the first.
  auto volume = [&](const LocalTet& t) {
    return orient3d(positions[ids[t[0]]], positions[ids[t[1]]], positions[ids[t[2]]], positions[ids[t[3]]]);
  };
  double total = 0.0;
  for (int i = 0; i < candidates[0].count; ++i) total += volume(candidates[0].tets[i]);
  const double sign = total < 0.0 ? -1.0 : 1.0;
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < candidates.size(); ++k) {
    double worst = std::numeric_limits<double>::infinity();
    for (int i = 0; i < candidates[k].count; ++i) {
      if (!repeatsId(candidates[k].tets[i], ids)) worst = std::min(worst, sign * volume(candidates[k].tets[i]));
    }
    if (worst > best_score) {
      best_score = worst;
      best = k;
    }
  }

  // Step 3: emit; tets that repeat a node id (cells collapsed by repeating ids) are dropped.
  int dropped = 0;
  for (int i = 0; i < candidates[best].count; ++i) {
    const LocalTet& t = candidates[best].tets[i];
    if (repeatsId(t, ids)) {
      ++dropped;
    } else {
      out.push_back({ids[t[0]], ids[t[1]], ids[t[2]], ids[t[3]]});
    }
  }
  return dropped;
}

std::vector<std::array<NodeId, 4>> splitStructuredGrid(int ni, int nj, int nk, HexSplit split,
                                                       const std::function<NodeId(int, int, int)>& node_of,
                                                       const std::function<bool(int, int, int)>& keep_hex) {
  // Corner c = a + 2b + 4d is grid point (i+a, j+b, k+d).
  // Five tets: cut off the four corners of one parity, keep the tet of the other four in the
  // middle. Even cells cut the even corners (c0, c3, c5, c6), odd cells the odd ones, so each
  // shared quad gets the same diagonal from both sides.
  static constexpr int kEven[5][4] = {{0, 1, 2, 4}, {3, 2, 1, 7}, {5, 4, 7, 1}, {6, 7, 4, 2}, {1, 2, 4, 7}};
  static constexpr int kOdd[5][4] = {{0, 1, 3, 5}, {3, 2, 0, 6}, {5, 4, 6, 0}, {6, 7, 5, 3}, {3, 0, 5, 6}};
  // Six tets: the monotone paths c0 -> c7 through one, then two axes (odd permutations of the
  // axes listed with their last two nodes swapped, so every tet is positive on a right-handed grid).
  static constexpr int kKuhn[6][4] = {{0, 1, 3, 7}, {0, 1, 7, 5}, {0, 2, 7, 3}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 7, 6}};
  std::vector<std::array<NodeId, 4>> tets;
  if (ni < 2 || nj < 2 || nk < 2) return tets;
  tets.reserve(static_cast<size_t>(ni - 1) * (nj - 1) * (nk - 1) * (split == HexSplit::kFive ? 5 : 6));
  for (int k = 0; k + 1 < nk; ++k) {
    for (int j = 0; j + 1 < nj; ++j) {
      for (int i = 0; i + 1 < ni; ++i) {
        if (keep_hex && !keep_hex(i, j, k)) continue;
        NodeId c[8];
        for (int corner = 0; corner < 8; ++corner) c[corner] = node_of(i + (corner & 1), j + ((corner >> 1) & 1), k + (corner >> 2));
        if (split == HexSplit::kSix) {
          for (const auto& t : kKuhn) tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]});
        } else {
          const auto& pattern = ((i + j + k) % 2 == 0) ? kEven : kOdd;
          for (const auto& t : pattern) tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]});
        }
      }
    }
  }
  return tets;
}

}  // namespace pvr
