// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// K-way partitioning by recursive multilevel bisection. A range of k parts is split into
// ⌊k/2⌋ and ⌈k/2⌉ parts with target weights in that proportion. Each bisection gets the adaptive
// imbalance
//   ε' = ((1 + ε)·k·⌈W/K⌉ / W_sub)^(1/⌈log₂ k⌉) − 1,
// so the bounds compound to exactly (1 + ε)·⌈W/K⌉ at the leaves while early bisections may use
// what later ones leave over. Under km1 cut nets are split: each side keeps the net restricted to
// its own pins, so the cut of every bisection adds exactly the λ − 1 increase it causes, and the
// sum over all bisections is the km1 of the final partition. Under cut a cut net is dropped from
// both sides: it is paid for once, whatever later bisections do, so the sum over all bisections
// is the cut of the final partition.
#pragma once

#include <vector>

#include "partitioner/bisection.h"
#include "partitioner/partitioner.h"
#include "partitioner/random.h"

namespace hgp {

struct RecursionTargets {
  Weight perfect_part_weight = 0;  // ⌈W/K⌉ of the whole hypergraph
  Weight max_part_weight = 0;      // (1 + ε)·⌈W/K⌉
  double epsilon = 0.0;
};

// Bounds of the bisection of a sub-hypergraph of weight `weight` into k parts (k ≥ 2).
BisectionBounds bisectionBounds(Weight weight, PartId k, PartId first_part, const RecursionTargets& targets);

// The sub-hypergraph of the vertices on side `s`; `to_parent` maps its vertices to `hg`'s. Under
// km1 cut nets are restricted to their pins on `s`, under cut they are dropped; single-pin
// remainders are dropped under both.
Hypergraph extractSide(const Hypergraph& hg, const std::vector<Side>& side, Side s, Objective objective,
                       std::vector<VertexId>& to_parent);

// Writes parts in [first_part, first_part + k) into parts[to_original[v]] for every vertex v.
// `communities` (per vertex of hg, or empty) are detected once on the input and restricted to
// each sub-hypergraph, which is cheaper than detecting them again at every bisection.
void recursiveBisection(const Hypergraph& hg, const std::vector<VertexId>& to_original,
                        const std::vector<PartId>& communities, PartId first_part, PartId k,
                        const RecursionTargets& targets, const Options& options, Random& rng,
                        std::vector<PartId>& parts);

}  // namespace hgp
