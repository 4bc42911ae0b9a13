// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// A .vtu file's content before its cells become tetrahedra: what readVtu assembles into a mesh,
// and what the .pvtu reader merges piece by piece (pvtu_reader.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/mesh/cell_data.h"
#include "renderer/mesh/reader_util.h"

namespace pvr::io {

struct VtuContent {
  SourceLocation where;                   // the file and the lines of its Points and Cells
  std::vector<Vec3> points;
  RawCells cells;
  bool has_scalar = false;                // false: the file has no point or cell arrays
  std::string scalar_name;
  std::vector<double> point_scalar;       // per point; empty when the scalar is cell data or absent
  std::optional<CellScalar> cell_scalar;  // per cell, for cell data
  std::vector<std::uint8_t> ghost_cells;  // vtkGhostType per cell; empty when the file has none
};

// Reads and checks everything but the cells' structure (assembleVtkMesh checks that). The scalar
// is picked as readVtu picks it. Throws MeshError naming the file.
VtuContent readVtuContent(const std::filesystem::path& file, std::string_view scalar, CellData cell_data);

// vtkGhostType's flag of a cell that another piece owns (vtkDataSetAttributes::DUPLICATECELL).
inline constexpr std::uint8_t kDuplicateCell = 1;

// The mesh of a content (its cells split into tetrahedra by assembleVtkMesh; a warning naming
// where.file when it has no scalar). `report` (optional) receives counts and diagnostics.
TetMesh assembleContent(VtuContent content, MeshReport* report);

// Leaves out the cells flagged kDuplicateCell (ghost copies of another piece's cells, as ParaView
// leaves them out when it draws), with their cell values; then clears ghost_cells.
void dropDuplicateCells(VtuContent& content);

}  // namespace pvr::io
