// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The immutable hypergraph: pins of every net and nets of every vertex, both in CSR, vertex
// weights, net costs, and an optional fixed part per vertex. Partition state (the part of each
// vertex, pin counts per part) lives apart, in PartitionedHypergraph.
#pragma once

#include <span>
#include <vector>

#include "partitioner/types.h"

namespace hgp {

class Hypergraph {
 public:
  Hypergraph() = default;
  // Takes net → pin CSR arrays (pins 0-based, no duplicates within a net) and builds the
  // vertex → net view. `vertex_weights` and `net_costs` may be empty (all 1); `fixed_parts` may
  // be empty (all free) or hold kInvalidPart for free vertices. Throws std::invalid_argument on
  // inconsistent sizes, pins out of range or negative weights. Use HypergraphBuilder to
  // construct from unchecked net lists (it removes duplicates and single-pin nets).
  Hypergraph(VertexId num_vertices, std::vector<std::int64_t> net_offsets,
             std::vector<VertexId> pins, std::vector<Weight> vertex_weights = {},
             std::vector<Weight> net_costs = {}, std::vector<PartId> fixed_parts = {});

  VertexId numVertices() const { return _num_vertices; }
  NetId numNets() const { return static_cast<NetId>(_net_offsets.size()) - 1; }
  std::int64_t numPins() const { return static_cast<std::int64_t>(_pins.size()); }

  std::span<const VertexId> pins(NetId n) const {
    return {_pins.data() + _net_offsets[n], static_cast<size_t>(_net_offsets[n + 1] - _net_offsets[n])};
  }
  std::span<const NetId> nets(VertexId v) const {
    return {_incident_nets.data() + _vertex_offsets[v],
            static_cast<size_t>(_vertex_offsets[v + 1] - _vertex_offsets[v])};
  }
  VertexId netSize(NetId n) const { return static_cast<VertexId>(_net_offsets[n + 1] - _net_offsets[n]); }
  VertexId degree(VertexId v) const { return static_cast<VertexId>(_vertex_offsets[v + 1] - _vertex_offsets[v]); }

  Weight vertexWeight(VertexId v) const { return _vertex_weights[v]; }
  Weight netCost(NetId n) const { return _net_costs[n]; }
  Weight totalVertexWeight() const { return _total_vertex_weight; }
  Weight totalNetCost() const { return _total_net_cost; }

  bool hasFixedVertices() const { return _num_fixed > 0; }
  VertexId numFixedVertices() const { return _num_fixed; }
  // Part a vertex is fixed to, or kInvalidPart when it is free.
  PartId fixedPart(VertexId v) const { return _fixed_parts.empty() ? kInvalidPart : _fixed_parts[v]; }
  bool isFixed(VertexId v) const { return fixedPart(v) != kInvalidPart; }

  std::span<const std::int64_t> netOffsets() const { return _net_offsets; }
  std::span<const VertexId> pinArray() const { return _pins; }
  std::span<const Weight> vertexWeights() const { return _vertex_weights; }
  std::span<const Weight> netCosts() const { return _net_costs; }
  std::span<const PartId> fixedParts() const { return _fixed_parts; }

  // Replaces the fixed parts (empty = all free). Throws std::invalid_argument on a size mismatch.
  void setFixedParts(std::vector<PartId> fixed_parts);

 private:
  VertexId _num_vertices = 0;
  std::vector<std::int64_t> _net_offsets{0};
  std::vector<VertexId> _pins;
  std::vector<std::int64_t> _vertex_offsets{0};
  std::vector<NetId> _incident_nets;
  std::vector<Weight> _vertex_weights;
  std::vector<Weight> _net_costs;
  std::vector<PartId> _fixed_parts;  // empty when no vertex is fixed
  Weight _total_vertex_weight = 0;
  Weight _total_net_cost = 0;
  VertexId _num_fixed = 0;
};

}  // namespace hgp
