// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The cut objective beside km1: cut gains equal the cut change of the move, every K-way phase
// under cut reports the true cut decrease, recursive bisection drops the nets it has cut, k = 2
// gives the same partition under both objectives, and at k = 4 and 8 each objective beats the
// other on its own metric by a wide margin (means over seeds, not a single lucky run).
#include <doctest/doctest.h>

#include <vector>

#include "partitioner/generators.h"
#include "partitioner/hypergraph_builder.h"
#include "partitioner/kway_flows.h"
#include "partitioner/kway_refiner.h"
#include "partitioner/metrics.h"
#include "partitioner/partitioned_hypergraph.h"
#include "partitioner/partitioner.h"
#include "partitioner/recursive_bisection.h"

using namespace hgp;

namespace {

// A random hypergraph plus single-pin nets, which are never cut (the builder would drop them, so
// the CSR is built by hand).
Hypergraph withSinglePinNets(const Hypergraph& base) {
  std::vector<std::int64_t> offsets{0};
  std::vector<VertexId> pins;
  std::vector<Weight> costs;
  for (NetId n = 0; n < base.numNets(); ++n) {
    for (VertexId v : base.pins(n)) pins.push_back(v);
    offsets.push_back(static_cast<std::int64_t>(pins.size()));
    costs.push_back(base.netCost(n));
    if (n % 5 == 0) {
      pins.push_back(base.pins(n)[0]);
      offsets.push_back(static_cast<std::int64_t>(pins.size()));
      costs.push_back(3);
    }
  }
  std::vector<Weight> weights(base.numVertices());
  for (VertexId v = 0; v < base.numVertices(); ++v) weights[v] = base.vertexWeight(v);
  return Hypergraph(base.numVertices(), std::move(offsets), std::move(pins), std::move(weights), std::move(costs));
}

std::vector<PartId> randomParts(const Hypergraph& hg, PartId k, Random& rng) {
  std::vector<PartId> parts(hg.numVertices());
  for (auto& p : parts) p = static_cast<PartId>(rng.below(k));
  return parts;
}

}  // namespace

TEST_CASE("Objectives are parsed and named as on KaHyPar's command line") {
  CHECK(parseObjective("km1") == Objective::Km1);
  CHECK(parseObjective("cut") == Objective::Cut);
  CHECK_FALSE(parseObjective("soed").has_value());
  CHECK_FALSE(parseObjective("Cut").has_value());
  CHECK(std::string(objectiveName(Objective::Km1)) == "km1");
  CHECK(std::string(objectiveName(Objective::Cut)) == "cut");
  CHECK(Options{}.objective == Objective::Km1);
}

TEST_CASE("Cut gains equal the cut change of the move and the tracked cut matches a recount") {
  const Hypergraph hg = withSinglePinNets(randomHypergraph(400, 700, 6, 12, 3, 4));
  Random rng(9);
  for (PartId k : {2, 3, 6}) {
    PartitionedHypergraph phg(hg, k, randomParts(hg, k, rng));
    for (int i = 0; i < 3000; ++i) {
      const VertexId v = static_cast<VertexId>(rng.below(hg.numVertices()));
      const PartId to = static_cast<PartId>(rng.below(k));
      const Weight before = cutNets(hg, phg.parts());
      const Weight g = phg.gain(v, to, Objective::Cut);
      if (k == 2) REQUIRE(g == phg.gain(v, to, Objective::Km1));
      phg.move(v, to);
      INFO("k = " << k << ", move " << i << " of vertex " << v << " to " << to);
      REQUIRE(before - cutNets(hg, phg.parts()) == g);
      REQUIRE(phg.cut() == cutNets(hg, phg.parts()));
    }
    CHECK(phg.check() == "");
  }
}

TEST_CASE("K-way label propagation, FM and rebalancing under cut report the true cut decrease") {
  const Hypergraph hg = withSinglePinNets(randomHypergraph(800, 1200, 6, 21, 4, 3));
  const PartId k = 5;
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), k, 0.05);
  Random rng(3);
  PartitionedHypergraph phg(hg, k, randomParts(hg, k, rng));

  REQUIRE(rebalance(phg, bound, Objective::Cut));
  CHECK(isFeasible(hg, phg.parts(), k, 0.05));
  CHECK(phg.check() == "");

  Weight before = cutNets(hg, phg.parts());
  const Weight lp_gain = kwayRefine(phg, bound, 4, rng, Objective::Cut);
  CHECK(lp_gain > 0);
  CHECK(cutNets(hg, phg.parts()) == before - lp_gain);
  CHECK(phg.check() == "");

  before = cutNets(hg, phg.parts());
  const Weight fm_gain = kwayFm(phg, bound, 4, 200, rng, Objective::Cut);
  CHECK(fm_gain >= 0);
  CHECK(cutNets(hg, phg.parts()) == before - fm_gain);
  CHECK(isFeasible(hg, phg.parts(), k, 0.05));
  CHECK(phg.check() == "");
}

TEST_CASE("K-way refinement under cut lowers the cut of a km1-optimized partition") {
  const Hypergraph hg = randomHypergraph(1000, 1500, 6, 3);
  Options options;
  options.k = 8;
  options.preset = Preset::Fast;
  const Result r = partition(hg, options);
  REQUIRE(r.feasible);
  PartitionedHypergraph phg(hg, options.k, r.parts);
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), options.k, options.epsilon);
  Random rng(1);
  const Weight gain = kwayRefine(phg, bound, 4, rng, Objective::Cut) + kwayFm(phg, bound, 4, 250, rng, Objective::Cut);
  MESSAGE("cut " << r.cut << " -> " << phg.cut());
  CHECK(gain > 0);
  CHECK(phg.cut() == r.cut - gain);
  CHECK(phg.cut() == cutNets(hg, phg.parts()));
}

TEST_CASE("Pairwise K-way flows under cut reduce the cut by exactly the reported gain") {
  const Hypergraph hg = randomHypergraph(1200, 1600, 5, 17);
  Options options;
  options.k = 4;
  options.preset = Preset::Fast;
  std::vector<PartId> parts = partition(hg, options).parts;
  const Weight bound = maxPartWeight(hg.totalVertexWeight(), 4, options.epsilon);
  const Weight before = cutNets(hg, parts);
  Random rng(2);
  const Weight gain = kwayFlowRefine(hg, 4, parts, bound, 3, rng, Objective::Cut);
  MESSAGE("cut " << before << " -> " << cutNets(hg, parts));
  CHECK(gain >= 0);
  CHECK(cutNets(hg, parts) == before - gain);
  CHECK(isFeasible(hg, parts, 4, options.epsilon));
}

TEST_CASE("A side of a bisection keeps its part of a cut net under km1 and drops the net under cut") {
  // Nets {0,1,2} (cut), {0,1} (side 0), {2,3} (side 1), {1,3} (cut, one pin per side).
  HypergraphBuilder b(4);
  const VertexId n0[] = {0, 1, 2}, n1[] = {0, 1}, n2[] = {2, 3}, n3[] = {1, 3};
  b.addNet(n0, 5);
  b.addNet(n1, 2);
  b.addNet(n2, 3);
  b.addNet(n3, 7);
  const Hypergraph hg = std::move(b).build();
  const std::vector<Side> side = {0, 0, 1, 1};
  std::vector<VertexId> to_parent;

  const Hypergraph km1_side = extractSide(hg, side, 0, Objective::Km1, to_parent);
  CHECK(to_parent == std::vector<VertexId>{0, 1});
  REQUIRE(km1_side.numNets() == 2);  // {0,1} of net 0, and net 1; net 3 leaves one pin
  CHECK(km1_side.netCost(0) == 5);
  CHECK(km1_side.netCost(1) == 2);

  const Hypergraph cut_side = extractSide(hg, side, 0, Objective::Cut, to_parent);
  REQUIRE(cut_side.numNets() == 1);
  CHECK(cut_side.netCost(0) == 2);
  const Hypergraph cut_other = extractSide(hg, side, 1, Objective::Cut, to_parent);
  REQUIRE(cut_other.numNets() == 1);
  CHECK(cut_other.netCost(0) == 3);
}

TEST_CASE("For k = 2 both objectives give the same partition") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Hypergraph hg = randomHypergraph(1500, 2200, 7, seed, 3, 5);
    for (Preset preset : {Preset::Fast, Preset::Default, Preset::Quality}) {
      Options options;
      options.k = 2;
      options.seed = seed;
      options.preset = preset;
      const Result km1_run = partition(hg, options);
      options.objective = Objective::Cut;
      const Result cut_run = partition(hg, options);
      INFO("seed " << seed << ", preset " << presetName(preset));
      CHECK(km1_run.parts == cut_run.parts);
      CHECK(km1_run.cut == km1_run.km1);
    }
  }
}

TEST_CASE("At k = 4 and 8 each objective beats the other on its own metric, in the mean over seeds") {
  // On random hypergraphs the two objectives pull apart: a partition for km1 spreads some nets
  // over many parts to keep others whole, one for cut does the opposite. The margins asked for
  // here are a fraction of those seen on this instance, so the test is not at the mercy of a seed.
  const Hypergraph hg = randomHypergraph(1000, 1500, 6, 3);
  for (PartId k : {4, 8}) {
    double cut_under[2] = {0, 0}, km1_under[2] = {0, 0};  // [0]: -o km1, [1]: -o cut
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      for (int o = 0; o < 2; ++o) {
        Options options;
        options.k = k;
        options.seed = seed;
        options.preset = Preset::Fast;
        options.objective = o == 0 ? Objective::Km1 : Objective::Cut;
        const Result r = partition(hg, options);
        REQUIRE(r.feasible);
        REQUIRE(r.cut == cutNets(hg, r.parts));
        cut_under[o] += static_cast<double>(r.cut);
        km1_under[o] += static_cast<double>(r.km1);
      }
    MESSAGE("k = " << k << ": summed cut " << cut_under[0] << " under km1, " << cut_under[1] << " under cut; summed km1 "
                   << km1_under[0] << " under km1, " << km1_under[1] << " under cut");
    CHECK(cut_under[1] < 0.95 * cut_under[0]);
    CHECK(km1_under[0] < 0.95 * km1_under[1]);
  }
}
