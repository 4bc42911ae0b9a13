// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Contiguous chunk ranges.
#include "remap/chunks.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace remap {

Chunks::Chunks(pvr::CellId num_cells, Rank k) {
  if (k < 1) throw std::invalid_argument("Chunks: k must be >= 1, got " + std::to_string(k));
  if (num_cells < 0) throw std::invalid_argument("Chunks: negative cell count");
  _begin.resize(static_cast<size_t>(k) + 1);
  for (Rank p = 0; p <= k; ++p) {
    _begin[p] = static_cast<pvr::CellId>(static_cast<std::int64_t>(num_cells) * p / k);
  }
}

Rank Chunks::chunkOf(pvr::CellId c) const {
  auto it = std::upper_bound(_begin.begin(), _begin.end(), c);
  return static_cast<Rank>(it - _begin.begin()) - 1;
}

}  // namespace remap
