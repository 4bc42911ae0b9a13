// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/frame_render.h"

#include <chrono>

namespace par {

FrameResult renderFrame(MPI_Comm comm, const pvr::TetMesh& mesh, const pvr::Camera& camera,
                        const pvr::TransferFunction& tf, const pvr::RenderOptions& options) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const pvr::PixelSet mine = interleavedRows(rank, ranks, camera.width(), camera.height());
  const auto start = std::chrono::steady_clock::now();
  const pvr::RenderResult local = pvr::render(mesh, camera, tf, options, mine);
  const double t_lr = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  FrameResult result;
  MPI_Reduce(&t_lr, &result.t_lr_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
  const std::int64_t counters[7] = {local.stats.pixels,   local.stats.rays,      local.stats.samples,
                                    local.stats.segments, local.stats.steps,     local.stats.lost_rays,
                                    local.stats.terminated_rays};
  std::int64_t sums[7] = {};
  MPI_Reduce(counters, sums, 7, MPI_INT64_T, MPI_SUM, 0, comm);
  result.totals = local.stats;
  result.totals.pixels = sums[0];
  result.totals.rays = sums[1];
  result.totals.samples = sums[2];
  result.totals.segments = sums[3];
  result.totals.steps = sums[4];
  result.totals.lost_rays = sums[5];
  result.totals.terminated_rays = sums[6];
  const auto gather_start = std::chrono::steady_clock::now();
  result.image = gatherImage(comm, local.image, mine);
  result.t_gather = std::chrono::duration<double>(std::chrono::steady_clock::now() - gather_start).count();
  return result;
}

}  // namespace par
