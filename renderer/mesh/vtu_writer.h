// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// A tetrahedral mesh as a VTK XML unstructured grid (.vtu) that ParaView opens and readMesh reads
// back: Float64 points, the cells as VTK_TETRA, the scalar as a point array of its name (and, for
// cell data rendered constant, a cell array of the same name), and any further cell arrays the
// caller gives (cluster ids, ranks), all inline binary. Written through a temporary file.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "renderer/mesh/tet_mesh.h"

namespace pvr {

struct CellArray {
  std::string name;
  std::vector<double> values;  // one per cell
};

// Throws OutputError (renderer/output_file.h) when the file cannot be written or an array has
// the wrong size.
void writeVtu(const std::filesystem::path& path, const TetMesh& mesh, std::span<const CellArray> cell_arrays = {});

}  // namespace pvr
