// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The adaptive integrator keeps its promise: in every pixel and channel the image differs from
// the exact reference by no more than the bound it reports, on smooth and on stiff cases
// (extinction 1e6, a step transfer function, a coarse 6-tet cube, a layer of 1e-12-thick slivers), with and
// without early ray termination; the bound is the tolerance asked for, and the image and bounds
// are the same for any number of threads.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "renderer/mesh/face_adjacency.h"
#include "renderer/generators.h"
#include "renderer/render.h"

using namespace pvr;

namespace {

RenderResult renderWith(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, IntegratorSpec spec,
                        double ert = 1.0, int threads = 1) {
  RenderOptions options;
  options.integrator = spec;
  options.ert = ert;
  options.threads = threads;
  return render(mesh, camera, tf, options, PixelSet::fullFrame(camera.width(), camera.height()));
}

IntegratorSpec adaptive(double tolerance) {
  IntegratorSpec spec = IntegratorSpec::parse("adaptive");
  spec.tolerance = tolerance;
  return spec;
}

double linearScalar(const Vec3& p) { return 0.3 * p.x + 0.5 * p.y + 0.2 * p.z; }
double wavyScalar(const Vec3& p) { return 0.5 + 0.5 * std::sin(3.0 * p.x + 2.0 * p.y) * std::cos(2.5 * p.z); }

TetMesh box(int n, HexSplit split, ScalarFunction scalar) {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = n;
  o.split = split;
  o.scalar = scalar;
  TetMesh mesh = makeBoxMesh(o);
  buildFaceAdjacency(mesh);
  return mesh;
}

// A 4x4x3 box of hexes whose middle layer is squeezed to 1e-12 in z: a layer of slivers.
TetMesh sliverBox() {
  BoxMeshOptions o;
  o.nx = o.ny = 4;
  o.nz = 3;
  const TetMesh raw = makeBoxMesh(o);
  std::vector<Vec3> positions(raw.positions().begin(), raw.positions().end());
  for (Vec3& p : positions) {
    const long layer = std::lround(p.z * 3.0);
    p.z = layer == 0 ? 0.0 : layer == 1 ? 0.5 : layer == 2 ? 0.5 + 1e-12 : 1.0;
  }
  std::vector<double> values(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) values[i] = wavyScalar(positions[i]);
  TetMesh mesh(positions, {raw.cells().begin(), raw.cells().end()}, values, "s");
  buildFaceAdjacency(mesh);
  return mesh;
}

// Transparent up to t = 0.5, then a jump to extinction 4 per unit length within 1e-6.
TransferFunction stepTf() {
  return TransferFunction({{0.0, 0.2, 0.4, 1.0, 0.0}, {0.5, 0.2, 0.4, 1.0, 0.0}, {0.5 + 1e-6, 1.0, 0.5, 0.1, 4.0},
                           {1.0, 1.0, 0.5, 0.1, 4.0}});
}

// Every pixel and channel within its reported bound of the exact reference (plus the rounding of
// both images to float); returns the RMSE over all channels.
double checkWithinBound(const RenderResult& got, const RenderResult& reference) {
  REQUIRE(got.error_bounds.size() * 4 == got.image.data().size());
  double squares = 0.0;
  int over = 0;
  for (size_t i = 0; i < got.image.data().size(); ++i) {
    const double error = std::fabs(static_cast<double>(got.image.data()[i]) - reference.image.data()[i]);
    squares += error * error;
    if (error > got.error_bounds[i / 4] + 2e-7) ++over;
  }
  CHECK(over == 0);
  return std::sqrt(squares / static_cast<double>(got.image.data().size()));
}

}  // namespace

TEST_CASE("Adaptive integration stays within its reported bound in every pixel, on smooth and stiff cases") {
  const TransferFunction smooth = TransferFunction::preset("default").scaledExtinction(5.0);
  const TransferFunction dense = TransferFunction::preset("default").scaledExtinction(1e6);
  const TransferFunction step = stepTf();
  const TetMesh cube = box(1, HexSplit::kSix, linearScalar);
  const TetMesh wavy = box(6, HexSplit::kFive, wavyScalar);
  const TetMesh scene = makeDefaultScene();
  const TetMesh slivers = sliverBox();
  struct Case {
    const char* name;
    const TetMesh* mesh;
    const TransferFunction* tf;
  };
  for (const Case c : {Case{"coarse cube, smooth", &cube, &smooth}, Case{"coarse cube, step", &cube, &step},
                       Case{"wavy box, smooth", &wavy, &smooth}, Case{"wavy box, extinction 1e6", &wavy, &dense},
                       Case{"wavy box, step", &wavy, &step}, Case{"scene, smooth", &scene, &smooth},
                       Case{"sliver layer, smooth", &slivers, &smooth}, Case{"sliver layer, extinction 1e6", &slivers, &dense}}) {
    for (const ViewAngles& view : {ViewAngles{0, 0, 1}, ViewAngles{35, 25, 1}}) {
      const Camera camera = Camera::fitted(c.mesh->bounds(), 40, 32, view);
      const RenderResult reference = renderWith(*c.mesh, camera, *c.tf, IntegratorSpec::parse("exact-reference"));
      for (double tolerance : {1e-2, 1e-4, 1e-6}) {
        for (double ert : {1.0, 0.9}) {
          CAPTURE(c.name);
          CAPTURE(view.azimuth);
          CAPTURE(tolerance);
          CAPTURE(ert);
          const RenderResult got = renderWith(*c.mesh, camera, *c.tf, adaptive(tolerance), ert);
          const double rmse = checkWithinBound(got, reference);
          // Early termination leaves out up to 1 - ert, and says so; without it the bound is the
          // tolerance, up to the exact rule's own error (1e-8 per quadrature piece at most).
          if (ert == 1.0) {
            CHECK(got.stats.error_bound_max <= tolerance * 1.01 + 1e-7);
            CHECK(rmse <= tolerance);
          }
        }
      }
    }
  }
}

TEST_CASE("Adaptive integration chooses midpoint where the image allows and exact where it does not") {
  const TetMesh wavy = box(6, HexSplit::kFive, wavyScalar);
  const TransferFunction tf = TransferFunction::preset("default").scaledExtinction(5.0);
  const Camera camera = Camera::fitted(wavy.bounds(), 40, 32, {35, 25, 1});
  const RenderResult loose = renderWith(wavy, camera, tf, adaptive(1e-1));
  const RenderResult tight = renderWith(wavy, camera, tf, adaptive(1e-7));
  CHECK(loose.stats.exact_segments < tight.stats.exact_segments);
  CHECK(tight.stats.exact_segments > 0);
  CHECK(loose.stats.exact_segments < loose.stats.samples);
}

TEST_CASE("Adaptive integration gives the same image and bounds for any number of threads") {
  const TetMesh scene = makeDefaultScene();
  const TransferFunction tf = TransferFunction::preset("scene");
  const Camera camera = Camera::fitted(scene.bounds(), 48, 40, {30, 20, 1});
  const RenderResult one = renderWith(scene, camera, tf, adaptive(1e-5), 1.0, 1);
  const RenderResult three = renderWith(scene, camera, tf, adaptive(1e-5), 1.0, 3);
  CHECK(one.image.data() == three.image.data());
  CHECK(one.error_bounds == three.error_bounds);
  CHECK(one.stats.exact_segments == three.stats.exact_segments);
}

TEST_CASE("The adaptive integrator is spelled adaptive or adaptive:T, and tolerances T outside 0 < T <= 1 are refused") {
  CHECK(IntegratorSpec::parse("adaptive").tolerance == IntegratorSpec::kDefaultTolerance);
  CHECK(IntegratorSpec::parse("adaptive:1e-6").tolerance == 1e-6);
  CHECK(IntegratorSpec::parse("adaptive:1e-6").name() == "adaptive:1e-06");
  CHECK_THROWS_AS(IntegratorSpec::parse("adaptive:0"), std::invalid_argument);
  CHECK_THROWS_AS(IntegratorSpec::parse("adaptive:2"), std::invalid_argument);
  CHECK_THROWS_AS(IntegratorSpec::parse("adaptive:x"), std::invalid_argument);
}
