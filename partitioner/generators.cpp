// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Generators built on splitmix64 with an unbiased rejection mapping to [lo, hi]. Every draw is
// made in a fixed, documented order so that changing one part of a generator is a visible,
// deliberate change of its output.
#include "partitioner/generators.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace hgp {

namespace {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : _state(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  // Uniform in [lo, hi]. Draws below 2^64 mod range are rejected, so every value of the range
  // has exactly the same number of preimages (no modulo bias).
  std::int64_t uniform(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t range = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo) + 1;
    if (range == 0) return static_cast<std::int64_t>(next());  // the full 64-bit range
    const std::uint64_t reject_below = (0 - range) % range;
    std::uint64_t r = next();
    while (r < reject_below) r = next();
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + r % range);
  }

 private:
  std::uint64_t _state;
};

}  // namespace

Hypergraph randomHypergraph(VertexId n, NetId m, VertexId max_net_size, std::uint64_t seed,
                            Weight max_vertex_weight, Weight max_net_cost) {
  if (n < 0 || m < 0) throw std::invalid_argument("randomHypergraph: negative vertex or net count");
  if (max_vertex_weight < 1 || max_net_cost < 1)
    throw std::invalid_argument("randomHypergraph: maximum vertex weight and net cost must be >= 1");
  if (m > 0 && (n < 2 || max_net_size < 2))
    throw std::invalid_argument("randomHypergraph: nets need at least 2 vertices and max_net_size >= 2 (n = " +
                                std::to_string(n) + ", max_net_size = " + std::to_string(max_net_size) + ")");
  SplitMix64 rng(seed);

  // Draw order: all vertex weights, then per net its size, its pins and its cost.
  std::vector<Weight> vertex_weights(static_cast<size_t>(n));
  for (Weight& w : vertex_weights) w = rng.uniform(1, max_vertex_weight);

  // Pins by a partial Fisher–Yates shuffle of one persistent permutation: distinct pins in
  // O(net size), however large the net is relative to n.
  std::vector<VertexId> perm(static_cast<size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  const VertexId largest = std::min(max_net_size, n);
  std::vector<std::int64_t> offsets{0};
  offsets.reserve(static_cast<size_t>(m) + 1);
  std::vector<VertexId> pins;
  std::vector<Weight> costs(static_cast<size_t>(m));
  for (NetId e = 0; e < m; ++e) {
    const auto size = static_cast<VertexId>(rng.uniform(2, largest));
    for (VertexId i = 0; i < size; ++i) std::swap(perm[i], perm[rng.uniform(i, n - 1)]);
    const size_t start = pins.size();
    pins.insert(pins.end(), perm.begin(), perm.begin() + size);
    std::sort(pins.begin() + static_cast<std::ptrdiff_t>(start), pins.end());
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
    costs[e] = rng.uniform(1, max_net_cost);
  }
  return Hypergraph(n, std::move(offsets), std::move(pins), std::move(vertex_weights), std::move(costs));
}

Hypergraph remapDemoHypergraph(int grid_w, int grid_h, PartId k, std::uint64_t seed) {
  if (grid_w < 1 || grid_h < 1 || k < 1)
    throw std::invalid_argument("remapDemoHypergraph: grid " + std::to_string(grid_w) + "x" + std::to_string(grid_h) +
                                " and k = " + std::to_string(k) + " must all be >= 1");
  const std::int64_t cells = static_cast<std::int64_t>(grid_w) * grid_h;
  if (cells + k > std::numeric_limits<VertexId>::max())
    throw std::invalid_argument("remapDemoHypergraph: grid too large");
  SplitMix64 rng(seed);

  // Clusters: about one per 8 cells, at least one per processor. Footprints are rectangles of up
  // to 1/8 of the screen side; centres follow a triangular density so the "object" sits in the
  // middle of the screen, leaving a sparsely covered border as in a real view. Cost in KiB.
  struct Cluster {
    int x0, y0, w, h;
    Weight kib;
    std::int64_t order;  // screen position of the centre, row-major
  };
  const std::int64_t num_clusters = std::max<std::int64_t>(k, cells / 8);
  std::vector<Cluster> clusters(static_cast<size_t>(num_clusters));
  for (Cluster& c : clusters) {
    c.w = static_cast<int>(rng.uniform(1, std::max(1, grid_w / 8)));
    c.h = static_cast<int>(rng.uniform(1, std::max(1, grid_h / 8)));
    const auto cx = static_cast<int>((rng.uniform(0, grid_w - 1) + rng.uniform(0, grid_w - 1)) / 2);
    const auto cy = static_cast<int>((rng.uniform(0, grid_h - 1) + rng.uniform(0, grid_h - 1)) / 2);
    c.x0 = std::clamp(cx - c.w / 2, 0, grid_w - c.w);
    c.y0 = std::clamp(cy - c.h / 2, 0, grid_h - c.h);
    c.kib = rng.uniform(8, 128);
    c.order = static_cast<std::int64_t>(c.y0 + c.h / 2) * grid_w + (c.x0 + c.w / 2);
  }
  // Top to bottom; stable so that equal centres keep their draw order on every platform.
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const Cluster& a, const Cluster& b) { return a.order < b.order; });

  // Load of a cell: a background cost of 1 plus, per covering cluster, 1 + its data density.
  std::vector<Weight> weights(static_cast<size_t>(cells + k), 1);
  std::vector<std::int64_t> offsets{0};
  std::vector<VertexId> pins;
  std::vector<Weight> costs;
  for (std::int64_t i = 0; i < num_clusters; ++i) {
    const Cluster& c = clusters[static_cast<size_t>(i)];
    const Weight density = c.kib / (static_cast<Weight>(c.w) * c.h);
    for (int y = c.y0; y < c.y0 + c.h; ++y)
      for (int x = c.x0; x < c.x0 + c.w; ++x) {
        const auto cell = static_cast<VertexId>(static_cast<std::int64_t>(y) * grid_w + x);
        weights[cell] += 1 + density;
        pins.push_back(cell);
      }
    const auto owner = static_cast<PartId>(i * k / num_clusters);  // contiguous blocks
    pins.push_back(static_cast<VertexId>(cells + owner));
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
    costs.push_back(c.kib);
  }

  std::vector<PartId> fixed(static_cast<size_t>(cells + k), kInvalidPart);
  for (PartId p = 0; p < k; ++p) {
    weights[static_cast<size_t>(cells + p)] = 0;
    fixed[static_cast<size_t>(cells + p)] = p;
  }
  return Hypergraph(static_cast<VertexId>(cells + k), std::move(offsets), std::move(pins), std::move(weights),
                    std::move(costs), std::move(fixed));
}

}  // namespace hgp
