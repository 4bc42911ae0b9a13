// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// TetMesh, face adjacency and its diagnostics, sub-meshes, and the generated meshes.
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "renderer/mesh/cell_order.h"
#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/thread_ranges.h"
#include "renderer/generators.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

TetMesh meshOf(std::vector<Vec3> p, std::vector<std::array<NodeId, 4>> cells) {
  std::vector<double> values(p.size(), 0.0);
  return TetMesh(std::move(p), std::move(cells), std::move(values), "zero");
}

std::vector<std::array<NodeId, 4>> oneHex(int offset, int ni, int nj) {
  // A single hex of a larger grid, split with the even pattern whatever its parity.
  auto node = [=](int i, int j, int k) { return static_cast<NodeId>((i + offset) + ni * (j + nj * k)); };
  return splitStructuredGrid(2, 2, 2, HexSplit::kFive, node);
}

}  // namespace

TEST_CASE("A box mesh has every interior face pointing back through the matching face") {
  for (HexSplit split : {HexSplit::kFive, HexSplit::kSix}) {
    BoxMeshOptions o;
    o.nx = 4;
    o.ny = 3;
    o.nz = 2;
    o.hi = {2.0, 1.5, 1.0};
    o.split = split;
    TetMesh m = makeBoxMesh(o);
    const int per_hex = split == HexSplit::kFive ? 5 : 6;
    CHECK(m.numNodes() == 5 * 4 * 3);
    CHECK(m.numCells() == per_hex * 24);
    CHECK(checkFaceAdjacency(m) == "");
    CHECK(test::facesNotPointingBack(m) == 0);
    const std::int64_t boundary = 2 * 2 * (4 * 3 + 3 * 2 + 4 * 2);  // two triangles per boundary quad
    CHECK(m.boundaryFaces().size() == static_cast<size_t>(boundary));
    CHECK(test::openBoundaryEdges(m) == 0);
    CHECK(test::totalVolume(m) == doctest::Approx(3.0));
    MeshReport r = buildFaceAdjacency(m);
    CHECK(r.conforming());
    CHECK(r.interior_faces == (4 * m.numCells() - boundary) / 2);
    CHECK(r.flipped_cells == 0);
  }
}

TEST_CASE("The bucketed face matching agrees with the std::map twin") {
  TetMesh a = makeDefaultScene({1.0, 3});
  TetMesh b = a;
  buildFaceAdjacencySimple(b);
  REQUIRE(a.numCells() == b.numCells());
  for (CellId c = 0; c < a.numCells(); ++c) {
    for (int f = 0; f < 4; ++f) {
      REQUIRE(a.neighbor(c, f) == b.neighbor(c, f));
      REQUIRE(a.neighborFace(c, f) == b.neighborFace(c, f));
    }
  }
  CHECK(std::equal(a.boundaryFaces().begin(), a.boundaryFaces().end(), b.boundaryFaces().begin(), b.boundaryFaces().end()));
}

TEST_CASE("The Morton index interleaves the coordinates' bits, x highest") {
  CHECK(mortonIndex(0, 0, 0) == 0);
  CHECK(mortonIndex(0, 0, 1) == 1);
  CHECK(mortonIndex(0, 1, 0) == 2);
  CHECK(mortonIndex(1, 0, 0) == 4);
  CHECK(mortonIndex(3, 3, 3) == 63);
  CHECK(mortonIndex(2, 0, 0) == 32);
  const std::uint32_t top = (1u << 21) - 1;
  CHECK(mortonIndex(top, top, top) == (std::uint64_t{1} << 63) - 1);
  CHECK(mortonIndex(top, 0, 0) == 0x4924924924924924ull);
}

TEST_CASE("Renumbering cells and nodes keeps every cell, face, neighbour, boundary and fold face") {
  TetMesh original = makeDefaultScene({1.0, 3});
  TetMesh mesh = original;
  const std::vector<CellId> new_cell = orderAlongCurve(mesh);
  REQUIRE(mesh.numCells() == original.numCells());
  REQUIRE(mesh.numNodes() == original.numNodes());
  CHECK(checkFaceAdjacency(mesh).empty());
  CHECK(mesh.boundaryFaces().size() == original.boundaryFaces().size());
  CHECK(mesh.foldFaces().size() == original.foldFaces().size());
  int differ = 0;
  for (CellId c = 0; c < original.numCells(); ++c) {
    const CellId d = new_cell[c];
    for (int k = 0; k < 4; ++k) {
      differ += !(mesh.position(mesh.cellNodes(d)[k]) == original.position(original.cellNodes(c)[k]));
      differ += mesh.value(mesh.cellNodes(d)[k]) != original.value(original.cellNodes(c)[k]);
      const CellId across = original.neighbor(c, k);
      differ += (across == kNoCell ? kNoCell : new_cell[across]) != mesh.neighbor(d, k);
      differ += original.neighborFace(c, k) != mesh.neighborFace(d, k);
    }
  }
  CHECK(differ == 0);
  // Cells that follow each other lie close: a shuffled numbering is put back in spatial order.
  auto meanStep = [](const TetMesh& m) {
    double sum = 0.0;
    auto centre = [&m](CellId c) {
      const auto& n = m.cellNodes(c);
      return 0.25 * (m.position(n[0]) + m.position(n[1]) + m.position(n[2]) + m.position(n[3]));
    };
    for (CellId c = 1; c < m.numCells(); ++c) sum += length(centre(c) - centre(c - 1));
    return sum / (m.numCells() - 1);
  };
  BoxMeshOptions box;
  box.nx = box.ny = box.nz = 16;
  TetMesh shuffled = makeBoxMesh(box);
  buildFaceAdjacency(shuffled);
  std::vector<CellId> shuffle(static_cast<size_t>(shuffled.numCells()));
  std::vector<NodeId> same_nodes(static_cast<size_t>(shuffled.numNodes()));
  for (size_t c = 0; c < shuffle.size(); ++c) shuffle[c] = static_cast<CellId>((c * 7919) % shuffle.size());
  for (size_t n = 0; n < same_nodes.size(); ++n) same_nodes[n] = static_cast<NodeId>(n);
  REQUIRE(std::gcd(std::size_t{7919}, shuffle.size()) == 1);
  shuffled.renumber(shuffle, same_nodes);
  CHECK(checkFaceAdjacency(shuffled).empty());
  const double before = meanStep(shuffled);
  orderAlongCurve(shuffled);
  CHECK(meanStep(shuffled) < 0.25 * before);
  std::vector<CellId> twice(new_cell.begin(), new_cell.end());
  twice[0] = twice[1];
  std::vector<NodeId> nodes(static_cast<size_t>(mesh.numNodes()));
  for (size_t n = 0; n < nodes.size(); ++n) nodes[n] = static_cast<NodeId>(n);
  CHECK_THROWS_AS(mesh.renumber(twice, nodes), std::invalid_argument);
}

TEST_CASE("Face matching on the machine's cores (a mesh big enough to split) agrees with the std::map twin") {
  BoxMeshOptions box;
  box.nx = box.ny = box.nz = 32;
  TetMesh a = makeBoxMesh(box);
  REQUIRE(4 * static_cast<std::int64_t>(a.numCells()) >= 2 * kMinItemsPerThread);
  TetMesh b = a;
  const MeshReport report = buildFaceAdjacency(a);
  buildFaceAdjacencySimple(b);
  int differ = 0;
  for (CellId c = 0; c < a.numCells(); ++c)
    for (int f = 0; f < 4; ++f) differ += a.neighbor(c, f) != b.neighbor(c, f) || a.neighborFace(c, f) != b.neighborFace(c, f);
  CHECK(differ == 0);
  CHECK(std::equal(a.boundaryFaces().begin(), a.boundaryFaces().end(), b.boundaryFaces().begin(), b.boundaryFaces().end()));
  CHECK(report.interior_faces == (4 * static_cast<std::int64_t>(a.numCells()) - report.boundary_faces) / 2);
  CHECK(report.conforming());
}

TEST_CASE("Nodes that no face starts from (an unused node 0, the largest ids) leave their buckets empty") {
  // Fuzzing found the empty first bucket: its storage was still null when the sort was called.
  TetMesh m = meshOf({{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}, {{1, 2, 3, 4}, {2, 3, 4, 5}});
  const MeshReport report = buildFaceAdjacency(m);
  CHECK(report.interior_faces == 1);
  CHECK(report.boundary_faces == 6);
  CHECK(checkFaceAdjacency(m).empty());
}

TEST_CASE("Face f is opposite node f and its nodes turn counter-clockwise seen from outside") {
  TetMesh m = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}});
  for (int f = 0; f < 4; ++f) {
    const auto t = m.faceNodes(0, f);
    for (NodeId n : t) CHECK(n != m.cellNodes(0)[f]);
    const Vec3 normal = cross(m.position(t[1]) - m.position(t[0]), m.position(t[2]) - m.position(t[0]));
    CHECK(dot(normal, m.position(t[0]) - m.position(m.cellNodes(0)[f])) > 0.0);
  }
}

TEST_CASE("TetMesh orients negative cells and counts them") {
  TetMesh m = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 3, 2}, {0, 1, 2, 3}});
  CHECK(m.flippedCells() == 1);
  CHECK(m.signedVolume(0) == doctest::Approx(1.0 / 6.0));
  CHECK(m.signedVolume(1) == doctest::Approx(1.0 / 6.0));
}

TEST_CASE("TetMesh rejects node ids out of range and repeated nodes and non-finite input and size mismatches") {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  CHECK_THROWS_AS(meshOf(p, {{0, 1, 2, 4}}), std::invalid_argument);
  CHECK_THROWS_AS(meshOf(p, {{0, 1, 2, -1}}), std::invalid_argument);
  CHECK_THROWS_AS(meshOf(p, {{0, 1, 1, 3}}), std::invalid_argument);
  CHECK_THROWS_AS(meshOf({{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}, {0, 0, 1}}, {{0, 1, 2, 3}}), std::invalid_argument);
  CHECK_THROWS_AS(TetMesh(p, {{0, 1, 2, 3}}, {1.0, 2.0}, "short"), std::invalid_argument);
  CHECK_THROWS_AS(TetMesh(p, {{0, 1, 2, 3}}, {1.0, 2.0, INFINITY, 0.0}, "inf"), std::invalid_argument);
}

TEST_CASE("TetMesh keeps the scalar's name and range and the bounds") {
  TetMesh m({{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}}, {{0, 1, 2, 3}}, {-1.0, 0.5, 2.0, 0.0}, "s");
  CHECK(m.scalarName() == "s");
  CHECK(m.valueRange().min == -1.0);
  CHECK(m.valueRange().max == 2.0);
  CHECK(m.bounds().hi == Vec3{1, 2, 3});
  CHECK(m.bounds().lo == Vec3{0, 0, 0});
  CHECK_FALSE(m.hasAdjacency());
}

TEST_CASE("The report counts a face shared by three cells as non-manifold and leaves it unpaired") {
  TetMesh m = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2, 2}},
                     {{0, 1, 2, 3}, {0, 1, 2, 4}, {0, 1, 2, 5}});
  MeshReport r = buildFaceAdjacency(m);
  CHECK(r.non_manifold_faces == 1);
  CHECK(r.interior_faces == 0);
  CHECK(r.boundary_faces == 12);
  CHECK_FALSE(r.conforming());
  CHECK(checkFaceAdjacency(m) == "");
  CHECK(r.summary().find("1 non-manifold faces") != std::string::npos);
}

TEST_CASE("The report flags two cells on the same side of their shared face") {
  TetMesh m = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.5}}, {{0, 1, 2, 3}, {0, 1, 2, 4}});
  MeshReport r = buildFaceAdjacency(m);
  CHECK(r.interior_faces == 1);
  CHECK(r.overlapping_faces == 1);
  CHECK_FALSE(r.conforming());
}

TEST_CASE("The report flags a quad face that its two hexes split along different diagonals") {
  // Two hexes of a 3 x 2 x 2 point grid, both split with the even pattern: their shared quad gets
  // crossing diagonals, so its four triangles stay unmatched and its edges carry four boundary faces.
  std::vector<Vec3> p;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) p.push_back({double(i), double(j), double(k)});
  auto cells = oneHex(0, 3, 2);
  const auto second = oneHex(1, 3, 2);
  cells.insert(cells.end(), second.begin(), second.end());
  TetMesh m = meshOf(p, cells);
  MeshReport r = buildFaceAdjacency(m);
  CHECK(r.non_manifold_faces == 0);
  CHECK(r.boundary_faces == 2 * 10 + 4);
  CHECK(r.unpaired_boundary_edges == 4);
  CHECK_FALSE(r.conforming());

  // The same two hexes with alternating parity conform.
  auto node = [](int i, int j, int k) { return static_cast<NodeId>(i + 3 * (j + 2 * k)); };
  TetMesh good = meshOf(p, splitStructuredGrid(3, 2, 2, HexSplit::kFive, node));
  MeshReport g = buildFaceAdjacency(good);
  CHECK(g.conforming());
  CHECK(g.boundary_faces == 2 * 10);
}

TEST_CASE("The report flags boundary faces folded onto each other along an edge (a crack)") {
  // Four tets around the axis of an octahedron; the last one uses a copy of node 2, so the face
  // (0, 1, 2) opens into two boundary faces that face each other across the crack.
  TetMesh m = meshOf({{0, 0, -1}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}},
                     {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 1, 4, 5}, {0, 1, 5, 6}});
  MeshReport r = buildFaceAdjacency(m);
  CHECK(r.interior_faces == 3);
  CHECK(r.unpaired_boundary_edges == 0);
  CHECK(r.folded_boundary_edges == 1);
  CHECK_FALSE(r.conforming());
}

TEST_CASE("The report counts duplicate cells and flat cells and holes in the boundary") {
  SUBCASE("duplicate") {
    TetMesh m = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}, {0, 2, 1, 3}});
    MeshReport r = buildFaceAdjacency(m);
    CHECK(r.duplicate_cells == 1);
    CHECK_FALSE(r.conforming());
  }
  SUBCASE("flat") {
    TetMesh m = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2, 3}});
    MeshReport r = buildFaceAdjacency(m);
    CHECK(r.zero_volume_cells == 1);
    CHECK(m.numCells() == 1);  // counted, not dropped
  }
  SUBCASE("hanging node") {
    // A big tet beside two small ones that split its face at an edge midpoint: no face matches
    // and the boundary has unpaired edges along the split.
    TetMesh m = meshOf({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, -1}, {1, 0, 0}, {0, 0, 1}},
                       {{0, 1, 2, 3}, {0, 4, 2, 5}, {4, 1, 2, 5}});
    MeshReport r = buildFaceAdjacency(m);
    CHECK(r.unpaired_boundary_edges > 0);
    CHECK_FALSE(r.conforming());
  }
}

TEST_CASE("A sub-mesh keeps its cells' geometry and maps back to global ids") {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 3;
  o.scalar = [](const Vec3& p) { return p.x + 10 * p.y + 100 * p.z; };
  const TetMesh whole = makeBoxMesh(o);
  std::vector<CellId> pick;
  for (CellId c = whole.numCells() - 1; c >= 0; c -= 2) pick.push_back(c);  // every other cell, reversed
  const SubMesh sub = extractSubMesh(whole, pick);
  REQUIRE(sub.mesh.numCells() == static_cast<CellId>(pick.size()));
  CHECK(checkFaceAdjacency(sub.mesh) == "");
  CHECK(std::is_sorted(sub.global_nodes.begin(), sub.global_nodes.end()));
  for (CellId c = 0; c < sub.mesh.numCells(); ++c) {
    const CellId g = sub.global_cells[c];
    CHECK(g == pick[c]);
    for (int k = 0; k < 4; ++k) {
      const NodeId local = sub.mesh.cellNodes(c)[k];
      CHECK(sub.global_nodes[local] == whole.cellNodes(g)[k]);
      CHECK(sub.mesh.position(local) == whole.position(whole.cellNodes(g)[k]));
      CHECK(sub.mesh.value(local) == whole.value(whole.cellNodes(g)[k]));
    }
    for (int f = 0; f < 4; ++f) {
      const CellId n = sub.mesh.neighbor(c, f);
      if (n != kNoCell) {
        CHECK(sub.global_cells[n] == whole.neighbor(g, f));
        CHECK(sub.mesh.neighborFace(c, f) == whole.neighborFace(g, f));
        CHECK(sub.cut_neighbors[c][f] == kNoCell);
      } else {
        CHECK(sub.cut_neighbors[c][f] == whole.neighbor(g, f));  // kNoCell on the outer boundary
      }
    }
  }
  // Without the parent's adjacency the sub-mesh builds its own, with the same neighbours.
  TetMesh bare(std::vector<Vec3>(whole.positions().begin(), whole.positions().end()),
               std::vector<std::array<NodeId, 4>>(whole.cells().begin(), whole.cells().end()),
               std::vector<double>(whole.values().begin(), whole.values().end()), "s");
  const SubMesh rebuilt = extractSubMesh(bare, pick);
  int differ = 0;
  for (CellId c = 0; c < sub.mesh.numCells(); ++c)
    for (int f = 0; f < 4; ++f) differ += rebuilt.mesh.neighbor(c, f) != sub.mesh.neighbor(c, f);
  CHECK(differ == 0);
}

TEST_CASE("extractSubMesh rejects repeated and out-of-range cell ids") {
  const TetMesh m = makeBoxMesh({});
  const std::vector<CellId> repeated = {0, 1, 0};
  const std::vector<CellId> outside = {0, m.numCells()};
  CHECK_THROWS_AS(extractSubMesh(m, repeated), std::invalid_argument);
  CHECK_THROWS_AS(extractSubMesh(m, outside), std::invalid_argument);
}

TEST_CASE("The default scene is a conforming non-convex ring with blobs that scales") {
  const TetMesh m = makeDefaultScene({1.0, 4});
  CHECK(m.numCells() == 5 * 4 * 4 * 32);
  CHECK(m.numNodes() == 33 * 5 * 5);
  CHECK(checkFaceAdjacency(m) == "");
  CHECK(test::openBoundaryEdges(m) == 0);
  TetMesh copy = m;
  CHECK(buildFaceAdjacency(copy).conforming());
  // Chords make the mesh a little smaller than the exact ring sector.
  const double exact = 0.5 * (325.0 - 35.0) * std::numbers::pi / 180.0 * (1.0 - 0.45 * 0.45) * 0.6;
  CHECK(test::totalVolume(m) < exact);
  CHECK(test::totalVolume(m) > 0.98 * exact);
  // Non-convex: the centre hole and the gap lie inside the bounds but in no cell.
  CHECK_FALSE(test::insideAnyCell(m, {0.0, 0.0, 0.0}));
  CHECK_FALSE(test::insideAnyCell(m, {0.7, 0.0, 0.0}));
  CHECK(test::insideAnyCell(m, {0.0, 0.7, 0.0}));
  CHECK(m.valueRange().max > 0.9);
  CHECK(m.valueRange().min < 0.1);

  const TetMesh big = makeDefaultScene({2.5, 4});
  CHECK(big.bounds().hi.y == doctest::Approx(2.5 * m.bounds().hi.y));
  CHECK(big.valueRange().max == doctest::Approx(m.valueRange().max));
  CHECK(m.value(100) == doctest::Approx(defaultSceneScalar(m.position(100))));
}

TEST_CASE("Face adjacency of a 215040-tet box is conforming with the expected boundary") {
  BoxMeshOptions o;
  o.nx = 56;
  o.ny = 32;
  o.nz = 24;  // 43,008 hexes, the Combustion chamber's count
  TetMesh m = makeBoxMesh(o);
  REQUIRE(m.numCells() == 215040);
  const MeshReport r = buildFaceAdjacency(m);
  CHECK(r.conforming());
  // Each boundary quad is split into two triangles: 2·(2·(nx·ny + ny·nz + nx·nz)).
  CHECK(m.boundaryFaces().size() == 4u * (56 * 32 + 32 * 24 + 56 * 24));
}

TEST_CASE("The report summary names only the problems that occurred") {
  MeshReport r;
  r.cells = 10;
  r.boundary_faces = 4;
  CHECK(r.summary() == "10 cells, 0 interior faces, 4 boundary faces");
  r.zero_volume_cells = 3;
  r.skipped_cells = 2;
  CHECK(r.summary() == "10 cells, 0 interior faces, 4 boundary faces; 2 non-volume cells skipped; 3 zero-volume cells");
  CHECK(r.conforming());
}
