// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// VTK XML unstructured grids: ascii, base64 and appended (raw or base64) arrays, zlib blocks,
// both header types and byte orders; then a tiny render of what the reader accepts.
#include "fuzz/fuzz_input.h"
#include "fuzz/mesh_checks.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/vtu_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::InputFile file(fuzz::bytesOf(data, size), ".vtu");
  try {
    fuzz::renderTiny(pvr::readVtu(file.path()));
  } catch (const pvr::MeshError&) {
  }
  return 0;
}
