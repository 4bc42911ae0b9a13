// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Checks the MPI tests share.
#pragma once

#include <doctest/doctest.h>
#include <mpi.h>

#include "parallel/remap_pipeline.h"
#include "renderer_test_util.h"

namespace pvr::test {

inline int worldRank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

inline int worldSize() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// A pipeline frame (at rank 0) against the sequential renderer's image of the same view: bit for
// bit, no cell a rank needed and lacked, exactly the predicted migration, no lost ray.
inline void checkMatchesSequential(const par::PipelineFrame& frame, const Image& expected) {
  CHECK(sameBits(frame.image, expected));
  CHECK(frame.missing_cells == 0);
  CHECK(frame.migrated_bytes == frame.tvoc_bytes);
  CHECK(frame.totals.lost_rays == 0);
}

}  // namespace pvr::test
