// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/hypergraph_builder.h"

#include <string>

namespace hgp {

namespace {
VertexId checkedCount(VertexId num_vertices) {
  if (num_vertices < 0) throw std::invalid_argument("hypergraph: negative vertex count");
  return num_vertices;
}
}  // namespace

HypergraphBuilder::HypergraphBuilder(VertexId num_vertices)
    : _num_vertices(checkedCount(num_vertices)), _seen(static_cast<size_t>(num_vertices), 0) {}

NetId HypergraphBuilder::addNet(std::span<const VertexId> pins, Weight cost) {
  if (pins.empty()) throw std::invalid_argument("net has no pins");
  if (cost < 0) throw std::invalid_argument("net cost " + std::to_string(cost) + " is negative");
  ++_stats.nets_read;
  const std::uint32_t stamp = static_cast<std::uint32_t>(_stats.nets_read);
  const size_t start = _pins.size();
  for (VertexId p : pins) {
    if (p < 0 || p >= _num_vertices)
      throw std::out_of_range("pin " + std::to_string(p) + " outside [0, " + std::to_string(_num_vertices) + ")");
    if (_seen[p] == stamp) {
      ++_stats.duplicate_pins;
      continue;
    }
    _seen[p] = stamp;
    _pins.push_back(p);
  }
  if (_pins.size() - start < 2) {  // a single-pin net can never be cut
    _pins.resize(start);
    ++_stats.single_pin_nets;
    return kInvalidNet;
  }
  _net_offsets.push_back(static_cast<std::int64_t>(_pins.size()));
  _net_costs.push_back(cost);
  return static_cast<NetId>(_net_costs.size()) - 1;
}

void HypergraphBuilder::setVertexWeights(std::vector<Weight> weights) { _vertex_weights = std::move(weights); }
void HypergraphBuilder::setFixedParts(std::vector<PartId> fixed_parts) { _fixed_parts = std::move(fixed_parts); }

Hypergraph HypergraphBuilder::build() && {
  return Hypergraph(_num_vertices, std::move(_net_offsets), std::move(_pins), std::move(_vertex_weights),
                    std::move(_net_costs), std::move(_fixed_parts));
}

}  // namespace hgp
