// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// .fix files and partition files. The first two bytes choose |V| (0..255) and K (1..16), the
// rest is the file; what reads must hold |V| parts in range.
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "partitioner/hmetis_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const hgp::VertexId n = data[0];
  const hgp::PartId k = 1 + data[1] % 16;
  const fuzz::InputFile file(fuzz::bytesOf(data + 2, size - 2), ".part");
  for (hgp::PartId lowest : {hgp::kInvalidPart, hgp::PartId{0}}) {
    try {
      const auto parts = lowest < 0 ? hgp::readFixFile(file.path(), n, k) : hgp::readPartition(file.path(), n, k);
      if (static_cast<hgp::VertexId>(parts.size()) != n) std::abort();
      for (hgp::PartId p : parts)
        if (p < lowest || p >= k) std::abort();
    } catch (const hgp::ParseError&) {
    }
  }
  return 0;
}
