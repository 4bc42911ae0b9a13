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

#include "partitioner/coarsening.h"
#include "partitioner/partitioner.h"
#include "partitioner/random.h"

namespace hgp {

// Refines `parts` in place; options.objective never increases and no part grows beyond `max_part_weight`
// (parts already heavier only get lighter). Fixed vertices stay.
// The way up of a multilevel K-way run: `coarsest_parts` partitions h's coarsest level; it is
// refined there (K-way label propagation, then K-way FM), projected to the next finer level and
// refined again, down to `hg` itself. Returns the partition of `hg`.
std::vector<PartId> kwayUncoarsen(const Hypergraph& hg, const Hierarchy& h, PartId k, std::vector<PartId> coarsest_parts,
                                  Weight max_part_weight, const Options& options, Random& rng);

void kwayVcycle(const Hypergraph& hg, PartId k, std::vector<PartId>& parts, Weight max_part_weight,
                const Options& options, Random& rng);

}  // namespace hgp
