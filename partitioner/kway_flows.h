// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Flow refinement of a K-way partition, one pair of parts at a time. Restricted to the pins in
// parts a and b, a net is cut exactly when it has pins in both, and moving vertices between a
// and b changes km1 by exactly the change of that restricted cut. So the two-way flow refiner
// on the sub-hypergraph of a ∪ b improves km1 directly. Pairs are visited by decreasing cut
// cost between them.
#pragma once

#include <vector>

#include "partitioner/random.h"
#include "partitioner/hypergraph.h"

namespace hgp {

// Refines `parts` in place with `rounds` flow rounds per pair; no part grows beyond
// `max_part_weight`; fixed vertices stay. Returns the km1 reduction.
Weight kwayFlowRefine(const Hypergraph& hg, PartId k, std::vector<PartId>& parts, Weight max_part_weight, int rounds,
                      Random& rng);

}  // namespace hgp
