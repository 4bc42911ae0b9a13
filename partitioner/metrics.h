// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Objective and balance metrics computed from scratch: the slow, obviously correct reference
// that every test and debug check compares the incremental partition state against.
//   km1       = Σ_n c(n)·(λ(n) − 1), λ(n) = number of parts net n touches (connectivity − 1)
//   cut       = Σ_{n: λ(n) > 1} c(n)
//   imbalance = max_p W(p) / ⌈W/K⌉ − 1
//   feasible  ⇔ every part weighs at most (1 + ε)·⌈W/K⌉
#pragma once

#include <span>
#include <string>
#include <vector>

#include "partitioner/hypergraph.h"
#include "partitioner/objective.h"

namespace hgp {

Weight km1(const Hypergraph& hg, std::span<const PartId> parts);
Weight cutNets(const Hypergraph& hg, std::span<const PartId> parts);
// km1 or cut, as `objective` says.
Weight objectiveValue(const Hypergraph& hg, std::span<const PartId> parts, Objective objective);
std::vector<Weight> partWeights(const Hypergraph& hg, std::span<const PartId> parts, PartId k);
// ⌈W/K⌉, the weight of a perfectly balanced part.
Weight perfectPartWeight(Weight total, PartId k);
// ⌊(1 + ε)·⌈W/K⌉⌋, the heaviest a part may be.
Weight maxPartWeight(Weight total, PartId k, double epsilon);
double imbalance(const Hypergraph& hg, std::span<const PartId> parts, PartId k);
bool isFeasible(const Hypergraph& hg, std::span<const PartId> parts, PartId k, double epsilon);

// Checks that `parts` is a valid partition: one entry per vertex, each in [0, k), fixed vertices
// in their parts. Returns an empty string when valid, else a description of the first problem.
std::string validatePartition(const Hypergraph& hg, std::span<const PartId> parts, PartId k);

}  // namespace hgp
