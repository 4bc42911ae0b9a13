// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Direct K-way refinement of the objective (km1 or cut) after recursive bisection, and a
// rebalancer for partitions that exceed the weight bound. Fixed vertices never move.
#pragma once

#include <span>

#include "partitioner/partitioned_hypergraph.h"
#include "partitioner/random.h"

namespace hgp {

// The weight bound of every part: one value for all (the usual (1 + ε)·W/K), or one per part, for
// parts of different sizes (processors of different speeds, say).
class PartCapacity {
 public:
  PartCapacity(Weight uniform) : _uniform(uniform) {}  // NOLINT: a plain bound converts implicitly
  explicit PartCapacity(std::span<const Weight> per_part) : _per_part(per_part) {}
  Weight of(PartId p) const { return _per_part.empty() ? _uniform : _per_part[p]; }
  bool uniform() const { return _per_part.empty(); }

 private:
  Weight _uniform = 0;
  std::span<const Weight> _per_part;
};

// Passes over the boundary vertices in random order; each vertex moves to the adjacent part of
// highest gain when that gain is positive (or zero while it evens out part weights) and the
// target stays within `max_part_weight`. The objective never increases. Returns the total gain.
Weight kwayRefine(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, int passes, Random& rng,
                  Objective objective = Objective::Km1);

// K-way FM: repeatedly applies the best move among the boundary vertices, negative gains
// included, locks the moved vertex, and rolls back to the best prefix of the pass; a pass stops
// after `stop_moves` moves without a new best. The objective never increases. Returns the total gain.
Weight kwayFm(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, int passes, int stop_moves, Random& rng,
              Objective objective = Objective::Km1);

// Moves free vertices out of parts heavier than `max_part_weight` into parts with room, choosing
// the moves of least loss in the objective first. Returns true when every part fits afterwards.
bool rebalance(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, Objective objective = Objective::Km1);

}  // namespace hgp
