// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Under mpiexec with any number of ranks: the static row split covers the screen exactly once,
// the image gather puts every pixel where it belongs, and the distributed rendering of the
// default scene is bitwise identical to the sequential rendering of the same view.
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "parallel/image_exchange.h"
#include "renderer/generators.h"
#include "renderer/render.h"
#include "mpi_test_util.h"

namespace {

using pvr::test::worldRank;
using pvr::test::worldSize;

}  // namespace

TEST_CASE("Row blocks of all ranks cover every row exactly once") {
  for (int ranks : {1, 2, 3, 7}) {
    std::vector<int> covered(101, 0);
    for (int r = 0; r < ranks; ++r) {
      const pvr::PixelSet block = par::rowBlock(r, ranks, 64, 101);  // spans() borrows from it
      for (const auto& s : block.spans()) {
        CHECK(s.x0 == 0);
        CHECK(s.x1 == 64);
        ++covered[s.y];
      }
    }
    for (int c : covered) CHECK(c == 1);
  }
}

TEST_CASE("Interleaved rows of all ranks cover every row exactly once") {
  for (int ranks : {1, 2, 3, 7}) {
    std::vector<int> covered(101, 0);
    for (int r = 0; r < ranks; ++r) {
      const pvr::PixelSet rows = par::interleavedRows(r, ranks, 64, 101);
      for (const auto& s : rows.spans()) {
        CHECK(s.y % ranks == r);
        ++covered[s.y];
      }
    }
    for (int c : covered) CHECK(c == 1);
  }
}

TEST_CASE("The image gather puts every rank's pixels in place on rank 0") {
  const int width = 37, height = 23;
  const pvr::PixelSet mine = par::interleavedRows(worldRank(), worldSize(), width, height);
  pvr::Image local(width, height);
  for (const auto& s : mine.spans())
    for (int x = s.x0; x < s.x1; ++x) {
      float* p = local.pixel(x, s.y);
      p[0] = static_cast<float>(x);
      p[1] = static_cast<float>(s.y);
      p[2] = static_cast<float>(worldRank());
      p[3] = 1.0f;
    }
  const pvr::Image full = par::gatherImage(MPI_COMM_WORLD, local, mine);
  if (worldRank() != 0) return;
  REQUIRE(full.width() == width);
  int wrong = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (full.pixel(x, y)[0] != static_cast<float>(x) || full.pixel(x, y)[1] != static_cast<float>(y) ||
          full.pixel(x, y)[3] != 1.0f)
        ++wrong;
  CHECK(wrong == 0);
}

TEST_CASE("Rendering row blocks on every rank gives the sequential image bit for bit") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = pvr::TransferFunction::load("default");
  for (const pvr::ViewAngles& view : {pvr::ViewAngles{0, 0, 1}, pvr::ViewAngles{35, 20, 1.3}}) {
    const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), 96, 80, view);
    pvr::RenderOptions options;
    const pvr::PixelSet mine = par::rowBlock(worldRank(), worldSize(), 96, 80);
    const pvr::RenderResult part = pvr::render(mesh, camera, tf, options, mine);
    const pvr::Image full = par::gatherImage(MPI_COMM_WORLD, part.image, mine);
    if (worldRank() != 0) continue;
    const pvr::RenderResult sequential = pvr::render(mesh, camera, tf, options, pvr::PixelSet::fullFrame(96, 80));
    REQUIRE(full.data().size() == sequential.image.data().size());
    CHECK(std::memcmp(full.data().data(), sequential.image.data().data(), full.data().size() * sizeof(float)) == 0);
  }
}
