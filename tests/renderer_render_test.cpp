// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The sequential renderer: exact predicates, camera, transfer function, traversal (watertight on
// axis-aligned rays, re-entry on a non-convex mesh, agreement with the brute-force locator), the
// integrators against closed forms, scale invariance and the image writers.
#include "renderer/render.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <set>
#include <tuple>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "renderer/camera.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/generators.h"
#include "renderer/image.h"
#include "renderer/integrator.h"
#include "renderer/predicates.h"
#include "renderer/transfer_function.h"
#include "renderer/traversal.h"
#include "renderer_test_util.h"

// stb_image reads the PNGs back; its functions static to this file.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

using namespace pvr;

namespace {

// The unit corner tetrahedron with s = z, seen from below (rays along +z), so a ray at (x, y)
// enters at z = 0 with s = 0 and leaves at z = 1 - x - y.
TetMesh cornerTet() {
  TetMesh mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}}, {0.0, 0.0, 0.0, 1.0}, "z");
  buildFaceAdjacency(mesh);
  return mesh;
}

Camera cameraFromBelow(int size) { return Camera({0.5, 0.5, -1.0}, {0, 0, 1}, {0, 1, 0}, 0.5, 0.5, size, size, 1.0); }

// r = t, g = 1 - t, b = 1/2, sigma = k t.
TransferFunction linearTf(double k) { return TransferFunction({{0.0, 0.0, 1.0, 0.5, 0.0}, {1.0, 1.0, 0.0, 0.5, k}}); }

// Closed form along a chord of length L with s = z from 0: T = exp(-k z^2 / 2),
// C_r = integral z k z T dz = I - L T(L), I = sqrt(pi / 2k) erf(L sqrt(k / 2)).
RayColor closedForm(double L, double k) {
  if (L <= 0.0) return {};
  const double T = std::exp(-0.5 * k * L * L);
  const double I = std::sqrt(std::numbers::pi / (2.0 * k)) * std::erf(L * std::sqrt(0.5 * k));
  const double alpha = 1.0 - T;
  const double r = I - L * T;
  return {r, alpha - r, 0.5 * alpha, alpha};
}

double maxErrorAgainstClosedForm(const Image& image, const Camera& camera, double k) {
  double worst = 0.0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Ray ray = camera.ray(x, y);
      const RayColor want = closedForm(1.0 - ray.origin.x - ray.origin.y, k);
      const float* got = image.pixel(x, y);
      worst = std::max({worst, std::abs(got[0] - want.r), std::abs(got[1] - want.g), std::abs(got[2] - want.b),
                        std::abs(got[3] - want.a)});
    }
  }
  return worst;
}

RenderResult renderAll(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf,
                       const std::string& integrator, bool counts = false) {
  RenderOptions options;
  options.integrator = IntegratorSpec::parse(integrator);
  options.count_intersections = counts;
  return render(mesh, camera, tf, options, PixelSet::fullFrame(camera.width(), camera.height()));
}

bool allFinite(const Image& image) {
  for (float v : image.data()) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("Spans in tile order: the same pixels, cut at tile columns, tile by tile and row by row inside a tile") {
  const int t = kTilePixels;
  const std::vector<PixelSpan> spans = {{0, 0, 3 * t + 5}, {1, t - 2, t + 2}, {t + 1, 5, 6}, {2, 2 * t, 2 * t + 1}};
  const std::vector<PixelSpan> tiled = inTileOrder(spans);
  std::set<std::pair<int, int>> before, after;
  for (const PixelSpan& s : spans)
    for (int x = s.x0; x < s.x1; ++x) before.insert({s.y, x});
  for (const PixelSpan& s : tiled) {
    CHECK(s.x0 / t == (s.x1 - 1) / t);  // within one tile column
    for (int x = s.x0; x < s.x1; ++x) CHECK(after.insert({s.y, x}).second);
  }
  CHECK(before == after);
  for (size_t i = 1; i < tiled.size(); ++i) {
    const auto key = [t](const PixelSpan& s) { return std::tuple(s.y / t, s.x0 / t, s.y, s.x0); };
    CHECK(key(tiled[i - 1]) < key(tiled[i]));
  }
  CHECK(sameTile(tiled[0], tiled[1]));  // rows 0 and 1 of the first tile
  CHECK(tiled[0].y == 0);
  CHECK(tiled[1].y == 1);
  CHECK(tiled[1].x0 == t - 2);
  CHECK(tiled[1].x1 == t);
}

TEST_CASE("The exact orientation predicate is antisymmetric and breaks ties consistently") {
  double det;
  // Exactly collinear (dyadic) points: the tie-break gives opposite signs for the two edge directions.
  CHECK(orient2dSign(0.0, 0.0, 1.0, 1.0, 0.5, 0.5, &det) == -orient2dSign(1.0, 1.0, 0.0, 0.0, 0.5, 0.5, &det));
  CHECK(orient2dSign(0.0, 0.0, 1.0, 1.0, 0.5, 0.5, &det) != 0);
  // Nearly collinear (0.1, 0.3, 0.7, 0.9 and 0.4, 0.6 are not exact in binary): the filter cannot
  // decide, the exact sign is still antisymmetric and agrees with the slow path.
  const int s = orient2dSign(0.1, 0.3, 0.7, 0.9, 0.4, 0.6, &det);
  CHECK(s == -orient2dSign(0.7, 0.9, 0.1, 0.3, 0.4, 0.6, &det));
  CHECK(orient2dSlow(0.1, 0.3, 0.7, 0.9, 0.4, 0.6) == s);
  CHECK(orient2dSlow(0.7, 0.9, 0.4, 0.6, 0.1, 0.3) == s);  // cyclic order keeps the sign
  // A point-like edge (an edge parallel to the rays) is the only zero.
  CHECK(orient2dSign(0.25, 0.5, 0.25, 0.5, 0.0, 0.0, &det) == 0);
  CHECK(orient2dSign(0.0, 0.0, 1.0, 0.0, 0.3, 1.0, &det) == 1);
}

TEST_CASE("A fitted camera looks down -z at 0,0 and down -x at azimuth 90") {
  Bounds box;
  box.extend({-1, -2, -3});
  box.extend({1, 2, 3});
  const Camera top = Camera::fitted(box, 100, 50, {0, 0, 1});
  CHECK(top.direction().z == doctest::Approx(-1.0));
  CHECK(top.up().y == doctest::Approx(1.0));
  CHECK(top.right().x == doctest::Approx(1.0));
  // The box's 2 x 4 face fits a 2:1 window with a thin margin.
  CHECK(top.halfHeight() == doctest::Approx(2.0 * 1.02));
  CHECK(top.halfWidth() == doctest::Approx(4.0 * 1.02));
  const Ray r = top.ray(0, 0);
  CHECK(length(r.direction) == doctest::Approx(1.0));
  CHECK(top.depth(r.origin) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(top.depth({0, 0, 3}) > 0.0);  // the whole box lies at positive t
  const Camera side = Camera::fitted(box, 64, 64, {90, 0, 1});
  CHECK(side.direction().x == doctest::Approx(-1.0));
  const Camera over = Camera::fitted(box, 64, 64, {0, 90, 1});
  CHECK(over.direction().y == doctest::Approx(-1.0));
}

TEST_CASE("A camera with another window keeps its rays' direction and start and scales the screen") {
  Bounds box;
  box.extend({-1, -2, -3});
  box.extend({1, 2, 3});
  for (const double fov : {0.0, 40.0}) {
    CAPTURE(fov);
    const Camera c = Camera::fitted(box, 80, 60, {30, 10, 1, fov});
    const Camera wide = c.withWindow(2.0 * c.halfWidth(), 2.0 * c.halfHeight());
    CHECK(wide.halfWidth() == doctest::Approx(2.0 * c.halfWidth()));
    CHECK(wide.direction().x == doctest::Approx(c.direction().x));
    CHECK(wide.up().y == doctest::Approx(c.up().y));
    CHECK(wide.eyeDistance() == c.eyeDistance());
    CHECK(wide.pixelCenter(7, 11).u == doctest::Approx(2.0 * c.pixelCenter(7, 11).u));
    CHECK(wide.pixelCenter(7, 11).v == doctest::Approx(2.0 * c.pixelCenter(7, 11).v));
    // A point's screen coordinates (world units) and depth stay; only the pixels they fall in change.
    CHECK(wide.project({0.3, 0.2, 0.1}).u == doctest::Approx(c.project({0.3, 0.2, 0.1}).u));
    CHECK(wide.depth({0.3, 0.2, 0.1}) == doctest::Approx(c.depth({0.3, 0.2, 0.1})));
    CHECK_THROWS_AS(c.withWindow(0.0, 1.0), std::invalid_argument);
  }
}

TEST_CASE("The default transfer function is the REFERENCE.md ramp") {
  const TransferFunction tf = TransferFunction::preset("default");
  auto at = [&](double t) { return tf.atNormalized(t); };
  CHECK(at(0.0).b == doctest::Approx(1.0));
  CHECK(at(0.0).sigma == doctest::Approx(0.0));
  CHECK(at(0.05).sigma == doctest::Approx(0.02));
  CHECK(at(0.25).g == doctest::Approx(1.0));
  CHECK(at(0.25).b == doctest::Approx(1.0));
  CHECK(at(0.25).sigma == doctest::Approx(0.10));
  CHECK(at(0.5).g == doctest::Approx(1.0));
  CHECK(at(0.5).r == doctest::Approx(0.0));
  CHECK(at(0.75).r == doctest::Approx(1.0));
  CHECK(at(0.75).g == doctest::Approx(1.0));
  CHECK(at(1.0).r == doctest::Approx(1.0));
  CHECK(at(1.0).sigma == doctest::Approx(0.60));
  CHECK(at(0.625).sigma == doctest::Approx(0.10 + 0.5 * (0.625 - 0.25) / 0.75));
  CHECK(at(2.0).sigma == doctest::Approx(0.60));  // clamped
  const ScalarTransfer bound(tf, {10.0, 20.0});
  CHECK(bound.at(12.5).sigma == doctest::Approx(0.10));
  CHECK(bound.at(-5.0).sigma == 0.0);
  CHECK_THROWS_AS(TransferFunction::preset("nope"), TransferFunctionError);
}

TEST_CASE("A transfer function file reads with comments and CRLF and names file and line on errors") {
  const std::filesystem::path dir = std::filesystem::path(PVR_TEST_DATA_DIR) / "tf";
  const TransferFunction tf = TransferFunction::readFile(dir / "crlf_and_comments.tf");
  REQUIRE(tf.points().size() == 3);
  CHECK(tf.atNormalized(0.75).sigma == doctest::Approx(3.0));

  auto messageOf = [&](const std::string& name) {
    try {
      TransferFunction::readFile(dir / name);
    } catch (const TransferFunctionError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  struct Case {
    const char* file;
    const char* where;  // file:line
    const char* what;
  };
  const Case cases[] = {{"missing_sigma.tf", "missing_sigma.tf:2:", "found 4 fields"},
                        {"extra_field.tf", "extra_field.tf:2:", "found 6 fields"},
                        {"t_not_increasing.tf", "t_not_increasing.tf:2:", "increase"},
                        {"sigma_not_a_number.tf", "sigma_not_a_number.tf:2:", "'zero'"},
                        {"sigma_infinite.tf", "sigma_infinite.tf:1:", "finite"},
                        {"negative_sigma.tf", "negative_sigma.tf:1:", "sigma"},
                        {"colour_above_one.tf", "colour_above_one.tf:1:", "colour"},
                        {"t_above_one.tf", "t_above_one.tf:2:", "[0, 1]"},
                        {"no_points.tf", "no_points.tf", "no control points"}};
  for (const Case& c : cases) {
    CAPTURE(c.file);
    const std::string m = messageOf(c.file);
    CHECK(m.find(c.where) != std::string::npos);
    CHECK(m.find(c.what) != std::string::npos);
  }
  CHECK_THROWS_AS(TransferFunction::readFile(dir / "missing.tf"), TransferFunctionError);
  CHECK_THROWS_AS(TransferFunction::load("no_such_preset_or_file"), TransferFunctionError);
  CHECK(TransferFunction::load("default").points().size() == 6);
}

TEST_CASE("Exact integration of a linear field in one tetrahedron matches the closed form") {
  const TetMesh mesh = cornerTet();
  const Camera camera = cameraFromBelow(24);
  for (double k : {0.5, 3.0, 20.0}) {
    CAPTURE(k);
    const RenderResult result = renderAll(mesh, camera, linearTf(k), "exact");
    CHECK(result.stats.lost_rays == 0);
    CHECK(maxErrorAgainstClosedForm(result.image, camera, k) < 1e-6);
  }
}

TEST_CASE("Cell data rendered constant: each cell's own value along its whole chord, the node values unused") {
  // The corner tet with s = z at the nodes but the cell value c: along a chord of length L,
  // alpha = 1 - exp(-k c L) and the colour (c, 1 - c, 1/2) alpha, for every integrator.
  TetMesh mesh = cornerTet();
  const double c = 0.3, k = 4.0;
  mesh.setCellValues({c});
  CHECK(mesh.valueRange().min == c);
  CHECK(mesh.valueRange().max == c);
  const Camera camera = cameraFromBelow(24);
  RenderOptions options;
  options.range = ValueRange{0.0, 1.0};  // the transfer function's span, not the single value
  for (const char* integrator : {"exact", "midpoint", "adaptive:1e-6", "samples:3"}) {
    CAPTURE(integrator);
    options.integrator = IntegratorSpec::parse(integrator);
    const RenderResult result = render(mesh, camera, linearTf(k), options, PixelSet::fullFrame(24, 24));
    CHECK(result.stats.lost_rays == 0);
    double worst = 0.0;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 24; ++x) {
        const Ray ray = camera.ray(x, y);
        const double chord = std::max(0.0, 1.0 - ray.origin.x - ray.origin.y);
        const double alpha = 1.0 - std::exp(-k * c * chord);
        const float* got = result.image.pixel(x, y);
        worst = std::max({worst, std::abs(got[0] - c * alpha), std::abs(got[1] - (1.0 - c) * alpha),
                          std::abs(got[2] - 0.5 * alpha), std::abs(got[3] - alpha)});
      }
    }
    CHECK(worst < 1e-6);
  }
  // Setting the node scalar again drops the cell values: the field is interpolated once more.
  mesh.setScalar({0.0, 0.0, 0.0, 1.0}, "z");
  CHECK(mesh.cellValues().empty());
  CHECK(mesh.valueRange().max == 1.0);
  CHECK_THROWS_AS(mesh.setCellValues({0.1, 0.2}), std::invalid_argument);
  CHECK_THROWS_AS(mesh.setCellValues({NAN}), std::invalid_argument);
}

TEST_CASE("Cell values follow the cells through renumbering and sub-meshes") {
  TetMesh mesh = makeDefaultScene();
  std::vector<double> values(static_cast<size_t>(mesh.numCells()));
  for (CellId c = 0; c < mesh.numCells(); ++c) values[c] = 0.25 + 0.5 * ((c * 7) % 11) / 10.0;
  mesh.setCellValues(values);
  const Camera camera = Camera::fitted(mesh.bounds(), 40, 40, {30, 20, 1.0});
  const TransferFunction tf = TransferFunction::load("scene");
  const RenderResult before = renderAll(mesh, camera, tf, "exact");
  // Reversed cell order: every value moves with its cell, so the image stays bit for bit.
  std::vector<CellId> new_cell(values.size());
  std::vector<NodeId> new_node(static_cast<size_t>(mesh.numNodes()));
  for (size_t c = 0; c < new_cell.size(); ++c) new_cell[c] = static_cast<CellId>(new_cell.size() - 1 - c);
  for (size_t n = 0; n < new_node.size(); ++n) new_node[n] = static_cast<NodeId>(n);
  TetMesh renumbered = mesh;
  renumbered.renumber(new_cell, new_node);
  for (size_t c = 0; c < values.size(); ++c) CHECK(renumbered.cellValues()[new_cell[c]] == values[c]);
  const RenderResult after = renderAll(renumbered, camera, tf, "exact");
  CHECK(after.image.data() == before.image.data());
  // A sub-mesh keeps its cells' values.
  const std::vector<CellId> some = {5, 2, 9};
  const SubMesh sub = extractSubMesh(mesh, some);
  REQUIRE(sub.mesh.cellValues().size() == 3);
  for (size_t i = 0; i < some.size(); ++i) CHECK(sub.mesh.cellValues()[i] == values[some[i]]);
  // And the image differs from the interpolated node field: the cells show.
  TetMesh nodes_only = makeDefaultScene();
  CHECK(renderAll(nodes_only, camera, tf, "exact").image.data() != before.image.data());
}

TEST_CASE("samples:N converges toward the exact result and samples:1 is midpoint") {
  const TetMesh mesh = cornerTet();
  const Camera camera = cameraFromBelow(16);
  const TransferFunction tf = linearTf(3.0);
  double previous = 1.0;
  for (int n : {1, 4, 16, 64}) {
    CAPTURE(n);
    const double error =
        maxErrorAgainstClosedForm(renderAll(mesh, camera, tf, "samples:" + std::to_string(n)).image, camera, 3.0);
    CHECK(error < 0.3 * previous);
    previous = error;
  }
  CHECK(previous < 1e-3);
  CHECK(maxDifference(renderAll(mesh, camera, tf, "samples:1").image, renderAll(mesh, camera, tf, "midpoint").image) ==
        0.0);
}

TEST_CASE("An extinction of 1e6 saturates the opacity at 1 without NaN") {
  const TetMesh mesh = cornerTet();
  const Camera camera = cameraFromBelow(16);
  const TransferFunction tf({{0.0, 0.2, 0.4, 0.6, 1e6}, {1.0, 0.8, 0.6, 0.4, 1e6}});
  const TransferFunction ramp({{0.0, 0.2, 0.4, 0.6, 0.0}, {1.0, 0.8, 0.6, 0.4, 1e6}});
  for (const TransferFunction* f : {&tf, &ramp}) {
    for (const char* integrator : {"midpoint", "samples:8", "exact"}) {
      CAPTURE(integrator);
      const RenderResult result = renderAll(mesh, camera, *f, integrator);
      CHECK(allFinite(result.image));
      for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
          const Ray ray = camera.ray(x, y);
          const float* p = result.image.pixel(x, y);
          for (int c = 0; c < 4; ++c) CHECK(p[c] <= 1.0f);
          if (1.0 - ray.origin.x - ray.origin.y > 0.05) CHECK(p[3] == doctest::Approx(1.0).epsilon(1e-6));
        }
      }
    }
  }
}

TEST_CASE("Rays along the faces and edges of a convex box mesh give one segment per pixel and lose none") {
  // Pixel centres at multiples of 1/8 (exact doubles) hit every grid line of a 4 x 4 x 4 box.
  struct View {
    Vec3 dir, up;
  };
  const View views[] = {{{0, 0, -1}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {0, 0, 1}},
                        {{-1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {1, 0, 0}}, {{0, -1, 0}, {0, 0, 1}}};
  const double sigma = 0.7;
  const TransferFunction tf({{0.0, 1.0, 1.0, 1.0, sigma}});
  for (HexSplit split : {HexSplit::kFive, HexSplit::kSix}) {
    BoxMeshOptions o;
    o.split = split;
    o.scalar = [](const Vec3& p) { return p.x + 2.0 * p.y + 3.0 * p.z; };
    const TetMesh mesh = makeBoxMesh(o);
    CHECK(boundaryIsConvex(mesh));
    for (const View& view : views) {
      CAPTURE(view.dir.x);
      CAPTURE(view.dir.y);
      CAPTURE(view.dir.z);
      const Camera camera({0.5, 0.5, 0.5}, view.dir, view.up, 0.5625, 0.5625, 9, 9, 2.0);
      const RenderResult result = renderAll(mesh, camera, tf, "exact", true);
      CHECK(result.stats.lost_rays == 0);
      CHECK(result.stats.convex);
      for (int y = 0; y < 9; ++y) {
        for (int x = 0; x < 9; ++x) {
          const ScreenPoint q = camera.pixelCenter(x, y);
          const std::uint32_t walks = result.segment_counts[y * 9 + x];
          const bool inside = std::abs(q.u) < 0.5 && std::abs(q.v) < 0.5;
          const bool outside = std::abs(q.u) > 0.5 || std::abs(q.v) > 0.5;
          CAPTURE(x);
          CAPTURE(y);
          if (inside) CHECK(walks == 1);
          if (outside) CHECK(walks == 0);
          CHECK(walks <= 1);
          // A full chord of length 1, crossed exactly once, whatever the pixel's edge situation.
          if (walks == 1) CHECK(result.image.pixel(x, y)[3] == doctest::Approx(-std::expm1(-sigma)).epsilon(1e-6));
        }
      }
    }
    // Fitted cameras along the axes and a diagonal view.
    for (ViewAngles v :
         {ViewAngles{0, 0, 1}, ViewAngles{90, 0, 1}, ViewAngles{0, 90, 1}, ViewAngles{45, 35.264389682754654, 1}}) {
      const Camera camera = Camera::fitted(mesh.bounds(), 40, 40, v);
      const RenderResult result = renderAll(mesh, camera, tf, "midpoint", true);
      CHECK(result.stats.lost_rays == 0);
      CHECK(result.stats.segments == result.stats.rays);
      CHECK(result.stats.rays > 0);
    }
  }
}

TEST_CASE("The non-convex default scene renders without losing a ray and re-enters where the ring folds back") {
  const TetMesh mesh = makeDefaultScene();
  CHECK_FALSE(boundaryIsConvex(mesh));
  const TransferFunction tf = TransferFunction::preset("default");
  for (ViewAngles v : {ViewAngles{0, 0, 1}, ViewAngles{0, 90, 1}, ViewAngles{30, 20, 1}, ViewAngles{90, 0, 1}}) {
    CAPTURE(v.azimuth);
    CAPTURE(v.elevation);
    const Camera camera = Camera::fitted(mesh.bounds(), 64, 64, v);
    const RenderResult result = renderAll(mesh, camera, tf, "midpoint", true);
    CHECK(result.stats.lost_rays == 0);
    CHECK(result.stats.steps == result.stats.samples);
    if (v.elevation == 90 || v.azimuth == 90) CHECK(result.stats.segments > result.stats.rays);  // through the hole
    CHECK(allFinite(result.image));
  }
}

TEST_CASE("A zero-volume cell between two differently split halves is passed through, whatever its node order") {
  // An octahedron: the upper half splits the middle square along p0-p2, the lower half along
  // p1-p3, and a flat tet fills the gap between them. Its volume cannot tell its orientation:
  // {0, 2, 1, 3} matches its neighbours' faces, {0, 1, 2, 3} is the mirror image (invertedCells).
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}, {0.5, 0.5, -1}};
  for (const bool mirrored : {false, true}) {
    CAPTURE(mirrored);
    const std::array<NodeId, 4> flat = mirrored ? std::array<NodeId, 4>{0, 1, 2, 3} : std::array<NodeId, 4>{0, 2, 1, 3};
    TetMesh mesh(p, {{0, 1, 2, 4}, {0, 2, 3, 4}, {0, 1, 3, 5}, {1, 2, 3, 5}, flat}, {0, 1, 2, 3, 4, 5}, "id");
    const MeshReport report = buildFaceAdjacency(mesh);
    CHECK(invertedCells(mesh).size() == (mirrored ? 5u : 0u));
    REQUIRE(report.zero_volume_cells == 1);
    REQUIRE(report.boundary_faces == 8);
    const double sigma = 0.9;
    const TransferFunction tf({{0.0, 1.0, 1.0, 1.0, sigma}});
    // Rays in general position: the brute-force twin counts a ray lying in a shared face twice.
    const Camera cameras[] = {Camera({0.5123, 0.5371, 2.0}, {0, 0, -1}, {0, 1, 0}, 0.6, 0.6, 17, 17, 3.0),
                              Camera::fitted(mesh.bounds(), 17, 17, {20, 30, 1}),
                              Camera::fitted(mesh.bounds(), 16, 16, {0, 90, 1})};
    for (const Camera& camera : cameras) {
      CAPTURE(camera.direction().y);
      const RenderResult result = renderAll(mesh, camera, tf, "exact", true);
      CHECK(result.stats.lost_rays == 0);
      CHECK(result.stats.segments == result.stats.rays);
      const int w = camera.width();
      int through_flat = 0;
      for (int y = 0; y < camera.height(); ++y) {
        for (int x = 0; x < w; ++x) {
          double chord = 0.0;
          for (const Segment& s : bruteForceSegments(mesh, camera.ray(x, y))) chord += s.t_out - s.t_in;
          CHECK(result.image.pixel(x, y)[3] == doctest::Approx(-std::expm1(-sigma * chord)).epsilon(1e-6));
          through_flat += result.intersections[y * w + x] == 3;  // upper cell, flat cell, lower cell
        }
      }
      if (camera.direction().z == -1.0) CHECK(through_flat > 0);
    }
  }
}

TEST_CASE("The cell walk agrees with the brute-force locator on the default scene") {
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  const Camera camera = Camera::fitted(mesh.bounds(), 24, 24, {20, 70, 1});
  const ProjectedMesh projected(mesh, camera);
  std::vector<std::uint8_t> mask(24 * 24, 1);
  EntryTable entries;
  entries.build(projected, mask);
  // The scene is not convex: some rays enter twice, and their hits come front to back, each at
  // the depth of its face.
  REQUIRE(entries.pixelsWithSeveral() > 0);
  int several = 0;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 24; ++x) {
      const EntryHits hits = entries.at(y * 24 + x);
      if (hits.size() < 2) continue;
      ++several;
      for (const EntryHit* h = hits.begin(); h != hits.end(); ++h) {
        CHECK(h->t == entryDepth(projected, camera.pixelCenter(x, y), *h));
        if (h != hits.begin()) CHECK((h - 1)->t <= h->t);
      }
    }
  }
  CHECK(several == entries.pixelsWithSeveral());
  int compared = 0;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 24; ++x) {
      double walked = 0.0;
      int cells = 0;
      for (const EntryHit& hit : entries.at(y * 24 + x)) {
        CellWalker walker(projected, camera.pixelCenter(x, y), hit, mesh.numCells() + 1);
        Segment s;
        while (walker.next(s)) {
          walked += s.t_out - s.t_in;
          cells += s.t_out - s.t_in > 1e-9;
        }
        CHECK_FALSE(walker.lost());
      }
      double brute = 0.0;
      int brute_cells = 0;
      for (const Segment& s : bruteForceSegments(mesh, camera.ray(x, y))) {
        brute += s.t_out - s.t_in;
        brute_cells += s.t_out - s.t_in > 1e-9;
      }
      CAPTURE(x);
      CAPTURE(y);
      CHECK(walked == doctest::Approx(brute).epsilon(1e-9));
      CHECK(cells == brute_cells);
      compared += brute > 0.0;
    }
  }
  CHECK(compared > 100);
}

TEST_CASE("The entry table holds exactly the front-facing boundary faces each pixel centre lies in") {
  // Against every (pixel, boundary face) pair tested with the same predicates, no box and no rows:
  // zoomed out, fitted, and zoomed in until faces reach far off the image (where the row scan's
  // crossings are computed from coordinates thousands of pixels away), orthographic and perspective.
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  const int n = 40;
  const ViewAngles views[] = {{20, 70, 0.5, 0}, {35, 25, 1, 0},  {80, 40, 1, 30},  {0, 90, 9, 0},
                              {90, 0, 9, 0},    {45, 45, 9, 0},  {60, 10, 20, 0}, {30, 20, 6, 60}};
  for (const ViewAngles& view : views) {
    CAPTURE(view.zoom);
    CAPTURE(view.fov);
    const Camera camera = Camera::fitted(mesh.bounds(), n, n, view);
    const ProjectedMesh projected(mesh, camera);
    std::vector<std::uint8_t> mask(n * n, 1);
    EntryTable entries;
    entries.build(projected, mask);
    std::int64_t hits = 0;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const ScreenPoint q = camera.pixelCenter(x, y);
        std::vector<std::pair<CellId, int>> expected;
        for (const CellFace& bf : mesh.boundaryFaces()) {
          const auto fn = mesh.faceNodes(bf.cell, bf.face);
          const bool flip = projected.inverted() && projected.inverted()[bf.cell] != 0;
          const ProjectedNode& a = projected.node(fn[0]);
          const ProjectedNode& b = projected.node(fn[flip ? 2 : 1]);
          const ProjectedNode& c = projected.node(fn[flip ? 1 : 2]);
          double w;
          if (orient2dSign(a.u, a.v, b.u, b.v, c.u, c.v, &w) <= 0) continue;
          if (orient2dSign(b.u, b.v, c.u, c.v, q.u, q.v, &w) <= 0) continue;
          if (orient2dSign(c.u, c.v, a.u, a.v, q.u, q.v, &w) <= 0) continue;
          if (orient2dSign(a.u, a.v, b.u, b.v, q.u, q.v, &w) <= 0) continue;
          expected.emplace_back(bf.cell, bf.face);
        }
        std::vector<std::pair<CellId, int>> got;
        for (const EntryHit& h : entries.at(static_cast<std::int64_t>(y) * n + x)) got.emplace_back(h.cell, h.face);
        std::sort(expected.begin(), expected.end());
        std::sort(got.begin(), got.end());
        CAPTURE(x);
        CAPTURE(y);
        CHECK(got == expected);
        hits += static_cast<std::int64_t>(expected.size());
      }
    }
    CHECK(hits > 0);
  }
}

TEST_CASE("Scaling the scene by 1e-6 or 1e6 with extinction scaled back leaves the image unchanged") {
  const TransferFunction tf = TransferFunction::preset("default").scaledExtinction(10.0);
  const TetMesh unit = makeDefaultScene({1.0, 4});
  for (const char* integrator : {"midpoint", "exact"}) {
    const Image reference = renderAll(unit, Camera::fitted(unit.bounds(), 40, 40, {30, 20, 1}), tf, integrator).image;
    for (double scale : {1e-6, 1e6}) {
      CAPTURE(scale);
      const TetMesh scaled = makeDefaultScene({scale, 4});
      const RenderResult result = renderAll(scaled, Camera::fitted(scaled.bounds(), 40, 40, {30, 20, 1}),
                                            tf.scaledExtinction(1.0 / scale), integrator);
      CHECK(result.stats.lost_rays == 0);
      CHECK(maxDifference(reference, result.image) < 1e-5);
    }
  }
}

TEST_CASE("Rendering a rectangle fills exactly its pixels and matches the full frame there") {
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  const Camera camera = Camera::fitted(mesh.bounds(), 32, 32, {10, 30, 1});
  const TransferFunction tf = TransferFunction::preset("default");
  const RenderResult full = renderAll(mesh, camera, tf, "midpoint");
  RenderOptions options;
  const RenderResult part = render(mesh, camera, tf, options, PixelSet::rectangle(8, 4, 20, 30));
  CHECK(part.stats.pixels == 12 * 26);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      const bool in = x >= 8 && x < 20 && y >= 4 && y < 30;
      for (int c = 0; c < 4; ++c) CHECK(part.image.pixel(x, y)[c] == (in ? full.image.pixel(x, y)[c] : 0.0f));
    }
  }
  CHECK_THROWS_AS(render(mesh, camera, tf, options, PixelSet::rectangle(0, 0, 33, 1)), std::invalid_argument);
}

TEST_CASE("A frame drawn in a recycled canvas equals one drawn in a fresh image") {
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  const Camera camera = Camera::fitted(mesh.bounds(), 32, 32, {10, 30, 1});
  const TransferFunction tf = TransferFunction::preset("default");
  const RenderOptions options;
  const PixelSet part = PixelSet::rectangle(8, 4, 20, 30);
  const RenderResult fresh = render(mesh, camera, tf, options, part);
  // The last frame's image, bigger and drawn all over: nothing of it may show through, and the
  // result has the camera's size.
  RenderResult last = render(mesh, Camera::fitted(mesh.bounds(), 40, 36, {80, 10, 1}), tf, options,
                             PixelSet::fullFrame(40, 36));
  const size_t last_capacity = last.image.data().capacity();
  const RenderResult reused = render(mesh, camera, tf, options, part, std::move(last.image));
  CHECK(reused.image.width() == 32);
  CHECK(reused.image.height() == 32);
  CHECK(sameBits(reused.image, fresh.image));
  CHECK(reused.image.data().capacity() == last_capacity);  // the storage was reused, not reallocated
}

TEST_CASE("Early ray termination stops rays once opaque enough") {
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  const Camera camera = Camera::fitted(mesh.bounds(), 32, 32, {0, 90, 1});
  const TransferFunction tf = TransferFunction::preset("default").scaledExtinction(50.0);
  RenderOptions off, on;
  on.ert = 0.9;
  const auto pixels = PixelSet::fullFrame(32, 32);
  const RenderResult a = render(mesh, camera, tf, off, pixels);
  const RenderResult b = render(mesh, camera, tf, on, pixels);
  CHECK(b.stats.terminated_rays > 0);
  CHECK(b.stats.samples < a.stats.samples);
  CHECK(maxDifference(a.image, b.image) < 0.1 + 1e-6);  // what is left behind at most 1 - ert
}

TEST_CASE("Images write as PNG and PFM through a temporary name") {
  test::TempDir dir;
  Image image(3, 2);
  image.pixel(0, 0)[0] = 1.0f;
  image.pixel(2, 1)[2] = 0.5f;
  image.write(dir.file("a.png"));
  image.write(dir.file("a.pfm"));
  const std::string png = test::readText(dir.file("a.png"));
  CHECK(png.substr(1, 3) == "PNG");
  const std::string pfm = test::readText(dir.file("a.pfm"));
  CHECK(pfm.rfind("PF\n3 2\n-1.0\n", 0) == 0);
  CHECK(pfm.size() == std::string("PF\n3 2\n-1.0\n").size() + 3 * 2 * 3 * sizeof(float));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.file(""))) files += entry.is_regular_file();
  CHECK(files == 2);
  CHECK_THROWS_AS(image.write(dir.file("a.jpg")), ImageError);
  CHECK_THROWS_AS(image.write(dir.file("missing/a.png")), ImageError);
}

TEST_CASE("A PNG is written over the background colour, or with the opacity as alpha for a transparent one") {
  test::TempDir dir;
  Image image(2, 1);
  float* p = image.pixel(0, 0);  // premultiplied: red 0.25 at opacity 0.5
  p[0] = 0.25f;
  p[3] = 0.5f;
  struct Want {
    const char* background;
    int channels;
    std::array<int, 4> first, second;  // the two pixels as read back
  };
  const Want wants[] = {
      {"black", 3, {64, 0, 0, 0}, {0, 0, 0, 0}},
      {"white", 3, {191, 128, 128, 0}, {255, 255, 255, 0}},
      {"0.2,0.4,1", 3, {89, 51, 128, 0}, {51, 102, 255, 0}},
      {"transparent", 4, {128, 0, 0, 128}, {0, 0, 0, 0}},
  };
  for (const Want& want : wants) {
    CAPTURE(want.background);
    const std::optional<Background> background = parseBackground(want.background);
    REQUIRE(background.has_value());
    image.write(dir.file("b.png"), *background);
    int w = 0, h = 0, channels = 0;
    unsigned char* pixels = stbi_load(dir.file("b.png").c_str(), &w, &h, &channels, 0);
    REQUIRE(pixels != nullptr);
    CHECK(w == 2);
    CHECK(channels == want.channels);
    for (int c = 0; c < channels; ++c) {
      CHECK(pixels[c] == want.first[c]);
      CHECK(pixels[channels + c] == want.second[c]);
    }
    stbi_image_free(pixels);
  }
  // The PFM takes the colour over the background too; black leaves it as it is.
  image.write(dir.file("w.pfm"), *parseBackground("white"));
  const std::string pfm = test::readText(dir.file("w.pfm"));
  float first[3];
  std::memcpy(first, pfm.data() + std::string("PF\n2 1\n-1.0\n").size(), sizeof first);
  CHECK(first[0] == 0.75f);
  CHECK(first[1] == 0.5f);
  for (const char* bad : {"pink", "1,1", "1,1,1,1", "0.5,-0.1,0", "2,0,0", ""}) CHECK_FALSE(parseBackground(bad).has_value());
}

TEST_CASE("A perspective walk agrees with the brute-force locator in distance and scalar") {
  // The walk interpolates -D/z and s·D/z on the screen; the brute force intersects the eye's ray
  // with every cell in world space. Both must give the same cells, distances and scalars.
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  for (const ViewAngles& view : {ViewAngles{20, 70, 1, 60}, ViewAngles{-35, 10, 1.4, 25}}) {
    const Camera camera = Camera::fitted(mesh.bounds(), 24, 24, view);
    REQUIRE(camera.perspective());
    const ProjectedMesh projected(mesh, camera);
    std::vector<std::uint8_t> mask(24 * 24, 1);
    EntryTable entries;
    entries.build(projected, mask);
    int compared = 0, wrong = 0;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 24; ++x) {
        const ScreenPoint q = camera.pixelCenter(x, y);
        std::vector<Segment> walked;
        for (const EntryHit& hit : entries.at(y * 24 + x)) {
          CellWalker walker(projected, q, hit, mesh.numCells() + 1);
          Segment s;
          while (walker.next(s)) {
            perspectiveSegment(s, camera.rayLengthScale(q) * camera.eyeDistance());
            if (s.t_out - s.t_in > 1e-9) walked.push_back(s);
          }
          CHECK_FALSE(walker.lost());
        }
        std::vector<Segment> brute;
        for (const Segment& s : bruteForceSegments(mesh, camera.ray(x, y)))
          if (s.t_out - s.t_in > 1e-9) brute.push_back(s);
        CAPTURE(x);
        CAPTURE(y);
        REQUIRE(walked.size() == brute.size());
        for (size_t i = 0; i < brute.size(); ++i) {
          wrong += walked[i].cell != brute[i].cell;
          wrong += std::abs(walked[i].t_in - brute[i].t_in) > 1e-9 * (1.0 + brute[i].t_in);
          wrong += std::abs(walked[i].t_out - brute[i].t_out) > 1e-9 * (1.0 + brute[i].t_out);
          wrong += std::abs(walked[i].s_in - brute[i].s_in) > 1e-9;
          wrong += std::abs(walked[i].s_out - brute[i].s_out) > 1e-9;
        }
        compared += !brute.empty();
      }
    }
    CHECK(wrong == 0);
    CHECK(compared > 100);
  }
}

TEST_CASE("A perspective image of a constant box has the opacity of each eye ray's chord") {
  BoxMeshOptions o;
  o.scalar = [](const Vec3&) { return 0.5; };
  const TetMesh mesh = makeBoxMesh(o);  // the unit cube
  const double sigma = 1.3;
  const TransferFunction tf({{0.0, 1.0, 1.0, 1.0, sigma}, {1.0, 1.0, 1.0, 1.0, sigma}});
  const Camera camera = Camera::fitted(mesh.bounds(), 32, 32, {30, 25, 1.0, 50});
  RenderOptions options;
  options.integrator = IntegratorSpec::parse("exact");
  const RenderResult result = render(mesh, camera, tf, options, PixelSet::fullFrame(32, 32));
  CHECK(result.stats.lost_rays == 0);
  double worst = 0.0;
  int hit = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      // Slab intersection of the eye's ray with [0, 1]^3.
      const Ray ray = camera.ray(x, y);
      double t0 = -INFINITY, t1 = INFINITY;
      const double o3[3] = {ray.origin.x, ray.origin.y, ray.origin.z}, d3[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
      for (int a = 0; a < 3; ++a) {
        const double ta = (0.0 - o3[a]) / d3[a], tb = (1.0 - o3[a]) / d3[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
      }
      const double chord = std::max(0.0, t1 - t0);
      hit += chord > 0.0;
      worst = std::max(worst, std::abs(result.image.pixel(x, y)[3] - (1.0 - std::exp(-sigma * chord))));
    }
  }
  CHECK(hit > 200);
  CHECK(worst < 1e-6);
}

TEST_CASE("A perspective eye inside the mesh and a bad field of view are refused with a reason") {
  const TetMesh mesh = makeDefaultScene({1.0, 4});
  const Vec3 centre = 0.5 * (mesh.bounds().lo + mesh.bounds().hi);
  const Camera inside(centre, {0, 0, -1}, {0, 1, 0}, 0.1, 0.1, 8, 8, 0.0, 0.05);
  CHECK_THROWS_WITH_AS(render(mesh, inside, TransferFunction::load("default"), RenderOptions{}, PixelSet::fullFrame(8, 8)),
                       doctest::Contains("behind the eye"), std::invalid_argument);
  CHECK_THROWS_AS(Camera::fitted(mesh.bounds(), 8, 8, {0, 0, 1, 180}), std::invalid_argument);
  CHECK_THROWS_AS(Camera::fitted(mesh.bounds(), 8, 8, {0, 0, 1, -5}), std::invalid_argument);
  const Camera ortho = Camera::fitted(mesh.bounds(), 8, 8, {0, 0, 1, 0});
  CHECK_FALSE(ortho.perspective());
}

TEST_CASE("The entry depth of each pixel is where its ray meets the box, orthographic and perspective") {
  BoxMeshOptions box;
  box.nx = box.ny = box.nz = 2;
  box.scalar = [](const Vec3& p) { return p.x + p.y + p.z; };
  TetMesh mesh = makeBoxMesh(box);
  buildFaceAdjacency(mesh);
  const TransferFunction tf = TransferFunction::preset("default");
  for (double fov : {0.0, 40.0}) {
    CAPTURE(fov);
    // At 0,0 the camera looks down -z: every ray that hits enters through the face z = 1.
    const Camera camera = Camera::fitted(mesh.bounds(), 24, 20, ViewAngles{0, 0, 1, fov});
    RenderOptions options;
    options.record_depth = true;
    const RenderResult r = render(mesh, camera, tf, options, PixelSet::fullFrame(24, 20));
    REQUIRE(r.entry_depth.size() == 24u * 20u);
    int hits = 0, misses = 0;
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 24; ++x) {
        const float depth = r.entry_depth[static_cast<size_t>(y) * 24 + x];
        const Ray ray = camera.ray(x, y);
        const double t = (1.0 - ray.origin.z) / ray.direction.z;  // the ray parameter at z = 1
        const Vec3 p = ray.origin + t * ray.direction;
        const bool inside = p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0;
        if (!inside) {
          if (std::isnan(depth)) ++misses;
          continue;
        }
        ++hits;
        // Orthographic: the distance from the plane the rays start on; perspective: from the eye.
        CHECK(depth == doctest::Approx(t).epsilon(1e-6));
      }
    CHECK(hits > 100);
    CHECK(misses > 50);
  }
  RenderOptions off;
  CHECK(render(mesh, Camera::fitted(mesh.bounds(), 8, 8), tf, off, PixelSet::fullFrame(8, 8)).entry_depth.empty());
}
