// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The immutable hypergraph, its builder and the deterministic generators: the two CSR views
// agree, the builder's counts are right, 64-bit totals, huge nets, rejected arguments, and
// generator output that is the same on every platform.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "partitioner/generators.h"
#include "partitioner/hypergraph.h"
#include "partitioner/hypergraph_builder.h"

using namespace hgp;

namespace {

// Every (net, pin) incidence appears exactly once in each view.
void checkViewsAgree(const Hypergraph& hg) {
  std::int64_t degree_sum = 0;
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    degree_sum += hg.degree(v);
    for (NetId n : hg.nets(v)) {
      const auto pins = hg.pins(n);
      REQUIRE(std::count(pins.begin(), pins.end(), v) == 1);
    }
  }
  CHECK(degree_sum == hg.numPins());
  for (NetId n = 0; n < hg.numNets(); ++n)
    for (VertexId v : hg.pins(n)) {
      const auto nets = hg.nets(v);
      REQUIRE(std::count(nets.begin(), nets.end(), n) == 1);
    }
}

// FNV-1a over everything that defines a hypergraph, to pin generator output down.
std::uint64_t fingerprint(const Hypergraph& hg) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&](std::int64_t x) {
    for (int i = 0; i < 8; ++i) {
      h ^= static_cast<std::uint64_t>(x >> (8 * i)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  mix(hg.numVertices());
  for (std::int64_t o : hg.netOffsets()) mix(o);
  for (VertexId p : hg.pinArray()) mix(p);
  for (Weight w : hg.vertexWeights()) mix(w);
  for (Weight c : hg.netCosts()) mix(c);
  for (VertexId v = 0; v < hg.numVertices(); ++v) mix(hg.fixedPart(v));
  return h;
}

}  // namespace

TEST_CASE("The vertex-to-net view is the transpose of the net-to-pin view") {
  const Hypergraph hg(7, {0, 2, 6, 9, 12}, {0, 2, 0, 1, 3, 4, 3, 4, 6, 2, 5, 6});
  checkViewsAgree(hg);
  CHECK(hg.numNets() == 4);
  CHECK(hg.degree(0) == 2);
  CHECK(hg.degree(5) == 1);
  CHECK(std::vector<NetId>(hg.nets(4).begin(), hg.nets(4).end()) == std::vector<NetId>{1, 2});
  CHECK(hg.totalVertexWeight() == 7);
  CHECK(hg.totalNetCost() == 4);
  checkViewsAgree(randomHypergraph(500, 800, 12, 7, 5, 5));
}

TEST_CASE("The builder removes duplicate pins, drops single-pin nets and counts both") {
  HypergraphBuilder builder(5);
  const std::vector<VertexId> a = {0, 1, 1, 2, 0}, b = {3}, c = {4, 4, 4}, d = {3, 4};
  CHECK(builder.addNet(a, 2) == 0);
  CHECK(builder.addNet(b) == kInvalidNet);
  CHECK(builder.addNet(c) == kInvalidNet);
  CHECK(builder.addNet(d, 5) == 1);
  CHECK(builder.stats().nets_read == 4);
  CHECK(builder.stats().duplicate_pins == 4);
  CHECK(builder.stats().single_pin_nets == 2);
  const Hypergraph hg = std::move(builder).build();
  CHECK(hg.numNets() == 2);
  CHECK(hg.numPins() == 5);
  CHECK(hg.netCost(0) == 2);
  CHECK(hg.netCost(1) == 5);
  checkViewsAgree(hg);
}

TEST_CASE("Vertex weights and net costs summing over 2^31 are totalled in 64 bits") {
  const Weight big = std::numeric_limits<std::int32_t>::max();
  const Hypergraph hg(4, {0, 2, 4}, {0, 1, 2, 3}, {big, big, big, big}, {big, big});
  CHECK(hg.totalVertexWeight() == 4 * big);
  CHECK(hg.totalNetCost() == 2 * big);
  CHECK_THROWS_AS(Hypergraph(2, {0, 2}, {0, 1}, {kMaxWeight, 1}), std::invalid_argument);
}

TEST_CASE("A net with 10^4 pins is stored whole") {
  const VertexId n = 10000;
  HypergraphBuilder builder(n);
  std::vector<VertexId> pins(n);
  std::iota(pins.begin(), pins.end(), 0);
  std::reverse(pins.begin(), pins.end());
  builder.addNet(pins);
  builder.addNet(std::vector<VertexId>{0, n - 1});
  const Hypergraph hg = std::move(builder).build();
  CHECK(hg.netSize(0) == n);
  CHECK(hg.pins(0).front() == n - 1);
  CHECK(hg.degree(0) == 2);
  CHECK(hg.degree(5000) == 1);
  checkViewsAgree(hg);
}

TEST_CASE("Inconsistent constructor and builder arguments throw") {
  CHECK_THROWS_AS(Hypergraph(-1, {0}, {}), std::invalid_argument);
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1, 2}), std::invalid_argument);   // offsets do not span
  CHECK_THROWS_AS(Hypergraph(3, {1, 3}, {0, 1, 2}), std::invalid_argument);   // offsets do not start at 0
  CHECK_THROWS_AS(Hypergraph(3, {0, 2, 1, 3}, {0, 1, 2}), std::invalid_argument);  // decreasing
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 3}), std::invalid_argument);      // pin out of range
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {-1, 0}), std::invalid_argument);
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1}, {1, 1}), std::invalid_argument);     // too few weights
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1}, {1, -1, 1}), std::invalid_argument);  // negative weight
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1}, {}, {1, 1}), std::invalid_argument);  // too many costs
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1}, {}, {-2}), std::invalid_argument);    // negative cost
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1}, {}, {}, {0, 1}), std::invalid_argument);  // fixed size
  CHECK_THROWS_AS(Hypergraph(3, {0, 2}, {0, 1}, {}, {}, {0, -2, -1}), std::invalid_argument);

  Hypergraph hg(3, {0, 2}, {0, 1});
  CHECK_THROWS_AS(hg.setFixedParts({0, 1}), std::invalid_argument);

  HypergraphBuilder builder(3);
  CHECK_THROWS_AS(builder.addNet(std::vector<VertexId>{}), std::invalid_argument);
  CHECK_THROWS_AS(builder.addNet(std::vector<VertexId>{0, 3}), std::out_of_range);
  CHECK_THROWS_AS(builder.addNet(std::vector<VertexId>{0, 1}, -1), std::invalid_argument);
  CHECK_THROWS(HypergraphBuilder(-1));  // see the report: it throws std::length_error, not invalid_argument
}

TEST_CASE("Fixed parts count only the vertices that are not free") {
  Hypergraph hg(4, {0, 2}, {0, 1});
  CHECK_FALSE(hg.hasFixedVertices());
  hg.setFixedParts({-1, 2, -1, 0});
  CHECK(hg.numFixedVertices() == 2);
  CHECK(hg.fixedPart(1) == 2);
  CHECK_FALSE(hg.isFixed(2));
  hg.setFixedParts({-1, -1, -1, -1});
  CHECK_FALSE(hg.hasFixedVertices());
  CHECK(hg.fixedPart(1) == kInvalidPart);
}

TEST_CASE("The random generator honours its bounds and is deterministic per seed") {
  const Hypergraph hg = randomHypergraph(300, 400, 9, 11, 7, 13);
  CHECK(hg.numVertices() == 300);
  CHECK(hg.numNets() == 400);
  for (NetId n = 0; n < hg.numNets(); ++n) {
    CHECK(hg.netSize(n) >= 2);
    CHECK(hg.netSize(n) <= 9);
    CHECK(hg.netCost(n) >= 1);
    CHECK(hg.netCost(n) <= 13);
  }
  for (VertexId v = 0; v < hg.numVertices(); ++v) {
    CHECK(hg.vertexWeight(v) >= 1);
    CHECK(hg.vertexWeight(v) <= 7);
  }
  checkViewsAgree(hg);
  CHECK(fingerprint(randomHypergraph(300, 400, 9, 11, 7, 13)) == fingerprint(hg));
  CHECK(fingerprint(randomHypergraph(300, 400, 9, 12, 7, 13)) != fingerprint(hg));
  // Nets as large as the vertex set still get distinct pins.
  const Hypergraph dense = randomHypergraph(5, 50, 100, 3);
  for (NetId n = 0; n < dense.numNets(); ++n) CHECK(dense.netSize(n) <= 5);
  checkViewsAgree(dense);
  CHECK_THROWS_AS(randomHypergraph(1, 1, 2, 1), std::invalid_argument);
  CHECK_THROWS_AS(randomHypergraph(5, 1, 1, 1), std::invalid_argument);
  CHECK_THROWS_AS(randomHypergraph(5, 1, 2, 1, 0), std::invalid_argument);
  CHECK(randomHypergraph(1, 0, 0, 1).numVertices() == 1);
}

TEST_CASE("Generator output is pinned down bit for bit, so it is the same on every platform") {
  // The values were produced by this implementation; a change here changes every benchmark and
  // demo figure, so it must be deliberate.
  CHECK(fingerprint(randomHypergraph(100, 60, 8, 42, 10, 5)) == 0x3ad0209bcef786bdULL);
  CHECK(fingerprint(remapDemoHypergraph(48, 32, 8, 2026)) == 0x317df20471f24b17ULL);
}

TEST_CASE("The remap demo has zero-weight processors fixed to their parts and one owner per cluster") {
  const int w = 48, h = 32;
  const PartId k = 8;
  const Hypergraph hg = remapDemoHypergraph(w, h, k, 2026);
  const VertexId cells = w * h;
  REQUIRE(hg.numVertices() == cells + k);
  CHECK(hg.numFixedVertices() == k);
  CHECK(hg.numNets() == cells / 8);
  for (VertexId v = 0; v < cells; ++v) {
    CHECK(hg.vertexWeight(v) >= 1);
    CHECK_FALSE(hg.isFixed(v));
  }
  for (PartId p = 0; p < k; ++p) {
    CHECK(hg.vertexWeight(cells + p) == 0);
    CHECK(hg.fixedPart(cells + p) == p);
    CHECK(hg.degree(cells + p) > 0);
  }
  // Each net has exactly one processor pin, and owners come in contiguous blocks of net ids.
  PartId previous_owner = 0;
  for (NetId n = 0; n < hg.numNets(); ++n) {
    CHECK(hg.netSize(n) >= 2);
    CHECK(hg.netCost(n) >= 8);
    CHECK(hg.netCost(n) <= 128);
    int processors = 0;
    PartId owner = kInvalidPart;
    for (VertexId v : hg.pins(n))
      if (v >= cells) {
        ++processors;
        owner = v - cells;
      }
    CHECK(processors == 1);
    CHECK(owner >= previous_owner);
    CHECK(owner <= previous_owner + 1);
    previous_owner = owner;
  }
  CHECK(previous_owner == k - 1);
  checkViewsAgree(hg);
  CHECK(fingerprint(remapDemoHypergraph(w, h, k, 2026)) == fingerprint(hg));
  CHECK(fingerprint(remapDemoHypergraph(w, h, k, 2027)) != fingerprint(hg));
  CHECK(remapDemoHypergraph(1, 1, 3, 1).numNets() == 3);  // at least one cluster per processor
  CHECK_THROWS_AS(remapDemoHypergraph(0, 4, 2, 1), std::invalid_argument);
  CHECK_THROWS_AS(remapDemoHypergraph(4, 4, 0, 1), std::invalid_argument);
}
