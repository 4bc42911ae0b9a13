// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Memory order for the cell walk. A ray steps from a cell to its neighbour; when neighbours lie
// far apart in memory every step misses the cache, and on a mesh of millions of cells the walk
// becomes bound by memory. Numbering cells along a space-filling curve through their centroids
// puts cells that are close in space close in memory, and numbering nodes in the order those
// cells first use them does the same for the nodes. The curve is Morton's (Z-order): its index is
// the coordinates' bits interleaved, a few instructions a cell, and for cache lines and pages it
// keeps neighbours about as close as Hilbert's, whose index costs a loop per level. Nothing the renderer computes depends on ids (its
// tie rules are geometric), so the image does not change.
#pragma once

#include <cstdint>
#include <vector>

#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// The position of grid cell (x, y, z) along the Morton curve: bit b of x, y, z become bits
// 3b + 2, 3b + 1, 3b of the index (x, y, z below 2^21).
std::uint64_t mortonIndex(std::uint32_t x, std::uint32_t y, std::uint32_t z);

// Renumbers the mesh's cells along the Morton curve (2^11 cells per axis of the bounding box's
// longest side; cells in one curve cell keep their old order) and its nodes by first use, with or
// without adjacency (TetMesh::renumber).
// Returns new_cell: old cell c is now new_cell[c].
std::vector<CellId> orderAlongCurve(TetMesh& mesh);

}  // namespace pvr
