// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The initial data distribution: K chunks of cells as a parallel simulation would leave them,
// contiguous ranges of cell ids of (almost) equal size. Chunk p is what processor p holds
// before clustering; the ranges are the only state.
#pragma once

#include <vector>

#include "remap/types.h"
#include "renderer/mesh/tet_mesh.h"

namespace remap {

class Chunks {
 public:
  // Chunk p holds cells [p·N/K, (p+1)·N/K). Throws std::invalid_argument when k < 1.
  Chunks(pvr::CellId num_cells, Rank k);

  Rank count() const { return static_cast<Rank>(_begin.size()) - 1; }
  pvr::CellId begin(Rank p) const { return _begin[p]; }
  pvr::CellId end(Rank p) const { return _begin[p + 1]; }
  pvr::CellId size(Rank p) const { return end(p) - begin(p); }
  // Binary search over the range starts.
  Rank chunkOf(pvr::CellId c) const;

 private:
  std::vector<pvr::CellId> _begin;  // K + 1 offsets
};

}  // namespace remap
