// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The from-scratch metrics against values computed by hand on the README's small example
// (nets {0,2} {0,1,3,4} {3,4,6} {2,5,6}; net weights 4,2,3,8; vertex weights 5,8,2,3,4,9,8).
#include <doctest/doctest.h>

#include <vector>

#include "partitioner/generators.h"
#include "partitioner/metrics.h"

using namespace hgp;

namespace {

const std::vector<std::int64_t> kOffsets = {0, 2, 6, 9, 12};
const std::vector<VertexId> kPins = {0, 2, 0, 1, 3, 4, 3, 4, 6, 2, 5, 6};

Hypergraph unweighted() { return Hypergraph(7, kOffsets, kPins); }
Hypergraph weighted() { return Hypergraph(7, kOffsets, kPins, {5, 8, 2, 3, 4, 9, 8}, {4, 2, 3, 8}); }

// Bisection {0,1,2 | 3,4,5,6}: λ = 1, 2, 1, 2 for the four nets.
const std::vector<PartId> kTwoWay = {0, 0, 0, 1, 1, 1, 1};
// Three parts {0,2 | 1,3 | 4,5,6}: λ = 1, 3, 2, 2.
const std::vector<PartId> kThreeWay = {0, 1, 0, 1, 2, 2, 2};

}  // namespace

TEST_CASE("km1, cut and imbalance of the unweighted example match the hand computation") {
  const Hypergraph hg = unweighted();
  CHECK(km1(hg, kTwoWay) == 2);
  CHECK(cutNets(hg, kTwoWay) == 2);
  CHECK(partWeights(hg, kTwoWay, 2) == std::vector<Weight>{3, 4});
  CHECK(imbalance(hg, kTwoWay, 2) == doctest::Approx(0.0));  // heaviest 4 = ⌈7/2⌉
  CHECK(isFeasible(hg, kTwoWay, 2, 0.0));

  CHECK(km1(hg, kThreeWay) == 4);  // 0 + 2 + 1 + 1
  CHECK(cutNets(hg, kThreeWay) == 3);
  CHECK(partWeights(hg, kThreeWay, 3) == std::vector<Weight>{2, 2, 3});
  CHECK(imbalance(hg, kThreeWay, 3) == doctest::Approx(0.0));  // heaviest 3 = ⌈7/3⌉

  const std::vector<PartId> lopsided = {0, 0, 0, 0, 0, 0, 1};
  CHECK(km1(hg, lopsided) == 2);  // nets {3,4,6} and {2,5,6} are cut
  CHECK(imbalance(hg, lopsided, 2) == doctest::Approx(6.0 / 4.0 - 1.0));
  CHECK_FALSE(isFeasible(hg, lopsided, 2, 0.49));
  CHECK(isFeasible(hg, lopsided, 2, 0.5));
}

TEST_CASE("km1 and cut weigh nets by their cost, imbalance weighs vertices") {
  const Hypergraph hg = weighted();
  CHECK(km1(hg, kTwoWay) == 2 * 1 + 8 * 1);
  CHECK(cutNets(hg, kTwoWay) == 2 + 8);
  CHECK(partWeights(hg, kTwoWay, 2) == std::vector<Weight>{15, 24});
  CHECK(imbalance(hg, kTwoWay, 2) == doctest::Approx(24.0 / 20.0 - 1.0));  // ⌈39/2⌉ = 20
  CHECK_FALSE(isFeasible(hg, kTwoWay, 2, 0.03));                           // bound 20
  CHECK(isFeasible(hg, kTwoWay, 2, 0.2));                                   // bound ⌊1.2·20⌋ = 24

  CHECK(km1(hg, kThreeWay) == 4 * 0 + 2 * 2 + 3 * 1 + 8 * 1);
  CHECK(cutNets(hg, kThreeWay) == 2 + 3 + 8);
  CHECK(partWeights(hg, kThreeWay, 3) == std::vector<Weight>{7, 11, 21});
  CHECK(imbalance(hg, kThreeWay, 3) == doctest::Approx(21.0 / 13.0 - 1.0));  // ⌈39/3⌉ = 13

  const std::vector<PartId> one(7, 0);
  CHECK(km1(hg, one) == 0);
  CHECK(cutNets(hg, one) == 0);
  CHECK(imbalance(hg, one, 1) == doctest::Approx(0.0));
}

TEST_CASE("The balance bounds round as documented") {
  CHECK(perfectPartWeight(7, 2) == 4);
  CHECK(perfectPartWeight(8, 2) == 4);
  CHECK(perfectPartWeight(0, 4) == 0);
  CHECK(maxPartWeight(100, 4, 0.03) == 25);   // ⌊25.75⌋
  CHECK(maxPartWeight(100, 4, 0.04) == 26);   // exactly 26, not 25.999…
  CHECK(maxPartWeight(39, 2, 0.2) == 24);
  const Hypergraph empty(0, {0}, {});
  CHECK(imbalance(empty, std::vector<PartId>{}, 3) == doctest::Approx(0.0));
}

TEST_CASE("For two parts km1 equals the cut") {
  const Hypergraph hg = randomHypergraph(200, 300, 6, 5, 1, 9);
  std::vector<PartId> parts(200);
  for (VertexId v = 0; v < 200; ++v) parts[v] = (v * 7 + 3) % 5 < 2 ? 0 : 1;
  CHECK(km1(hg, parts) == cutNets(hg, parts));
}

TEST_CASE("validatePartition names size errors, parts out of range and moved fixed vertices") {
  Hypergraph hg = unweighted();
  CHECK(validatePartition(hg, kTwoWay, 2).empty());
  CHECK_FALSE(validatePartition(hg, std::vector<PartId>{0, 1}, 2).empty());
  CHECK(validatePartition(hg, kThreeWay, 2).find("vertex 4 in part 2") != std::string::npos);
  hg.setFixedParts({-1, -1, -1, 0, -1, -1, -1});
  CHECK(validatePartition(hg, kTwoWay, 2).find("vertex 3 fixed to part 0") != std::string::npos);
}
