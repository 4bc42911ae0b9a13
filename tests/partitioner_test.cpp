// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Invariants of the partitioner and of each of its phases: every vertex in [0, k), fixed vertices
// in place, balance within ε whenever it can be met, reported metrics equal to a from-scratch
// recomputation, determinism, and the extreme cases (all fixed, zero and huge weights, a net with
// 10^4 pins, k > |V|).
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <string>

#include "partitioner/assignment.h"
#include "partitioner/coarsening.h"
#include "partitioner/community_detection.h"
#include "partitioner/direct_kway.h"
#include "partitioner/flow_refiner.h"
#include "partitioner/max_flow.h"
#include "partitioner/fm_refiner.h"
#include "partitioner/generators.h"
#include "partitioner/hmetis_io.h"
#include "partitioner/hypergraph_builder.h"
#include "partitioner/isolated_vertices.h"
#include "partitioner/kway_flows.h"
#include "partitioner/kway_refiner.h"
#include "partitioner/large_nets.h"
#include "partitioner/metrics.h"
#include "partitioner/multilevel.h"
#include "partitioner/partitioned_hypergraph.h"
#include "partitioner/partitioner.h"
#include "partitioner/recursive_bisection.h"
#include "partitioner_test_util.h"

using namespace hgp;

namespace {

const PartId kKs[] = {1, 2, 3, 7, 8, 64};

// Everything a returned partition must satisfy; `expect_feasible` when a feasible one exists.
void checkResult(const Hypergraph& hg, const Options& options, const Result& r, bool expect_feasible) {
  INFO("k = " << options.k << ", eps = " << options.epsilon << ", seed = " << options.seed);
  REQUIRE(validatePartition(hg, r.parts, options.k) == "");
  CHECK(r.km1 == km1(hg, r.parts));
  CHECK(r.cut == cutNets(hg, r.parts));
  CHECK(r.imbalance == doctest::Approx(imbalance(hg, r.parts, options.k)));
  CHECK(r.feasible == isFeasible(hg, r.parts, options.k, options.epsilon));
  if (expect_feasible) CHECK(r.feasible);
  if (!r.feasible) CHECK(!r.infeasible_reason.empty());
}

std::string sharedFile(const char* name) { return std::string(PVR_SHARED_DIR) + "/hypergraphs/" + name; }

// The w × w grid graph as 2-pin nets; vertex y·w + x.
Hypergraph gridGraph(VertexId w) {
  HypergraphBuilder b(w * w);
  for (VertexId y = 0; y < w; ++y)
    for (VertexId x = 0; x < w; ++x) {
      if (x + 1 < w) {
        const VertexId pins[] = {y * w + x, y * w + x + 1};
        b.addNet(pins);
      }
      if (y + 1 < w) {
        const VertexId pins[] = {y * w + x, (y + 1) * w + x};
        b.addNet(pins);
      }
    }
  return std::move(b).build();
}

}  // namespace

TEST_CASE("A partition of random hypergraphs meets every invariant for k in 1, 2, 3, 7, 8, 64") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Hypergraph hg = randomHypergraph(600, 900, 6, seed, 1, 5);
    for (PartId k : kKs) {
      Options options;
      options.k = k;
      options.seed = seed;
      checkResult(hg, options, partition(hg, options), true);
    }
  }
}

TEST_CASE("A partition of weighted random hypergraphs stays within epsilon") {
  const Hypergraph hg = randomHypergraph(2000, 2500, 8, 7, 10, 20);
  for (PartId k : kKs) {
    Options options;
    options.k = k;
    options.epsilon = 0.05;
    checkResult(hg, options, partition(hg, options), true);
  }
}

TEST_CASE("The same seed gives the same partition and another seed may not") {
  const Hypergraph hg = randomHypergraph(1500, 2000, 5, 11);
  Options options;
  options.k = 7;
  const Result a = partition(hg, options);
  const Result b = partition(hg, options);
  CHECK(a.parts == b.parts);
  options.seed = 2;
  checkResult(hg, options, partition(hg, options), true);
}

TEST_CASE("The partition is the same for any number of threads, with and without fixed vertices") {
  // Big enough that the halves of the first bisections run on threads (recursive_bisection.cpp).
  const Hypergraph free_hg = randomHypergraph(3000, 4000, 6, 23);
  const Hypergraph remap_hg = remapDemoHypergraph(96, 64, 12, 5);  // 12 fixed processor vertices
  REQUIRE(free_hg.numPins() >= 2000);
  REQUIRE(remap_hg.numPins() >= 2000);
  for (const Hypergraph* hg : {&free_hg, &remap_hg}) {
    for (PartId k : {5, 12, 24}) {
      if (hg == &remap_hg && k < 12) continue;  // its processors are fixed to parts 0..11
      CAPTURE(k);
      Options options;
      options.k = k;
      options.preset = Preset::Fast;
      const Result one = partition(*hg, options);
      for (int threads : {2, 3, 8}) {
        CAPTURE(threads);
        options.threads = threads;
        const Result many = partition(*hg, options);
        CHECK(many.parts == one.parts);
        CHECK(many.km1 == one.km1);
      }
    }
  }
  Options bad;
  bad.threads = 0;
  CHECK_THROWS_AS(partition(free_hg, bad), std::invalid_argument);
}

TEST_CASE("Fixed vertices stay in their parts, also with zero weight") {
  for (Weight processor_weight : {Weight{0}, Weight{1}}) {
    const Hypergraph base = randomHypergraph(800, 1200, 6, 5);
    for (PartId k : {2, 3, 8}) {
      // The last k vertices act as processor vertices, each fixed to its own part.
      std::vector<Weight> weights(base.vertexWeights().begin(), base.vertexWeights().end());
      std::vector<PartId> fixed(base.numVertices(), kInvalidPart);
      for (PartId p = 0; p < k; ++p) {
        fixed[base.numVertices() - 1 - p] = p;
        weights[base.numVertices() - 1 - p] = processor_weight;
      }
      Hypergraph hg(base.numVertices(), {base.netOffsets().begin(), base.netOffsets().end()},
                    {base.pinArray().begin(), base.pinArray().end()}, weights, {}, fixed);
      Options options;
      options.k = k;
      const Result r = partition(hg, options);
      checkResult(hg, options, r, true);
      for (PartId p = 0; p < k; ++p) CHECK(r.parts[base.numVertices() - 1 - p] == p);
    }
  }
}

TEST_CASE("A hypergraph whose vertices are all fixed keeps them all") {
  const Hypergraph base = randomHypergraph(100, 150, 4, 3);
  std::vector<PartId> fixed(base.numVertices());
  for (VertexId v = 0; v < base.numVertices(); ++v) fixed[v] = v % 4;
  Hypergraph hg = base;
  hg.setFixedParts(fixed);
  Options options;
  options.k = 4;
  const Result r = partition(hg, options);
  CHECK(r.parts == fixed);
  checkResult(hg, options, r, true);
}

TEST_CASE("Zero-weight vertices and huge weights summing over 2^31 are handled") {
  const Hypergraph hg = testing::heavyPath();
  CHECK(hg.totalVertexWeight() > (Weight{1} << 31));
  for (PartId k : {2, 7, 64}) {
    Options options;
    options.k = k;
    // At k = 64 a part holds about 10 heavy vertices, too coarse for 3%: no feasible partition
    // exists, and the result must say so.
    checkResult(hg, options, partition(hg, options), k < 64);
  }
}

TEST_CASE("A hypergraph whose vertices all weigh zero is partitioned") {
  const Hypergraph base = randomHypergraph(300, 400, 5, 9);
  Hypergraph hg(base.numVertices(), {base.netOffsets().begin(), base.netOffsets().end()},
                {base.pinArray().begin(), base.pinArray().end()}, std::vector<Weight>(base.numVertices(), 0));
  Options options;
  options.k = 8;
  checkResult(hg, options, partition(hg, options), true);
}

TEST_CASE("A net with 10^4 pins is partitioned") {
  HypergraphBuilder b(12000);
  std::vector<VertexId> big(10000);
  for (VertexId v = 0; v < 10000; ++v) big[v] = v;
  b.addNet(big, 3);
  for (VertexId v = 0; v + 1 < 12000; ++v) {
    const VertexId pins[] = {v, v + 1};
    b.addNet(pins, 1);
  }
  const Hypergraph hg = std::move(b).build();
  for (PartId k : {2, 8}) {
    Options options;
    options.k = k;
    checkResult(hg, options, partition(hg, options), true);
  }
}

namespace {

// `base` followed by `isolated` vertices without nets, weighing `weight(i)`; every 97th is fixed
// to part i % k when `fix_some`.
template <class WeightOf>
Hypergraph withIsolated(const Hypergraph& base, VertexId isolated, WeightOf weight, PartId k, bool fix_some) {
  std::vector<Weight> weights(base.vertexWeights().begin(), base.vertexWeights().end());
  std::vector<PartId> fixed(base.numVertices(), kInvalidPart);
  for (VertexId i = 0; i < isolated; ++i) {
    weights.push_back(weight(i));
    fixed.push_back(fix_some && i % 97 == 0 ? static_cast<PartId>(i % k) : kInvalidPart);
  }
  return Hypergraph(base.numVertices() + isolated, {base.netOffsets().begin(), base.netOffsets().end()},
                    {base.pinArray().begin(), base.pinArray().end()}, std::move(weights),
                    {base.netCosts().begin(), base.netCosts().end()}, fix_some ? fixed : std::vector<PartId>{});
}

}  // namespace

TEST_CASE("Many isolated vertices, unit, zero or up to 10^4 in weight, some fixed, are balanced exactly where they can be") {
  const Hypergraph base = randomHypergraph(300, 400, 5, 3);
  for (PartId k : {2, 7}) {
    for (bool fix_some : {false, true}) {
      const Hypergraph unit = withIsolated(base, 20000, [](VertexId) { return 1; }, k, fix_some);
      const Hypergraph zero = withIsolated(base, 20000, [](VertexId) { return 0; }, k, fix_some);
      const Hypergraph heavy = withIsolated(base, 20000, [](VertexId i) { return 1 + (i * 7919) % 10000; }, k, fix_some);
      for (const Hypergraph* hg : {&unit, &zero, &heavy}) {
        REQUIRE(worthGroupingIsolated(*hg));
        for (double eps : {0.0, 0.03}) {
          Options options;
          options.k = k;
          options.epsilon = eps;
          INFO("k = " << k << ", fixed = " << fix_some << ", eps = " << eps << ", weights = " << (hg == &unit ? "unit" : hg == &zero ? "zero" : "heavy"));
          const Result r = partition(*hg, options);
          // Unit isolated vertices can fill every part to the exact perfect weight.
          checkResult(*hg, options, r, eps > 0.0 || hg != &heavy);
          for (VertexId v = 0; v < hg->numVertices(); ++v)
            if (hg->isFixed(v)) REQUIRE(r.parts[v] == hg->fixedPart(v));
          CHECK(partition(*hg, options).parts == r.parts);
        }
      }
    }
  }
}

TEST_CASE("Isolated vertices move from an overloaded part to the lightest ones and nothing else moves") {
  const Hypergraph hg = withIsolated(randomHypergraph(50, 60, 4, 5), 1000, [](VertexId) { return 1; }, 4, false);
  std::vector<PartId> parts(hg.numVertices(), 0);
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), 4, 0.0);
  rebalanceWithIsolated(hg, 4, bound, parts);
  CHECK(isFeasible(hg, parts, 4, 0.0));
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    if (hg.degree(v) > 0) CHECK(parts[v] == 0);
}

TEST_CASE("k larger than the number of vertices gives a valid partition") {
  const Hypergraph hg = randomHypergraph(10, 12, 3, 1);
  Options options;
  options.k = 64;
  const Result r = partition(hg, options);
  REQUIRE(validatePartition(hg, r.parts, 64) == "");
  CHECK(r.km1 == km1(hg, r.parts));
}

TEST_CASE("A vertex heavier than the part bound is reported as infeasible with the reason") {
  HypergraphBuilder b(10);
  for (VertexId v = 0; v + 1 < 10; ++v) {
    const VertexId pins[] = {v, v + 1};
    b.addNet(pins);
  }
  std::vector<Weight> weights(10, 1);
  weights[4] = 100;
  b.setVertexWeights(weights);
  const Hypergraph hg = std::move(b).build();
  Options options;
  options.k = 2;
  const Result r = partition(hg, options);
  CHECK_FALSE(r.feasible);
  CHECK(r.infeasible_reason.find("vertex 5") != std::string::npos);
}

TEST_CASE("Invalid options and fixed parts outside 0..k-1 are rejected") {
  const Hypergraph base = randomHypergraph(20, 20, 3, 1);
  Options options;
  options.k = 0;
  CHECK_THROWS_AS(partition(base, options), std::invalid_argument);
  options.k = 2;
  options.epsilon = -0.1;
  CHECK_THROWS_AS(partition(base, options), std::invalid_argument);
  Hypergraph hg = base;
  std::vector<PartId> fixed(20, kInvalidPart);
  fixed[3] = 5;
  hg.setFixedParts(fixed);
  options.epsilon = 0.03;
  CHECK_THROWS_AS(partition(hg, options), std::invalid_argument);
}

TEST_CASE("Coarsening conserves weight, keeps fixed parts apart and preserves the cut of projected bisections") {
  const Hypergraph base = randomHypergraph(3000, 4000, 6, 21);
  std::vector<PartId> fixed(base.numVertices(), kInvalidPart);
  for (VertexId v = 0; v < 40; ++v) fixed[v * 7] = v % 4;
  Hypergraph hg = base;
  hg.setFixedParts(fixed);
  Random rng(1);
  std::vector<VertexId> cluster_of;
  CoarseningOptions co;
  co.max_cluster_weight = 20;
  const VertexId clusters = clusterVertices(hg, co, nullptr, rng, cluster_of);
  CHECK(clusters < hg.numVertices());
  const Hypergraph coarse = contract(hg, cluster_of, clusters);
  CHECK(coarse.totalVertexWeight() == hg.totalVertexWeight());
  for (VertexId c = 0; c < clusters; ++c) CHECK(coarse.vertexWeight(c) <= 20);
  for (VertexId v = 0; v < hg.numVertices(); ++v)
    if (hg.isFixed(v)) CHECK(coarse.fixedPart(cluster_of[v]) == hg.fixedPart(v));
  // Two vertices fixed to different parts never share a cluster.
  std::vector<PartId> seen(clusters, kInvalidPart);
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    if (!hg.isFixed(v)) continue;
    PartId& p = seen[cluster_of[v]];
    CHECK((p == kInvalidPart || p == hg.fixedPart(v)));
    p = hg.fixedPart(v);
  }
  // km1 of any coarse partition equals km1 of its projection.
  for (PartId k : {2, 5}) {
    std::vector<PartId> coarse_parts(clusters);
    for (VertexId c = 0; c < clusters; ++c) coarse_parts[c] = static_cast<PartId>(rng.below(k));
    std::vector<PartId> fine_parts(hg.numVertices());
    for (VertexId v = 0; v < hg.numVertices(); ++v) fine_parts[v] = coarse_parts[cluster_of[v]];
    CHECK(km1(coarse, coarse_parts) == km1(hg, fine_parts));
  }
}

TEST_CASE("FM refinement never worsens a bisection and reports the true cut") {
  const Hypergraph hg = randomHypergraph(2000, 3000, 5, 4);
  Random rng(3);
  std::vector<Side> side(hg.numVertices());
  for (auto& s : side) s = static_cast<Side>(rng.below(2));
  BisectionBounds bounds;
  bounds.max_weight[0] = bounds.max_weight[1] = 1030;
  Weight weight[2];
  sideWeights(hg, side, weight);
  const BisectionQuality before = bisectionQuality(bisectionCut(hg, side), weight, bounds);
  TwoWayFm fm;
  FmOptions fm_options;
  fm_options.verify_gains = true;
  fm_options.stop_moves = 5000;  // long passes exercise many delta-gain updates
  const BisectionQuality after = fm.refine(hg, bounds, side, fm_options, rng);
  sideWeights(hg, side, weight);
  CHECK(after.cut == bisectionCut(hg, side));
  CHECK_FALSE(before < after);
  CHECK(after.cut < before.cut);
  CHECK(weight[0] <= 1030);
  CHECK(weight[1] <= 1030);
}

TEST_CASE("K-way gains equal the km1 change of the move and tracked state matches a recount") {
  const Hypergraph hg = randomHypergraph(500, 800, 7, 8, 3, 4);
  Random rng(5);
  std::vector<PartId> parts(hg.numVertices());
  for (auto& p : parts) p = static_cast<PartId>(rng.below(6));
  PartitionedHypergraph phg(hg, 6, parts);
  for (int i = 0; i < 2000; ++i) {
    const VertexId v = static_cast<VertexId>(rng.below(hg.numVertices()));
    const PartId to = static_cast<PartId>(rng.below(6));
    const Weight before = phg.km1();
    const Weight g = phg.gain(v, to);
    phg.move(v, to);
    REQUIRE(before - phg.km1() == g);
  }
  CHECK(phg.check() == "");
  const Weight before = phg.km1();
  kwayRefine(phg, maxPartWeight(hg.totalVertexWeight(), 6, 0.5), 4, rng);
  CHECK(phg.km1() <= before);
  CHECK(phg.check() == "");
}

TEST_CASE("Recursive bisection bounds compound to the final part bound") {
  RecursionTargets targets;
  targets.epsilon = 0.03;
  targets.perfect_part_weight = perfectPartWeight(7000, 7);
  targets.max_part_weight = maxPartWeight(7000, 7, 0.03);
  const BisectionBounds top = bisectionBounds(7000, 7, 0, targets);
  CHECK(top.split == 3);
  CHECK(top.max_weight[0] <= 3 * targets.max_part_weight);
  CHECK(top.max_weight[0] >= 3000);
  CHECK(top.max_weight[1] >= 4000);
  const BisectionBounds last = bisectionBounds(2000, 2, 5, targets);
  CHECK(last.max_weight[0] == targets.max_part_weight);
}

TEST_CASE("Shared instances are partitioned feasibly for k in 1, 2, 3, 7, 8, 64") {
  if (!std::filesystem::exists(sharedFile("test_instance.hgr"))) {
    MESSAGE("skipped: " << sharedFile("") << " is absent");
    return;
  }
  for (const char* name : {"test_instance.hgr", "karate_club.graph.hgr", "twocenters.hgr", "bad_for_ec.hgr",
                           "isolated_hns.hgr", "star_like_structure.hgr", "yaim13_example.hgr"}) {
    const Hypergraph hg = readHgr(sharedFile(name)).hypergraph;
    for (PartId k : kKs) {
      INFO(name);
      Options options;
      options.k = k;
      const Result r = partition(hg, options);
      // Tiny instances may not admit a partition within 3% for large k: then say why.
      checkResult(hg, options, r, false);
      if (k <= 2) CHECK(r.feasible);
    }
  }
  const Hypergraph ibm = readHgr(sharedFile("ISPD98_ibm01.hgr")).hypergraph;
  for (PartId k : {3, 8}) {
    Options options;
    options.k = k;
    checkResult(ibm, options, partition(ibm, options), true);
  }
}

TEST_CASE("The fixed-vertex instance ibm01.k4.p1 keeps all 127 fixed vertices") {
  if (!std::filesystem::exists(sharedFile("ibm01.k4.p1.fix"))) {
    MESSAGE("skipped: " << sharedFile("") << " is absent");
    return;
  }
  Hypergraph hg = readHgr(sharedFile("ISPD98_ibm01.hgr")).hypergraph;
  hg.setFixedParts(readFixFile(sharedFile("ibm01.k4.p1.fix"), hg.numVertices(), 4));
  CHECK(hg.numFixedVertices() == 127);
  Options options;
  options.k = 4;
  const Result r = partition(hg, options);
  checkResult(hg, options, r, true);
}

TEST_CASE("Max flow equals the minimum cut found by brute force on small random networks") {
  Random rng(17);
  for (int trial = 0; trial < 40; ++trial) {
    const int nodes = 6;
    std::vector<std::array<Weight, 3>> arcs;
    MaxFlow flow(nodes);
    for (int a = 0; a < 14; ++a) {
      const int u = static_cast<int>(rng.below(nodes)), v = static_cast<int>(rng.below(nodes));
      if (u == v) continue;
      const Weight c = static_cast<Weight>(rng.below(9));
      arcs.push_back({u, v, c});
      flow.addArc(u, v, c);
    }
    const Weight max_flow = flow.solve(0, nodes - 1);
    // Minimum over all s-t cuts (sets containing 0 but not nodes - 1) of the capacity leaving.
    Weight best = kMaxWeight;
    for (int mask = 0; mask < (1 << nodes); ++mask) {
      if (!(mask & 1) || (mask & (1 << (nodes - 1)))) continue;
      Weight cut = 0;
      for (const auto& a : arcs)
        if ((mask >> a[0] & 1) && !(mask >> a[1] & 1)) cut += a[2];
      best = std::min(best, cut);
    }
    REQUIRE(max_flow == best);
    // The source side of the residual graph is a minimum cut too.
    const auto source_side = flow.reachableFromSource(0);
    Weight cut = 0;
    for (const auto& a : arcs)
      if (source_side[a[0]] && !source_side[a[1]]) cut += a[2];
    CHECK(cut == best);
  }
}

namespace {

// The slow twin of MaxFlow: Edmonds-Karp on an adjacency matrix (shortest augmenting paths).
Weight edmondsKarp(int nodes, const std::vector<std::array<Weight, 3>>& arcs, int s, int t) {
  std::vector<std::vector<Weight>> residual(nodes, std::vector<Weight>(nodes, 0));
  for (const auto& a : arcs) residual[a[0]][a[1]] += a[2];
  Weight flow = 0;
  while (true) {
    std::vector<int> parent(nodes, -1);
    parent[s] = s;
    std::vector<int> queue{s};
    for (std::size_t head = 0; head < queue.size() && parent[t] < 0; ++head)
      for (int v = 0; v < nodes; ++v)
        if (parent[v] < 0 && residual[queue[head]][v] > 0) {
          parent[v] = queue[head];
          queue.push_back(v);
        }
    if (parent[t] < 0) return flow;
    Weight bottleneck = kMaxWeight;
    for (int v = t; v != s; v = parent[v]) bottleneck = std::min(bottleneck, residual[parent[v]][v]);
    for (int v = t; v != s; v = parent[v]) {
      residual[parent[v]][v] -= bottleneck;
      residual[v][parent[v]] += bottleneck;
    }
    flow += bottleneck;
  }
}

}  // namespace

TEST_CASE("Max flow agrees with Edmonds-Karp on random networks, and its residual sides are minimum cuts") {
  // Trees only, phases only (no tree work allowed) and trees giving way to phases part way.
  for (const std::int64_t tree_work : {MaxFlow::kTreeWorkPerArc, std::int64_t{0}, std::int64_t{1}}) {
    INFO("tree work per arc " << tree_work);
    Random rng(23);
    for (int trial = 0; trial < 60; ++trial) {
      const int nodes = 20 + static_cast<int>(rng.below(60));
      const int arcs_wanted = nodes * (2 + static_cast<int>(rng.below(6)));
      std::vector<std::array<Weight, 3>> arcs;
      MaxFlow flow(nodes, tree_work);
      for (int a = 0; a < arcs_wanted; ++a) {
        const int u = static_cast<int>(rng.below(nodes)), v = static_cast<int>(rng.below(nodes));
        if (u == v) continue;
        // Unit, small and (as in the Lawler networks) infinite capacities.
        const std::uint64_t kind = rng.below(10);
        const Weight c = kind < 5 ? 1 : kind < 9 ? static_cast<Weight>(1 + rng.below(1000)) : MaxFlow::kInfinity;
        arcs.push_back({u, v, c});
        flow.addArc(u, v, c);
      }
      const Weight expected = edmondsKarp(nodes, arcs, 0, 1);
      if (expected >= MaxFlow::kInfinity) continue;  // no finite cut
      INFO("trial " << trial);
      REQUIRE(flow.solve(0, 1) == expected);
      const auto source_side = flow.reachableFromSource(0);
      const auto sink_side = flow.reachingSink(1);
      Weight source_cut = 0, sink_cut = 0;
      for (const auto& a : arcs) {
        if (source_side[a[0]] && !source_side[a[1]]) source_cut += a[2];
        if (!sink_side[a[0]] && sink_side[a[1]]) sink_cut += a[2];
      }
      CHECK(source_cut == expected);
      CHECK(sink_cut == expected);
      CHECK_FALSE(source_side[1]);
      CHECK_FALSE(sink_side[0]);
    }
  }
}

TEST_CASE("Flow refinement never worsens a bisection, keeps the bounds and the fixed vertices") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Hypergraph hg = randomHypergraph(3000, 4500, 4, seed);
    std::vector<PartId> fixed(hg.numVertices(), kInvalidPart);
    for (VertexId v = 0; v < 30; ++v) fixed[v * 11] = v % 2;
    hg.setFixedParts(fixed);
    Random rng(seed);
    BisectionBounds bounds;
    bounds.max_weight[0] = bounds.max_weight[1] = 1545;
    std::vector<Side> side(hg.numVertices());
    TwoWayFm fm;
    fm.grow(hg, bounds, side, 0, 1500, rng);
    fm.refine(hg, bounds, side, FmOptions{}, rng);
    Weight weight[2];
    sideWeights(hg, side, weight);
    const BisectionQuality before = bisectionQuality(bisectionCut(hg, side), weight, bounds);
    FlowOptions options;
    const Weight gain = flowRefine(hg, bounds, side, options, rng);
    sideWeights(hg, side, weight);
    const Weight cut = bisectionCut(hg, side);
    CHECK(cut == before.cut - gain);
    CHECK(weight[0] <= 1545);
    CHECK(weight[1] <= 1545);
    for (VertexId v = 0; v < hg.numVertices(); ++v)
      if (hg.isFixed(v)) CHECK(side[v] == hg.fixedPart(v));
  }
}

TEST_CASE("Community detection labels every vertex and keeps cliques joined by one edge apart") {
  // Eight 6-cliques (as 2-pin nets) in a ring, joined by single edges.
  HypergraphBuilder b(48);
  for (VertexId c = 0; c < 8; ++c) {
    for (VertexId i = 0; i < 6; ++i)
      for (VertexId j = i + 1; j < 6; ++j) {
        const VertexId pins[] = {c * 6 + i, c * 6 + j};
        b.addNet(pins);
      }
    const VertexId bridge[] = {c * 6, ((c + 1) % 8) * 6 + 1};
    b.addNet(bridge);
  }
  const Hypergraph hg = std::move(b).build();
  Random rng(1);
  const std::vector<PartId> community = detectCommunities(hg, CommunityOptions{}, rng);
  REQUIRE(community.size() == 48u);
  for (VertexId c = 0; c < 8; ++c)
    for (VertexId i = 1; i < 6; ++i) CHECK(community[c * 6 + i] == community[c * 6]);
  CHECK(community[0] != community[6]);
}

TEST_CASE("Flow refinement straightens a jagged cut through a grid, in one region or in pieces along the cut") {
  // A 60 x 60 grid graph; the initial cut zig-zags around x = 30 in steps of 4 columns. With
  // regions of at most 40 vertices a side the boundary (about 130 vertices a side) needs pieces.
  const VertexId w = 60;
  const Hypergraph hg = gridGraph(w);
  for (const bool pieces : {false, true}) {
    INFO("pieces " << pieces);
    std::vector<Side> side(hg.numVertices());
    for (VertexId y = 0; y < w; ++y)
      for (VertexId x = 0; x < w; ++x) side[y * w + x] = x < 30 + ((y / 5) % 2 == 0 ? 2 : -2) ? 0 : 1;
    BisectionBounds bounds;
    bounds.max_weight[0] = bounds.max_weight[1] = 1854;  // 3% over 1800
    const Weight before = bisectionCut(hg, side);
    Random rng(1);
    FlowOptions options;
    options.rounds = 4;
    if (pieces) options.max_region = 40;
    const Weight gain = flowRefine(hg, bounds, side, options, rng);
    Weight weight[2];
    sideWeights(hg, side, weight);
    CHECK(gain > 0);
    CHECK(bisectionCut(hg, side) == before - gain);
    CHECK(bisectionCut(hg, side) >= 60);  // no bisection of the grid cuts fewer edges
    if (pieces) CHECK(gain >= (before - 60) / 2);  // the pieces together undo most of the zig-zag
    CHECK(weight[0] <= 1854);
    CHECK(weight[1] <= 1854);
  }
}

TEST_CASE("Pairwise K-way flows reduce km1 by exactly the reported gain and keep balance and fixed vertices") {
  // A 40 x 40 grid cut into four jagged vertical stripes.
  const VertexId w = 40;
  Hypergraph hg = gridGraph(w);
  std::vector<PartId> parts(hg.numVertices());
  std::vector<PartId> fixed(hg.numVertices(), kInvalidPart);
  for (VertexId y = 0; y < w; ++y)
    for (VertexId x = 0; x < w; ++x) {
      const VertexId shifted = x + ((y / 4) % 2 == 0 ? 2 : -2);
      parts[y * w + x] = std::clamp<PartId>(shifted / 10, 0, 3);
    }
  for (VertexId y = 0; y < w; y += 8) fixed[y * w] = parts[y * w];
  hg.setFixedParts(fixed);
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), 4, 0.03);
  REQUIRE(isFeasible(hg, parts, 4, 0.03));
  const Weight before = km1(hg, parts);
  Random rng(2);
  const Weight gain = kwayFlowRefine(hg, 4, parts, bound, 4, rng);
  CHECK(gain > 0);
  CHECK(km1(hg, parts) == before - gain);
  CHECK(isFeasible(hg, parts, 4, 0.03));
  CHECK(validatePartition(hg, parts, 4) == "");
}

TEST_CASE("The relabelled free start helps when fixed labels are scattered against the recursion order") {
  // The remap demo with its processors renamed, p -> (5p + 3) mod 8: processors that hold
  // neighbouring clusters no longer have neighbouring part numbers.
  const Hypergraph demo = remapDemoHypergraph(48, 32, 8, 2026);
  std::vector<PartId> fixed(demo.fixedParts().begin(), demo.fixedParts().end());
  for (PartId& f : fixed)
    if (f != kInvalidPart) f = (5 * f + 3) % 8;
  Hypergraph hg = demo;
  hg.setFixedParts(fixed);
  Options options;
  options.k = 8;
  options.relabel_start = -1;
  const Result without = partition(hg, options);
  options.relabel_start = 1;
  const Result with = partition(hg, options);
  checkResult(hg, options, with, true);
  MESSAGE("km1 without relabelling " << without.km1 << ", with " << with.km1);
  CHECK(with.km1 < without.km1);
}

TEST_CASE("The maximum-weight assignment equals brute force on small matrices") {
  Random rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 1 + static_cast<int>(rng.below(6));
    std::vector<std::vector<Weight>> w(n, std::vector<Weight>(n));
    for (auto& row : w)
      for (Weight& x : row) x = static_cast<Weight>(rng.below(100));
    const std::vector<PartId> row_of_column = maxWeightAssignment(w);
    Weight got = 0;
    std::vector<int> used(n, 0);
    for (int c = 0; c < n; ++c) {
      got += w[row_of_column[c]][c];
      ++used[row_of_column[c]];
    }
    for (int u : used) CHECK(u == 1);
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    Weight best = 0;
    do {
      Weight sum = 0;
      for (int c = 0; c < n; ++c) sum += w[perm[c]][c];
      best = std::max(best, sum);
    } while (std::next_permutation(perm.begin(), perm.end()));
    CHECK(got == best);
  }
}

TEST_CASE("Large nets are left out of a bisection's guide but still count in its cut") {
  // Two 50 x 50 grids joined by one edge, and five nets of 2,000 random pins each spanning both
  // grids: the best bisection separates the grids and cuts the bridge and the five large nets.
  const VertexId w = 50, half = w * w;
  HypergraphBuilder b(2 * half);
  for (VertexId g = 0; g < 2; ++g)
    for (VertexId y = 0; y < w; ++y)
      for (VertexId x = 0; x < w; ++x) {
        const VertexId v = g * half + y * w + x;
        if (x + 1 < w) {
          const VertexId pins[] = {v, v + 1};
          b.addNet(pins);
        }
        if (y + 1 < w) {
          const VertexId pins[] = {v, v + w};
          b.addNet(pins);
        }
      }
  const VertexId bridge[] = {half - 1, half};
  b.addNet(bridge);
  Random rng(7);
  for (int n = 0; n < 5; ++n) {
    std::vector<VertexId> pins(2 * half);
    for (VertexId v = 0; v < 2 * half; ++v) pins[v] = v;
    rng.shuffle(std::span<VertexId>(pins));
    pins.resize(2000);
    b.addNet(pins);
  }
  const Hypergraph hg = std::move(b).build();

  const VertexId threshold = largeNetThreshold(hg);
  CHECK(threshold == kLargeNetFloor);
  CHECK(hasLargeNets(hg, threshold));
  const Hypergraph guide = withoutLargeNets(hg, threshold);
  CHECK(guide.numVertices() == hg.numVertices());
  CHECK(guide.numNets() == hg.numNets() - 5);
  CHECK(guide.totalVertexWeight() == hg.totalVertexWeight());
  CHECK_FALSE(hasLargeNets(guide, threshold));

  for (std::uint64_t seed : {1, 2, 3}) {
    Options options;
    options.k = 2;
    options.epsilon = 0.0;
    options.seed = seed;
    const Result r = partition(hg, options);
    checkResult(hg, options, r, true);
    CHECK(r.cut == 6);
  }
}

namespace {

// Both sides at most 2% of the weight above half of it.
hgp::BisectionBounds twoPercentBounds(hgp::Weight w) {
  hgp::BisectionBounds bounds;
  bounds.max_weight[0] = bounds.max_weight[1] = (w + 1) / 2 + w / 50;
  return bounds;
}

}  // namespace

TEST_CASE("Carrying several initial bisections up never gives a worse bisection than carrying one") {
  int better = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    const hgp::Hypergraph hg = hgp::randomHypergraph(3000, 4000, 6, seed);
    const hgp::Weight w = hg.totalVertexWeight();
    const hgp::BisectionBounds bounds = twoPercentBounds(w);
    hgp::Options one;
    one.seed = seed;
    one.initial_candidates = 1;
    one.applyPreset();
    hgp::Options four = one;
    four.initial_candidates = 4;
    hgp::Random a(seed), b(seed);
    const std::vector<hgp::Side> single = hgp::multilevelBisection(hg, bounds, w / 2, {}, one, a);
    const std::vector<hgp::Side> several = hgp::multilevelBisection(hg, bounds, w / 2, {}, four, b);
    hgp::Weight ws[2], wm[2];
    hgp::sideWeights(hg, single, ws);
    hgp::sideWeights(hg, several, wm);
    CHECK(wm[0] <= bounds.max_weight[0]);
    CHECK(wm[1] <= bounds.max_weight[1]);
    const hgp::Weight cut_several = hgp::bisectionCut(hg, several), cut_single = hgp::bisectionCut(hg, single);
    CHECK(cut_several <= cut_single);
    better += cut_several < cut_single;
  }
  MESSAGE(better << " of 6 seeds better with four candidates");
  CHECK(better > 0);  // the candidates do something
}

TEST_CASE("Recombining two runs' bisections never gives a worse one, keeps the bounds and fixed vertices") {
  int better = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    const hgp::Hypergraph hg = hgp::randomHypergraph(3000, 4000, 6, seed);
    const hgp::Weight w = hg.totalVertexWeight();
    const hgp::BisectionBounds bounds = twoPercentBounds(w);
    hgp::Options options;
    options.seed = seed;
    options.applyPreset();
    hgp::Random first(seed), second(seed + 100), again(seed + 200);
    std::vector<hgp::Side> a = hgp::multilevelBisection(hg, bounds, w / 2, {}, options, first);
    std::vector<hgp::Side> b = hgp::multilevelBisection(hg, bounds, w / 2, {}, options, second);
    if (hgp::bisectionCut(hg, b) < hgp::bisectionCut(hg, a)) std::swap(a, b);
    const std::vector<hgp::Side> mixed = hgp::recombineBisections(hg, bounds, a, b, options, again);
    hgp::Weight weight[2];
    hgp::sideWeights(hg, mixed, weight);
    CHECK(weight[0] <= bounds.max_weight[0]);
    CHECK(weight[1] <= bounds.max_weight[1]);
    const hgp::Weight cut = hgp::bisectionCut(hg, mixed);
    CHECK(cut <= hgp::bisectionCut(hg, a));
    better += cut < hgp::bisectionCut(hg, a);
  }
  MESSAGE(better << " of 6 seeds better after recombination");
  CHECK(better > 0);  // recombination does something
  // Fixed vertices stay on their sides: half of the vertices fixed, alternately.
  hgp::HypergraphBuilder builder(2000);
  const hgp::Hypergraph loose = hgp::randomHypergraph(2000, 3000, 5, 7);
  for (hgp::NetId e = 0; e < loose.numNets(); ++e) {
    std::vector<hgp::VertexId> pins(loose.pins(e).begin(), loose.pins(e).end());
    builder.addNet(pins);
  }
  std::vector<hgp::PartId> fixed_parts(2000, hgp::kInvalidPart);
  for (hgp::VertexId v = 0; v < 2000; v += 7) fixed_parts[v] = (v / 7) % 2;
  builder.setFixedParts(std::move(fixed_parts));
  const hgp::Hypergraph fixed = std::move(builder).build();
  hgp::BisectionBounds bounds;
  bounds.max_weight[0] = bounds.max_weight[1] = 1040;
  hgp::Options options;
  options.applyPreset();
  hgp::Random r1(1), r2(2), r3(3);
  std::vector<hgp::Side> a = hgp::multilevelBisection(fixed, bounds, 1000, {}, options, r1);
  std::vector<hgp::Side> b = hgp::multilevelBisection(fixed, bounds, 1000, {}, options, r2);
  if (hgp::bisectionCut(fixed, b) < hgp::bisectionCut(fixed, a)) std::swap(a, b);
  const std::vector<hgp::Side> mixed = hgp::recombineBisections(fixed, bounds, a, b, options, r3);
  for (hgp::VertexId v = 0; v < 2000; v += 7) CHECK(mixed[v] == (v / 7) % 2);
}

TEST_CASE("Direct K-way partitions far above its contraction limit: valid, deterministic, fixed vertices home, km1 near recursive") {
  // A 160 x 160 grid at K = 16 is 25 600 vertices against a direct contraction limit of 160 per part.
  const Hypergraph grid = gridGraph(160);
  Options options;
  options.k = 16;
  options.mode = Mode::Direct;
  const Result direct = partition(grid, options);
  checkResult(grid, options, direct, true);
  CHECK(partition(grid, options).parts == direct.parts);
  options.threads = 2;
  CHECK(partition(grid, options).parts == direct.parts);
  options.threads = 1;
  options.mode = Mode::Recursive;
  const Result recursive = partition(grid, options);
  INFO("direct km1 " << direct.km1 << ", recursive km1 " << recursive.km1);
  CHECK(direct.parts != recursive.parts);  // the direct path really ran
  CHECK(static_cast<double>(direct.km1) <= 1.25 * static_cast<double>(recursive.km1));

  // The one-phase remap model: zero-weight processor vertices fixed to their parts.
  const Hypergraph remap = remapDemoHypergraph(192, 128, 12, 3);
  options.k = 12;
  Options filled = options;
  filled.applyPreset();
  REQUIRE(remap.numVertices() > 4 * directContractionLimit(filled));
  options.epsilon = 0.05;
  options.mode = Mode::Direct;
  const Result r = partition(remap, options);
  checkResult(remap, options, r, true);
  for (VertexId v = 0; v < remap.numVertices(); ++v)
    if (remap.isFixed(v)) CHECK(r.parts[v] == remap.fixedPart(v));

  CHECK(parseMode("direct") == Mode::Direct);
  CHECK(parseMode("recursive") == Mode::Recursive);
  CHECK(!parseMode("kway"));
}
