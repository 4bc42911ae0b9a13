// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Reader dispatch by file name.
#include "renderer/mesh/mesh_io.h"

#include <algorithm>
#include <cctype>

#include "renderer/mesh/plot3d_reader.h"
#include "renderer/mesh/vtk_legacy_reader.h"
#include "renderer/mesh/pvtu_reader.h"
#include "renderer/mesh/vtu_reader.h"

namespace pvr {

std::string meshExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

TetMesh readMesh(const MeshSource& source, MeshReport* report) {
  if (!source.q_path.empty()) return readPlot3d(source.path, source.q_path, source.scalar, report);
  const std::string ext = meshExtension(source.path);
  if (ext == ".vtk") return readVtkLegacy(source.path, source.scalar, report, source.cell_data);
  if (ext == ".vtu") return readVtu(source.path, source.scalar, report, source.cell_data);
  if (ext == ".pvtu") return readPvtu(source.path, source.scalar, report, source.cell_data);
  if (ext == ".bin" || ext == ".xyz" || ext == ".x" || ext == ".g" || ext == ".grd") {
    throw MeshError(source.path, 0, "file", "looks like a PLOT3D grid: give its Q (solution) file too");
  }
  throw MeshError(source.path, 0, "file", "unknown mesh format '" + ext + "' (expected .vtk, .vtu, .pvtu, or a PLOT3D xyz + q pair)");
}

void requireConforming(const MeshSource& source, const MeshReport& report) {
  if (report.conforming()) return;
  throw MeshError(source.path, 0, "mesh", "not a conforming tetrahedral mesh: " + report.summary());
}

}  // namespace pvr
