// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/initial_partitioning.h"

namespace hgp {

std::vector<Side> initialBisection(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0, int tries,
                                   const FmOptions& fm, Random& rng) {
  TwoWayFm refiner;
  std::vector<Side> best_side, side;
  BisectionQuality best;
  const Weight target[2] = {target0, hg.totalVertexWeight() - target0};
  for (int t = 0; t < tries; ++t) {
    const Side grow = static_cast<Side>(t % 2);
    refiner.grow(hg, bounds, side, grow, target[grow], rng);
    const BisectionQuality q = refiner.refine(hg, bounds, side, fm, rng);
    if (best_side.empty() || q < best) {
      best = q;
      best_side = side;
    }
  }
  return best_side;
}

}  // namespace hgp
