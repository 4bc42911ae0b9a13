// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The remapping models: the Hungarian matching is optimal, the one-phase km1 equals the migration
// volume measured from the pixels (with replicas kept too), every cluster reaches every processor
// whose region it covers, jagged, jagged-grid and bands keep their rules, warm starts never lose to
// the two-phase solution, and a fit to unequal speeds gives each rank its share.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "partitioner/metrics.h"
#include "remap/bands.h"
#include "remap/distribution.h"
#include "remap/matching.h"
#include "remap/metrics.h"
#include "remap/models.h"
#include "remap/remap_hypergraph.h"
#include "remap/screen_grid.h"
#include "remap/simulate.h"
#include "remap/workload.h"
#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/mesh_io.h"
#include "remap_test_util.h"

using namespace remap;
using namespace remap_test;

TEST_CASE("The Hungarian matching agrees with brute force on small random matrices") {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 6;
    std::vector<std::vector<std::int64_t>> w(n, std::vector<std::int64_t>(n));
    for (auto& row : w)
      for (auto& x : row) x = static_cast<std::int64_t>(rng() % (trial % 2 ? 5 : 1000));
    std::vector<Rank> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::int64_t best = -1;
    do best = std::max(best, matchingWeight(w, perm));
    while (std::next_permutation(perm.begin(), perm.end()));
    const std::vector<Rank> m = maxWeightMatching(w);
    std::vector<Rank> sorted = m;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < n; ++i) CHECK(sorted[i] == i);
    CHECK(matchingWeight(w, m) == best);
  }
}

TEST_CASE("The one-phase km1 equals the total volume of communication measured from the pixels") {
  for (WorkloadScheme scheme : {WorkloadScheme::kInsideOutside, WorkloadScheme::kClusterBox, WorkloadScheme::kCellBox}) {
    for (Rank k : {4, 7}) {
      CAPTURE(workloadSchemeName(scheme));
      CAPTURE(k);
      const Frame f = makeFrame(scene(), k, scheme, 200, 20);
      const ScreenAssignment a = runHp1(f.rh, holdersFromOwners(f.owner), k, {});
      const auto plan = migrationPlan(clusterCoverage(f.workload, a.pixel_rank, k), holdersFromOwners(f.owner));
      CHECK(a.km1 == totalVolumeOfCommunication(plan, f.clustering));
      // and the partitioner's figure is the from-scratch km1 of the one-phase hypergraph
      const hgp::Hypergraph hg = toOnePhaseHypergraph(f.rh, holdersFromOwners(f.owner), k);
      std::vector<hgp::PartId> parts(hg.numVertices());
      for (hgp::VertexId v = 0; v < f.rh.numScreenVertices(); ++v) parts[v] = a.cell_rank[f.rh.vertex_cell[v]];
      for (Rank p = 0; p < k; ++p) parts[f.rh.numScreenVertices() + p] = p;
      CHECK(hgp::km1(hg, parts) == a.km1);
      CHECK(loadImbalance(rankLoads(f.workload.pixel_load, a.pixel_rank, k)) < 0.15);
    }
  }
}

TEST_CASE("With the last frame's replicas kept, the one-phase km1 less the holders' constant is the migration volume") {
  const Rank k = 5;
  const Frame last = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 200, 20, Distribution::kSca, {30, 20, 1});
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 200, 20, Distribution::kSca, {60, 20, 1});
  REQUIRE(f.owner == last.owner);
  const ClusterRanks owners = holdersFromOwners(f.owner);
  const ScreenAssignment before = runHp2(last.rh, owners, k, {});
  const ClusterRanks last_cover = clusterCoverage(last.workload, before.pixel_rank, k);
  const ClusterRanks holders = nextHolders(f.owner, last_cover);
  // holders = owner ∪ what the last frame covered, sorted and distinct
  int several = 0;
  for (ClusterId c = 0; c < f.clustering.numClusters(); ++c) {
    const auto h = holders.of(c);
    std::set<Rank> want(last_cover.of(c).begin(), last_cover.of(c).end());
    want.insert(f.owner[c]);
    CHECK(std::vector<Rank>(h.begin(), h.end()) == std::vector<Rank>(want.begin(), want.end()));
    several += h.size() > 1;
  }
  REQUIRE(several > 0);
  const ScreenAssignment two = runHp2(f.rh, holders, k, {});
  const ScreenAssignment jag = runJagged(f.workload, f.clustering, holders, k);
  const ScreenAssignment one = runHp1Warm(f.rh, f.workload, holders, k, {}, two, jag);
  for (const ScreenAssignment* a : {&one, &two, &jag}) {
    CAPTURE(modelName(a->model));
    const ClusterRanks cover = clusterCoverage(f.workload, a->pixel_rank, k);
    const ClusterRanks plan = migrationPlan(cover, holders);
    const ClusterRanks plan_static = migrationPlan(cover, owners);
    std::int64_t by_hand = 0;
    for (ClusterId c = 0; c < f.clustering.numClusters(); ++c) {
      for (Rank r : cover.of(c)) {
        const auto h = holders.of(c);
        const bool holds = std::find(h.begin(), h.end(), r) != h.end();
        by_hand += holds ? 0 : f.clustering.clusters[c].bytes;
        CHECK(holds != (std::find(plan.of(c).begin(), plan.of(c).end(), r) != plan.of(c).end()));
      }
    }
    CHECK(totalVolumeOfCommunication(plan, f.clustering) == by_hand);
    CHECK(by_hand <= totalVolumeOfCommunication(plan_static, f.clustering));
    if (a->model == Model::kHp1) {
      CHECK(a->km1 == by_hand);
      const hgp::Hypergraph hg = toOnePhaseHypergraph(f.rh, holders, k);
      std::vector<hgp::PartId> parts(hg.numVertices());
      for (hgp::VertexId v = 0; v < f.rh.numScreenVertices(); ++v) parts[v] = a->cell_rank[f.rh.vertex_cell[v]];
      for (Rank p = 0; p < k; ++p) parts[f.rh.numScreenVertices() + p] = p;
      CHECK(hgp::km1(hg, parts) - holderOffset(f.rh, holders) == by_hand);
      CHECK(holderOffset(f.rh, holders) > 0);
    }
  }
}

TEST_CASE("On a grid aligned with jagged's cuts, jagged's regions are unions of screen cells and hp1 migrates no more") {
  for (Rank k : {4, 6, 9}) {
    CAPTURE(k);
    SimulationOptions o;
    o.k = k;
    o.frames = 3;
    o.width = o.height = 160;
    o.plan.target_cells = 120;
    o.clusters.clusters_per_chunk = 20;
    o.true_load = false;
    o.models = {Model::kHp1, Model::kJagged};
    // The same holders for both models every frame (with replicas kept each model has its own
    // history, and the guarantee holds for the first frame only).
    o.keep_replicas = false;
    const auto records = simulate(scene(), o);
    for (size_t i = 0; i + 1 < records.size(); i += 2) {
      CAPTURE(records[i].frame);
      REQUIRE(records[i].model == Model::kHp1);
      REQUIRE(records[i + 1].model == Model::kJagged);
      CHECK(records[i].tvoc_bytes <= records[i + 1].tvoc_bytes);
      CHECK(records[i].km1 == records[i].tvoc_bytes);
      CHECK(records[i].li_est <= ModelOptions{}.epsilon + 0.01);
    }
  }
  // the lines are in the grid: no screen cell straddles a jagged cut
  const Frame f = makeFrame(scene(), 6, WorkloadScheme::kInsideOutside, 160, 20);
  const ScreenGrid grid = remapGrid(f.workload, 6, 120, true, true);
  const ScreenAssignment jag = runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), 6);
  int straddling = 0;
  for (ScreenCellId cell = 0; cell < grid.numCells(); ++cell) {
    const int r = cell / grid.cols, c = cell % grid.cols;
    std::set<Rank> ranks;
    for (int y = grid.row_start[r]; y < grid.row_start[r + 1]; ++y)
      for (int x = grid.col_start[c]; x < grid.col_start[c + 1]; ++x) ranks.insert(jag.pixel_rank[y * 160 + x]);
    straddling += ranks.size() > 1;
  }
  CHECK(straddling == 0);
  CHECK(std::abs(loadedCells(grid, f.workload.pixel_load) - 120) < 40);
}

TEST_CASE("Every cluster covering a screen cell is sent to that cell's processor") {
  const Rank k = 6;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 200, 20);
  for (Model model : {Model::kHp1, Model::kHp2, Model::kJagged}) {
    CAPTURE(modelName(model));
    const ScreenAssignment a = model == Model::kHp1   ? runHp1(f.rh, holdersFromOwners(f.owner), k, {})
                               : model == Model::kHp2 ? runHp2(f.rh, holdersFromOwners(f.owner), k, {})
                                                      : runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), k);
    const auto plan = migrationPlan(clusterCoverage(f.workload, a.pixel_rank, k), holdersFromOwners(f.owner));
    int missing = 0;
    for (ClusterId c = 0; c < f.clustering.numClusters(); ++c) {
      const auto to = plan.of(c);
      auto holds = [&](Rank r) { return r == f.owner[c] || std::find(to.begin(), to.end(), r) != to.end(); };
      for (const pvr::PixelSpan& s : f.workload.footprint(c)) {
        for (int x = s.x0; x < s.x1; ++x) {
          const Rank r = a.pixel_rank[static_cast<size_t>(s.y) * 200 + x];
          if (r != kNoRank && !holds(r)) ++missing;
          // a footprint pixel with load must belong to somebody
          if (f.workload.pixel_load[static_cast<size_t>(s.y) * 200 + x] > 0.0 && r == kNoRank) ++missing;
        }
      }
    }
    CHECK(missing == 0);
    if (model != Model::kJagged) {
      // and at screen-cell level, through the hypergraph's pins
      for (hgp::NetId n = 0; n < f.rh.numNets(); ++n) {
        const ClusterId c = f.rh.net_cluster[n];
        const auto to = plan.of(c);
        for (hgp::VertexId v : f.rh.netPins(n)) {
          const Rank r = a.cell_rank[f.rh.vertex_cell[v]];
          CHECK((r == f.owner[c] || std::find(to.begin(), to.end(), r) != to.end()));
        }
      }
    }
  }
}

TEST_CASE("Jagged partitioning gives K regions with balanced load") {
  for (Rank k : {4, 12}) {
    CAPTURE(k);
    const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 256, 10);
    const ScreenAssignment a = runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), k);
    std::set<Rank> ranks(a.pixel_rank.begin(), a.pixel_rank.end());
    CHECK(ranks.size() == static_cast<size_t>(k));
    CHECK(*ranks.begin() == 0);
    const auto loads = rankLoads(f.workload.pixel_load, a.pixel_rank, k);
    for (double l : loads) CHECK(l > 0.0);
    CHECK(loadImbalance(loads) < 0.25);
  }
  CHECK(jaggedStripes(12) == 3);
  CHECK(jaggedStripes(7) == 1);
  const std::vector<double> load{1, 1, 1, 1, 4};
  CHECK(cutByLoad(load, 2) == std::vector<int>{0, 4, 5});
}

TEST_CASE("Jagged with K stripes cuts the screen into K horizontal bands of balanced load") {
  const Rank k = 6;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 240, 10);
  const JaggedCuts bands = jaggedCuts(f.workload, k, 1, k);
  REQUIRE(bands.rows.size() == static_cast<size_t>(k) + 1);
  for (const std::vector<int>& cols : bands.cols) CHECK(cols == std::vector<int>{0, f.workload.width});
  const ScreenAssignment a = runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), k, 1, nullptr, nullptr, k);
  // Every pixel row belongs to one rank, and the K bands are K different ranks.
  std::set<Rank> ranks;
  for (int y = 0; y < f.workload.height; ++y) {
    const Rank* row = a.pixel_rank.data() + static_cast<size_t>(y) * f.workload.width;
    CHECK(std::all_of(row, row + f.workload.width, [&](Rank r) { return r == row[0]; }));
    ranks.insert(row[0]);
  }
  CHECK(ranks.size() == static_cast<size_t>(k));
  CHECK(loadImbalance(rankLoads(f.workload.pixel_load, a.pixel_rank, k)) < 0.25);
  // Given as cuts, the same bands; the aligned grid has their rows among its lines.
  CHECK(runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), k, 1, nullptr, &bands).pixel_rank == a.pixel_rank);
  JaggedCuts grid_cuts;
  const ScreenGrid grid = remapGrid(f.workload, k, 120, true, true, &grid_cuts, k);
  CHECK(grid_cuts.rows == bands.rows);
  for (int y : bands.rows)
    if (y > 0 && y < grid.height) CHECK(grid.row_of_y[y] != grid.row_of_y[y - 1]);
  CHECK_THROWS_AS(jaggedCuts(f.workload, k, 1, 4), std::invalid_argument);  // 4 does not divide 6
  CHECK_THROWS_AS(jaggedCuts(f.workload, k, 1, -1), std::invalid_argument);
}

TEST_CASE("Bands: K horizontal bands within the bound, cut where they migrate least, nothing when the view stays") {
  const Rank k = 3;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 48, 10);
  const ClusterRanks owners = holdersFromOwners(f.owner);
  const double eps = 0.1;
  JaggedCuts cuts;
  const ScreenAssignment a = runBands(f.workload, f.clustering, owners, k, eps, &cuts);
  CHECK(a.model == Model::kBands);
  const int w = f.workload.width, h = f.workload.height;
  std::vector<Rank> order;
  for (int y = 0; y < h; ++y) {
    const Rank* row = a.pixel_rank.data() + static_cast<size_t>(y) * w;
    CHECK(std::all_of(row, row + w, [&](Rank r) { return r == row[0]; }));
    if (order.empty() || order.back() != row[0]) order.push_back(row[0]);
  }
  CHECK(std::set<Rank>(order.begin(), order.end()).size() == order.size());  // each rank one band
  REQUIRE(cuts.rows.size() == static_cast<size_t>(k) + 1);
  const auto loads = rankLoads(f.workload.pixel_load, a.pixel_rank, k);
  const double total = f.workload.totalPixelLoad();
  for (double l : loads) CHECK(l <= (1.0 + eps) * total / k * (1.0 + 1e-12));
  auto tvoc = [&](std::span<const Rank> pixels, const ClusterRanks& holders) {
    return totalVolumeOfCommunication(migrationPlan(clusterCoverage(f.workload, pixels, k), holders), f.clustering);
  };
  // Brute force over every pair of cuts with the same order of ranks: none within the bound moves less.
  std::vector<Rank> rank_of_band(k);
  for (Rank b = 0; b < k; ++b) rank_of_band[b] = a.pixel_rank[static_cast<size_t>(std::min(cuts.rows[b], h - 1)) * w];
  std::vector<double> row_load(h, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) row_load[y] += f.workload.pixel_load[static_cast<size_t>(y) * w + x];
  std::int64_t best = std::numeric_limits<std::int64_t>::max();
  std::vector<Rank> pixels(a.pixel_rank.size());
  for (int y1 = 0; y1 <= h; ++y1)
    for (int y2 = y1; y2 <= h; ++y2) {
      const int c[4] = {0, y1, y2, h};
      bool fits = true;
      for (Rank b = 0; b < k && fits; ++b) {
        double l = 0.0;
        for (int y = c[b]; y < c[b + 1]; ++y) l += row_load[y];
        fits = l <= (1.0 + eps) * total / k;
      }
      if (!fits) continue;
      for (Rank b = 0; b < k; ++b)
        std::fill(pixels.begin() + static_cast<std::ptrdiff_t>(c[b]) * w, pixels.begin() + static_cast<std::ptrdiff_t>(c[b + 1]) * w,
                  rank_of_band[b]);
      best = std::min(best, tvoc(pixels, owners));
    }
  CHECK(tvoc(a.pixel_rank, owners) == best);
  // (On this instance the load-splitting cuts of jagged's K stripes are not the cheapest.)
  CHECK(best < tvoc(runJagged(f.workload, f.clustering, owners, k, 1, nullptr, nullptr, k).pixel_rank, owners));
  // The same view again with what the bands sent kept: nothing to move.
  const ClusterRanks held = nextHolders(f.owner, clusterCoverage(f.workload, a.pixel_rank, k));
  CHECK(tvoc(runBands(f.workload, f.clustering, held, k, eps).pixel_rank, held) == 0);
  CHECK(parseModel("bands") == Model::kBands);
  CHECK(std::string(modelName(Model::kBands)) == "bands");
}

TEST_CASE("On the Combustion chamber one-phase km1 equals TVoC and the load is balanced") {
  const std::filesystem::path dir = std::filesystem::path(PVR_SHARED_DIR) / "datasets" / "plot3d";
  if (!std::filesystem::exists(dir / "combxyz.bin")) {
    MESSAGE("no Combustion chamber in " << dir.string() << ": skipped");
    return;
  }
  const pvr::TetMesh mesh = pvr::readMesh({dir / "combxyz.bin", dir / "combq.bin", ""});
  SimulationOptions o;
  o.k = 8;
  o.width = o.height = 400;
  o.models = {Model::kHp1, Model::kJagged};
  const auto records = simulate(mesh, o);
  REQUIRE(records.size() == 2);
  for (const auto& r : records) {
    CAPTURE(modelName(r.model));
    CHECK(r.li_est < 0.1);
    CHECK(r.li_true >= 0.0);
    CHECK(r.li_true < 0.3);
    if (r.model == Model::kHp1) CHECK(r.km1 == r.tvoc_bytes);
  }
}

TEST_CASE("Warm-started one-phase TVoC is at most the two-phase TVoC at equal epsilon") {
  for (Rank k : {4, 8}) {
    CAPTURE(k);
    const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 200, 20);
    const ScreenAssignment two = runHp2(f.rh, holdersFromOwners(f.owner), k, {});
    const ScreenAssignment jag = runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), k);
    const std::vector<std::vector<Rank>> starts{two.cell_rank,
                                                snapToGrid(f.grid, jag.pixel_rank, f.workload.pixel_load, k)};
    const ScreenAssignment one = runHp1(f.rh, holdersFromOwners(f.owner), k, {}, starts);
    auto tvoc = [&](const ScreenAssignment& a) {
      return totalVolumeOfCommunication(migrationPlan(clusterCoverage(f.workload, a.pixel_rank, k), holdersFromOwners(f.owner)),
                                        f.clustering);
    };
    CHECK(one.km1 == tvoc(one));
    CHECK(tvoc(one) <= tvoc(two));
    // both within the same balance bound on the hypergraph's integer loads
    const hgp::Hypergraph hg = toOnePhaseHypergraph(f.rh, holdersFromOwners(f.owner), k);
    std::vector<hgp::PartId> parts(hg.numVertices());
    for (hgp::VertexId v = 0; v < f.rh.numScreenVertices(); ++v) parts[v] = one.cell_rank[f.rh.vertex_cell[v]];
    for (Rank p = 0; p < k; ++p) parts[f.rh.numScreenVertices() + p] = p;
    CHECK(hgp::isFeasible(hg, parts, k, ModelOptions{}.epsilon));
  }
}

TEST_CASE("Jagged as screen cells equals its pixel map snapped to the grid") {
  // On the uniform grid jagged's rectangles cut through cells; on the aligned one they do not.
  for (Rank k : {2, 3, 6, 8}) {
    for (int clusters : {20, 60}) {
      CAPTURE(k);
      CAPTURE(clusters);
      const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 200, clusters);
      const ClusterRanks holders = holdersFromOwners(f.owner);
      const ScreenAssignment pixels = runJagged(f.workload, f.clustering, holders, k);
      for (const ScreenGrid& grid : {f.grid, remapGrid(f.workload, k, 450, true, true)}) {
        const ScreenAssignment as_cells = runJagged(f.workload, f.clustering, holders, k, 1, &grid);
        CHECK(as_cells.pixel_rank.empty());
        CHECK(as_cells.cell_rank == snapToGrid(grid, pixels.pixel_rank, f.workload.pixel_load, k));
      }
    }
  }
}

TEST_CASE("Jagged-grid cuts only on screen-grid lines") {
  const Rank k = 6;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 200, 10);
  const ScreenAssignment a = runJagged(f.workload, f.clustering, holdersFromOwners(f.owner), k, f.grid.g);
  CHECK(a.model == Model::kJaggedGrid);
  for (int y = 0; y < 200; ++y)
    for (int x = 1; x < 200; ++x)
      if (a.pixel_rank[y * 200 + x] != a.pixel_rank[y * 200 + x - 1]) CHECK(x % f.grid.g == 0);
}

TEST_CASE("Fitting an assignment to unequal speeds gives each rank its share and keeps km1 the volume") {
  const Rank k = 3;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 240, 20);
  const ScreenAssignment a = runHp1(f.rh, holdersFromOwners(f.owner), k, {});
  const std::vector<double> speeds = {1.0, 3.0, 2.0};
  ModelOptions options;
  const ScreenAssignment fit = fitToSpeeds(f.rh, holdersFromOwners(f.owner), k, a, speeds, options);
  // Loads by screen-cell weight, as the partitioner sees them.
  std::vector<double> load(k, 0.0);
  double total = 0.0;
  for (hgp::VertexId v = 0; v < f.rh.numScreenVertices(); ++v) {
    load[fit.cell_rank[f.rh.vertex_cell[v]]] += static_cast<double>(f.rh.vertex_weights[v]);
    total += static_cast<double>(f.rh.vertex_weights[v]);
  }
  for (Rank p = 0; p < k; ++p) {
    CAPTURE(p);
    CHECK(load[p] <= (1.0 + options.epsilon) * total * speeds[p] / 6.0 + 1.0);
    CHECK(load[p] >= 0.8 * total * speeds[p] / 6.0);  // and not starved either
  }
  const auto plan = migrationPlan(clusterCoverage(f.workload, fit.pixel_rank, k), holdersFromOwners(f.owner));
  CHECK(fit.km1 == totalVolumeOfCommunication(plan, f.clustering));
  CHECK_THROWS_AS(fitToSpeeds(f.rh, holdersFromOwners(f.owner), k, a, std::vector<double>{1.0, 0.0, 1.0}, options), std::invalid_argument);
}
