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

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/mesh/face_adjacency.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

// The names readPlot3d accepts as scalar, default first.
std::span<const std::string_view> plot3dScalarNames();

// One PLOT3D pair with its headers and sizes checked and its data not yet read: readPlot3d reads
// all of it, an MPI rank only the cells of its chunk and the node planes they touch (readCells),
// so no process ever holds the whole grid.
class Plot3dPair {
 public:
  // Throws MeshError for missing or short files, dims that disagree between the two files, a grid
  // without a hexahedron and unknown scalar names. Trailing bytes after the Q data (bluntfinq.bin
  // has 484 zero bytes) become warnings().
  Plot3dPair(std::filesystem::path xyz_file, std::filesystem::path q_file, std::string_view scalar = {});

  CellId numCells() const { return static_cast<CellId>(5 * _hexes); }  // 5 tets per hexahedron
  NodeId numNodes() const { return static_cast<NodeId>(_ni * _nj * _nk); }
  const std::string& scalarName() const { return _scalar; }
  const std::vector<std::string>& warnings() const { return _warnings; }
  const std::filesystem::path& xyzFile() const { return _xyz; }

  struct Cells {
    TetMesh mesh;                      // the cells, oriented, over the nodes they use; no adjacency
    std::vector<NodeId> global_nodes;  // local node -> node of the whole grid, increasing
    bool energy_seen = false;          // Q's energy is non-zero at some node read
  };
  // Cells [begin, end) of readPlot3d's numbering (hexahedra with i fastest, 5 tets each). Throws
  // MeshError for a non-finite coordinate or value among the nodes read, and for a density <= 0
  // where the scalar divides by it.
  Cells readCells(CellId begin, CellId end) const;
  // pressure and mach need the energy Q[4]: MeshError when they are asked for and no part of the
  // grid had any (`seen_anywhere`: energy_seen of every part, or-ed).
  void requireEnergy(bool seen_anywhere) const;

 private:
  std::filesystem::path _xyz, _q;
  bool _big_endian = true;
  std::int64_t _ni = 0, _nj = 0, _nk = 0, _hexes = 0;
  std::string _scalar;
  int _which = 0;  // index into plot3dScalarNames()
  std::vector<std::string> _warnings;
};

// The whole pair as one mesh with its face adjacency: every error of Plot3dPair and readCells.
TetMesh readPlot3d(const std::filesystem::path& xyz_file, const std::filesystem::path& q_file, std::string_view scalar = {},
                   MeshReport* report = nullptr);

}  // namespace pvr
