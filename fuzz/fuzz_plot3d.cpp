// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// PLOT3D pairs: the input is the grid file, the separator "PLOT3DQ!" and the solution file.
// Read whole (then rendered) and in two parts of cells, as MPI ranks read it; oracle: the
// parts hold as many tets as the whole.
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "fuzz/mesh_checks.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/mesh_io.h"
#include "renderer/mesh/plot3d_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [xyz_bytes, q_bytes] = fuzz::splitAt(fuzz::bytesOf(data, size), "PLOT3DQ!");
  const fuzz::InputFile xyz(xyz_bytes, ".xyz");
  const fuzz::InputFile q(q_bytes, ".q");
  std::int64_t whole_cells = -1;
  try {
    const pvr::TetMesh mesh = pvr::readMesh({xyz.path(), q.path(), ""});
    whole_cells = mesh.numCells();
    fuzz::renderTiny(mesh);
  } catch (const pvr::MeshError&) {
  }
  try {
    const pvr::Plot3dPair pair(xyz.path(), q.path());
    const pvr::CellId n = pair.numCells();
    if (n > 200000) return 0;  // a valid large grid: reading it proves nothing more
    const auto first = pair.readCells(0, n / 2);
    const auto second = pair.readCells(n / 2, n);
    if (whole_cells >= 0 && first.mesh.numCells() + second.mesh.numCells() != whole_cells) std::abort();
  } catch (const pvr::MeshError&) {
  }
  return 0;
}
