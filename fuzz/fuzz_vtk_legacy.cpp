// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Legacy VTK, ASCII and BINARY: the whole-file reader (then a tiny render of what it accepts),
// and the reader in parts as MPI ranks use it. Oracle: when the whole file reads, reading it in
// two parts gives the same number of tets.
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "fuzz/mesh_checks.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/vtk_legacy_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::InputFile file(fuzz::bytesOf(data, size), ".vtk");
  std::int64_t whole_cells = -1;
  try {
    const pvr::TetMesh mesh = pvr::readVtkLegacy(file.path());
    whole_cells = mesh.numCells();
    fuzz::renderTiny(mesh);
  } catch (const pvr::MeshError&) {
  }
  try {
    const auto parts = pvr::VtkLegacyParts::open(file.path());
    if (!parts) return 0;
    const std::int64_t n = parts->numFileCells();
    const std::int64_t half = n / 2;
    parts->readPoints(0, parts->numPoints());
    const auto first = parts->readCells(0, half);
    const auto second = parts->readCells(half, n);
    if (whole_cells >= 0 && first.mesh.numCells() + second.mesh.numCells() != whole_cells) std::abort();
  } catch (const pvr::MeshError&) {
  }
  return 0;
}
