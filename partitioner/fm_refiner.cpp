// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Two-way FM on the cut (= km1 for two parts). With pc(n, s) the pins of net n on side s, the
// gain of moving v from side a to side b is
//   g(v) = Σ_{n ∋ v} c(n)·([pc(n, a) = 1] − [pc(n, b) = 0])
// (benefit: v was the last pin of n on a; penalty: n had no pin on b). After a move only nets
// whose pin counts cross 0 or 1 change other vertices' gains, which gives the four delta rules in
// move(). A pass moves the best-gain feasible vertex, locks it, logs it, and finally rolls back to
// the best prefix of the log; it stops after `stop_moves` moves without a new best.
#include "partitioner/fm_refiner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "partitioner/metrics.h"

namespace hgp {

Weight bisectionCut(const Hypergraph& hg, const std::vector<Side>& side) {
  Weight cut = 0;
  for (NetId n = 0; n < hg.numNets(); ++n) {
    const auto pins = hg.pins(n);
    const Side first = side[pins[0]];
    for (VertexId v : pins)
      if (side[v] != first) {
        cut += hg.netCost(n);
        break;
      }
  }
  return cut;
}

void sideWeights(const Hypergraph& hg, const std::vector<Side>& side, Weight weight[2]) {
  weight[0] = weight[1] = 0;
  for (VertexId v = 0; v < hg.numVertices(); ++v) weight[side[v]] += hg.vertexWeight(v);
}

BisectionQuality bisectionQuality(Weight cut, const Weight weight[2], const BisectionBounds& bounds) {
  BisectionQuality q;
  q.cut = cut;
  for (int s = 0; s < 2; ++s) q.overload += std::max<Weight>(0, weight[s] - bounds.max_weight[s]);
  // How unevenly the sides use their bounds: |w0/M0 − w1/M1|, cross-multiplied.
  q.unevenness = std::fabs(static_cast<long double>(weight[0]) * bounds.max_weight[1] -
                           static_cast<long double>(weight[1]) * bounds.max_weight[0]);
  return q;
}

void TwoWayFm::initialize(const Hypergraph& hg, const std::vector<Side>& side) {
  _side = side;
  const VertexId n = hg.numVertices();
  _pin_count.assign(2 * static_cast<size_t>(hg.numNets()), 0);
  _cut = 0;
  for (NetId e = 0; e < hg.numNets(); ++e) {
    for (VertexId v : hg.pins(e)) ++_pin_count[2 * e + _side[v]];
    if (_pin_count[2 * e] > 0 && _pin_count[2 * e + 1] > 0) _cut += hg.netCost(e);
  }
  _weight[0] = _weight[1] = 0;
  _locked.assign(n, 0);
  for (VertexId v = 0; v < n; ++v) {
    _weight[_side[v]] += hg.vertexWeight(v);
    if (hg.isFixed(v)) _locked[v] = 1;
  }
  for (auto& q : _queue) q.resize(n);
}

Weight TwoWayFm::gain(const Hypergraph& hg, VertexId v) const {
  const Side from = _side[v];
  Weight g = 0;
  for (NetId e : hg.nets(v)) {
    if (_pin_count[2 * e + from] == 1) g += hg.netCost(e);
    if (_pin_count[2 * e + (1 - from)] == 0) g -= hg.netCost(e);
  }
  return g;
}

void TwoWayFm::enqueue(const Hypergraph& hg, VertexId v) {
  if (_locked[v] || _queue[_side[v]].contains(v)) return;
  _queue[_side[v]].insert(v, gain(hg, v));
}

void TwoWayFm::move(const Hypergraph& hg, VertexId v, bool queue_new) {
  const Side from = _side[v];
  const Side to = 1 - from;
  if (_queue[from].contains(v)) _queue[from].remove(v);
  _touched.clear();
  for (NetId e : hg.nets(v)) {
    const Weight c = hg.netCost(e);
    std::int32_t& pc_from = _pin_count[2 * e + from];
    std::int32_t& pc_to = _pin_count[2 * e + to];
    const auto pins = hg.pins(e);
    // Before the move.
    if (pc_to == 0) {
      _cut += c;
      for (VertexId u : pins) {
        if (u == v) continue;
        if (_queue[from].contains(u)) _queue[from].addToKey(u, c);  // penalty on `to` disappears
        else if (queue_new) _touched.push_back(u);
      }
    } else if (pc_to == 1) {
      for (VertexId u : pins)
        if (_side[u] == to) {
          if (_queue[to].contains(u)) _queue[to].addToKey(u, -c);  // no longer alone on `to`
          break;
        }
    }
    --pc_from;
    ++pc_to;
    // After the move.
    if (pc_from == 0) {
      _cut -= c;
      for (VertexId u : pins)
        if (u != v && _queue[to].contains(u)) _queue[to].addToKey(u, -c);  // `from` is now empty
    } else if (pc_from == 1) {
      for (VertexId u : pins)
        if (u != v && _side[u] == from) {
          if (_queue[from].contains(u)) _queue[from].addToKey(u, c);  // now alone on `from`
          break;
        }
    }
  }
  _side[v] = to;
  _weight[from] -= hg.vertexWeight(v);
  _weight[to] += hg.vertexWeight(v);
  for (VertexId u : _touched) enqueue(hg, u);
}

int TwoWayFm::pass(const Hypergraph& hg, const BisectionBounds& bounds, const FmOptions& options, Random& rng) {
  for (auto& q : _queue) q.clear();
  for (VertexId v = 0; v < hg.numVertices(); ++v) _locked[v] = hg.isFixed(v) ? 1 : 0;

  // Queue the boundary vertices in random order (the order breaks gain ties).
  std::vector<VertexId> boundary;
  std::vector<std::uint8_t> seen(hg.numVertices(), 0);
  for (NetId e = 0; e < hg.numNets(); ++e) {
    if (_pin_count[2 * e] == 0 || _pin_count[2 * e + 1] == 0) continue;
    for (VertexId v : hg.pins(e))
      if (!seen[v] && !_locked[v]) {
        seen[v] = 1;
        boundary.push_back(v);
      }
  }
  rng.shuffle(std::span<VertexId>(boundary));
  for (VertexId v : boundary) enqueue(hg, v);

  const BisectionQuality start = bisectionQuality(_cut, _weight, bounds);
  BisectionQuality best = start;
  std::size_t best_prefix = 0;
  _moves.clear();
  while (true) {
    // The best feasible move out of either side; a vertex too heavy for the other side leaves
    // the queue for the rest of this pass.
    int chosen = -1;
    for (int s = 0; s < 2; ++s) {
      while (!_queue[s].empty()) {
        const VertexId v = _queue[s].top();
        if (_weight[1 - s] + hg.vertexWeight(v) <= bounds.max_weight[1 - s] || hg.vertexWeight(v) == 0) break;
        _queue[s].remove(v);
      }
      if (_queue[s].empty()) continue;
      if (chosen < 0 || _queue[s].topKey() > _queue[chosen].topKey()) {
        chosen = s;
      } else if (_queue[s].topKey() == _queue[chosen].topKey()) {
        // Equal gains: move out of the fuller side (relative to its bound).
        const long double fill_s = static_cast<long double>(_weight[s]) * bounds.max_weight[chosen];
        const long double fill_c = static_cast<long double>(_weight[chosen]) * bounds.max_weight[s];
        if (fill_s > fill_c) chosen = s;
      }
    }
    if (chosen < 0) break;
    const VertexId v = _queue[chosen].top();
    if (options.verify_gains && _queue[chosen].topKey() != gain(hg, v))
      throw std::logic_error("FM: queued gain " + std::to_string(_queue[chosen].topKey()) + " of vertex " +
                             std::to_string(v) + " but recomputed " + std::to_string(gain(hg, v)));
    _locked[v] = 1;
    move(hg, v, true);
    _moves.push_back(v);
    const BisectionQuality q = bisectionQuality(_cut, _weight, bounds);
    if (q < best) {
      best = q;
      best_prefix = _moves.size();
    } else if (_moves.size() - best_prefix > static_cast<std::size_t>(options.stop_moves)) {
      break;
    }
  }
  for (auto& q : _queue) q.clear();
  for (std::size_t i = _moves.size(); i > best_prefix; --i) move(hg, _moves[i - 1], false);
  return start < best || best < start ? static_cast<int>(best_prefix) : 0;
}

BisectionQuality TwoWayFm::refine(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side,
                                  const FmOptions& options, Random& rng) {
  initialize(hg, side);
  for (int p = 0; p < options.passes; ++p)
    if (pass(hg, bounds, options, rng) == 0) break;
#ifdef PVR_HEAVY_ASSERTIONS
  if (bisectionCut(hg, _side) != _cut) throw std::logic_error("FM: tracked cut differs from recomputed cut");
#endif
  side = _side;
  return bisectionQuality(_cut, _weight, bounds);
}

void TwoWayFm::grow(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side, Side grow_side,
                    Weight target, Random& rng) {
  const VertexId n = hg.numVertices();
  side.assign(n, static_cast<Side>(1 - grow_side));
  for (VertexId v = 0; v < n; ++v) {
    const int fs = fixedSide(hg, v, bounds.split);
    if (fs >= 0) side[v] = static_cast<Side>(fs);
  }
  initialize(hg, side);
  // Vertices already on the growing side are locked: only the other side's queue is used.
  for (VertexId v = 0; v < n; ++v)
    if (_side[v] == grow_side) _locked[v] = 1;
  for (NetId e = 0; e < hg.numNets(); ++e)
    if (_pin_count[2 * e] > 0 && _pin_count[2 * e + 1] > 0)
      for (VertexId v : hg.pins(e)) enqueue(hg, v);

  std::vector<VertexId> order(n);
  for (VertexId v = 0; v < n; ++v) order[v] = v;
  rng.shuffle(std::span<VertexId>(order));
  std::size_t next_seed = 0;
  GainQueue& queue = _queue[1 - grow_side];
  while (_weight[grow_side] < target) {
    VertexId v = kInvalidVertex;
    while (!queue.empty()) {
      const VertexId top = queue.top();
      if (_weight[grow_side] + hg.vertexWeight(top) <= bounds.max_weight[grow_side]) {
        v = top;
        break;
      }
      queue.remove(top);
      _locked[top] = 1;  // too heavy for the growing side
    }
    if (v == kInvalidVertex) {  // no frontier: start a new region at a random free vertex
      while (next_seed < order.size() &&
             (_locked[order[next_seed]] ||
              _weight[grow_side] + hg.vertexWeight(order[next_seed]) > bounds.max_weight[grow_side]))
        ++next_seed;
      if (next_seed == order.size()) break;
      v = order[next_seed];
    }
    _locked[v] = 1;
    move(hg, v, true);
  }
  side = _side;
}

}  // namespace hgp
