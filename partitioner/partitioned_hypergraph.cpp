// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/partitioned_hypergraph.h"

#include <stdexcept>

#include "partitioner/metrics.h"

namespace hgp {

PartitionedHypergraph::PartitionedHypergraph(const Hypergraph& hg, PartId k, std::vector<PartId> parts)
    : _hg(&hg), _k(k), _parts(std::move(parts)) {
  if (static_cast<VertexId>(_parts.size()) != hg.numVertices())
    throw std::invalid_argument("partitioned hypergraph: one part per vertex expected");
  _part_weight.assign(k, 0);
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (_parts[v] < 0 || _parts[v] >= k) throw std::invalid_argument("partitioned hypergraph: part out of range");
    _part_weight[_parts[v]] += hg.vertexWeight(v);
  }
  _pin_count.assign(static_cast<size_t>(hg.numNets()) * k, 0);
  _connectivity.assign(hg.numNets(), 0);
  const bool masks = k <= 64;
  if (masks) _part_mask.assign(hg.numNets(), 0);
  for (NetId n = 0; n < hg.numNets(); ++n) {
    for (VertexId v : hg.pins(n)) {
      if (_pin_count[static_cast<size_t>(n) * k + _parts[v]]++ > 0) continue;
      ++_connectivity[n];  // the part's first pin in the net
      if (masks) _part_mask[n] |= std::uint64_t{1} << _parts[v];
    }
    _km1 += hg.netCost(n) * (_connectivity[n] - 1);
    if (_connectivity[n] > 1) _cut += hg.netCost(n);
  }
}

Weight PartitionedHypergraph::gain(VertexId v, PartId to, Objective objective) const {
  const PartId from = _parts[v];
  if (from == to) return 0;
  Weight g = 0;
  for (NetId n : _hg->nets(v)) {
    const VertexId size = _hg->netSize(n);
    if (objective == Objective::Cut) {
      if (pinCount(n, from) == 1 && pinCount(n, to) == size - 1 && size > 1) g += _hg->netCost(n);
      if (pinCount(n, from) == size && size > 1) g -= _hg->netCost(n);
    } else {
      if (pinCount(n, from) == 1) g += _hg->netCost(n);
      if (pinCount(n, to) == 0) g -= _hg->netCost(n);
    }
  }
  return g;
}

void PartitionedHypergraph::move(VertexId v, PartId to) {
  const PartId from = _parts[v];
  if (from == to) return;
  for (NetId n : _hg->nets(v)) {
    std::int32_t* row = &_pin_count[static_cast<size_t>(n) * _k];
    if (--row[from] == 0) {
      if (--_connectivity[n] == 1) _cut -= _hg->netCost(n);
      _km1 -= _hg->netCost(n);
      if (!_part_mask.empty()) _part_mask[n] &= ~(std::uint64_t{1} << from);
    }
    if (row[to]++ == 0) {
      if (++_connectivity[n] == 2) _cut += _hg->netCost(n);
      _km1 += _hg->netCost(n);
      if (!_part_mask.empty()) _part_mask[n] |= std::uint64_t{1} << to;
    }
  }
  _parts[v] = to;
  _part_weight[from] -= _hg->vertexWeight(v);
  _part_weight[to] += _hg->vertexWeight(v);
}

std::string PartitionedHypergraph::check() const {
  const Weight fresh = hgp::km1(*_hg, _parts);
  if (fresh != _km1) return "km1 tracked " + std::to_string(_km1) + " but recomputed " + std::to_string(fresh);
  const Weight fresh_cut = cutNets(*_hg, _parts);
  if (fresh_cut != _cut) return "cut tracked " + std::to_string(_cut) + " but recomputed " + std::to_string(fresh_cut);
  const auto weights = partWeights(*_hg, _parts, _k);
  for (PartId p = 0; p < _k; ++p)
    if (weights[p] != _part_weight[p])
      return "weight of part " + std::to_string(p) + " tracked " + std::to_string(_part_weight[p]) +
             " but recomputed " + std::to_string(weights[p]);
  if (!_part_mask.empty())
    for (NetId n = 0; n < _hg->numNets(); ++n)
      for (PartId p = 0; p < _k; ++p)
        if (((_part_mask[n] >> p) & 1) != static_cast<std::uint64_t>(pinCount(n, p) > 0))
          return "part mask of net " + std::to_string(n) + " disagrees with its pin count in part " + std::to_string(p);
  std::vector<std::int32_t> counts(_pin_count.size(), 0);
  for (NetId n = 0; n < _hg->numNets(); ++n)
    for (VertexId v : _hg->pins(n)) ++counts[static_cast<size_t>(n) * _k + _parts[v]];
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (counts[i] != _pin_count[i])
      return "pin count of net " + std::to_string(i / _k) + " in part " + std::to_string(i % _k) + " tracked " +
             std::to_string(_pin_count[i]) + " but recomputed " + std::to_string(counts[i]);
  return {};
}

}  // namespace hgp
