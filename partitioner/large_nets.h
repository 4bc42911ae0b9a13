// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Nets too large to guide a bisection. A net with thousands of pins (a clock or reset net of a
// netlist, a dense row of a matrix) is cut by almost every bisection, yet it makes all its pins
// look adjacent: greedy growing jumps between them instead of growing a compact region, FM sees
// them all as boundary vertices, and coarsening cannot rate them. So a bisection is computed on
// the hypergraph without them and refined once more with them restored; they still count in the
// cut, and the K-way refinement after recursive bisection sees every net.
#pragma once

#include "partitioner/hypergraph.h"

namespace hgp {

// Nets with more pins than this never make a cut worth keeping at their size; below the floor a
// net is never large, so small hypergraphs keep every net.
inline constexpr VertexId kLargeNetFloor = 1000;

// A net is large when it has more than max(kLargeNetFloor, |V| / 100) pins.
VertexId largeNetThreshold(const Hypergraph& hg);
bool hasLargeNets(const Hypergraph& hg, VertexId threshold);

// The same vertices (weights, fixed parts) with every net of more than `threshold` pins left out.
Hypergraph withoutLargeNets(const Hypergraph& hg, VertexId threshold);

}  // namespace hgp
