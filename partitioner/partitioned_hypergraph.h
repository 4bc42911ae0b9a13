// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// K-way partition state over an immutable Hypergraph: the part of every vertex, part weights,
// the pin count of every (net, part) pair and the connectivity λ(n) of every net, kept
// incrementally under move(), with both objectives, km1 and cut, tracked alongside. check()
// recomputes all of it from scratch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "partitioner/hypergraph.h"
#include "partitioner/objective.h"

namespace hgp {

class PartitionedHypergraph {
 public:
  PartitionedHypergraph(const Hypergraph& hg, PartId k, std::vector<PartId> parts);

  const Hypergraph& hypergraph() const { return *_hg; }
  PartId k() const { return _k; }
  PartId partOf(VertexId v) const { return _parts[v]; }
  const std::vector<PartId>& parts() const { return _parts; }
  Weight partWeight(PartId p) const { return _part_weight[p]; }
  std::int32_t pinCount(NetId n, PartId p) const { return _pin_count[static_cast<size_t>(n) * _k + p]; }
  // The k pin counts of n, contiguous: pinCounts(n)[p] == pinCount(n, p).
  const std::int32_t* pinCounts(NetId n) const { return _pin_count.data() + static_cast<size_t>(n) * _k; }
  PartId connectivity(NetId n) const { return _connectivity[n]; }
  // For k <= 64: bit p of partMask(n) is set when n has a pin in part p, so that the parts of a
  // net are found without reading its k pin counts (the K-way refinement's inner loop).
  bool hasPartMasks() const { return !_part_mask.empty(); }
  std::uint64_t partMask(NetId n) const { return _part_mask[n]; }
  Weight km1() const { return _km1; }
  Weight cut() const { return _cut; }
  Weight objective(Objective objective) const { return objective == Objective::Cut ? _cut : _km1; }

  // Decrease of the objective if v moved from its part a to part `to`, with |n| the size of n:
  //   km1: Σ c(n)·([pc(n, a) = 1] − [pc(n, to) = 0])
  //   cut: Σ c(n)·([pc(n, a) = 1 ∧ pc(n, to) = |n| − 1 > 0] − [pc(n, a) = |n| > 1])
  // (a single-pin net is never cut, so moving its pin gains nothing under either).
  Weight gain(VertexId v, PartId to, Objective objective = Objective::Km1) const;
  // Moves v (fixed vertices too: callers keep them in place) and updates everything.
  void move(VertexId v, PartId to);

  // Empty when the tracked state equals a from-scratch recomputation, else the first mismatch.
  std::string check() const;

 private:
  const Hypergraph* _hg;
  PartId _k;
  std::vector<PartId> _parts;
  std::vector<Weight> _part_weight;
  std::vector<std::int32_t> _pin_count;
  std::vector<PartId> _connectivity;
  std::vector<std::uint64_t> _part_mask;  // k <= 64 only
  Weight _km1 = 0;
  Weight _cut = 0;
};

}  // namespace hgp
