// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// VTK XML parallel unstructured grids (.pvtu): a small XML file naming its pieces, each a .vtu
// (<Piece Source="name/name_0.vtu"/>, relative to the .pvtu), as ParaView and parallel solvers
// write them. The pieces are read one after the other and merged into one mesh: a point of a
// piece that has the exact coordinates of a point of an earlier piece is that point (pieces
// repeat the points of the faces they share; points inside one piece are never merged), and a
// cell flagged as a duplicate in vtkGhostType (a ghost cell another piece owns) is left out.
#pragma once

#include <filesystem>
#include <string_view>

#include "renderer/mesh/cell_data.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// scalar and cell_data as readVtu takes them; every piece must render the same array. Throws
// MeshError naming the .pvtu (its structure, pieces that disagree) or the piece (its content).
TetMesh readPvtu(const std::filesystem::path& file, std::string_view scalar = {}, MeshReport* report = nullptr,
                 CellData cell_data = CellData::kConstant);

}  // namespace pvr
