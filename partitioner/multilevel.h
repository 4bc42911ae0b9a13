// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The multilevel bisection: coarsen, bisect the coarsest level, project and refine level by
// level; optional V-cycles re-coarsen inside the sides of the current bisection and refine again,
// and recombination does the same inside the agreement of two bisections.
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

// One V-cycle: coarsens `hg` where `start` and `other` agree (vertices on the same side in both;
// other = start: inside the sides of start), projects start to the coarsest level and refines it
// on the way up. Both bisections are exact at every level, so the refinement can combine the cut
// of one with that of the other. Returns the refined bisection (not always better than start).
std::vector<Side> vcycle(const Hypergraph& hg, const BisectionBounds& bounds, const std::vector<Side>& start,
                         const std::vector<Side>& other, const Options& options, Random& rng);

// The better of `better` and its V-cycle with `other` (large nets set aside while coarsening, as
// in multilevelBisection): recombination of two runs' bisections, never worse than `better`.
std::vector<Side> recombineBisections(const Hypergraph& hg, const BisectionBounds& bounds, const std::vector<Side>& better,
                                      const std::vector<Side>& other, const Options& options, Random& rng);

}  // namespace hgp
