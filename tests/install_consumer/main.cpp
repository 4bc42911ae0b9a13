// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Uses the installed headers and libraries only: partitions a 4-cycle of 2-pin nets into two
// parts (km1 2 for any balanced bisection of a cycle), refines a bad bisection of it with the
// public refinement entry point (which must bring it down to 2), renders the default scene and
// writes it as PNG (argv[1]), and exits non-zero if anything is off.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "partitioner/metrics.h"
#include "partitioner/partitioner.h"
#include "partitioner/refinement.h"
#include "renderer/camera.h"
#include "renderer/generators.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"

// The default scene at 32 x 24: some pixel must be drawn, and the PNG written.
bool renders(const char* png) {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), 32, 24, pvr::ViewAngles{30, 20, 1});
  pvr::RenderOptions options;
  const pvr::RenderResult r = pvr::render(mesh, camera, pvr::TransferFunction::preset("scene"), options,
                                          pvr::PixelSet::fullFrame(32, 24));
  float most = 0.0f;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) most = std::max(most, r.image.pixel(x, y)[3]);
  std::printf("rendered: largest opacity %.3f\n", most);
  if (png) r.image.write(png, {});
  return most > 0.01f;
}

int main(int argc, char** argv) {
  hgp::Hypergraph hg(4, {0, 2, 4, 6, 8}, {0, 1, 1, 2, 2, 3, 3, 0});
  hgp::Options options;
  options.k = 2;
  const hgp::Result r = hgp::partition(hg, options);
  std::printf("km1 %lld feasible %d\n", static_cast<long long>(r.km1), r.feasible ? 1 : 0);
  hgp::RefinementOptions refinement;
  refinement.max_part_weight = {3};  // room to move one vertex: label propagation does not swap
  refinement.start_passes = 4;
  const std::vector<std::vector<hgp::PartId>> starts{{0, 1, 0, 1}};  // every net cut: km1 4
  const hgp::Refinement refined = hgp::refine(hg, 2, starts, refinement);
  std::printf("refined km1 %lld (checked %lld)\n", static_cast<long long>(refined.km1),
              static_cast<long long>(hgp::km1(hg, refined.parts)));
  const bool drawn = renders(argc > 1 ? argv[1] : nullptr);
  return r.km1 == 2 && r.feasible && refined.km1 == 2 && hgp::km1(hg, refined.parts) == 2 && drawn ? 0 : 1;
}
