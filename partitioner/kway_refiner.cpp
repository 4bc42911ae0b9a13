// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// For a vertex v in part a, with A(b) = Σ_{n ∋ v, pc(n, b) > 0} c(n) the cost of v's nets that
// already touch part b, the km1 gain of moving v to b is
//   g(v, b) = Σ_{n ∋ v, pc(n, a) = 1} c(n) − (Σ_{n ∋ v} c(n) − A(b)),
// so one sweep over v's nets gives the gains to every adjacent part at once. The cut gain has the
// same shape: a net becomes uncut when v is its last pin in a and all others are in b, and an
// uncut net of more than one pin (all in a) becomes cut whatever b is. With
// B(b) = Σ_{n ∋ v, pc(n, a) = 1, λ(n) = 2, pc(n, b) > 0} c(n),
//   g_cut(v, b) = B(b) − Σ_{n ∋ v, λ(n) = 1, |n| > 1} c(n).
// For k = 2 both formulas give the same gain for every move, so both objectives find the same
// partition.
#include "partitioner/kway_refiner.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

#include "partitioner/gain_queue.h"

namespace hgp {

namespace {

struct Move {
  PartId to = kInvalidPart;
  Weight gain = 0;
};

class MoveFinder {
 public:
  MoveFinder(PartId k, Objective objective) : _objective(objective), _affinity(k, 0), _stamp(k, kInvalidNet) {}

  // Best target for v among the parts its nets touch (or, with `any_part`, all parts) whose
  // weight allows it; ties go to the lighter part.
  Move best(const PartitionedHypergraph& phg, VertexId v, const PartCapacity& max_part_weight, bool any_part) {
    const Hypergraph& hg = phg.hypergraph();
    const PartId from = phg.partOf(v);
    const PartId k = phg.k();
    const bool cut = _objective == Objective::Cut;
    // g(v, b) = base + affinity(b): km1 base = benefit − incident, cut base = −(uncut nets' cost).
    Weight base = 0;
    _touched.clear();
    for (NetId n : hg.nets(v)) {
      const Weight c = hg.netCost(n);
      if (phg.connectivity(n) == 1) {  // only `from`
        if (cut ? hg.netSize(n) > 1 : phg.pinCount(n, from) > 1) base -= c;
        continue;
      }
      if (!cut) base += (phg.pinCount(n, from) == 1 ? c : 0) - c;
      // Every part of n is a candidate; under cut only a net v alone holds in `from` and whose
      // other pins share one part adds to that part's affinity.
      const Weight share = !cut ? c : phg.pinCount(n, from) == 1 && phg.connectivity(n) == 2 ? c : 0;
      // The parts holding pins of n: from a bit mask of its pin counts, built without a branch, or
      // from its pins when the net is small against k. (Walking the pins of every net, as this did
      // for nets of at most k pins, was most of the K-way refinement's time at K = 24: a dependent
      // load and an unpredictable branch per pin.)
      if (4 * static_cast<std::int64_t>(hg.netSize(n)) < k) {
        for (VertexId u : hg.pins(n)) add(phg.partOf(u), from, n, share);
      } else if (phg.hasPartMasks()) {
        // The same parts in the same (ascending) order as the pin-count scan below, kept as bits.
        for (std::uint64_t mask = phg.partMask(n); mask != 0; mask &= mask - 1) add(std::countr_zero(mask), from, n, share);
      } else {
        const std::int32_t* count = phg.pinCounts(n);
        for (PartId first = 0; first < k; first += 32) {
          const PartId last = std::min<PartId>(k, first + 32);
          std::uint32_t mask = 0;
          for (PartId b = first; b < last; ++b) mask |= static_cast<std::uint32_t>(count[b] > 0) << (b - first);
          for (; mask != 0; mask &= mask - 1) add(first + std::countr_zero(mask), from, n, share);
        }
      }
    }
    Move best;
    const Weight w = hg.vertexWeight(v);
    auto consider = [&](PartId b, Weight affinity) {
      if (phg.partWeight(b) + w > max_part_weight.of(b) && w > 0) return;
      const Weight g = base + affinity;
      if (best.to == kInvalidPart || g > best.gain || (g == best.gain && phg.partWeight(b) < phg.partWeight(best.to))) {
        best.to = b;
        best.gain = g;
      }
    };
    if (any_part)  // parts none of v's nets touch (stamp never set)
      for (PartId b = 0; b < k; ++b)
        if (b != from && _stamp[b] == kInvalidNet) consider(b, 0);
    for (PartId b : _touched) {
      consider(b, _affinity[b]);
      _affinity[b] = 0;
      _stamp[b] = kInvalidNet;
    }
    return best;
  }

 private:
  void add(PartId b, PartId from, NetId n, Weight c) {
    if (b == from || _stamp[b] == n) return;
    if (_stamp[b] == kInvalidNet) _touched.push_back(b);
    _stamp[b] = n;
    _affinity[b] += c;
  }
  Objective _objective;
  std::vector<Weight> _affinity;
  std::vector<NetId> _stamp;
  std::vector<PartId> _touched;
};

}  // namespace

Weight kwayRefine(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, int passes, Random& rng,
                  Objective objective) {
  const Hypergraph& hg = phg.hypergraph();
  MoveFinder finder(phg.k(), objective);
  Weight total_gain = 0;
  std::vector<std::uint8_t> queued(hg.numVertices(), 0);
  std::vector<VertexId> boundary;
  for (int pass = 0; pass < passes; ++pass) {
    boundary.clear();
    for (NetId n = 0; n < hg.numNets(); ++n) {
      if (phg.connectivity(n) == 1) continue;
      for (VertexId v : hg.pins(n))
        if (!queued[v] && !hg.isFixed(v)) {
          queued[v] = 1;
          boundary.push_back(v);
        }
    }
    rng.shuffle(std::span<VertexId>(boundary));
    Weight pass_gain = 0;
    bool moved_any = false;
    for (VertexId v : boundary) {
      queued[v] = 0;
      const Move m = finder.best(phg, v, max_part_weight, false);
      if (m.to == kInvalidPart) continue;
      const PartId from = phg.partOf(v);
      const Weight w = hg.vertexWeight(v);
      // With per-part bounds "evens out" compares how full the parts are, not their weights.
      const bool evens_out =
          m.gain == 0 && w > 0 &&
          (max_part_weight.uniform()
               ? phg.partWeight(m.to) + w < phg.partWeight(from)
               : static_cast<double>(phg.partWeight(m.to) + w) / static_cast<double>(std::max<Weight>(1, max_part_weight.of(m.to))) <
                     static_cast<double>(phg.partWeight(from)) / static_cast<double>(std::max<Weight>(1, max_part_weight.of(from))));
      if (m.gain > 0 || evens_out) {
        phg.move(v, m.to);
        pass_gain += m.gain;
        moved_any = true;
      }
    }
    total_gain += pass_gain;
    if (pass_gain == 0 && !moved_any) break;
    if (pass_gain == 0 && pass > 0) break;
  }
#ifdef PVR_HEAVY_ASSERTIONS
  if (const std::string problem = phg.check(); !problem.empty()) throw std::logic_error("k-way refinement: " + problem);
#endif
  return total_gain;
}

Weight kwayFm(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, int passes, int stop_moves, Random& rng,
              Objective objective) {
  const Hypergraph& hg = phg.hypergraph();
  const VertexId n = hg.numVertices();
  MoveFinder finder(phg.k(), objective);
  GainQueue queue(n);
  std::vector<PartId> target(n, kInvalidPart);
  std::vector<std::uint8_t> locked(n, 0);
  struct Step {
    VertexId v;
    PartId from;
  };
  std::vector<Step> log;
  std::vector<VertexId> boundary;
  std::vector<std::uint32_t> rated_at(n, 0);
  std::uint32_t move_stamp = 0;
  const Weight initial = phg.objective(objective);
  // Neighbours are re-rated after a move only through nets this small; larger nets leave stale
  // keys that are corrected when the vertex reaches the top of the queue.
  constexpr VertexId kUpdateNetSize = 64;
  auto rate = [&](VertexId v) {
    const Move m = finder.best(phg, v, max_part_weight, false);
    target[v] = m.to;
    if (m.to == kInvalidPart) {
      if (queue.contains(v)) queue.remove(v);
      return;
    }
    if (queue.contains(v)) queue.changeKey(v, m.gain);
    else queue.insert(v, m.gain);
  };
  for (int pass = 0; pass < passes; ++pass) {
    const Weight start = phg.objective(objective);
    std::fill(locked.begin(), locked.end(), 0);
    boundary.clear();
    for (NetId e = 0; e < hg.numNets(); ++e) {
      if (phg.connectivity(e) == 1) continue;
      for (VertexId v : hg.pins(e))
        if (!locked[v] && !hg.isFixed(v)) {
          locked[v] = 1;  // reused as "seen" while collecting
          boundary.push_back(v);
        }
    }
    for (VertexId v : boundary) locked[v] = 0;
    rng.shuffle(std::span<VertexId>(boundary));
    for (VertexId v : boundary) rate(v);

    log.clear();
    Weight best = phg.objective(objective);
    std::size_t best_prefix = 0;
    while (!queue.empty()) {
      const VertexId v = queue.top();
      const Weight key = queue.topKey();
      const Move m = finder.best(phg, v, max_part_weight, false);
      if (m.to == kInvalidPart) {
        queue.remove(v);
        continue;
      }
      if (m.gain != key) {  // stale: re-rate and look again
        queue.changeKey(v, m.gain);
        continue;
      }
      queue.remove(v);
      locked[v] = 1;
      log.push_back({v, phg.partOf(v)});
      phg.move(v, m.to);
      const Weight now = phg.objective(objective);
      if (now < best) {
        best = now;
        best_prefix = log.size();
      } else if (log.size() - best_prefix > static_cast<std::size_t>(stop_moves)) {
        break;
      }
      // Only nets whose pin count in `from` fell to 0 or 1, or in `to` rose to 1 or 2, change a
      // neighbour's gains (the cut gains too: they change only where λ(n) passes 1 or 2 or a part
      // keeps one pin); each neighbour is re-rated once per move.
      const PartId from = log.back().from;
      ++move_stamp;
      for (NetId e : hg.nets(v)) {
        if (hg.netSize(e) > kUpdateNetSize) continue;
        if (phg.pinCount(e, from) > 1 && phg.pinCount(e, m.to) > 2) continue;
        for (VertexId u : hg.pins(e))
          if (!locked[u] && !hg.isFixed(u) && rated_at[u] != move_stamp) {
            rated_at[u] = move_stamp;
            rate(u);
          }
      }
    }
    queue.clear();
    for (std::size_t i = log.size(); i > best_prefix; --i) phg.move(log[i - 1].v, log[i - 1].from);
    if (phg.objective(objective) >= start) break;
  }
#ifdef PVR_HEAVY_ASSERTIONS
  if (const std::string problem = phg.check(); !problem.empty()) throw std::logic_error("k-way FM: " + problem);
#endif
  return initial - phg.objective(objective);
}

bool rebalance(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, Objective objective) {
  const Hypergraph& hg = phg.hypergraph();
  MoveFinder finder(phg.k(), objective);
  auto overloaded = [&] {
    for (PartId p = 0; p < phg.k(); ++p)
      if (phg.partWeight(p) > max_part_weight.of(p)) return true;
    return false;
  };
  // Each round ranks the free vertices of overloaded parts by their best feasible move and
  // applies the cheapest ones while their part is still too heavy; a few rounds settle it.
  for (int round = 0; round < 16 && overloaded(); ++round) {
    struct Candidate {
      Weight gain;
      VertexId v;
    };
    std::vector<Candidate> candidates;
    for (VertexId v = 0; v < hg.numVertices(); ++v) {
      if (hg.isFixed(v) || hg.vertexWeight(v) == 0 || phg.partWeight(phg.partOf(v)) <= max_part_weight.of(phg.partOf(v)))
        continue;
      const Move m = finder.best(phg, v, max_part_weight, true);
      if (m.to != kInvalidPart) candidates.push_back({m.gain, v});
    }
    if (candidates.empty()) break;
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.gain > b.gain; });
    for (const Candidate& c : candidates) {
      if (phg.partWeight(phg.partOf(c.v)) <= max_part_weight.of(phg.partOf(c.v))) continue;
      const Move m = finder.best(phg, c.v, max_part_weight, true);
      if (m.to != kInvalidPart) phg.move(c.v, m.to);
    }
  }
  return !overloaded();
}

}  // namespace hgp
