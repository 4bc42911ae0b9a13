// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Flow refinement of a K-way partition, one pair of parts at a time. Restricted to the pins in
// parts a and b, a net is cut exactly when it has pins in both, and moving vertices between a
// and b changes km1 by exactly the change of that restricted cut. So the two-way flow refiner
// on the sub-hypergraph of a ∪ b improves km1 directly. Under the cut objective a net with a pin
// outside a ∪ b stays cut whatever a and b exchange, so the sub-hypergraph keeps only the nets
// all of whose pins are in a ∪ b, and its cut changes exactly as the cut of the whole. Pairs are
// visited by decreasing cost of the nets between them that the objective can still save.
#pragma once

#include <vector>

#include "partitioner/random.h"
#include "partitioner/hypergraph.h"
#include "partitioner/objective.h"

namespace hgp {

// Refines `parts` in place with `rounds` flow rounds per pair; no part grows beyond
// `max_part_weight`; fixed vertices stay. Returns the reduction of the objective.
Weight kwayFlowRefine(const Hypergraph& hg, PartId k, std::vector<PartId>& parts, Weight max_part_weight, int rounds,
                      Random& rng, Objective objective = Objective::Km1);

}  // namespace hgp
