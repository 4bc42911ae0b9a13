// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Simulated annealing of a K-way partition under km1: a slow, global search used to ask how far
// the multilevel partitioner's local optima are from better partitions (an experiment's oracle,
// not a step of the default pipeline). Fixed vertices never move.
#pragma once

#include <cstdint>

#include "partitioner/kway_refiner.h"
#include "partitioner/partitioned_hypergraph.h"
#include "partitioner/random.h"

namespace hgp {

struct AnnealStats {
  std::int64_t accepted = 0;
  Weight start_km1 = 0;
  Weight best_km1 = 0;  // of the best partition that fits max_part_weight (start_km1 if none did)
};

// `moves` proposals (those that would leave the vertex in its part included) under the energy
// km1 + μ·Σ overflow, accepted by the Metropolis rule. A proposal moves a free vertex, mostly to
// the part of a random pin of one of its nets, and half the time, when that part has free
// vertices, swaps one of similar weight back. μ starts at the free vertices' incident net cost
// per unit of their weight (of those with nets) and rises a hundredfold over the run; the
// temperature cools geometrically from one that takes a typical loss with probability
// `start_acceptance` to a thousandth of it (0.01 did best after hp1's polish on remapping
// hypergraphs: docs/reproducing-the-thesis.md). Leaves phg at the best partition that fitted max_part_weight, or where it
// started when none did; so km1 never ends above a start that fitted. Deterministic for a given
// rng state on one platform (acceptance goes through std::exp, which libraries may round
// differently).
AnnealStats anneal(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, std::int64_t moves, Random& rng,
                   double start_acceptance = 0.01);

}  // namespace hgp
