// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// One frame rendered by all ranks together: every rank renders its own screen region from the
// mesh it holds and rank 0 assembles the image. Until the remap pipeline lands, the regions are
// the interleaved rows of image_exchange.h and every rank holds the whole mesh; the image is
// bitwise identical to the sequential one for any number of ranks, because a pixel's ray does
// not depend on which rank casts it.
#pragma once

#include "parallel/image_exchange.h"
#include "renderer/render.h"

namespace par {

struct FrameResult {
  pvr::Image image;         // the whole frame on rank 0, empty elsewhere
  pvr::RenderStats totals;  // counters summed over ranks (on rank 0)
  double t_lr_max = 0.0;    // local rendering time, maximum over ranks (on rank 0)
  double t_gather = 0.0;    // image gather time on rank 0
};

FrameResult renderFrame(MPI_Comm comm, const pvr::TetMesh& mesh, const pvr::Camera& camera,
                        const pvr::TransferFunction& tf, const pvr::RenderOptions& options);

}  // namespace par
