// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Footprint spans → screen-cell pins, deduplicated per cluster with a stamp per screen cell.
#include "remap/remap_hypergraph.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace remap {

RemapHypergraph buildRemapHypergraph(const Workload& workload, const ScreenGrid& grid, const Clustering& clustering) {
  if (grid.width != workload.width || grid.height != workload.height)
    throw std::invalid_argument("buildRemapHypergraph: grid and work load differ in image size");
  RemapHypergraph rh;
  rh.grid = grid;

  // ---- vertices: loaded screen cells ----
  std::vector<double> cell_load(grid.numCells(), 0.0);
  std::vector<char> loaded(grid.numCells(), 0);
  forEachCellRun(grid, [&](int y, int x0, int x1, ScreenCellId cell) {
    const double* row = workload.pixel_load.data() + static_cast<size_t>(y) * grid.width;
    // The run's sum in a local (the same additions in the same order as into cell_load, which the
    // compiler may otherwise store and reload at every pixel).
    double sum = cell_load[cell];
    bool any = false;
    for (int x = x0; x < x1; ++x) {
      if (row[x] > 0.0) {
        sum += row[x];
        any = true;
      }
    }
    cell_load[cell] = sum;
    if (any) loaded[cell] = 1;
  });
  rh.cell_vertex.assign(grid.numCells(), hgp::kInvalidVertex);
  for (ScreenCellId s = 0; s < grid.numCells(); ++s) {
    if (!loaded[s]) continue;
    rh.cell_vertex[s] = static_cast<hgp::VertexId>(rh.vertex_cell.size());
    rh.vertex_cell.push_back(s);
    rh.vertex_weights.push_back(std::max<hgp::Weight>(1, std::llround(kLoadScale * cell_load[s])));
  }

  // ---- nets: clusters, pins = loaded screen cells under the footprint ----
  std::vector<ClusterId> stamp(rh.vertex_cell.size(), kNoCluster);
  for (ClusterId c = 0; c < clustering.numClusters(); ++c) {
    const size_t first = rh.pins.size();
    for (const pvr::PixelSpan& s : workload.footprint(c)) {
      const int row = grid.row_of_y[s.y];
      for (int col = grid.col_of_x[s.x0]; col <= grid.col_of_x[s.x1 - 1]; ++col) {
        const hgp::VertexId v = rh.cell_vertex[row * grid.cols + col];
        if (v == hgp::kInvalidVertex || stamp[v] == c) continue;
        stamp[v] = c;
        rh.pins.push_back(v);
      }
    }
    if (rh.pins.size() == first) continue;  // invisible this frame: nobody needs it
    std::sort(rh.pins.begin() + static_cast<std::ptrdiff_t>(first), rh.pins.end());
    rh.net_cluster.push_back(c);
    rh.net_costs.push_back(clustering.clusters[c].bytes);
    rh.net_offsets.push_back(static_cast<std::int64_t>(rh.pins.size()));
  }
  return rh;
}

hgp::Hypergraph toHypergraph(const RemapHypergraph& rh) {
  return hgp::Hypergraph(rh.numScreenVertices(), rh.net_offsets, rh.pins, rh.vertex_weights, rh.net_costs);
}

hgp::Hypergraph toOnePhaseHypergraph(const RemapHypergraph& rh, const ClusterRanks& holders, Rank k) {
  const hgp::VertexId v0 = rh.numScreenVertices();
  std::vector<std::int64_t> offsets{0};
  std::vector<hgp::VertexId> pins;
  pins.reserve(rh.pins.size() + rh.net_cluster.size());
  for (hgp::NetId n = 0; n < rh.numNets(); ++n) {
    const auto p = rh.netPins(n);
    pins.insert(pins.end(), p.begin(), p.end());
    const ClusterId c = rh.net_cluster[n];
    if (static_cast<size_t>(c) + 1 >= holders.offsets.size())
      throw std::invalid_argument("toOnePhaseHypergraph: no holders for cluster " + std::to_string(c));
    for (Rank o : holders.of(c)) {
      if (o < 0 || o >= k)
        throw std::invalid_argument("toOnePhaseHypergraph: holder " + std::to_string(o) + " of cluster " +
                                    std::to_string(c) + " outside [0, k)");
      pins.push_back(v0 + o);
    }
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
  }
  std::vector<hgp::Weight> weights = rh.vertex_weights;
  weights.resize(static_cast<size_t>(v0) + k, 0);
  std::vector<hgp::PartId> fixed(static_cast<size_t>(v0) + k, hgp::kInvalidPart);
  for (Rank p = 0; p < k; ++p) fixed[v0 + p] = p;
  return hgp::Hypergraph(v0 + k, std::move(offsets), std::move(pins), std::move(weights), rh.net_costs,
                         std::move(fixed));
}

hgp::Weight holderOffset(const RemapHypergraph& rh, const ClusterRanks& holders) {
  hgp::Weight sum = 0;
  for (hgp::NetId n = 0; n < rh.numNets(); ++n)
    sum += rh.net_costs[n] * (static_cast<hgp::Weight>(holders.of(rh.net_cluster[n]).size()) - 1);
  return sum;
}

}  // namespace remap
