// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Read this first: the V-cycle of one bisection.
//   1. coarsening     — cluster and contract until the contraction limit or no progress;
//   2. initial        — greedy growing + FM on the coarsest level, best of several tries;
//   3. uncoarsening   — project the sides to each finer level and run FM there;
//   4. V-cycles       — coarsen again without crossing sides, refine back up, keep if better.
#include "partitioner/multilevel.h"

#include <algorithm>
#include <deque>

#include "partitioner/coarsening.h"
#include "partitioner/fm_refiner.h"
#include "partitioner/initial_partitioning.h"

namespace hgp {

namespace {

struct Hierarchy {
  std::deque<Hypergraph> levels;                 // levels[0] is the first coarse level (a deque: stable addresses)
  std::vector<std::vector<VertexId>> fine_to_coarse;  // fine_to_coarse[i]: level i−1 (or input) → level i
};

Hierarchy coarsen(const Hypergraph& hg, const Options& options, const std::vector<Side>* sides, Random& rng,
                  std::deque<std::vector<Side>>* level_sides) {
  Hierarchy h;
  CoarseningOptions co;
  co.max_cluster_weight = std::max<Weight>(1, hg.totalVertexWeight() / std::max<VertexId>(1, options.contraction_limit));
  const Hypergraph* current = &hg;
  const std::vector<Side>* current_sides = sides;
  while (current->numVertices() > options.contraction_limit) {
    std::vector<VertexId> cluster_of;
    const VertexId clusters = clusterVertices(*current, co, current_sides, rng, cluster_of);
    if (clusters > current->numVertices() * 0.97) break;  // no real progress: stop here
    if (level_sides) {
      std::vector<Side> coarse_sides(clusters);
      for (VertexId v = 0; v < current->numVertices(); ++v) coarse_sides[cluster_of[v]] = (*current_sides)[v];
      level_sides->push_back(std::move(coarse_sides));
      current_sides = &level_sides->back();
    }
    h.levels.push_back(contract(*current, cluster_of, clusters));
    h.fine_to_coarse.push_back(std::move(cluster_of));
    current = &h.levels.back();
  }
  return h;
}

// Projects the coarsest sides to the input level, refining at every level on the way.
void uncoarsen(const Hypergraph& hg, const Hierarchy& h, const BisectionBounds& bounds, std::vector<Side>& side,
               const FmOptions& fm, Random& rng) {
  TwoWayFm refiner;
  for (std::size_t i = h.levels.size(); i-- > 0;) {
    const Hypergraph& finer = i == 0 ? hg : h.levels[i - 1];
    const auto& map = h.fine_to_coarse[i];
    std::vector<Side> fine_side(finer.numVertices());
    for (VertexId v = 0; v < finer.numVertices(); ++v) fine_side[v] = side[map[v]];
    side = std::move(fine_side);
    refiner.refine(finer, bounds, side, fm, rng);
  }
}

}  // namespace

std::vector<Side> multilevelBisection(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0,
                                      const Options& options, Random& rng) {
  const FmOptions fm{options.fm_passes, options.fm_stop_moves};

  // 1. coarsening
  Hierarchy h = coarsen(hg, options, nullptr, rng, nullptr);
  const Hypergraph& coarsest = h.levels.empty() ? hg : h.levels.back();

  // 2. initial bisection
  std::vector<Side> side = initialBisection(coarsest, bounds, target0, options.initial_tries, fm, rng);

  // 3. uncoarsening
  uncoarsen(hg, h, bounds, side, fm, rng);
  auto qualityOf = [&](const std::vector<Side>& s) {
    Weight weight[2];
    sideWeights(hg, s, weight);
    return bisectionQuality(bisectionCut(hg, s), weight, bounds);
  };
  BisectionQuality quality = qualityOf(side);
  TwoWayFm refiner;

  // 4. V-cycles
  for (int cycle = 0; cycle < options.vcycles; ++cycle) {
    std::deque<std::vector<Side>> level_sides;  // a deque: coarsen() keeps pointers into it
    Hierarchy again = coarsen(hg, options, &side, rng, &level_sides);
    std::vector<Side> candidate = level_sides.empty() ? side : level_sides.back();
    if (!again.levels.empty()) refiner.refine(again.levels.back(), bounds, candidate, fm, rng);
    uncoarsen(hg, again, bounds, candidate, fm, rng);
    const BisectionQuality q = qualityOf(candidate);
    if (q < quality) {
      quality = q;
      side = std::move(candidate);
    }
  }
  return side;
}

}  // namespace hgp
