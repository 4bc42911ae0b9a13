// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Meshes the cell walk cannot follow: one that folds over itself (a node pushed through the
// layer in front of it turns its cells inside out) and two solids pressed into each other. The
// renderer recasts those pixels cell by cell (renderer/recast.h); the image must then be every
// cell the ray crosses composited in depth order, which bruteForceSegments gives independently
// (it clips the ray in 3D against every cell's planes).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "renderer/mesh/cell_order.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/generators.h"
#include "renderer/recast.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

double linearScalar(const Vec3& p) { return 0.3 * p.x + 0.5 * p.y + 0.2 * p.z; }

// The unit box of 4x4x4 hexes (5 tets each), `move` applied to every node, linearScalar at the
// moved nodes, with face adjacency.
TetMesh movedBox(const std::function<void(Vec3&)>& move, Vec3 shift = {}) {
  const TetMesh raw = makeBoxMesh(BoxMeshOptions{});
  std::vector<Vec3> positions(raw.positions().begin(), raw.positions().end());
  for (Vec3& p : positions) {
    move(p);
    p = p + shift;
  }
  std::vector<double> values(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) values[i] = linearScalar(positions[i]);
  TetMesh mesh(positions, {raw.cells().begin(), raw.cells().end()}, values, "s");
  buildFaceAdjacency(mesh);
  return mesh;
}

// Every cell the ray crosses, composited in render()'s depth order for a recast pixel
// (sortDepthOrder: by t_in; cells entered at one point, as the two sides of a fold face, by t_out).
Image bruteForceImage(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const std::string& kind) {
  const ScalarTransfer transfer(tf, mesh.valueRange());
  const Integrator integrator(transfer, IntegratorSpec::parse(kind), 1.0);
  Image image(camera.width(), camera.height());
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      std::vector<Segment> segments = bruteForceSegments(mesh, camera.ray(x, y));
      sortDepthOrder(segments);
      RayColor colour;
      for (const Segment& s : segments) integrator.add(s, colour);
      float* out = image.pixel(x, y);
      out[0] = static_cast<float>(colour.r), out[1] = static_cast<float>(colour.g);
      out[2] = static_cast<float>(colour.b), out[3] = static_cast<float>(colour.a);
    }
  return image;
}

double maxAbsDifference(const Image& a, const Image& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.data().size(); ++i)
    worst = std::max(worst, std::fabs(static_cast<double>(a.data()[i]) - b.data()[i]));
  return worst;
}

RenderResult renderWith(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const std::string& kind) {
  RenderOptions options;
  options.integrator = IntegratorSpec::parse(kind);
  return render(mesh, camera, tf, options, PixelSet::fullFrame(camera.width(), camera.height()));
}

const TransferFunction& denseTf() {
  static const TransferFunction tf({{0.0, 0.1, 0.3, 1.0, 0.5}, {0.5, 0.2, 1.0, 0.3, 2.0}, {1.0, 1.0, 0.3, 0.1, 4.0}});
  return tf;
}

}  // namespace

TEST_CASE("A mesh folded over itself renders as every cell it holds, composited in depth order") {
  // The interior node at (0.5, 0.5, 0.5) pushed to z = 0.9, through the layer of nodes at 0.75:
  // the cells above it turn inside out and overlap their neighbours.
  const TetMesh mesh = movedBox([](Vec3& p) {
    if (std::fabs(p.x - 0.5) < 1e-9 && std::fabs(p.y - 0.5) < 1e-9 && std::fabs(p.z - 0.5) < 1e-9) p.z = 0.9;
  });
  REQUIRE(mesh.flippedCells() > 0);
  for (const ViewAngles& view : {ViewAngles{10, 5, 1}, ViewAngles{15, 70, 1}, ViewAngles{30, 20, 1}, ViewAngles{30, 20, 1, 40}}) {
    CAPTURE(view.azimuth);
    CAPTURE(view.elevation);
    CAPTURE(view.fov);
    const Camera camera = Camera::fitted(mesh.bounds(), 48, 48, view);
    for (const std::string kind : {"midpoint", "exact"}) {
      CAPTURE(kind);
      const RenderResult r = renderWith(mesh, camera, denseTf(), kind);
      CHECK(r.stats.recast_rays > 0);
      CHECK(maxAbsDifference(r.image, bruteForceImage(mesh, camera, denseTf(), kind)) < 1e-6);
    }
  }
}

TEST_CASE("Cells and nodes renumbered along the curve give the same image bit for bit, folded meshes and recast rays too") {
  const TetMesh folded = movedBox([](Vec3& p) {
    if (std::fabs(p.x - 0.5) < 1e-9 && std::fabs(p.y - 0.5) < 1e-9 && std::fabs(p.z - 0.5) < 1e-9) p.z = 0.9;
  });
  for (const TetMesh& mesh : {folded, makeDefaultScene()}) {
    TetMesh ordered = mesh;
    const std::vector<CellId> new_cell = orderAlongCurve(ordered);
    int moved = 0;
    for (CellId c = 0; c < mesh.numCells(); ++c) moved += new_cell[c] != c;
    CHECK(moved > mesh.numCells() / 2);  // the curve's order is not the generator's
    for (const ViewAngles& view : {ViewAngles{10, 5, 1}, ViewAngles{30, 20, 1}, ViewAngles{200, -50, 1.5, 40}}) {
      CAPTURE(view.azimuth);
      const Camera camera = Camera::fitted(mesh.bounds(), 40, 36, view);
      for (const std::string kind : {"midpoint", "exact"}) {
        CAPTURE(kind);
        const RenderResult a = renderWith(mesh, camera, denseTf(), kind), b = renderWith(ordered, camera, denseTf(), kind);
        CHECK(a.image.data() == b.image.data());
        CHECK(a.stats.steps == b.stats.steps);
        CHECK(a.stats.recast_rays == b.stats.recast_rays);
      }
    }
  }
}

TEST_CASE("Two solids pressed into each other composite their cells in depth order, not one solid after the other") {
  // Two boxes as one mesh, the second moved by about half a box along every axis (not by whole
  // cells, which would make cells coincide and their order a tie), so that their volumes overlap
  // and a ray enters the second before it has left the first.
  const TetMesh a = movedBox([](Vec3&) {});
  const TetMesh b = movedBox([](Vec3&) {}, {0.45, 0.37, 0.41});
  std::vector<Vec3> positions(a.positions().begin(), a.positions().end());
  positions.insert(positions.end(), b.positions().begin(), b.positions().end());
  std::vector<std::array<NodeId, 4>> cells(a.cells().begin(), a.cells().end());
  for (auto c : b.cells()) {
    for (NodeId& n : c) n += a.numNodes();
    cells.push_back(c);
  }
  std::vector<double> values(a.values().begin(), a.values().end());
  for (double v : b.values()) values.push_back(1.5 - v);  // the other end of the colour map
  TetMesh both(positions, cells, values, "s");
  buildFaceAdjacency(both);
  for (const ViewAngles& view : {ViewAngles{10, 5, 1}, ViewAngles{40, 25, 1}, ViewAngles{40, 25, 1, 30}}) {
    CAPTURE(view.azimuth);
    CAPTURE(view.fov);
    const Camera camera = Camera::fitted(both.bounds(), 48, 48, view);
    const RenderResult r = renderWith(both, camera, denseTf(), "exact");
    CHECK(r.stats.lost_rays == 0);
    CHECK(r.stats.recast_rays > 100);
    CHECK(maxAbsDifference(r.image, bruteForceImage(both, camera, denseTf(), "exact")) < 1e-6);
  }
}

TEST_CASE("A conforming mesh is never recast") {
  const TetMesh box = movedBox([](Vec3&) {});
  const TetMesh scene = makeDefaultScene();
  for (const TetMesh* mesh : {&box, &scene}) {
    for (const ViewAngles& view : {ViewAngles{0, 0, 1}, ViewAngles{30, 20, 1}, ViewAngles{30, 20, 1, 40}}) {
      const Camera camera = Camera::fitted(mesh->bounds(), 64, 64, view);
      const RenderResult r = renderWith(*mesh, camera, denseTf(), "midpoint");
      CAPTURE(mesh->numCells());
      CAPTURE(view.azimuth);
      CAPTURE(view.fov);
      CHECK(r.stats.lost_rays == 0);
      CHECK(r.stats.recast_rays == 0);
    }
  }
}

TEST_CASE("A recast ray through a cell the volume lacks is reported as a cut crossing") {
  // The folded box cut out without one of the cells at its fold: every recast pixel over that
  // cell must say the volume lacks it (RenderResult::cut_crossings), as a walk does when it
  // meets a cut face.
  const TetMesh mesh = movedBox([](Vec3& p) {
    if (std::fabs(p.x - 0.5) < 1e-9 && std::fabs(p.y - 0.5) < 1e-9 && std::fabs(p.z - 0.5) < 1e-9) p.z = 0.9;
  });
  REQUIRE(!mesh.foldFaces().empty());
  const Camera camera = Camera::fitted(mesh.bounds(), 48, 48, ViewAngles{30, 20, 1});
  int checked = 0;
  for (const CellFace& fold : mesh.foldFaces()) {
    std::vector<CellId> kept;
    for (CellId c = 0; c < mesh.numCells(); ++c)
      if (c != fold.cell) kept.push_back(c);
    const SubMesh part = extractSubMesh(mesh, kept);
    std::vector<std::uint8_t> cut(static_cast<size_t>(part.mesh.numCells()) * 4, 0);
    for (CellId c = 0; c < part.mesh.numCells(); ++c)
      for (int f = 0; f < 4; ++f) cut[static_cast<size_t>(c) * 4 + f] = part.cut_neighbors[c][f] != kNoCell;
    RenderOptions options;
    options.integrator = IntegratorSpec::parse("midpoint");
    options.inverted = std::span<const std::uint8_t>{};
    options.cut_faces = cut;
    const RenderResult r = render(part.mesh, camera, denseTf(), options, PixelSet::fullFrame(48, 48));
    // Pixels whose centre the missing cell's projection holds strictly: some of them are recast,
    // and then a cut face next to the missing cell must have been reported.
    if (r.stats.recast_rays == 0) continue;
    ++checked;
    bool lacks_reported = false;
    for (const CellFace& crossing : r.cut_crossings)
      lacks_reported = lacks_reported || part.cut_neighbors[crossing.cell][crossing.face] == fold.cell;
    CHECK(lacks_reported);
  }
  CHECK(checked > 0);
}

TEST_CASE("Any number of rendering threads gives the same image and counters") {
  const TetMesh scene = makeDefaultScene();
  const TetMesh folded = movedBox([](Vec3& p) {
    if (std::fabs(p.x - 0.5) < 1e-9 && std::fabs(p.y - 0.5) < 1e-9 && std::fabs(p.z - 0.5) < 1e-9) p.z = 0.9;
  });
  for (const TetMesh* mesh : {&scene, &folded}) {
    for (const std::string kind : {"midpoint", "exact"}) {
      CAPTURE(mesh->numCells());
      CAPTURE(kind);
      const Camera camera = Camera::fitted(mesh->bounds(), 61, 47, ViewAngles{30, 20, 1});
      RenderOptions options;
      options.integrator = IntegratorSpec::parse(kind);
      options.count_intersections = true;
      const RenderResult one = render(*mesh, camera, denseTf(), options, PixelSet::fullFrame(61, 47));
      for (const int threads : {2, 3, 8}) {
        CAPTURE(threads);
        options.threads = threads;
        const RenderResult many = render(*mesh, camera, denseTf(), options, PixelSet::fullFrame(61, 47));
        CHECK(test::sameBits(one.image, many.image));
        CHECK(one.intersections == many.intersections);
        CHECK(one.stats.samples == many.stats.samples);
        CHECK(one.stats.steps == many.stats.steps);
        CHECK(one.stats.rays == many.stats.rays);
        CHECK(one.stats.recast_rays == many.stats.recast_rays);
      }
    }
  }
  // A cut-out volume lists the same cut crossings on any number of threads.
  std::vector<CellId> kept;
  for (CellId c = 0; c < folded.numCells(); ++c)
    if (c % 7 != 3) kept.push_back(c);
  const SubMesh part = extractSubMesh(folded, kept);
  std::vector<std::uint8_t> cut(static_cast<size_t>(part.mesh.numCells()) * 4, 0);
  for (CellId c = 0; c < part.mesh.numCells(); ++c)
    for (int f = 0; f < 4; ++f) cut[static_cast<size_t>(c) * 4 + f] = part.cut_neighbors[c][f] != kNoCell;
  RenderOptions options;
  options.inverted = std::span<const std::uint8_t>{};
  options.cut_faces = cut;
  const Camera camera = Camera::fitted(folded.bounds(), 48, 48, ViewAngles{30, 20, 1});
  const RenderResult one = render(part.mesh, camera, denseTf(), options, PixelSet::fullFrame(48, 48));
  options.threads = 2;
  const RenderResult two = render(part.mesh, camera, denseTf(), options, PixelSet::fullFrame(48, 48));
  CHECK(!one.cut_crossings.empty());
  CHECK(one.cut_crossings == two.cut_crossings);
}
