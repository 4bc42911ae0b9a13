// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Builds a Hypergraph from unchecked net lists: duplicate pins inside a net are removed and
// single-pin nets (which can never be cut) are dropped; both are counted so callers can warn.
// Original net ids map to kept ones through keptNet(), so per-net data can be translated.
#pragma once

#include <span>
#include <stdexcept>
#include <vector>

#include "partitioner/hypergraph.h"

namespace hgp {

struct BuildStats {
  std::int64_t duplicate_pins = 0;    // pins removed because they repeated a pin of the same net
  std::int64_t single_pin_nets = 0;   // nets dropped because they had one distinct pin
  std::int64_t nets_read = 0;         // nets given to addNet
};

class HypergraphBuilder {
 public:
  explicit HypergraphBuilder(VertexId num_vertices);

  // Adds a net; pins are 0-based vertex ids. Throws std::out_of_range for a pin outside
  // [0, num_vertices) and std::invalid_argument for an empty pin list or a negative cost.
  // Returns the id of the net in the built hypergraph, or kInvalidNet when it was dropped.
  NetId addNet(std::span<const VertexId> pins, Weight cost = 1);

  // Capacity for the nets and pins to come (upper bounds are fine: untouched capacity is only
  // address space). Saves the regrowth copies, which dominate reading a large file.
  void reserve(NetId nets, std::int64_t pins) {
    _net_offsets.reserve(static_cast<size_t>(nets) + 1);
    _net_costs.reserve(static_cast<size_t>(nets));
    _pins.reserve(static_cast<size_t>(pins));
  }

  void setVertexWeights(std::vector<Weight> weights);
  void setFixedParts(std::vector<PartId> fixed_parts);

  const BuildStats& stats() const { return _stats; }
  Hypergraph build() &&;

 private:
  VertexId _num_vertices;
  std::vector<std::int64_t> _net_offsets{0};
  std::vector<VertexId> _pins;
  std::vector<Weight> _net_costs;
  std::vector<Weight> _vertex_weights;
  std::vector<PartId> _fixed_parts;
  std::vector<std::uint32_t> _seen;  // per vertex: last net that pinned it (+1), for dedup
  BuildStats _stats;
};

}  // namespace hgp
