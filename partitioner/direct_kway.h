// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Direct multilevel K-way partitioning (KaHyPar's and Mt-KaHyPar's "direct" mode): the whole
// hypergraph is coarsened once, down to a few hundred vertices per part; the coarsest level is
// partitioned into K parts by the caller's method (recursive bisection there costs little); then
// the partition is projected back level by level with K-way refinement at each. Recursive
// bisection instead coarsens every sub-hypergraph again, ⌈log₂ K⌉ times the input's size in all,
// which is what makes large K slow on large inputs.
#pragma once

#include <functional>
#include <vector>

#include "partitioner/partitioner.h"
#include "partitioner/random.h"

namespace hgp {

using CoarsestPartitioner = std::function<std::vector<PartId>(const Hypergraph& coarsest, Random& rng)>;

// The contraction limit of a direct run: half a bisection's limit per part, so that every
// bisection of the coarsest level starts from as many vertices per part as a bisection of the
// input would coarsen to.
VertexId directContractionLimit(const Options& options);

// Partitions `hg` into options.k parts of at most `max_part_weight`. The K-way refinement on the
// way up never lets a part grow beyond the bound; the caller rebalances if the coarsest
// partition broke it.
std::vector<PartId> directKway(const Hypergraph& hg, const Options& options, Weight max_part_weight,
                               const CoarsestPartitioner& partition_coarsest, Random& rng);

}  // namespace hgp
