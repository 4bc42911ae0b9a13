// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Reader of VTK XML unstructured grids (.vtu), one <Piece>. DataArrays may be ascii, inline
// base64 ("binary") or appended (raw or base64 encoding), with a UInt32 or UInt64 header_type,
// either byte order, and vtkZLibDataCompressor compression. Only the arrays needed are decoded:
// points, connectivity, offsets, types, and the chosen point array.
#pragma once

#include <filesystem>
#include <string_view>

#include "renderer/mesh/cell_data.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// scalar: "" for the active point scalars (PointData Scalars="...") or else the first
// floating-point point array (magnitude when it has several components), in a file without point
// data the first cell array; otherwise as io::pickScalar takes it ("VEL", "VEL:magnitude",
// "DISPL:2"; point arrays first, then cell arrays). A cell array becomes the scalar as
// `cell_data` says (cell_data.h). Throws MeshError on bad input.
TetMesh readVtu(const std::filesystem::path& file, std::string_view scalar = {}, MeshReport* report = nullptr,
                CellData cell_data = CellData::kConstant);

}  // namespace pvr
