// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Multilevel K-way refinement: the whole hypergraph is coarsened again without merging vertices
// of different parts, so the partition carries over to every level unchanged; then K-way label
// propagation and K-way FM run at each level from the coarsest up. Moving a coarse vertex moves a
// whole cluster at once, which escapes local minima a single-level pass cannot. This is the
// direct K-way optimisation the thesis leaves as future work.
#pragma once

#include <vector>

#include "partitioner/partitioner.h"
#include "partitioner/random.h"

namespace hgp {

// Refines `parts` in place; options.objective never increases and no part grows beyond `max_part_weight`
// (parts already heavier only get lighter). Fixed vertices stay.
void kwayVcycle(const Hypergraph& hg, PartId k, std::vector<PartId>& parts, Weight max_part_weight,
                const Options& options, Random& rng);

}  // namespace hgp
