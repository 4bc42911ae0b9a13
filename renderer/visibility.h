// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Cells a transfer function makes fully transparent: its extinction is zero over the cell's whole
// scalar interval (the least to the greatest of its nodes' values). The walk interpolates the
// scalar linearly inside a cell, so no sample, midpoint or exact integral taken there sees any
// opacity or colour: such cells need neither walking nor migrating. Dropping them leaves a volume
// that is usually not convex; the entry scan then starts a walk at every visible stretch of a ray.
#pragma once

#include <optional>
#include <vector>

#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace pvr {

// Whether `tf`'s extinction is zero everywhere on normalised [t0, t1] (t0 <= t1, both clamped to
// [0, 1] as the transfer-function look-up clamps). Piecewise linear and non-negative, it is zero
// there exactly when it is zero at both ends and at every control point in between.
bool transparentOver(const TransferFunction& tf, double t0, double t1);

// The cells of `mesh` that `tf` over the scalar range `range` can make visible, in increasing id
// order (all of them when none is transparent).
std::vector<CellId> visibleCells(const TetMesh& mesh, const TransferFunction& tf, ValueRange range);

// The visible cells cut out of `mesh` (with face adjacency when `mesh` has it), or nothing when
// every cell is visible or fewer than `min_cells` are (then rendering all of them is the answer:
// a caller that splits the mesh over ranks needs a cell per rank).
std::optional<SubMesh> visiblePart(const TetMesh& mesh, const TransferFunction& tf, ValueRange range,
                                   size_t min_cells = 1);

}  // namespace pvr
