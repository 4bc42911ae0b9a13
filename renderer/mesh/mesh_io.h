// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The one entry point for loading a mesh from disk: readMesh picks the reader from the source
// (.vtk legacy, .vtu XML, or a PLOT3D xyz + q pair), reads, splits into tets and builds the face
// adjacency. Every reader throws MeshError on bad input; the MeshReport says what was skipped,
// fixed or suspicious, and the caller decides whether that is a warning or a failure.
#pragma once

#include <filesystem>
#include <string>

#include "renderer/mesh/cell_data.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

struct MeshSource {
  std::filesystem::path path;    // .vtk, .vtu, or the PLOT3D grid (XYZ) file
  std::filesystem::path q_path;  // PLOT3D solution file; non-empty selects the PLOT3D reader
  std::string scalar;            // empty: the reader's default (density; the first point array)
  CellData cell_data = CellData::kConstant;  // how a cell array becomes the scalar (cell_data.h)
};

TetMesh readMesh(const MeshSource& source, MeshReport* report = nullptr);

// The path's extension in lower case (".vtk", ".vtu", ...), by which readMesh picks the reader.
std::string meshExtension(const std::filesystem::path& path);

// Throws MeshError naming the file and the first problem when the report shows a mesh that is
// not a conforming tetrahedralisation (see MeshReport::conforming); for callers that want to fail.
void requireConforming(const MeshSource& source, const MeshReport& report);

}  // namespace pvr
