// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hgp::anneal: it never ends above a start that fits, keeps fixed vertices and the part bound,
// repeats itself for a seed, and really searches (from a random start it gets as low as the
// multilevel partitioner's km1 on a small remap-like instance, far below label propagation).
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "partitioner/annealing.h"
#include "partitioner/generators.h"
#include "partitioner/kway_refiner.h"
#include "partitioner/metrics.h"
#include "partitioner/partitioner.h"
#include "partitioner_test_util.h"

using namespace hgp;

namespace {

// Every free vertex in a part drawn at random, fixed vertices in theirs.
std::vector<PartId> randomParts(const Hypergraph& hg, PartId k, Random& rng) {
  std::vector<PartId> parts(hg.numVertices());
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    parts[v] = hg.isFixed(v) ? hg.fixedPart(v) : static_cast<PartId>(rng.below(k));
  return parts;
}

// A remap-like instance, its multilevel partition under the default options, and their part bound.
struct DemoCase {
  PartId k;
  Hypergraph hg;
  Result multilevel;
  Weight bound;
};

DemoCase demoCase(int grid, PartId k, std::uint64_t seed) {
  DemoCase c{k, remapDemoHypergraph(grid, grid, k, seed), {}, 0};
  Options o;
  o.k = k;
  c.multilevel = partition(c.hg, o);
  c.bound = maxPartWeight(c.hg.totalVertexWeight(), k, o.epsilon);
  return c;
}

}  // namespace

TEST_CASE("Annealing from a partition that fits never ends above it and keeps fixed vertices and the bound") {
  const DemoCase c = demoCase(20, 6, 3);
  const PartId k = c.k;
  const Hypergraph& hg = c.hg;
  const Result& r = c.multilevel;
  const Weight bound = c.bound;
  REQUIRE(r.feasible);
  for (double start_acceptance : {0.3, 0.05}) {
    PartitionedHypergraph phg(hg, k, r.parts);
    Random rng(11);
    const AnnealStats stats = anneal(phg, bound, 200000, rng, start_acceptance);
    CHECK(stats.start_km1 == r.km1);
    CHECK(phg.km1() == stats.best_km1);
    CHECK(phg.km1() <= r.km1);
    CHECK(stats.accepted > 0);
    CHECK(phg.check() == "");
    for (PartId p = 0; p < k; ++p) CHECK(phg.partWeight(p) <= bound);
    for (VertexId v = 0; v < hg.numVertices(); ++v)
      if (hg.isFixed(v)) CHECK(phg.partOf(v) == hg.fixedPart(v));
  }
}

TEST_CASE("Annealing is deterministic for a seed") {
  const Hypergraph hg = randomHypergraph(300, 500, 6, 4, 3, 5);
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), 4, 0.05);
  auto run = [&](std::uint64_t seed) {
    Random start_rng(2);
    PartitionedHypergraph phg(hg, 4, randomParts(hg, 4, start_rng));
    REQUIRE(rebalance(phg, bound));
    const std::vector<PartId> start = phg.parts();
    Random rng(seed);
    anneal(phg, bound, 100000, rng);
    CHECK(phg.parts() != start);
    return phg.parts();
  };
  CHECK(run(7) == run(7));
}

TEST_CASE("Annealing from a random start reaches the multilevel partition's km1, label propagation does not") {
  const DemoCase c = demoCase(16, 4, 5);
  const PartId k = c.k;
  const Hypergraph& hg = c.hg;
  const Result& r = c.multilevel;
  const Weight bound = c.bound;
  Random start_rng(9);
  const std::vector<PartId> start = randomParts(hg, k, start_rng);

  PartitionedHypergraph propagated(hg, k, start);
  REQUIRE(rebalance(propagated, bound));
  const Weight random_km1 = propagated.km1();
  Random lp_rng(1);
  kwayRefine(propagated, bound, 20, lp_rng);

  PartitionedHypergraph annealed(hg, k, start);
  REQUIRE(rebalance(annealed, bound));
  Random rng(1);
  anneal(annealed, bound, 2000000, rng, 0.3);
  INFO("random " << random_km1 << ", label propagation " << propagated.km1() << ", annealed " << annealed.km1()
                 << ", multilevel " << r.km1);
  CHECK(annealed.km1() < propagated.km1());
  CHECK(annealed.km1() <= r.km1);
  CHECK(propagated.km1() > 2 * r.km1);
  for (PartId p = 0; p < k; ++p) CHECK(annealed.partWeight(p) <= bound);
}

TEST_CASE("Annealing handles zero-weight vertices, huge weights and costs, and all-zero weights") {
  const Hypergraph heavy = testing::heavyPath();
  // The same path with every vertex weightless and every net of cost 2^40 too.
  const Hypergraph weightless(heavy.numVertices(), {heavy.netOffsets().begin(), heavy.netOffsets().end()},
                              {heavy.pinArray().begin(), heavy.pinArray().end()},
                              std::vector<Weight>(heavy.numVertices(), 0),
                              std::vector<Weight>(heavy.numNets(), Weight{1} << 40));
  for (const Hypergraph* hg : {&heavy, &weightless}) {
    const PartId k = 7;
    const Weight bound = maxPartWeight(hg->totalVertexWeight(), k, 0.03);
    Random start_rng(3);
    PartitionedHypergraph phg(*hg, k, randomParts(*hg, k, start_rng));
    REQUIRE(rebalance(phg, bound));
    const Weight start_km1 = phg.km1();
    Random rng(4);
    const AnnealStats stats = anneal(phg, bound, 300000, rng);
    CHECK(stats.accepted > 0);
    CHECK(phg.km1() == stats.best_km1);
    CHECK(phg.km1() < start_km1 / 4);
    CHECK(phg.check() == "");
    for (PartId p = 0; p < k; ++p) CHECK(phg.partWeight(p) <= bound);
  }
}

TEST_CASE("Annealing from a start over the bound ends at a partition within it") {
  const DemoCase c = demoCase(20, 5, 8);
  const PartId k = c.k;
  const Hypergraph& hg = c.hg;
  const Weight bound = c.bound;
  // Every free vertex in part 0: far over the bound.
  std::vector<PartId> start(hg.numVertices(), 0);
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    if (hg.isFixed(v)) start[v] = hg.fixedPart(v);
  PartitionedHypergraph phg(hg, k, start);
  REQUIRE(phg.partWeight(0) > bound);
  Random rng(2);
  const AnnealStats stats = anneal(phg, bound, 500000, rng);
  for (PartId p = 0; p < k; ++p) CHECK(phg.partWeight(p) <= bound);
  CHECK(phg.km1() == stats.best_km1);
  CHECK(phg.check() == "");
}

TEST_CASE("Annealing keeps the start when no partition fits, and per-part bounds when some do") {
  const DemoCase c = demoCase(12, 3, 4);
  const PartId k = c.k;
  const Hypergraph& hg = c.hg;
  const Result& r = c.multilevel;
  const Weight bound = c.bound;
  {
    // A bound below the heaviest vertex: nothing fits, so the start comes back unchanged.
    Weight heaviest = 0;
    for (VertexId v = 0; v < hg.numVertices(); ++v) heaviest = std::max(heaviest, hg.vertexWeight(v));
    PartitionedHypergraph phg(hg, k, r.parts);
    Random rng(1);
    const AnnealStats stats = anneal(phg, heaviest - 1, 100000, rng);
    CHECK(phg.parts() == r.parts);
    CHECK(stats.best_km1 == r.km1);
  }
  {
    // Parts of different sizes: 60%, 25% and 25% of the weight.
    const Weight total = hg.totalVertexWeight();
    const std::vector<Weight> capacity{total * 60 / 100, total * 25 / 100, total * 25 / 100};
    Random start_rng(5);
    PartitionedHypergraph phg(hg, k, randomParts(hg, k, start_rng));
    REQUIRE(rebalance(phg, PartCapacity(capacity)));
    const Weight start_km1 = phg.km1();
    Random rng(6);
    const AnnealStats stats = anneal(phg, PartCapacity(capacity), 300000, rng);
    INFO("accepted " << stats.accepted << ", start " << start_km1 << ", multilevel " << r.km1);
    CHECK(phg.km1() < start_km1);
    for (PartId p = 0; p < k; ++p) CHECK(phg.partWeight(p) <= capacity[p]);
  }
  {
    // Nothing to do: k = 1, no moves.
    PartitionedHypergraph one(hg, 1, std::vector<PartId>(hg.numVertices(), 0));
    Random rng(1);
    CHECK(anneal(one, hg.totalVertexWeight(), 1000, rng).accepted == 0);
    PartitionedHypergraph none(hg, k, r.parts);
    CHECK(anneal(none, bound, 0, rng).accepted == 0);
    CHECK(none.parts() == r.parts);
  }
}
