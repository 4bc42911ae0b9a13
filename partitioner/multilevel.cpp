// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Read this first: the V-cycle of one bisection.
//   0. large nets     — set aside the nets too large to guide a bisection (large_nets.h);
//   1. coarsening     — cluster and contract until the contraction limit or no progress;
//   2. initial        — greedy growing + FM on the coarsest level, the best few of many tries;
//   3. uncoarsening   — project them to each finer level and refine there, keeping the promising;
//   4. V-cycles       — coarsen again without crossing sides, refine back up, keep if better;
//   5. restoring      — FM once more on the input, large nets included.
#include "partitioner/multilevel.h"

#include <algorithm>

#include "partitioner/coarsening.h"
#include "partitioner/flow_refiner.h"
#include "partitioner/fm_refiner.h"
#include "partitioner/initial_partitioning.h"
#include "partitioner/large_nets.h"

namespace hgp {

namespace {

// FM, then flows around the cut, then FM again where the flows changed something.
void refine(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Side>& side, const FmOptions& fm,
            const Options& options, TwoWayFm& refiner, Random& rng) {
  refiner.refine(hg, bounds, side, fm, rng);
  if (options.flow_rounds <= 0) return;
  FlowOptions flow;
  flow.rounds = options.flow_rounds;
  if (flowRefine(hg, bounds, side, flow, rng) > 0) refiner.refine(hg, bounds, side, fm, rng);
}

BisectionQuality qualityOf(const Hypergraph& hg, const std::vector<Side>& side, const BisectionBounds& bounds) {
  Weight weight[2];
  sideWeights(hg, side, weight);
  return bisectionQuality(bisectionCut(hg, side), weight, bounds);
}

// How far above the best cut of a level a candidate may be and still go on to the next level: a
// coarse cut predicts the final one only roughly.
constexpr double kCandidateSlack = 0.1;

// A bisection on its way up, with the generator its refinement draws from.
struct Candidate {
  std::vector<Side> side;
  Random* rng;
  bool first;  // the one a single-candidate run would refine: it always stays
};

// Puts the best candidate first and drops those not within `slack` of its cut on `hg` (slack 0:
// only the best stays), except the first.
void pruneCandidates(const Hypergraph& hg, const BisectionBounds& bounds, std::vector<Candidate>& candidates, double slack) {
  std::vector<BisectionQuality> quality;
  for (const Candidate& c : candidates) quality.push_back(qualityOf(hg, c.side, bounds));
  std::size_t best = 0;
  for (std::size_t c = 1; c < candidates.size(); ++c)
    if (quality[c] < quality[best]) best = c;
  std::vector<Candidate> kept;
  kept.push_back(std::move(candidates[best]));
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (c != best && (candidates[c].first || (slack > 0.0 && quality[c].overload == 0 &&
                                              static_cast<double>(quality[c].cut) <=
                                                  static_cast<double>(quality[best].cut) * (1.0 + slack))))
      kept.push_back(std::move(candidates[c]));
  candidates = std::move(kept);
}

// Projects each candidate bisection of the coarsest level to the input, refining it at every
// level on the way, and returns the best; after each level the candidates far above the best
// cut there are dropped. The first candidate refines with `rng` itself and the others with
// generators drawn from a copy of it, and it is never dropped: it ends exactly as it would alone,
// so more candidates never give a worse bisection.
std::vector<Side> uncoarsen(const Hypergraph& hg, const Hierarchy& h, const BisectionBounds& bounds,
                            std::vector<std::vector<Side>> sides, const FmOptions& fm, const Options& options, Random& rng) {
  Random fork = rng;
  std::vector<Random> own;
  for (std::size_t c = 1; c < sides.size(); ++c) own.push_back(fork.split());
  std::vector<Candidate> candidates;
  for (std::size_t c = 0; c < sides.size(); ++c) candidates.push_back({std::move(sides[c]), c == 0 ? &rng : &own[c - 1], c == 0});
  TwoWayFm refiner;
  for (std::size_t i = h.levels.size(); i-- > 0;) {
    const Hypergraph& finer = i == 0 ? hg : h.levels[i - 1];
    const auto& map = h.fine_to_coarse[i];
    for (Candidate& c : candidates) {
      std::vector<Side> fine_side(finer.numVertices());
      for (VertexId v = 0; v < finer.numVertices(); ++v) fine_side[v] = c.side[map[v]];
      c.side = std::move(fine_side);
      refine(finer, bounds, c.side, fm, options, refiner, *c.rng);
    }
    if (candidates.size() > 1) pruneCandidates(finer, bounds, candidates, kCandidateSlack);
  }
  if (candidates.size() > 1) pruneCandidates(hg, bounds, candidates, 0.0);  // the best first
  return std::move(candidates.front().side);
}

FmOptions fmOptionsOf(const Options& options) { return FmOptions{options.fm_passes, options.fm_stop_moves}; }

// Steps 1-4 on a hypergraph without large nets.
std::vector<Side> vcycleBisection(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0,
                                  const std::vector<PartId>& communities, const Options& options, Random& rng) {
  const FmOptions fm = fmOptionsOf(options);
  const VertexId limit = std::max<VertexId>(2, options.contraction_limit);
  const Weight max_cluster_weight = clusterWeightCap(hg.totalVertexWeight(), limit);

  // 1. coarsening, inside communities while that makes progress
  const Hierarchy h =
      coarsenHierarchy(hg, limit, max_cluster_weight, communities.empty() ? nullptr : &communities, rng, true);

  // 2. initial bisection
  std::vector<std::vector<Side>> candidates =
      initialBisections(h.coarsest(hg), bounds, target0, options.initial_tries, options.initial_candidates, fm, rng);

  // 3. uncoarsening
  std::vector<Side> side = uncoarsen(hg, h, bounds, std::move(candidates), fm, options, rng);
  BisectionQuality quality = qualityOf(hg, side, bounds);

  // 4. V-cycles
  for (int cycle = 0; cycle < options.vcycles; ++cycle) {
    std::vector<Side> candidate = vcycle(hg, bounds, side, side, options, rng);
    const BisectionQuality q = qualityOf(hg, candidate, bounds);
    if (q < quality) {
      quality = q;
      side = std::move(candidate);
    }
  }
  return side;
}

// Steps 0 and 5 around `body`, which bisects a hypergraph without large nets.
template <typename Body>
std::vector<Side> withLargeNetsSetAside(const Hypergraph& hg, const BisectionBounds& bounds, const Options& options,
                                        Random& rng, const Body& body) {
  const VertexId threshold = largeNetThreshold(hg);
  if (!hasLargeNets(hg, threshold)) return body(hg);
  const Hypergraph guide = withoutLargeNets(hg, threshold);
  std::vector<Side> side = body(guide);
  TwoWayFm refiner;
  refiner.refine(hg, bounds, side, fmOptionsOf(options), rng);
  return side;
}

}  // namespace

std::vector<Side> vcycle(const Hypergraph& hg, const BisectionBounds& bounds, const std::vector<Side>& start,
                         const std::vector<Side>& other, const Options& options, Random& rng) {
  const FmOptions fm = fmOptionsOf(options);
  const VertexId limit = std::max<VertexId>(2, options.contraction_limit);
  // Vertices merge only where both bisections put them on the same side: label 2·start + other.
  std::vector<PartId> labels(hg.numVertices());
  for (VertexId v = 0; v < hg.numVertices(); ++v) labels[v] = 2 * start[v] + other[v];
  const Hierarchy again = coarsenHierarchy(hg, limit, clusterWeightCap(hg.totalVertexWeight(), limit), &labels, rng);
  const std::vector<PartId>& coarse = again.level_parts.empty() ? labels : again.level_parts.back();
  std::vector<Side> candidate(coarse.size());
  for (std::size_t v = 0; v < coarse.size(); ++v) candidate[v] = static_cast<Side>(coarse[v] / 2);
  TwoWayFm refiner;
  refiner.refine(again.coarsest(hg), bounds, candidate, fm, rng);
  return uncoarsen(hg, again, bounds, {std::move(candidate)}, fm, options, rng);
}

std::vector<Side> recombineBisections(const Hypergraph& hg, const BisectionBounds& bounds, const std::vector<Side>& better,
                                      const std::vector<Side>& other, const Options& options, Random& rng) {
  std::vector<Side> side = withLargeNetsSetAside(hg, bounds, options, rng, [&](const Hypergraph& g) {
    return vcycle(g, bounds, better, other, options, rng);
  });
  return qualityOf(hg, side, bounds) < qualityOf(hg, better, bounds) ? side : better;
}

std::vector<Side> multilevelBisection(const Hypergraph& hg, const BisectionBounds& bounds, Weight target0,
                                      const std::vector<PartId>& communities, const Options& options, Random& rng) {
  return withLargeNetsSetAside(hg, bounds, options, rng, [&](const Hypergraph& g) {
    return vcycleBisection(g, bounds, target0, communities, options, rng);
  });
}

}  // namespace hgp
