// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Moving pixels between ranks: the static screen splits used before any remapping (contiguous
// row blocks, or interleaved rows), and the gather of every rank's rendered pixels into the full image
// on rank 0. Each rank sends only its own spans (row, first and past-last column) and their RGBA
// values, so the volume sent is the rank's screen region, not the whole image.
#pragma once

#include <vector>

#include "parallel/mpi_session.h"
#include "renderer/image.h"
#include "renderer/render.h"

namespace par {

// Rows [rank·H/K, (rank+1)·H/K) of a width × height screen, K = ranks.
pvr::PixelSet rowBlock(Rank rank, int ranks, int width, int height);
// Rows rank, rank + K, rank + 2K, ...: every rank gets a share of every part of the image, which
// balances the load statistically without any estimate (the static split used until the remap).
pvr::PixelSet interleavedRows(Rank rank, int ranks, int width, int height);

// Every rank passes the image it rendered (full size, only `mine` filled, zero elsewhere) and its
// pixel set; rank 0 returns its own image with every other rank's pixels written in (the pixel sets
// must not overlap), other ranks an empty one.
// `buffers` (optional) keep their memory from one call to the next, with headroom, since a fresh
// buffer costs a page fault per 4 KB on first touch (docs/mpi-pipeline.md has what that saves).
struct GatherBuffers {
  std::vector<int> spans, all_spans;
  std::vector<float> pixels, all_pixels;
  // A rank other than 0 leaves its image here after the gather, for its next render to draw in
  // (pvr::render's canvas); rank 0's caller can put the full frame back here when done with it.
  pvr::Image canvas;
};
pvr::Image gatherImage(MPI_Comm comm, pvr::Image local, const pvr::PixelSet& mine, GatherBuffers* buffers = nullptr);

}  // namespace par
