// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Two-way Fiduccia–Mattheyses refinement and greedy hypergraph growing (the initial bisection),
// both on one incremental gain structure. Fixed vertices never move.
#pragma once

#include <vector>

#include "partitioner/bisection.h"
#include "partitioner/gain_queue.h"
#include "partitioner/random.h"

namespace hgp {

struct FmOptions {
  int passes = 4;        // a pass that does not improve ends the refinement
  int stop_moves = 200;  // moves without a new best before a pass stops
  // Debug check: compare the queued gain of every moved vertex with a fresh recomputation and
  // throw std::logic_error on a mismatch (tests turn it on; it costs O(degree) per move).
  bool verify_gains = false;
};

class TwoWayFm {
 public:
  // Refines `side` in place; never returns a worse bisection than it was given.
  BisectionQuality refine(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side,
                          const FmOptions& options, Random& rng);
  // Greedy hypergraph growing: every free vertex starts on side 1 - `grow`, then the vertex with
  // the best gain joins side `grow` until that side reaches `target` weight. Fixed vertices start
  // on their sides. Overwrites `side`.
  void grow(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side, Side grow,
            Weight target, Random& rng);

 private:
  void initialize(const Hypergraph& hg, const std::vector<Side>& side);
  Weight gain(const Hypergraph& hg, VertexId v) const;
  // Moves v to the other side, updating pin counts, weights, the cut and queued gains; vertices
  // that become boundary vertices are queued when `queue_new` is set.
  void move(const Hypergraph& hg, VertexId v, bool queue_new);
  void enqueue(const Hypergraph& hg, VertexId v);
  int pass(const Hypergraph& hg, const BisectionBounds& bounds, const FmOptions& options, Random& rng);

  std::vector<Side> _side;
  std::vector<std::int32_t> _pin_count;  // 2 per net
  std::vector<std::uint8_t> _locked;     // moved in this pass, or fixed
  std::vector<VertexId> _touched;        // vertices to (re)queue after a move
  std::vector<VertexId> _moves;
  GainQueue _queue[2];                   // _queue[s]: vertices on side s, keyed by gain of leaving
  Weight _weight[2] = {0, 0};
  Weight _cut = 0;
};

}  // namespace hgp
