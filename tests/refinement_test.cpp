// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// hgp::refine, the public entry point that refines given partitions: it never ends above the best
// feasible start, takes the best start (feasible first), honours per-part bounds and fixed vertices,
// leaves the caller's incumbent when no start beats it, is deterministic, and rejects bad starts.
#include <doctest/doctest.h>

#include <stdexcept>
#include <vector>

#include "partitioner/generators.h"
#include "partitioner/metrics.h"
#include "partitioner/partitioner.h"
#include "partitioner/refinement.h"

using namespace hgp;

namespace {

std::vector<PartId> stripes(VertexId n, PartId k) {
  std::vector<PartId> parts(n);
  for (VertexId v = 0; v < n; ++v) parts[v] = v % k;  // scattered: almost every net cut
  return parts;
}

}  // namespace

TEST_CASE("Refining given partitions lowers km1, keeps the bound and is deterministic") {
  const Hypergraph hg = randomHypergraph(400, 600, 5, 3);
  const PartId k = 4;
  RefinementOptions options;
  options.max_part_weight = {maxPartWeight(hg.totalVertexWeight(), k, 0.05)};
  options.start_passes = 1;
  options.best_passes = 3;
  options.fm_passes = 1;
  Options partition_options;
  partition_options.k = k;
  partition_options.epsilon = 0.05;
  const std::vector<std::vector<PartId>> starts{stripes(400, k), partition(hg, partition_options).parts};
  const Refinement a = refine(hg, k, starts, options), b = refine(hg, k, starts, options);
  REQUIRE(a.parts.size() == 400);
  CHECK(a.parts == b.parts);
  CHECK(a.km1 == km1(hg, a.parts));
  CHECK(a.feasible);
  CHECK(isFeasible(hg, a.parts, k, 0.05));
  CHECK(a.km1 <= km1(hg, starts[1]));
  CHECK(a.km1 < km1(hg, starts[0]));
}

TEST_CASE("Refinement meets per-part bounds and never moves fixed vertices") {
  const Hypergraph free_hg = randomHypergraph(300, 500, 4, 8);
  // Vertices 0..3 fixed to parts 0..3, the rest free.
  std::vector<PartId> fixed(300, kInvalidPart);
  for (PartId p = 0; p < 4; ++p) fixed[p] = p;
  const Hypergraph hg(free_hg.numVertices(), std::vector<std::int64_t>(free_hg.netOffsets().begin(), free_hg.netOffsets().end()),
                      std::vector<VertexId>(free_hg.pinArray().begin(), free_hg.pinArray().end()), {}, {}, fixed);
  const Weight total = hg.totalVertexWeight();
  RefinementOptions options;
  options.max_part_weight = {total / 2, total / 4, total / 8, total / 4};  // unequal parts, room of 1/8
  options.start_passes = 4;
  std::vector<PartId> start(300);
  for (VertexId v = 0; v < 300; ++v) start[v] = v < 4 ? v : v % 4;
  const Refinement r = refine(hg, 4, std::vector<std::vector<PartId>>{start}, options);
  REQUIRE(r.parts.size() == 300);
  CHECK(r.feasible);
  std::vector<Weight> weight(4, 0);
  for (VertexId v = 0; v < 300; ++v) weight[r.parts[v]] += hg.vertexWeight(v);
  for (PartId p = 0; p < 4; ++p) CHECK(weight[p] <= options.max_part_weight[p]);
  for (PartId p = 0; p < 4; ++p) CHECK(r.parts[p] == p);
}

TEST_CASE("A start must beat the incumbent to be taken, and bad starts are refused") {
  const Hypergraph hg = randomHypergraph(100, 150, 4, 5);
  RefinementOptions options;
  options.max_part_weight = {maxPartWeight(hg.totalVertexWeight(), 2, 0.03)};
  const std::vector<std::vector<PartId>> scattered{stripes(100, 2)};
  // An incumbent of km1 0 that is feasible cannot be beaten.
  CHECK(refine(hg, 2, scattered, options, Incumbent{0, true}).parts.empty());
  // One that is infeasible is beaten by any feasible start.
  CHECK_FALSE(refine(hg, 2, scattered, options, Incumbent{0, false}).parts.empty());
  CHECK(refine(hg, 2, std::vector<std::vector<PartId>>{}, options).parts.empty());
  std::vector<PartId> short_start(99, 0), outside = stripes(100, 2);
  outside[7] = 2;
  CHECK_THROWS_AS(refine(hg, 2, std::vector<std::vector<PartId>>{short_start}, options), std::invalid_argument);
  CHECK_THROWS_AS(refine(hg, 2, std::vector<std::vector<PartId>>{outside}, options), std::invalid_argument);
  RefinementOptions three_bounds = options;
  three_bounds.max_part_weight = {10, 10, 10};
  CHECK_THROWS_AS(refine(hg, 2, scattered, three_bounds), std::invalid_argument);
}
