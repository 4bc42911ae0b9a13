// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/annealing.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace hgp {
namespace {

Weight overflow(Weight weight, Weight capacity) { return std::max<Weight>(0, weight - capacity); }

}  // namespace

AnnealStats anneal(PartitionedHypergraph& phg, const PartCapacity& max_part_weight, std::int64_t moves, Random& rng,
                   double start_acceptance) {
  const Hypergraph& hg = phg.hypergraph();
  const PartId k = phg.k();
  AnnealStats stats;
  stats.start_km1 = stats.best_km1 = phg.km1();
  std::vector<VertexId> free_vertices;
  double cost_sum = 0.0, weight_sum = 0.0, free_weight = 0.0;
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (hg.isFixed(v)) continue;
    free_vertices.push_back(v);
    free_weight += static_cast<double>(hg.vertexWeight(v));
    if (hg.degree(v) == 0) continue;
    for (NetId n : hg.nets(v)) cost_sum += static_cast<double>(hg.netCost(n));
    weight_sum += static_cast<double>(hg.vertexWeight(v));
  }
  // When the vertices with nets weigh nothing, balance rests on the others: price it by theirs.
  if (weight_sum == 0.0) weight_sum = free_weight;
  if (free_vertices.empty() || k < 2 || moves <= 0 || !(start_acceptance > 0.0 && start_acceptance < 1.0)) return stats;

  // Free vertices of every part, those without nets too, so that a swap can draw its partner.
  std::vector<std::vector<VertexId>> members(k);
  std::vector<std::size_t> slot(hg.numVertices(), 0);
  for (VertexId v : free_vertices) {
    slot[v] = members[phg.partOf(v)].size();
    members[phg.partOf(v)].push_back(v);
  }
  auto relocate = [&](VertexId v, PartId to) {
    auto& out = members[phg.partOf(v)];
    out[slot[v]] = out.back();
    slot[out[slot[v]]] = slot[v];
    out.pop_back();
    slot[v] = members[to].size();
    members[to].push_back(v);
    phg.move(v, to);
  };
  // A proposal: a free vertex v and, seven times in eight, the part of a random pin of a random net
  // of it, so that most moves go to adjacent parts (a move elsewhere only adds connectivity, but
  // vertices without nets carry balance and need some); half of them also send a free vertex of
  // that part back the other way, because with parts of a few dozen vertices and a bound of a few
  // percent most single moves overfill their target.
  struct Proposal {
    VertexId v = 0, partner = kInvalidVertex;
    PartId from = 0, to = 0;
  };
  auto propose = [&](Proposal& m) {
    m.v = free_vertices[rng.below(free_vertices.size())];
    const auto nets = hg.nets(m.v);
    m.from = phg.partOf(m.v);
    if (nets.empty() || rng.below(8) == 0) {
      m.to = static_cast<PartId>(rng.below(static_cast<std::uint64_t>(k)));
    } else {
      const auto pins = hg.pins(nets[rng.below(nets.size())]);
      m.to = phg.partOf(pins[rng.below(pins.size())]);
    }
    m.partner = kInvalidVertex;
    if (m.to == m.from) return false;
    const auto& others = members[m.to];
    if (rng.flip() && !others.empty()) {
      // Of four draws, the partner nearest in weight, so that the swap keeps both parts' weights.
      const Weight w = hg.vertexWeight(m.v);
      for (int draw = 0; draw < 4; ++draw) {
        const VertexId u = others[rng.below(others.size())];
        if (m.partner == kInvalidVertex ||
            std::abs(hg.vertexWeight(u) - w) < std::abs(hg.vertexWeight(m.partner) - w))
          m.partner = u;
      }
    }
    return true;
  };
  auto partOverflow = [&](PartId p) { return overflow(phg.partWeight(p), max_part_weight.of(p)); };
  auto apply = [&](const Proposal& m) {
    relocate(m.v, m.to);
    if (m.partner != kInvalidVertex) relocate(m.partner, m.from);
  };
  auto undo = [&](const Proposal& m) {
    if (m.partner != kInvalidVertex) relocate(m.partner, m.to);
    relocate(m.v, m.from);
  };
  // Penalty per unit of overflow: what a vertex's nets cost per unit of its weight, on average, so
  // that overfilling a part by one vertex costs about as much as cutting all of that vertex's nets
  // at the start; it rises a hundredfold over the run, so that the end is as good as bound.
  const double base_penalty = weight_sum > 0 ? cost_sum / weight_sum : 0.0;

  // Start temperature: a typical km1 loss of a proposal is accepted with start_acceptance.
  double loss_sum = 0.0;
  int losses = 0;
  for (int i = 0; i < 256; ++i) {
    Proposal m;
    if (!propose(m)) continue;
    const Weight before = phg.km1();
    apply(m);
    if (phg.km1() > before) loss_sum += static_cast<double>(phg.km1() - before), ++losses;
    undo(m);
  }
  // No loss among the samples (few vertices with nets, say): the mean net cost stands in for one.
  const double typical_loss = losses > 0 ? loss_sum / losses
                                         : static_cast<double>(hg.totalNetCost()) / std::max<NetId>(1, hg.numNets());
  if (typical_loss <= 0.0) return stats;
  const double t_start = typical_loss / std::log(1.0 / start_acceptance);
  const double cooling = std::pow(1e-3, 1.0 / static_cast<double>(moves));

  Weight total_overflow = 0;
  for (PartId p = 0; p < k; ++p) total_overflow += partOverflow(p);
  std::vector<PartId> start = phg.parts();
  std::vector<PartId> best;
  if (total_overflow == 0) best = start;
  Weight best_km1 = total_overflow == 0 ? phg.km1() : 0;
  double temperature = t_start;
  for (std::int64_t i = 0; i < moves; ++i, temperature *= cooling) {
    Proposal m;
    if (!propose(m)) continue;
    const double penalty = base_penalty * std::pow(100.0, static_cast<double>(i) / static_cast<double>(moves));
    const Weight km1_before = phg.km1();
    const Weight overflow_before = partOverflow(m.from) + partOverflow(m.to);
    apply(m);
    const Weight overflow_after = partOverflow(m.from) + partOverflow(m.to);
    const double delta =
        static_cast<double>(phg.km1() - km1_before) + penalty * static_cast<double>(overflow_after - overflow_before);
    if (delta > 0) {
      // Uniform in (0, 1] from 53 random bits.
      const double u = (static_cast<double>(rng.next() >> 11) + 1.0) * 0x1.0p-53;
      if (u >= std::exp(-delta / temperature)) {
        undo(m);
        continue;
      }
    }
    ++stats.accepted;
    total_overflow += overflow_after - overflow_before;
    if (total_overflow == 0 && (best.empty() || phg.km1() < best_km1)) {
      best = phg.parts();
      best_km1 = phg.km1();
    }
  }
  if (best.empty()) {
    phg = PartitionedHypergraph(hg, k, std::move(start));
  } else {
    phg = PartitionedHypergraph(hg, k, std::move(best));
    stats.best_km1 = best_km1;
  }
  return stats;
}

}  // namespace hgp
