// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Reader of legacy VTK unstructured grids (.vtk), ASCII and BINARY (big-endian), file versions up
// to 5.1: classic "CELLS n size" lists before 5.0, OFFSETS/CONNECTIVITY arrays from 5.0 on. Point
// data may come as SCALARS (with or without LOOKUP_TABLE), VECTORS or FIELD arrays; every other
// attribute (normals, tensors, texture coordinates, colour scalars, lookup tables, METADATA) is
// parsed and skipped so that the arrays after it are found. Line numbers in errors count a binary
// block as one line, the way a person reads the file's keyword lines.
#pragma once

#include <filesystem>
#include <string_view>

#include "renderer/face_adjacency.h"
#include "renderer/tet_mesh.h"

namespace pvr {

// scalar: "" for the first point array, else a name as io::pickScalar takes it ("Pressure",
// "VEL:magnitude", "VEL:2"). Names are matched after decoding VTK's %XX escapes.
// Throws MeshError on any bad input. `report` (optional) receives counts and diagnostics.
TetMesh readVtkLegacy(const std::filesystem::path& file, std::string_view scalar = {}, MeshReport* report = nullptr);

}  // namespace pvr
