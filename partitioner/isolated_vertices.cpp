// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/isolated_vertices.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>

#include "partitioner/metrics.h"

namespace hgp {
namespace {

bool freeIsolated(const Hypergraph& hg, VertexId v) { return hg.degree(v) == 0 && !hg.isFixed(v); }

}  // namespace

VertexId countFreeIsolated(const Hypergraph& hg) {
  VertexId count = 0;
  for (VertexId v = 0; v < hg.numVertices(); ++v) count += freeIsolated(hg, v);
  return count;
}

bool worthGroupingIsolated(const Hypergraph& hg) {
  const VertexId isolated = countFreeIsolated(hg);
  return isolated > 1 && isolated > hg.numVertices() / 100;
}

Weight isolatedGroupBound(const Hypergraph& hg, PartId k, Weight max_part_weight) {
  Weight isolated_weight = 0;
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    if (freeIsolated(hg, v)) isolated_weight += hg.vertexWeight(v);
  const Weight slack = max_part_weight - perfectPartWeight(hg.totalVertexWeight(), k);
  const Weight most_groups = 256 * static_cast<Weight>(k);
  return std::max<Weight>({1, slack / 4, (isolated_weight + most_groups - 1) / most_groups});
}

IsolatedGrouping groupFreeIsolated(const Hypergraph& hg, Weight group_bound) {
  IsolatedGrouping out;
  out.vertex_of.assign(hg.numVertices(), kInvalidVertex);
  std::vector<Weight> weights;
  std::vector<PartId> fixed;
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (freeIsolated(hg, v)) continue;
    out.vertex_of[v] = static_cast<VertexId>(weights.size());
    weights.push_back(hg.vertexWeight(v));
    fixed.push_back(hg.fixedPart(v));
  }
  bool open = false;  // whether the last group takes more members
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (!freeIsolated(hg, v)) continue;
    const Weight w = hg.vertexWeight(v);
    if (!open || weights.back() + w > group_bound) {
      weights.push_back(0);
      fixed.push_back(kInvalidPart);
    }
    weights.back() += w;
    open = weights.back() < group_bound;
    out.vertex_of[v] = static_cast<VertexId>(weights.size() - 1);
  }
  std::vector<VertexId> pins(hg.pinArray().begin(), hg.pinArray().end());
  for (VertexId& p : pins) p = out.vertex_of[p];
  const bool any_fixed = hg.hasFixedVertices();
  const auto compact_vertices = static_cast<VertexId>(weights.size());
  out.compact = Hypergraph(compact_vertices,
                           std::vector<std::int64_t>(hg.netOffsets().begin(), hg.netOffsets().end()), std::move(pins),
                           std::move(weights), std::vector<Weight>(hg.netCosts().begin(), hg.netCosts().end()),
                           any_fixed ? std::move(fixed) : std::vector<PartId>{});
  return out;
}

std::vector<PartId> expandGrouping(const IsolatedGrouping& grouping, const std::vector<PartId>& compact_parts) {
  std::vector<PartId> parts(grouping.vertex_of.size());
  for (size_t v = 0; v < parts.size(); ++v) parts[v] = compact_parts[grouping.vertex_of[v]];
  return parts;
}

void rebalanceWithIsolated(const Hypergraph& hg, PartId k, Weight max_part_weight, std::vector<PartId>& parts) {
  std::vector<Weight> part_weight(k, 0);
  for (VertexId v = 0; v < hg.numVertices(); ++v) part_weight[parts[v]] += hg.vertexWeight(v);
  if (std::none_of(part_weight.begin(), part_weight.end(), [&](Weight w) { return w > max_part_weight; })) return;
  // Lightest part first; ties by part id, so the result does not depend on the heap's layout.
  using Entry = std::pair<Weight, PartId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> lightest;
  for (PartId p = 0; p < k; ++p) lightest.push({part_weight[p], p});
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    const PartId from = parts[v];
    if (!freeIsolated(hg, v) || part_weight[from] <= max_part_weight) continue;
    while (lightest.top().first != part_weight[lightest.top().second]) lightest.pop();  // stale entry
    const auto [to_weight, to] = lightest.top();
    const Weight w = hg.vertexWeight(v);
    // Only moves that lower the heavy part without lifting the target above the bound.
    if (to == from || to_weight + w > max_part_weight) continue;
    lightest.pop();
    part_weight[from] -= w;
    part_weight[to] += w;
    parts[v] = to;
    lightest.push({part_weight[to], to});
    lightest.push({part_weight[from], from});
  }
}

}  // namespace hgp
