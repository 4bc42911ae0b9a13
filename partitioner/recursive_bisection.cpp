// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "partitioner/recursive_bisection.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "partitioner/fm_refiner.h"
#include "partitioner/multilevel.h"
#include "partitioner/parallel_tasks.h"

namespace hgp {

namespace {
const std::vector<PartId> kNoCommunities;
// A thread costs tens of microseconds to start: only for work that is worth it.
constexpr std::int64_t kPinsWorthAThread = 2000;
}  // namespace

BisectionBounds bisectionBounds(Weight weight, PartId k, PartId first_part, const RecursionTargets& targets) {
  BisectionBounds b;
  const PartId k0 = k / 2;
  const PartId ks[2] = {k0, k - k0};
  b.split = first_part + k0;
  if (weight == 0) return b;  // only zero-weight vertices: every move is feasible
  const int depth = std::bit_width(static_cast<unsigned>(k - 1));  // ⌈log₂ k⌉
  const long double room = (1.0L + targets.epsilon) * k * static_cast<long double>(targets.perfect_part_weight) /
                           static_cast<long double>(weight);
  const long double eps = std::max(0.0L, std::pow(room, 1.0L / depth) - 1.0L);
  for (int s = 0; s < 2; ++s) {
    const long double share = static_cast<long double>(weight) * ks[s] / k;
    Weight bound = static_cast<Weight>(std::floor((1.0L + eps) * share + 1e-9L));
    bound = std::min<Weight>(bound, static_cast<Weight>(ks[s]) * targets.max_part_weight);
    bound = std::max<Weight>(bound, static_cast<Weight>(std::ceil(share)));
    b.max_weight[s] = bound;
  }
  return b;
}

Hypergraph extractSide(const Hypergraph& hg, const std::vector<Side>& side, Side s, Objective objective,
                       std::vector<VertexId>& to_parent) {
  std::vector<VertexId> local(hg.numVertices(), kInvalidVertex);
  to_parent.clear();
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    if (side[v] == s) {
      local[v] = static_cast<VertexId>(to_parent.size());
      to_parent.push_back(v);
    }
  const VertexId n = static_cast<VertexId>(to_parent.size());
  std::vector<Weight> weights(n);
  std::vector<PartId> fixed;
  if (hg.hasFixedVertices()) fixed.resize(n);
  for (VertexId i = 0; i < n; ++i) {
    weights[i] = hg.vertexWeight(to_parent[i]);
    if (hg.hasFixedVertices()) fixed[i] = hg.fixedPart(to_parent[i]);
  }
  std::vector<std::int64_t> offsets{0};
  std::vector<VertexId> pins;
  std::vector<Weight> costs;
  for (NetId e = 0; e < hg.numNets(); ++e) {
    const std::size_t start = pins.size();
    for (VertexId v : hg.pins(e))
      if (side[v] == s) pins.push_back(local[v]);
    const bool cut = pins.size() - start < static_cast<std::size_t>(hg.netSize(e));
    if (pins.size() - start < 2 || (cut && objective == Objective::Cut)) {
      pins.resize(start);
      continue;
    }
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
    costs.push_back(hg.netCost(e));
  }
  return Hypergraph(n, std::move(offsets), std::move(pins), std::move(weights), std::move(costs), std::move(fixed));
}

void recursiveBisection(const Hypergraph& hg, const std::vector<VertexId>& to_original,
                        const std::vector<PartId>& communities, PartId first_part, PartId k,
                        const RecursionTargets& targets, const Options& options, Random& rng,
                        std::vector<PartId>& parts) {
  if (k == 1 || hg.numVertices() == 0) {
    for (VertexId v = 0; v < hg.numVertices(); ++v) parts[to_original[v]] = first_part;
    return;
  }
  const BisectionBounds bounds = bisectionBounds(hg.totalVertexWeight(), k, first_part, targets);
  const PartId k0 = k / 2;
  const Weight target0 = static_cast<Weight>(static_cast<long double>(hg.totalVertexWeight()) * k0 / k);

  // The halves' generators are split before the runs, so that a preset with more runs repeats
  // the runs of one with fewer (same knobs otherwise) and can only find a better bisection.
  Random sub_rng[2] = {rng.split(), rng.split()};
  // The runs are independent too (a generator each, split in run order), so they run on the
  // threads at hand; the best is taken in run order, the same for any number of threads.
  const int runs = std::max(1, options.bisection_runs);
  std::vector<Random> run_rng;
  for (int run = 0; run < runs; ++run) run_rng.push_back(rng.split());
  std::vector<std::vector<Side>> candidates(static_cast<std::size_t>(runs));
  std::vector<BisectionQuality> quality(static_cast<std::size_t>(runs));
  const int run_threads = hg.numPins() >= kPinsWorthAThread ? options.threads : 1;
  runTasks(runs, run_threads, [&](int run) {
    // With communities = 2 the runs alternate: even runs coarsen freely, odd runs inside the
    // communities (each wins on other classes of hypergraphs); with 1 every run does.
    const bool inside_communities = options.communities == 1 || run % 2 == 1;
    std::vector<Side>& candidate = candidates[run];
    candidate = multilevelBisection(hg, bounds, target0, inside_communities ? communities : kNoCommunities, options,
                                    run_rng[run]);
    Weight weight[2];
    sideWeights(hg, candidate, weight);
    quality[run] = bisectionQuality(bisectionCut(hg, candidate), weight, bounds);
  });
  std::vector<int> order(static_cast<std::size_t>(runs));
  for (int run = 0; run < runs; ++run) order[run] = run;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return quality[a] < quality[b]; });
  std::vector<Side> side = std::move(candidates[order[0]]);
  // Recombination: the best bisection re-coarsened where it agrees with the next best ones, each in
  // turn, and refined again (multilevel.h); it only ever gets better.
  for (int r = 1; r < runs && r <= options.recombinations; ++r)
    side = recombineBisections(hg, bounds, side, candidates[order[r]], options, run_rng[order[r]]);
  candidates.clear();

  // The two halves are independent: each has its own generator (sub_rng, split in side order
  // above) and writes disjoint entries of `parts`. So with options.threads > 1 they run at once,
  // each with half the threads, and the partition is the same for any number of threads.
  auto half = [&](Side s, const Options& half_options) {
    std::vector<VertexId> to_parent;
    const Hypergraph sub = extractSide(hg, side, s, options.objective, to_parent);
    std::vector<PartId> sub_communities;
    if (!communities.empty())
      for (VertexId v : to_parent) sub_communities.push_back(communities[v]);
    for (VertexId& v : to_parent) v = to_original[v];
    recursiveBisection(sub, to_parent, sub_communities, s == 0 ? first_part : first_part + k0, s == 0 ? k0 : k - k0,
                       targets, half_options, sub_rng[s], parts);
  };
  const bool in_parallel = options.threads > 1 && k0 > 1 && hg.numPins() >= kPinsWorthAThread;
  Options half_options[2] = {options, options};
  if (in_parallel) {
    half_options[0].threads = options.threads / 2;
    half_options[1].threads = options.threads - half_options[0].threads;
  }
  runTasks(2, in_parallel ? 2 : 1, [&](int s) { half(static_cast<Side>(s), half_options[s]); });
}

}  // namespace hgp
