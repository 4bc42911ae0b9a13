// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Shared vocabulary of one 2-way step of recursive bisection: a side (0 or 1) per vertex, the
// weight bound of each side, and how fixed vertices map to sides. Vertices keep their original
// fixed part through every level; a part below `split` belongs to side 0, otherwise to side 1.
// That lets coarsening refuse to merge vertices fixed to different parts even when both parts
// fall on the same side.
#pragma once

#include <cstdint>
#include <vector>

#include "partitioner/hypergraph.h"

namespace hgp {

using Side = std::uint8_t;

struct BisectionBounds {
  Weight max_weight[2] = {0, 0};
  PartId split = 1;  // fixed parts < split go to side 0
};

inline int fixedSide(const Hypergraph& hg, VertexId v, PartId split) {
  const PartId p = hg.fixedPart(v);
  return p == kInvalidPart ? -1 : (p < split ? 0 : 1);
}

// The quality of a bisection, compared lexicographically: first how far the sides exceed their
// bounds, then the cut, then how unevenly the sides fill their bounds.
struct BisectionQuality {
  Weight overload = 0;
  Weight cut = 0;
  long double unevenness = 0;
  bool operator<(const BisectionQuality& o) const {
    if (overload != o.overload) return overload < o.overload;
    if (cut != o.cut) return cut < o.cut;
    return unevenness < o.unevenness;
  }
};

BisectionQuality bisectionQuality(Weight cut, const Weight weight[2], const BisectionBounds& bounds);
// From scratch; the reference for tests.
Weight bisectionCut(const Hypergraph& hg, const std::vector<Side>& side);
void sideWeights(const Hypergraph& hg, const std::vector<Side>& side, Weight weight[2]);

}  // namespace hgp
