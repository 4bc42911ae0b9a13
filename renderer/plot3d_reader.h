// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Reader of single-grid, whole-file PLOT3D pairs (grid XYZ + solution Q) as NASA's Blunt Fin and
// Combustion chamber data come: 3-D, float32, no IBLANK, no Fortran record markers, i fastest.
// The byte order is found from the sizes (big-endian first, as those files are). Each hexahedron
// becomes 5 tets (cell_split's parity pattern), all hexes kept, degenerate ones included: that
// gives exactly 5 * (ni-1)(nj-1)(nk-1) tets, the counts the thesis uses.
//
// Scalars derived from Q = (rho, rho*u, rho*v, rho*w, rho*E), gamma = 1.4:
//   density             rho (default)
//   x_momentum, y_momentum, z_momentum, momentum_magnitude = |rho*u|
//   velocity_magnitude  |rho*u| / rho
//   energy              rho*E (stagnation energy per unit volume)
//   pressure            p = (gamma - 1) (rho*E - |rho*u|^2 / (2 rho))
//   mach                |u| / sqrt(gamma p / rho)
// pressure and mach need the energy; a file whose energy is zero everywhere (combq.bin) is
// rejected for them rather than rendered as a meaningless negative pressure.
#pragma once

#include <filesystem>
#include <span>
#include <string_view>

#include "renderer/face_adjacency.h"
#include "renderer/tet_mesh.h"

namespace pvr {

// The names readPlot3d accepts as scalar, default first.
std::span<const std::string_view> plot3dScalarNames();

// Throws MeshError for missing or short files, dims that disagree between the two files,
// non-finite coordinates or values, and unknown scalar names. Trailing bytes after the Q data
// (bluntfinq.bin has 484 zero bytes) become a warning in `report`.
TetMesh readPlot3d(const std::filesystem::path& xyz_file, const std::filesystem::path& q_file, std::string_view scalar = {},
                   MeshReport* report = nullptr);

}  // namespace pvr
