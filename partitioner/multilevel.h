// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The multilevel bisection: coarsen, bisect the coarsest level, project and refine level by
// level; optional V-cycles re-coarsen inside the sides of the current bisection and refine again.
#pragma once

#include <vector>

#include "partitioner/bisection.h"
#include "partitioner/partitioner.h"
#include "partitioner/random.h"

namespace hgp {

// `target0` is the ideal weight of side 0; `communities` (one id per vertex, or empty) guide the
// coarsening. Never returns a bisection that breaks a fixed vertex.
std::vector<Side> multilevelBisection(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0,
                                      const std::vector<PartId>& communities, const Options& options, Random& rng);

}  // namespace hgp
