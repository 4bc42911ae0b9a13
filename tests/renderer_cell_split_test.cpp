// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Hexahedron, voxel, wedge and pyramid splits: volume kept, neighbours conforming under any
// global numbering, collapsed cells, and the VTK cell type table.
#include <numeric>
#include <set>
#include <random>

#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/reader_util.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

// Corner positions of the unit cube in VTK hexahedron order.
const Vec3 kCube[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

Vec3 affine(const Vec3& p) {
  // A sheared, stretched cube: faces stay planar, volume is det = 2 * 1.5 * 0.8.
  return {2.0 * p.x + 0.3 * p.y + 0.2 * p.z, 1.5 * p.y + 0.4 * p.z, 0.8 * p.z};
}
constexpr double kDet = 2.0 * 1.5 * 0.8;

struct SplitResult {
  double volume = 0.0;  // sum of |tet volumes|
  bool same_sign = true;
  size_t tets = 0;
  int dropped = 0;
};

// Splits one cell whose corner c sits at `corners[c]`, under a random global numbering.
SplitResult splitWithIds(int type, const std::vector<Vec3>& corners, const std::vector<int>& local, std::mt19937& rng) {
  std::vector<NodeId> ids(corners.size());
  std::iota(ids.begin(), ids.end(), 0);
  std::shuffle(ids.begin(), ids.end(), rng);
  std::vector<Vec3> positions(corners.size());
  for (size_t c = 0; c < corners.size(); ++c) positions[ids[c]] = corners[c];
  std::vector<NodeId> cell;
  for (int c : local) cell.push_back(ids[c]);
  std::vector<std::array<NodeId, 4>> out;
  SplitResult r;
  r.dropped = splitVtkCell(type, cell, positions, out);
  r.tets = out.size();
  int sign = 0;
  for (const auto& t : out) {
    const double v = orient3d(positions[t[0]], positions[t[1]], positions[t[2]], positions[t[3]]) / 6.0;
    const int s = v > 0 ? 1 : -1;
    if (sign != 0 && s != sign) r.same_sign = false;
    sign = s;
    r.volume += std::abs(v);
  }
  return r;
}

}  // namespace

TEST_CASE("Hexahedra and voxels and wedges and pyramids keep their volume under any node numbering") {
  std::mt19937 rng(7);
  std::vector<Vec3> hex;
  for (const Vec3& p : kCube) hex.push_back(affine(p));
  for (int trial = 0; trial < 40; ++trial) {
    const SplitResult h = splitWithIds(12, hex, {0, 1, 2, 3, 4, 5, 6, 7}, rng);
    CHECK(h.volume == doctest::Approx(kDet));
    CHECK(h.same_sign);
    CHECK((h.tets == 5 || h.tets == 6));
    // Voxel order: i fastest, then j, then k.
    const SplitResult v = splitWithIds(11, hex, {0, 1, 3, 2, 4, 5, 7, 6}, rng);
    CHECK(v.volume == doctest::Approx(kDet));
    CHECK(v.same_sign);
    // Wedge: half the hex, triangles (0,1,2) at the bottom and (4,5,6) on top.
    const SplitResult w = splitWithIds(13, hex, {0, 1, 2, 4, 5, 6}, rng);
    CHECK(w.volume == doctest::Approx(kDet / 2));
    CHECK(w.tets == 3);
    CHECK(w.same_sign);
    // Pyramid over the bottom face with the apex at corner 6.
    const SplitResult p = splitWithIds(14, hex, {0, 1, 2, 3, 6}, rng);
    CHECK(p.volume == doctest::Approx(kDet / 3));
    CHECK(p.tets == 2);
    CHECK(p.same_sign);
  }
}

TEST_CASE("A hexahedron collapsed by repeated node ids drops its flat tets and keeps the prism") {
  // Nodes 7 and 6 repeat 4 and 5: the top face shrinks to the edge 4-5, a prism of volume 1/2.
  std::vector<Vec3> positions(kCube, kCube + 6);
  const std::vector<NodeId> cell = {0, 1, 2, 3, 4, 5, 5, 4};
  std::vector<std::array<NodeId, 4>> out;
  const int dropped = splitVtkCell(12, cell, positions, out);
  CHECK(dropped > 0);
  double volume = 0.0;
  for (const auto& t : out) {
    CHECK(std::set<NodeId>(t.begin(), t.end()).size() == 4);
    volume += std::abs(orient3d(positions[t[0]], positions[t[1]], positions[t[2]], positions[t[3]])) / 6.0;
  }
  CHECK(volume == doctest::Approx(0.5));
}

TEST_CASE("Neighbouring hexahedra and wedges and pyramids split into a conforming mesh under any numbering") {
  // 3 x 3 x 3 unit hexes. Column (0, 0) is split into wedge pairs (their triangles face each
  // other up the column and end on the boundary); hexes of odd parity become six pyramids around
  // an extra centre node; the rest stay hexahedra. Node ids are shuffled each round.
  constexpr int n = 3;
  std::mt19937 rng(11);
  for (int round = 0; round < 10; ++round) {
    std::vector<Vec3> points;
    auto grid = [&](int i, int j, int k) { return static_cast<std::int64_t>(i + (n + 1) * (j + (n + 1) * k)); };
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) points.push_back({double(i), double(j), double(k)});
    io::RawCells cells;
    cells.offsets.push_back(0);
    auto add = [&](int type, std::vector<std::int64_t> ids) {
      cells.types.push_back(type);
      cells.connectivity.insert(cells.connectivity.end(), ids.begin(), ids.end());
      cells.offsets.push_back(static_cast<std::int64_t>(cells.connectivity.size()));
    };
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const std::int64_t c[8] = {grid(i, j, k),         grid(i + 1, j, k),         grid(i + 1, j + 1, k),
                                     grid(i, j + 1, k),     grid(i, j, k + 1),         grid(i + 1, j, k + 1),
                                     grid(i + 1, j + 1, k + 1), grid(i, j + 1, k + 1)};
          if (i == 0 && j == 0) {
            add(13, {c[0], c[1], c[2], c[4], c[5], c[6]});
            add(13, {c[0], c[2], c[3], c[4], c[6], c[7]});
          } else if ((i + j + k) % 2 == 1) {
            const auto centre = static_cast<std::int64_t>(points.size());
            points.push_back({i + 0.5, j + 0.5, k + 0.5});
            const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
            for (const auto& f : faces) add(14, {c[f[0]], c[f[1]], c[f[2]], c[f[3]], centre});
          } else {
            add(12, {c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]});
          }
        }
      }
    }
    // Shuffle the global numbering.
    std::vector<std::int64_t> perm(points.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Vec3> shuffled(points.size());
    for (size_t p = 0; p < points.size(); ++p) shuffled[perm[p]] = points[p];
    for (auto& id : cells.connectivity) id = perm[id];

    io::SourceLocation where;
    where.file = "mixed";
    MeshReport report;
    const TetMesh m = io::assembleVtkMesh(where, shuffled, cells, {}, "zero", report);
    CHECK(report.non_manifold_faces == 0);
    CHECK(report.unpaired_boundary_edges == 0);
    CHECK(report.folded_boundary_edges == 0);
    CHECK(report.overlapping_faces == 0);
    CHECK(report.conforming());
    CHECK(report.boundary_faces == 2 * 6 * n * n);
    CHECK(test::openBoundaryEdges(m) == 0);
    CHECK(test::totalVolume(m) == doctest::Approx(n * n * n));
  }
}

TEST_CASE("The VTK cell type table tells volume cells from skipped cells and unknown ids") {
  CHECK(vtkCellInfo(10).kind == VtkCellKind::kLinear);
  CHECK(vtkCellInfo(12).nodes == 8);
  CHECK(vtkCellInfo(14).name == "PYRAMID");
  for (int t : {1, 3, 5, 7, 9, 22, 23}) CHECK(vtkCellInfo(t).kind == VtkCellKind::kSkipped);
  CHECK(vtkCellInfo(24).kind == VtkCellKind::kQuadratic);
  CHECK(vtkCellInfo(24).linear_type == 10);
  CHECK(vtkCellInfo(25).linear_type == 12);
  CHECK(vtkCellInfo(15).kind == VtkCellKind::kUnsupported);
  CHECK(vtkCellInfo(42).kind == VtkCellKind::kUnsupported);
  for (int t : {-1, 17, 20, 99, 200}) CHECK(vtkCellInfo(t).kind == VtkCellKind::kUnknown);
}

TEST_CASE("Structured grids split conformingly with 5 and 6 tets per hex") {
  for (HexSplit split : {HexSplit::kFive, HexSplit::kSix}) {
    const int ni = 4, nj = 5, nk = 3;
    std::vector<Vec3> p;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i) p.push_back({i + 0.1 * j, j + 0.05 * k * k, k + 0.02 * i});
    auto node = [&](int i, int j, int k) { return static_cast<NodeId>(i + ni * (j + nj * k)); };
    // Drop one corner hex: the rest must still conform (an L-shaped block).
    auto keep = [](int i, int j, int k) { return !(i == 2 && j == 3 && k == 1); };
    auto tets = splitStructuredGrid(ni, nj, nk, split, node, keep);
    CHECK(tets.size() == static_cast<size_t>((3 * 4 * 2 - 1) * (split == HexSplit::kFive ? 5 : 6)));
    std::vector<double> zero(p.size(), 0.0);
    TetMesh m(p, std::move(tets), zero, "zero");
    CHECK(m.flippedCells() == 0);
    const MeshReport r = buildFaceAdjacency(m);
    CHECK(r.conforming());
    CHECK(test::openBoundaryEdges(m) == 0);
  }
}
