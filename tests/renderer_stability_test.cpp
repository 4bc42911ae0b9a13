// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Numerical stability of the renderer on purpose-built extreme inputs: a transfer function with a
// jump inside 1e-6 of the range, cells whose scalar is constant (also a mesh whose whole value
// range is one number), and a layer of slivers 1e-12 thick inside a regular mesh, crossed at
// right angles, obliquely and along its plane.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "renderer/mesh/face_adjacency.h"
#include "renderer/generators.h"
#include "renderer/render.h"

using namespace pvr;

namespace {

RenderResult renderWith(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf,
                        const std::string& integrator) {
  RenderOptions options;
  options.integrator = IntegratorSpec::parse(integrator);
  return render(mesh, camera, tf, options, PixelSet::fullFrame(camera.width(), camera.height()));
}

double maxAbsDifference(const Image& a, const Image& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.data().size(); ++i)
    worst = std::max(worst, std::fabs(static_cast<double>(a.data()[i]) - b.data()[i]));
  return worst;
}

bool finite(const Image& image) {
  return std::all_of(image.data().begin(), image.data().end(), [](float v) { return std::isfinite(v); });
}

// Transparent up to t = 0.5, then a jump to extinction 4 per unit length within 1e-6.
TransferFunction stepTf() {
  return TransferFunction({{0.0, 0.2, 0.4, 1.0, 0.0}, {0.5, 0.2, 0.4, 1.0, 0.0}, {0.5 + 1e-6, 1.0, 0.5, 0.1, 4.0},
                           {1.0, 1.0, 0.5, 0.1, 4.0}});
}

double linearScalar(const Vec3& p) { return 0.3 * p.x + 0.5 * p.y + 0.2 * p.z; }

// A 4x4x3 box of hexes (5 tets each) whose nodes `move` places, given each node and its layer
// 0..3, with linearScalar at the moved nodes; no face adjacency yet.
TetMesh layeredBox(const std::function<void(Vec3&, int)>& move) {
  BoxMeshOptions three;
  three.nx = three.ny = 4;
  three.nz = 3;
  const TetMesh raw = makeBoxMesh(three);
  std::vector<Vec3> positions(raw.positions().begin(), raw.positions().end());
  for (Vec3& p : positions) move(p, static_cast<int>(std::lround(p.z * 3.0)));
  std::vector<double> values(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) values[i] = linearScalar(positions[i]);
  return TetMesh(positions, {raw.cells().begin(), raw.cells().end()}, values, "s");
}

}  // namespace

TEST_CASE("A step transfer function gives the closed form where the scalar is constant along rays") {
  // s = x on the unit box; looking down -z every ray sees one scalar value over a depth of 1.
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 6;
  o.scalar = [](const Vec3& p) { return p.x; };
  const TetMesh mesh = makeBoxMesh(o);
  const Camera camera = Camera::fitted(mesh.bounds(), 64, 64, {0, 0, 1});
  const TransferFunction tf = stepTf();
  for (const std::string integrator : {"midpoint", "samples:4", "exact"}) {
    CAPTURE(integrator);
    const RenderResult r = renderWith(mesh, camera, tf, integrator);
    REQUIRE(finite(r.image));
    CHECK(r.stats.lost_rays == 0);
    int checked = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const Ray ray = camera.ray(x, y);
        const double s = ray.origin.x;
        if (s <= 0.0 || s >= 1.0 || ray.origin.y <= 0.0 || ray.origin.y >= 1.0 || std::fabs(s - 0.5) < 1e-3) continue;
        const double alpha = s > 0.5 ? 1.0 - std::exp(-4.0) : 0.0;
        CHECK(r.image.pixel(x, y)[3] == doctest::Approx(alpha).epsilon(1e-6));
        ++checked;
      }
    CHECK(checked > 1000);
  }
}

TEST_CASE("A step transfer function crossed obliquely stays finite and exact matches the reference") {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 6;
  o.scalar = [](const Vec3& p) { return p.x; };
  const TetMesh mesh = makeBoxMesh(o);
  const Camera camera = Camera::fitted(mesh.bounds(), 48, 48, {60, 15, 1});
  const RenderResult exact = renderWith(mesh, camera, stepTf(), "exact");
  const RenderResult reference = renderWith(mesh, camera, stepTf(), "exact-reference");
  REQUIRE(finite(exact.image));
  CHECK(exact.stats.lost_rays == 0);
  CHECK(maxAbsDifference(exact.image, reference.image) < 1e-6);
}

TEST_CASE("Cells of constant scalar, and a mesh whose value range is a single number, render without NaN") {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 4;
  o.scalar = [](const Vec3&) { return 0.7; };
  const TetMesh mesh = makeBoxMesh(o);
  REQUIRE(mesh.valueRange().min == mesh.valueRange().max);
  const Camera camera = Camera::fitted(mesh.bounds(), 40, 40, {30, 20, 1});
  const TransferFunction tf = TransferFunction::preset("default").scaledExtinction(20.0);
  const RenderResult midpoint = renderWith(mesh, camera, tf, "midpoint");
  REQUIRE(finite(midpoint.image));
  // With one value per ray every integrator is exact: they must agree.
  for (const std::string integrator : {"samples:8", "exact", "exact-reference"}) {
    CAPTURE(integrator);
    const RenderResult r = renderWith(mesh, camera, tf, integrator);
    REQUIRE(finite(r.image));
    CHECK(maxAbsDifference(r.image, midpoint.image) < 1e-6);
  }
}

TEST_CASE("A layer of 1e-12-thick slivers inside a regular mesh loses no ray and changes the image by < 1e-5") {
  // Three layers of hexes whose middle one is squeezed to 1e-12 in z, against the same box in two
  // layers; the scalar is linear, so both meshes represent the same field.
  TetMesh slivers = layeredBox([](Vec3& p, int layer) { p.z = layer == 0 ? 0.0 : layer == 1 ? 0.5 : layer == 2 ? 0.5 + 1e-12 : 1.0; });
  const MeshReport report = buildFaceAdjacency(slivers);
  CHECK(report.conforming());
  double smallest = 1.0;
  for (CellId c = 0; c < slivers.numCells(); ++c) smallest = std::min(smallest, slivers.signedVolume(c));
  CHECK(smallest < 1e-12);

  BoxMeshOptions two;
  two.nx = two.ny = 4;
  two.nz = 2;
  two.scalar = linearScalar;
  const TetMesh plain = makeBoxMesh(two);
  const TransferFunction tf = TransferFunction::preset("default").scaledExtinction(5.0);
  // Across the layer, obliquely, and along its plane (azimuth 90: rays run along x at fixed z).
  for (const ViewAngles& view : {ViewAngles{0, 0, 1}, ViewAngles{35, 25, 1}, ViewAngles{90, 0, 1}}) {
    CAPTURE(view.azimuth);
    const Camera camera = Camera::fitted(plain.bounds(), 64, 64, view);
    // The upper layer's tets alternate differently in the two meshes, so only the exact
    // integral (independent of the split for a linear field) is compared; midpoint must still
    // walk through the slivers without losing a ray.
    for (const std::string integrator : {"midpoint", "exact"}) {
      CAPTURE(integrator);
      const RenderResult a = renderWith(slivers, camera, tf, integrator);
      CHECK(a.stats.lost_rays == 0);
      REQUIRE(finite(a.image));
      if (integrator != "exact") continue;
      const RenderResult b = renderWith(plain, camera, tf, integrator);
      CHECK(maxAbsDifference(a.image, b.image) < 1e-5);
    }
  }
}

TEST_CASE("A layer of exactly flat hexes in a mirrored grid, shifted or collapsed onto the layer below, loses no ray") {
  // The middle layer of a 4x4x3 box has zero thickness: its upper nodes either moved by 0.3 of a
  // hex in x within the plane, or put exactly on the nodes below (tets with two nodes at one
  // point). Five flat tets per hex. The box is mirrored (z downwards), so TetMesh flips every
  // solid tet but cannot tell for the flat ones, and the central tet of each flat hex has only
  // flat neighbours. invertedCells orients them outward from the solid layers, round by round;
  // voting each against its own (equally unoriented) neighbours lost rays here.
  for (const double shift : {0.3, 0.0}) {
    CAPTURE(shift);
    TetMesh flat = layeredBox([shift](Vec3& p, int layer) {
      if (layer == 2) p.x += shift / 4.0;
      p.z = layer == 0 ? 0.0 : layer == 1 || layer == 2 ? -0.5 : -1.0;
    });
    buildFaceAdjacency(flat);
    int zero = 0;
    for (CellId c = 0; c < flat.numCells(); ++c) zero += flat.signedVolume(c) == 0.0;
    CHECK(zero == 5 * 4 * 4);
    const TransferFunction tf = TransferFunction::preset("default").scaledExtinction(5.0);
    for (const ViewAngles& view : {ViewAngles{0, 0, 1}, ViewAngles{35, 25, 1}, ViewAngles{160, -40, 1}}) {
      CAPTURE(view.azimuth);
      const Camera camera = Camera::fitted(flat.bounds(), 64, 64, view);
      for (const std::string integrator : {"midpoint", "exact"}) {
        CAPTURE(integrator);
        const RenderResult a = renderWith(flat, camera, tf, integrator);
        CHECK(a.stats.lost_rays == 0);
        CHECK(finite(a.image));
      }
    }
  }
}
