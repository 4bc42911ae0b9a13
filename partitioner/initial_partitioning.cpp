// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/initial_partitioning.h"

#include <algorithm>

namespace hgp {

std::vector<std::vector<Side>> initialBisections(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0,
                                                 int tries, int keep, const FmOptions& fm, Random& rng) {
  TwoWayFm refiner;
  std::vector<std::pair<BisectionQuality, std::vector<Side>>> best;  // sorted, best first
  std::vector<Side> side;
  const Weight target[2] = {target0, hg.totalVertexWeight() - target0};
  for (int t = 0; t < tries; ++t) {
    const Side grow = static_cast<Side>(t % 2);
    refiner.grow(hg, bounds, side, grow, target[grow], rng);
    const BisectionQuality q = refiner.refine(hg, bounds, side, fm, rng);
    if (std::any_of(best.begin(), best.end(), [&](const auto& b) { return b.second == side; })) continue;
    // After the equally good ones already kept: the first of equals found stays first.
    const auto at = std::upper_bound(best.begin(), best.end(), q, [](const BisectionQuality& x, const auto& b) { return x < b.first; });
    if (at - best.begin() >= std::max(1, keep)) continue;
    best.insert(at, {q, side});
    if (static_cast<int>(best.size()) > std::max(1, keep)) best.pop_back();
  }
  std::vector<std::vector<Side>> out;
  for (auto& b : best) out.push_back(std::move(b.second));
  return out;
}

}  // namespace hgp
