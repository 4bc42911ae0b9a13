// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Refinement of partitions the caller already has, the public entry point beside partition():
// each start is rebalanced to the part bounds and improved by K-way label propagation; the best of
// them (feasible first, then lowest km1) gets further label-propagation passes, K-way FM and, if
// asked, simulated annealing. The remap layer polishes its warm starts of the one-phase model with
// it, and fits an assignment to unequal part bounds. Fixed vertices never move. The same
// hypergraph, starts and options give the same result.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "partitioner/hypergraph.h"

namespace hgp {

struct RefinementOptions {
  // The part bounds: one for every part (one value) or one per part (k values).
  std::vector<Weight> max_part_weight;
  std::uint64_t seed = 1;
  int start_passes = 1;           // label-propagation passes on every start
  int best_passes = 0;            // more on the best start
  int fm_passes = 0;              // K-way FM passes on the best
  std::int64_t anneal_moves = 0;  // simulated-annealing proposals on the best, then one more pass if start_passes > 0
};

struct Refinement {
  std::vector<PartId> parts;  // empty when no start beat `to_beat`
  Weight km1 = -1;
  bool feasible = false;
};

// A partition the starts must beat to be taken (e.g. one partition() made): a start wins when it is
// feasible and this is not, or equally feasible with lower km1.
struct Incumbent {
  Weight km1 = 0;
  bool feasible = false;
};

// `starts`: partitions of hg into k parts, one part id per vertex (fixed vertices in their parts).
// Throws std::invalid_argument on a start of the wrong size, a part outside [0, k), a fixed vertex
// elsewhere than its part, or bounds of the wrong count.
Refinement refine(const Hypergraph& hg, PartId k, std::span<const std::vector<PartId>> starts,
                  const RefinementOptions& options, std::optional<Incumbent> to_beat = std::nullopt);

}  // namespace hgp
