// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/large_nets.h"

#include <algorithm>

namespace hgp {

VertexId largeNetThreshold(const Hypergraph& hg) {
  return std::max<VertexId>(kLargeNetFloor, hg.numVertices() / 100);
}

bool hasLargeNets(const Hypergraph& hg, VertexId threshold) {
  for (NetId e = 0; e < hg.numNets(); ++e)
    if (hg.netSize(e) > threshold) return true;
  return false;
}

Hypergraph withoutLargeNets(const Hypergraph& hg, VertexId threshold) {
  std::vector<std::int64_t> offsets{0};
  std::vector<VertexId> pins;
  std::vector<Weight> costs;
  for (NetId e = 0; e < hg.numNets(); ++e) {
    if (hg.netSize(e) > threshold) continue;
    const auto net_pins = hg.pins(e);
    pins.insert(pins.end(), net_pins.begin(), net_pins.end());
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
    costs.push_back(hg.netCost(e));
  }
  std::vector<Weight> weights(hg.numVertices());
  std::vector<PartId> fixed;
  if (hg.hasFixedVertices()) fixed.resize(hg.numVertices());
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    weights[v] = hg.vertexWeight(v);
    if (hg.hasFixedVertices()) fixed[v] = hg.fixedPart(v);
  }
  return Hypergraph(hg.numVertices(), std::move(offsets), std::move(pins), std::move(weights), std::move(costs),
                    std::move(fixed));
}

}  // namespace hgp
