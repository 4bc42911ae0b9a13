// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Construction of the dual CSR: the vertex → net view is a counting sort of the net → pin view.
#include "partitioner/hypergraph.h"

#include <stdexcept>
#include <string>

namespace hgp {

Hypergraph::Hypergraph(VertexId num_vertices, std::vector<std::int64_t> net_offsets,
                       std::vector<VertexId> pins, std::vector<Weight> vertex_weights,
                       std::vector<Weight> net_costs, std::vector<PartId> fixed_parts)
    : _num_vertices(num_vertices),
      _net_offsets(std::move(net_offsets)),
      _pins(std::move(pins)),
      _vertex_weights(std::move(vertex_weights)),
      _net_costs(std::move(net_costs)) {
  if (num_vertices < 0) throw std::invalid_argument("hypergraph: negative vertex count");
  if (_net_offsets.empty()) _net_offsets.push_back(0);
  if (_net_offsets.front() != 0 || _net_offsets.back() != static_cast<std::int64_t>(_pins.size()))
    throw std::invalid_argument("hypergraph: net offsets do not span the pin array");
  const NetId m = numNets();
  for (NetId n = 0; n < m; ++n)
    if (_net_offsets[n + 1] < _net_offsets[n])
      throw std::invalid_argument("hypergraph: net offsets decrease at net " + std::to_string(n));
  if (_vertex_weights.empty()) _vertex_weights.assign(num_vertices, 1);
  if (_net_costs.empty()) _net_costs.assign(m, 1);
  if (static_cast<VertexId>(_vertex_weights.size()) != num_vertices)
    throw std::invalid_argument("hypergraph: " + std::to_string(_vertex_weights.size()) +
                                " vertex weights for " + std::to_string(num_vertices) + " vertices");
  if (static_cast<NetId>(_net_costs.size()) != m)
    throw std::invalid_argument("hypergraph: " + std::to_string(_net_costs.size()) +
                                " net costs for " + std::to_string(m) + " nets");
  for (VertexId v = 0; v < num_vertices; ++v) {
    if (_vertex_weights[v] < 0)
      throw std::invalid_argument("hypergraph: negative weight of vertex " + std::to_string(v));
    if (_vertex_weights[v] > kMaxTotalWeight - _total_vertex_weight)
      throw std::invalid_argument("hypergraph: total vertex weight overflows the supported maximum 2^60");
    _total_vertex_weight += _vertex_weights[v];
  }
  for (NetId n = 0; n < m; ++n) {
    if (_net_costs[n] < 0) throw std::invalid_argument("hypergraph: negative cost of net " + std::to_string(n));
    if (_net_costs[n] > kMaxTotalWeight - _total_net_cost)
      throw std::invalid_argument("hypergraph: total net cost overflows the supported maximum 2^60");
    _total_net_cost += _net_costs[n];
  }

  // vertex → net view by counting sort over the pins.
  _vertex_offsets.assign(static_cast<size_t>(num_vertices) + 1, 0);
  for (VertexId p : _pins) {
    if (p < 0 || p >= num_vertices)
      throw std::invalid_argument("hypergraph: pin " + std::to_string(p) + " out of range [0, " +
                                  std::to_string(num_vertices) + ")");
    ++_vertex_offsets[p + 1];
  }
  for (VertexId v = 0; v < num_vertices; ++v) _vertex_offsets[v + 1] += _vertex_offsets[v];
  _incident_nets.resize(_pins.size());
  std::vector<std::int64_t> next(_vertex_offsets.begin(), _vertex_offsets.end() - 1);
  for (NetId n = 0; n < m; ++n)
    for (std::int64_t i = _net_offsets[n]; i < _net_offsets[n + 1]; ++i) _incident_nets[next[_pins[i]]++] = n;

  setFixedParts(std::move(fixed_parts));
}

void Hypergraph::setFixedParts(std::vector<PartId> fixed_parts) {
  _num_fixed = 0;
  if (!fixed_parts.empty() && static_cast<VertexId>(fixed_parts.size()) != _num_vertices)
    throw std::invalid_argument("hypergraph: " + std::to_string(fixed_parts.size()) +
                                " fixed parts for " + std::to_string(_num_vertices) + " vertices");
  for (PartId& p : fixed_parts) {
    if (p < kInvalidPart) throw std::invalid_argument("hypergraph: fixed part " + std::to_string(p) + " < -1");
    if (p != kInvalidPart) ++_num_fixed;
  }
  _fixed_parts = _num_fixed > 0 ? std::move(fixed_parts) : std::vector<PartId>{};
}

}  // namespace hgp
