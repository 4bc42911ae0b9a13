// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Hypergraphs that more than one partitioner test file needs.
#pragma once

#include <utility>
#include <vector>

#include "partitioner/hypergraph_builder.h"

namespace hgp::testing {

// A path of 1000 vertices as 2-pin nets of cost 2^40; every third vertex weighs zero, the others
// about 2^33, so that the total is far beyond 2^31.
inline Hypergraph heavyPath() {
  HypergraphBuilder b(1000);
  for (VertexId v = 0; v + 1 < 1000; ++v) {
    const VertexId pins[] = {v, v + 1};
    b.addNet(pins, Weight{1} << 40);
  }
  std::vector<Weight> weights(1000);
  for (VertexId v = 0; v < 1000; ++v) weights[v] = v % 3 == 0 ? 0 : (Weight{1} << 33) + v;
  b.setVertexWeights(weights);
  return std::move(b).build();
}

}  // namespace hgp::testing
