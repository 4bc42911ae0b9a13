// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Cell-centred data, which most finite-volume solvers write: one value per cell of the file
// (before its cells are split into tetrahedra). The renderer takes it in one of two ways:
//  * constant: every tetrahedron of a file cell carries that cell's value through its whole
//    length (TetMesh::cellValues); the exact integrator is then closed form in every cell, and
//    the image shows the cells as the solver computed them;
//  * to-points: averaged to the nodes as ParaView's Cell Data to Point Data filter does (each
//    point the plain mean over the cells that use it), then interpolated like point data.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace pvr {

enum class CellData { kConstant, kToPoints };

// "constant" or "to-points"; nullopt otherwise.
std::optional<CellData> parseCellData(std::string_view name);
const char* cellDataName(CellData mode);

// Per point, the mean of `cell_values` over the cells whose connectivity lists the point
// (cells as VTK stores them: offsets of size cells + 1 into connectivity, non-decreasing; ids
// outside [0, num_points) are passed over). A point no cell uses gets 0, as ParaView gives it.
std::vector<double> cellDataToPoints(std::span<const std::int64_t> offsets, std::span<const std::int64_t> connectivity,
                                     std::span<const double> cell_values, std::size_t num_points);

}  // namespace pvr
