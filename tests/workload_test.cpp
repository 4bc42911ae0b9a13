// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The screen side: equation 6.1 and the adaptive grid, cluster footprints (every pixel whose ray
// crosses a cell), run sums and merged spans, and a recycled load image.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <set>

#include "remap/chunks.h"
#include "remap/clusters.h"
#include "remap/load_sums.h"
#include "remap/metrics.h"
#include "remap/raster.h"
#include "remap/screen_grid.h"
#include "remap/workload.h"
#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/traversal.h"
#include "remap_test_util.h"

using namespace remap;
using namespace remap_test;

TEST_CASE("Equation 6.1 puts the mean of the best and worst screen-cell counts of a square at the target") {
  for (double n : {100.0, 300.0, 750.0}) {
    for (int c : {50, 450, 10000}) {
      const double g = granularity(n * n, c);
      const double best = n * n / (g * g), worst = (n - 2) * (n - 2) / (g * g) + (4 * n - 8) / g + 4;
      CAPTURE(n);
      CAPTURE(c);
      CHECK((best + worst) / 2 == doctest::Approx(c).epsilon(1e-9));
    }
  }
}

TEST_CASE("The adaptive grid aims at the target number of loaded screen cells") {
  for (int target : {100, 450, 10000}) {
    const Frame f = makeFrame(scene(), 4, WorkloadScheme::kInsideOutside, 400, 20);
    const ScreenGrid grid = adaptiveGrid(400, 400, f.workload.pixel_load, target, true);
    const double loaded = loadedCells(grid, f.workload.pixel_load);
    CAPTURE(target);
    CHECK(loaded > 0.7 * target);
    CHECK(loaded < 1.3 * target);
  }
}

TEST_CASE("A cluster's footprint holds every pixel whose ray crosses one of its cells, flat inverted cells too") {
  // The grid of tests/mpi_chunk_read_test.cpp: left-handed (z downwards), so TetMesh flips every
  // solid tet, and with a collapsed layer whose flat tets only the vote of pvr::invertedCells
  // orients. Where such a flat cell lies on the boundary, rays enter the mesh through it; a
  // footprint that judged its faces by their listing left those pixels to ranks lacking the
  // cluster, with no cut face to tell (the pipeline's images then differed from the sequential).
  constexpr int kNi = 6, kNj = 5, kNk = 7;
  std::vector<pvr::Vec3> positions;
  std::vector<double> values;
  for (int k = 0; k < kNk; ++k)
    for (int j = 0; j < kNj; ++j)
      for (int i = 0; i < kNi; ++i) {
        const double depth = k <= 3 ? k : k - 1.0, shift = k == 4 ? 0.3 : 0.0;
        positions.push_back({i + 0.15 * j + shift, 1.1 * j + 0.05 * i * i, -0.8 * depth});
        values.push_back(0.0);
      }
  auto node_of = [](int i, int j, int k) { return static_cast<pvr::NodeId>(i + kNi * (j + kNj * k)); };
  pvr::TetMesh mesh(std::move(positions), pvr::splitStructuredGrid(kNi, kNj, kNk, pvr::HexSplit::kFive, node_of),
                    std::move(values), "s");
  pvr::buildFaceAdjacency(mesh);
  const std::vector<std::uint8_t> inverted = pvr::invertedCells(mesh);
  REQUIRE(!inverted.empty());
  constexpr int kWidth = 64, kHeight = 48;
  std::int64_t crossings = 0;
  for (const Rank k : {2, 3, 4}) {
    ClusterOptions co;
    co.clusters_per_chunk = 8;
    const Clustering clustering = buildClusters(mesh, Chunks(mesh.numCells(), k), co);
    for (const pvr::ViewAngles& view : {pvr::ViewAngles{25, 15, 1}, pvr::ViewAngles{110, -30, 1},
                                       pvr::ViewAngles{200, 40, 1}, pvr::ViewAngles{290, -60, 1}}) {
      CAPTURE(k);
      CAPTURE(view.azimuth);
      const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), kWidth, kHeight, view);
      const Workload workload = computeWorkload(mesh, clustering, camera, WorkloadScheme::kInsideOutside);
      // Each footprint grown by a pixel: the scan conversion may end a pixel short of a ray that
      // grazes the outline (pixel sharing's margin covers that), never more.
      std::vector<std::uint8_t> near(static_cast<size_t>(clustering.numClusters()) * kWidth * kHeight, 0);
      for (ClusterId c = 0; c < clustering.numClusters(); ++c)
        for (const pvr::PixelSpan& s : workload.footprint(c))
          for (int y = std::max(0, s.y - 1); y <= std::min(kHeight - 1, s.y + 1); ++y)
            for (int x = std::max(0, s.x0 - 1); x < std::min(kWidth, s.x1 + 1); ++x)
              near[(static_cast<size_t>(c) * kHeight + y) * kWidth + x] = 1;
      // Every cell every walk of the renderer crosses, zero-length ones included.
      const pvr::ProjectedMesh projected(mesh, camera, inverted);
      pvr::EntryTable entries;
      entries.build(projected, std::vector<std::uint8_t>(static_cast<size_t>(kWidth) * kHeight, 1));
      int outside = 0;
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
          for (const pvr::EntryHit& hit : entries.at(static_cast<std::int64_t>(y) * kWidth + x)) {
            pvr::CellWalker walker(projected, camera.pixelCenter(x, y), hit, mesh.numCells() + 1);
            pvr::Segment segment;
            while (walker.next(segment)) {
              ++crossings;
              const ClusterId c = clustering.cluster_of_cell[segment.cell];
              outside += !near[(static_cast<size_t>(c) * kHeight + y) * kWidth + x];
            }
          }
      CHECK(outside == 0);
    }
  }
  CHECK(crossings > 10000);
}

TEST_CASE("Run sums and per-rank loads agree with plain sums, integer counts exactly") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> value(0.0, 3.0);
  // Every length around the four lanes' tail, and a long run.
  for (size_t n : {size_t{0}, size_t{1}, size_t{2}, size_t{3}, size_t{4}, size_t{5}, size_t{7}, size_t{8}, size_t{9}, size_t{1001}}) {
    std::vector<double> loads(n);
    for (double& l : loads) l = value(rng);
    long double plain = 0.0L;
    for (double l : loads) plain += l;
    CHECK(runSum(loads.data(), n) == doctest::Approx(static_cast<double>(plain)).epsilon(1e-14));
  }
  // Counts near 2^32 per pixel: their exact sum needs more than 32 bits and is exact in a double.
  const std::vector<std::uint32_t> counts(1000, 4'000'000'000u);
  CHECK(runSum(counts.data(), counts.size()) == 4'000'000'000'000.0);

  // A pixel map of runs (and unassigned pixels): each rank's load is the plain sum of its pixels.
  const Rank k = 3;
  std::vector<Rank> pixel_rank;
  std::vector<double> pixel_load;
  std::vector<std::uint32_t> pixel_count;
  std::uniform_int_distribution<int> run_length(1, 40), rank_of(-1, k - 1);
  while (pixel_rank.size() < 5000) {
    const int drawn = rank_of(rng);
    const Rank r = drawn < 0 ? kNoRank : static_cast<Rank>(drawn);
    for (int i = run_length(rng); i > 0; --i) {
      pixel_rank.push_back(r);
      pixel_load.push_back(value(rng));
      pixel_count.push_back(static_cast<std::uint32_t>(rng() % 1000));
    }
  }
  std::vector<long double> expected(k, 0.0L);
  long double expected_lost = 0.0L;
  std::vector<std::uint64_t> expected_counts(k, 0);
  for (size_t i = 0; i < pixel_rank.size(); ++i) {
    if (pixel_rank[i] == kNoRank) {
      expected_lost += pixel_load[i];
    } else {
      expected[pixel_rank[i]] += pixel_load[i];
      expected_counts[pixel_rank[i]] += pixel_count[i];
    }
  }
  double lost = -1.0;
  const std::vector<double> loads = rankLoads(pixel_load, pixel_rank, k, &lost);
  const std::vector<double> count_loads = rankLoads(pixel_count, pixel_rank, k);
  REQUIRE(loads.size() == static_cast<size_t>(k));
  for (Rank r = 0; r < k; ++r) {
    CHECK(loads[r] == doctest::Approx(static_cast<double>(expected[r])).epsilon(1e-13));
    CHECK(count_loads[r] == static_cast<double>(expected_counts[r]));
  }
  CHECK(lost == doctest::Approx(static_cast<double>(expected_lost)).epsilon(1e-13));
  CHECK_THROWS_AS(rankLoads(std::span<const double>(pixel_load).first(10), pixel_rank, k), std::invalid_argument);
}

TEST_CASE("Merged spans are the union of the spans, row by row, in order, neither overlapping nor touching") {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 400; ++trial) {
    // Short spans in a small box (the bit mask), long ones across many 64-pixel words, runs that
    // end on word boundaries, empty and repeated spans, and boxes too sparse for a mask (sorting).
    const int count = trial % 4 == 0 ? 1 + static_cast<int>(rng() % 15) : 16 + static_cast<int>(rng() % 400);
    const int max_length = trial % 3 == 0 ? 300 : 12, x_origin = static_cast<int>(rng() % 50);
    const int rows = 1 + static_cast<int>(rng() % (trial % 5 == 0 ? 400 : 30));
    std::vector<pvr::PixelSpan> spans;
    std::set<std::pair<int, int>> pixels;
    for (int i = 0; i < count; ++i) {
      const int y = static_cast<int>(rng() % rows);
      int x0 = x_origin + static_cast<int>(rng() % 200);
      if (rng() % 4 == 0) x0 = x0 / 64 * 64;  // on a word boundary of some box
      const int x1 = x0 + static_cast<int>(rng() % (max_length + 1)) - (rng() % 10 == 0 ? 3 : 0);
      spans.push_back({y, x0, x1});
      if (rng() % 8 == 0) spans.push_back({y, x0, x1});
      for (int x = x0; x < x1; ++x) pixels.insert({y, x});
    }
    mergeSpans(spans);
    std::set<std::pair<int, int>> merged;
    for (size_t i = 0; i < spans.size(); ++i) {
      REQUIRE(spans[i].x0 < spans[i].x1);
      if (i > 0) {
        // Sorted by row then x, and apart: touching spans would have been joined.
        const bool ordered = spans[i - 1].y < spans[i].y || (spans[i - 1].y == spans[i].y && spans[i - 1].x1 < spans[i].x0);
        CHECK(ordered);
      }
      for (int x = spans[i].x0; x < spans[i].x1; ++x) merged.insert({spans[i].y, x});
    }
    CHECK(merged == pixels);
  }
}

TEST_CASE("A recycled load image is overwritten everywhere: the same work load as a fresh one") {
  const Frame f = makeFrame(scene(), 4, WorkloadScheme::kInsideOutside, 120, 30);
  const Workload& w = f.workload;
  REQUIRE(w.totalPixelLoad() > 0.0);
  const size_t n = w.pixel_load.size();
  // Stale values everywhere (also where this frame has no load), of the right size, larger, smaller.
  for (size_t size : {n, n + 777, n / 3}) {
    std::vector<double> stale(size, std::nan(""));
    for (size_t i = 0; i < size; i += 7) stale[i] = 1e300;
    const Workload again = assembleWorkload(w.width, w.height, w.scheme, w.cluster_load, w.span_offsets, w.spans, {},
                                            std::move(stale));
    REQUIRE(again.pixel_load.size() == n);
    size_t differing = 0;
    for (size_t i = 0; i < n; ++i)
      differing += std::memcmp(&again.pixel_load[i], &w.pixel_load[i], sizeof(double)) != 0;
    CHECK(differing == 0);
  }
}
