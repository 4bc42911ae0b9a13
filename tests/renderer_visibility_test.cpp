// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Cells a transfer function makes fully transparent are left out of the walk (renderer/
// visibility.h): which cells those are, and that rendering only the others gives the image of the
// whole mesh.
#include <doctest/doctest.h>

#include <cstring>

#include "renderer/generators.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "renderer/visibility.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

// Transparent below t = 0.4, then a ramp.
TransferFunction thresholded(double extinction) {
  return TransferFunction({{0.0, 0, 0, 1, 0.0}, {0.4, 0, 0, 1, 0.0}, {0.6, 0, 1, 0, 0.3 * extinction}, {1.0, 1, 0, 0, extinction}});
}

}  // namespace

TEST_CASE("A transfer function is transparent over an interval only where it is zero at both ends and every point between") {
  const TransferFunction tf({{0.0, 0, 0, 0, 0.0}, {0.4, 0, 0, 0, 0.0}, {0.6, 0, 0, 0, 2.0}, {0.8, 0, 0, 0, 0.0}, {1.0, 0, 0, 0, 0.0}});
  CHECK(transparentOver(tf, 0.0, 0.4));
  CHECK(transparentOver(tf, 0.1, 0.2));
  CHECK_FALSE(transparentOver(tf, 0.3, 0.41));  // the ramp starts right after 0.4
  CHECK_FALSE(transparentOver(tf, 0.5, 0.5));
  CHECK_FALSE(transparentOver(tf, 0.35, 0.85));  // zero at both ends, not in between
  CHECK(transparentOver(tf, 0.8, 1.0));
  CHECK(transparentOver(tf, -3.0, 0.2));  // clamped like the look-up
  CHECK(transparentOver(tf, 0.9, 7.0));
}

TEST_CASE("Rendering only the cells the transfer function can see gives the whole mesh's image bit for bit") {
  const TetMesh mesh = makeDefaultScene();
  const ValueRange range = mesh.valueRange();
  CHECK(visibleCells(mesh, TransferFunction::preset("scene"), range).size() == static_cast<size_t>(mesh.numCells()));
  const TransferFunction tf = thresholded(20.0);
  const std::vector<CellId> visible = visibleCells(mesh, tf, range);
  REQUIRE(visible.size() > 0);
  REQUIRE(visible.size() < static_cast<size_t>(mesh.numCells()) / 2);
  const SubMesh part = extractSubMesh(mesh, visible);
  for (const ViewAngles& view : {ViewAngles{30, 20, 1}, ViewAngles{200, -50, 1}}) {
    CAPTURE(view.azimuth);
    const Camera camera = Camera::fitted(mesh.bounds(), 96, 80, view);
    for (const char* integrator : {"midpoint", "samples:4", "exact"}) {
      CAPTURE(integrator);
      RenderOptions options;
      options.integrator = IntegratorSpec::parse(integrator);
      const RenderResult whole = render(mesh, camera, tf, options, PixelSet::fullFrame(96, 80));
      options.range = range;  // the whole mesh's, not the visible part's
      const RenderResult seen = render(part.mesh, camera, tf, options, PixelSet::fullFrame(96, 80));
      CHECK(seen.stats.lost_rays == 0);
      CHECK(seen.stats.steps < whole.stats.steps);
      CHECK(test::sameBits(seen.image, whole.image));
    }
  }
  // Nothing visible: nothing to walk, a black image.
  const TransferFunction clear({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 0.0}});
  CHECK(visibleCells(mesh, clear, range).empty());
}
