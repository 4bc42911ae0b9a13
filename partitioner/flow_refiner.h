// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Max-flow min-cut refinement of a bisection (in the spirit of KaHyPar's flow refinement). A
// region around the cut is grown on each side, no larger than the other side can absorb
// without breaking its weight bound; the rest of each side is contracted into the source or the
// sink. In the Lawler network of that sub-hypergraph a minimum s-t cut is a bisection of least
// cut among all that only reassign region vertices. Of all minimum cuts the most balanced
// feasible one is taken. A cut with more boundary vertices than one region holds is covered by
// several regions along it. FM finds local moves; flows find the best global reshaping of the
// cut within a region.
#pragma once

#include <vector>

#include "partitioner/bisection.h"
#include "partitioner/large_nets.h"
#include "partitioner/random.h"

namespace hgp {

struct FlowOptions {
  int rounds = 2;                 // passes over the cut per call; stops early without improvement
  VertexId max_region = 20000;    // vertices per side of a region
  // Incidences (vertex, net) of a side's region vertices: the network's size, which decides
  // the cost of max flow.
  std::int64_t max_region_pins = 100000;
  VertexId large_net = kLargeNetFloor;  // nets larger than this do not grow the region
  // A side's region may hold what the other side can absorb plus this many times the slack of
  // the bounds; larger regions find better cuts, and cuts that then break a bound are rejected.
  double region_scale = 8.0;
};

// Improves `side` in place; never returns a worse bisection. Returns the cut reduction.
Weight flowRefine(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side,
                  const FlowOptions& options, Random& rng);

}  // namespace hgp
