// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Free vertices without nets. They cannot change the objective, only the balance, yet the
// multilevel search pays for each of them at every level (they never contract: no net pairs them
// with anything). So before the search they are packed into a few groups, each one vertex of the
// hypergraph that is partitioned; afterwards each member gets its group's part, and the members
// fine-tune the balance that the coarse groups left (a move of an isolated vertex costs nothing).
#pragma once

#include <vector>

#include "partitioner/hypergraph.h"

namespace hgp {

struct IsolatedGrouping {
  Hypergraph compact;               // the nets and the other vertices, then one vertex per group
  std::vector<VertexId> vertex_of;  // vertex of the input -> vertex of `compact`
};

// Number of free vertices of degree zero.
VertexId countFreeIsolated(const Hypergraph& hg);
// Whether grouping pays: more than |V| / 100 free isolated vertices (a few cost the search nothing).
bool worthGroupingIsolated(const Hypergraph& hg);

// Packs the free isolated vertices, in id order, into groups of weight at most `group_bound`
// (a vertex heavier than that is a group alone); every other vertex keeps its order.
IsolatedGrouping groupFreeIsolated(const Hypergraph& hg, Weight group_bound);

// Group weight for a partition into k parts with the bound `max_part_weight`: a quarter of the
// slack above the perfect weight, but never so fine that more than 256 k groups are made.
Weight isolatedGroupBound(const Hypergraph& hg, PartId k, Weight max_part_weight);

// Parts of the input from the parts of `compact`.
std::vector<PartId> expandGrouping(const IsolatedGrouping& grouping, const std::vector<PartId>& compact_parts);

// Moves free isolated vertices out of parts heavier than `max_part_weight` into the lightest
// part, when that part stays within the bound; the objective is unchanged.
void rebalanceWithIsolated(const Hypergraph& hg, PartId k, Weight max_part_weight, std::vector<PartId>& parts);

}  // namespace hgp
