// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The remap layer: clusters partition the mesh, disconnected clusters are split, the Hungarian
// matching is optimal, the one-phase km1 equals the migration volume measured from the pixels,
// every cluster reaches every processor whose region it covers, jagged regions are balanced, and
// the simulation runs end to end on the default scene (and on the Combustion chamber when the
// shared datasets are present).
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include "partitioner/metrics.h"
#include "remap/bands.h"
#include "remap/chunks.h"
#include "remap/cluster_data.h"
#include "remap/clusters.h"
#include "remap/distribution.h"
#include "remap/load_sums.h"
#include "remap/matching.h"
#include "remap/metrics.h"
#include "remap/models.h"
#include "remap/raster.h"
#include "remap/remap_hypergraph.h"
#include "remap/screen_grid.h"
#include "remap/simulate.h"
#include "remap/workload.h"
#include "renderer/cell_split.h"
#include "renderer/face_adjacency.h"
#include "renderer/generators.h"
#include "renderer/mesh_io.h"
#include "renderer/traversal.h"

using namespace remap;

namespace {

const pvr::TetMesh& scene() {
  static const pvr::TetMesh mesh = pvr::makeDefaultScene({1.0, 6});
  return mesh;
}

struct Frame {
  Clustering clustering;
  std::vector<Rank> owner;
  Workload workload;
  ScreenGrid grid;
  RemapHypergraph rh;
};

Frame makeFrame(const pvr::TetMesh& mesh, Rank k, WorkloadScheme scheme, int size, int clusters_per_chunk,
                Distribution distribution = Distribution::kSca, pvr::ViewAngles view = {30, 20, 1}) {
  Frame f;
  ClusterOptions co;
  co.clusters_per_chunk = clusters_per_chunk;
  f.clustering = buildClusters(mesh, Chunks(mesh.numCells(), k), co);
  f.owner = distributeClusters(f.clustering, k, distribution);
  const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), size, size, view);
  f.workload = computeWorkload(mesh, f.clustering, camera, scheme);
  f.grid = adaptiveGrid(size, size, f.workload.pixel_load, 450, true);
  f.rh = buildRemapHypergraph(f.workload, f.grid, f.clustering);
  return f;
}

// K = 4 on the default scene at 120 × 120, 150 screen cells, 20 clusters a chunk, turning 30° a
// frame, no truth render: a few frames in a fraction of a second.
SimulationOptions smallSimulation(int frames) {
  SimulationOptions o;
  o.k = 4;
  o.frames = frames;
  o.rotate_deg = 30.0;
  o.width = o.height = 120;
  o.plan.target_cells = 150;
  o.clusters.clusters_per_chunk = 20;
  o.true_load = false;
  return o;
}

pvr::Vec3 centroid(const pvr::TetMesh& mesh, pvr::CellId c) {
  pvr::Vec3 s;
  for (pvr::NodeId v : mesh.cellNodes(c)) s = s + mesh.position(v);
  return 0.25 * s;
}

}  // namespace

TEST_CASE("Chunks are contiguous cell ranges of almost equal size") {
  const Chunks chunks(10, 4);
  CHECK(chunks.count() == 4);
  CHECK(chunks.begin(0) == 0);
  CHECK(chunks.end(3) == 10);
  for (Rank p = 0; p < 4; ++p) {
    CHECK(chunks.size(p) >= 2);
    CHECK(chunks.size(p) <= 3);
    for (pvr::CellId c = chunks.begin(p); c < chunks.end(p); ++c) CHECK(chunks.chunkOf(c) == p);
  }
  CHECK_THROWS_AS(Chunks(10, 0), std::invalid_argument);
}

TEST_CASE("Clusters cover every cell exactly once under all six weighting schemes") {
  const pvr::TetMesh& mesh = scene();
  const Chunks chunks(mesh.numCells(), 3);
  for (VertexWeighting vw : {VertexWeighting::kUnit, VertexWeighting::kCellArea, VertexWeighting::kCellVolume}) {
    for (EdgeWeighting ew : {EdgeWeighting::kUnit, EdgeWeighting::kFaceArea}) {
      CAPTURE(vertexWeightingName(vw));
      CAPTURE(edgeWeightingName(ew));
      ClusterOptions co;
      co.clusters_per_chunk = 20;
      co.vertex = vw;
      co.edge = ew;
      const Clustering cl = buildClusters(mesh, chunks, co);
      CHECK(checkClustering(mesh, chunks, cl) == "");
      CHECK(cl.numClusters() >= 3 * 20);
      CHECK(cl.numClusters() <= 3 * 20 + 3);
      // After elimination at most the one gathered cluster per chunk may be disconnected.
      std::vector<int> disconnected(3, 0);
      for (ClusterId c = 0; c < cl.numClusters(); ++c)
        if (componentCount(mesh, cl, c) > 1) ++disconnected[cl.clusters[c].chunk];
      for (int d : disconnected) CHECK(d <= 1);
    }
  }
}

// The default scene in chunks of about cells_per_chunk cells, 100 clusters asked for per chunk;
// checked to cover every cell once.
Clustering hundredClustersPerChunkOf(int cells_per_chunk) {
  const pvr::TetMesh& mesh = scene();
  const Chunks chunks(mesh.numCells(), static_cast<Rank>(mesh.numCells() / cells_per_chunk));
  ClusterOptions co;
  co.clusters_per_chunk = 100;
  Clustering cl = buildClusters(mesh, chunks, co);
  CHECK(checkClustering(mesh, chunks, cl) == "");
  return cl;
}

TEST_CASE("A chunk with no more cells than the clusters asked for gets a cluster per cell") {
  // K large against the mesh (4096 ranks on the Combustion chamber: 52 cells a chunk, 100
  // clusters asked for): METIS is not asked for as many parts as vertices.
  const pvr::TetMesh& mesh = scene();
  const Clustering cl = hundredClustersPerChunkOf(5);
  CHECK(cl.numClusters() == mesh.numCells());
  for (ClusterId c = 0; c < cl.numClusters(); ++c) CHECK(cl.clusters[c].cells.size() == 1);
}

TEST_CASE("A chunk of about two cells a cluster still gets about the clusters asked for") {
  // METIS asked for 100 parts of 200 cells leaves most empty (40 clusters); grown clusters give
  // each chunk about its 100 (a few more where growing hits a pocket), each one connected.
  const pvr::TetMesh& mesh = scene();
  const Rank k = static_cast<Rank>(mesh.numCells() / 200);
  const Clustering cl = hundredClustersPerChunkOf(200);
  std::vector<int> per_chunk(k, 0);
  for (const Cluster& c : cl.clusters) ++per_chunk[c.chunk];
  for (Rank p = 0; p < k; ++p) {
    CAPTURE(p);
    CHECK(per_chunk[p] >= 90);
    CHECK(per_chunk[p] <= 110);
  }
  CHECK(cl.disconnected_found == 0);
  for (ClusterId c = 0; c < cl.numClusters(); c += 7) CHECK(componentCount(mesh, cl, c) == 1);
}

TEST_CASE("Disconnected clusters are split and their smaller components gathered into one cluster per chunk") {
  pvr::BoxMeshOptions bo;
  bo.nx = 8;
  bo.ny = 2;
  bo.nz = 2;
  const pvr::TetMesh mesh = pvr::makeBoxMesh(bo);
  const Chunks chunks(mesh.numCells(), 1);
  // Label by the parity of the x slab: two clusters of four slabs each, none of them touching.
  std::vector<ClusterId> labels(mesh.numCells());
  for (pvr::CellId c = 0; c < mesh.numCells(); ++c)
    labels[c] = static_cast<int>(std::floor(centroid(mesh, c).x * 8)) % 2;
  const Clustering unsplit = finishClustering(mesh, chunks, labels, false);
  REQUIRE(unsplit.numClusters() == 2);
  CHECK(componentCount(mesh, unsplit, 0) == 4);

  const Clustering cl = finishClustering(mesh, chunks, labels, true);
  CHECK(checkClustering(mesh, chunks, cl) == "");
  CHECK(cl.disconnected_found == 2);
  CHECK(cl.gathered_clusters == 1);
  REQUIRE(cl.numClusters() == 3);
  CHECK(componentCount(mesh, cl, 0) == 1);
  CHECK(componentCount(mesh, cl, 1) == 1);
  // The gathered cluster holds the six smaller slabs (here they touch, so it is even connected).
  CHECK(cl.clusters[2].cells.size() == 6 * cl.clusters[0].cells.size());
  // Bytes follow the documented formula.
  CHECK(cl.clusters[0].bytes == kNodeBytes * cl.clusters[0].nodes + kCellBytes * 20);
}

TEST_CASE("NCA keeps clusters with their chunk and SCA respects the cap and balances face area") {
  const pvr::TetMesh& mesh = scene();
  const Rank k = 5;
  ClusterOptions co;
  co.clusters_per_chunk = 12;
  const Clustering cl = buildClusters(mesh, Chunks(mesh.numCells(), k), co);
  const auto nca = distributeClusters(cl, k, Distribution::kNca);
  for (ClusterId c = 0; c < cl.numClusters(); ++c) CHECK(nca[c] == cl.clusters[c].chunk);
  const auto sca = distributeClusters(cl, k, Distribution::kSca);
  std::vector<int> count(k, 0);
  std::vector<double> area(k, 0.0);
  for (ClusterId c = 0; c < cl.numClusters(); ++c) ++count[sca[c]], area[sca[c]] += cl.clusters[c].face_area_sum;
  const int cap = (cl.numClusters() + k - 1) / k;
  for (Rank p = 0; p < k; ++p) CHECK(count[p] <= cap);
  CHECK(loadImbalance(area) < 0.1);
}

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

TEST_CASE("A simulation that keeps replicas sends each frame only what a rank did not need the frame before") {
  SimulationOptions o = smallSimulation(4);
  o.keep_regions = true;
  o.models = {Model::kHp1, Model::kJagged};
  const pvr::TetMesh& mesh = scene();
  const SimulationSetup setup = prepareSimulation(mesh, o);
  const auto kept = simulate(mesh, o, setup);
  o.keep_replicas = false;
  const auto dropped = simulate(mesh, o, setup);
  REQUIRE(kept.size() == dropped.size());
  std::map<Model, ClusterRanks> last_cover;
  std::int64_t sum_kept = 0, sum_dropped = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    const SimulationRecord& r = kept[i];
    CAPTURE(r.frame);
    CAPTURE(modelName(r.model));
    pvr::ViewAngles view = o.view;
    view.azimuth += r.frame * o.rotate_deg;
    const Workload w = computeWorkload(mesh, setup.clustering, pvr::Camera::fitted(mesh.bounds(), 120, 120, view),
                                       WorkloadScheme::kInsideOutside);
    const ClusterRanks cover = clusterCoverage(w, r.pixel_rank, o.k);
    std::int64_t expected = 0;
    std::array<std::int64_t, 5> by_regions{};
    for (ClusterId c = 0; c < setup.clustering.numClusters(); ++c) {
      const size_t regions = cover.of(c).size();
      if (regions > 0) by_regions[std::min<size_t>(regions, 5) - 1] += setup.clustering.clusters[c].bytes;
      for (Rank p : cover.of(c)) {
        bool held = p == setup.owner[c];
        if (last_cover.count(r.model)) {
          const auto before = last_cover[r.model].of(c);
          held = held || std::find(before.begin(), before.end(), p) != before.end();
        }
        if (!held) expected += setup.clustering.clusters[c].bytes;
      }
    }
    CHECK(r.tvoc_bytes == expected);
    if (r.model == Model::kHp1) CHECK(r.km1 == r.tvoc_bytes);
    // The visible bytes by regions, recounted from the coverage; they add up to the visible bytes.
    CHECK(r.visible_bytes_by_regions == by_regions);
    CHECK(std::accumulate(by_regions.begin(), by_regions.end(), std::int64_t{0}) == r.visible_bytes);
    last_cover[r.model] = cover;
    if (r.frame > 0) {
      sum_kept += r.tvoc_bytes;
      sum_dropped += dropped[i].tvoc_bytes;
    }
  }
  // A 30-degree turn leaves most of each region's clusters where they were.
  CHECK(sum_kept < sum_dropped / 2);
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
    for (const pvr::ViewAngles view : {pvr::ViewAngles{25, 15, 1}, pvr::ViewAngles{110, -30, 1},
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

TEST_CASE("The simulation runs on the default scene with every model and the exact scheme") {
  SimulationOptions o;
  o.k = 4;
  o.frames = 2;
  o.width = o.height = 128;
  o.plan.target_cells = 200;
  o.clusters.clusters_per_chunk = 20;
  o.schemes = {WorkloadScheme::kInsideOutside, WorkloadScheme::kExact};
  const auto records = simulate(scene(), o);
  REQUIRE(records.size() == 2 * 2 * 3);
  std::ostringstream json;
  for (const auto& r : records) {
    printJson(json, r);
    CHECK(r.li_true >= 0.0);
    CHECK(r.screen_cells > 0);
    if (r.model == Model::kHp1) CHECK(r.km1 == r.tvoc_bytes);
    if (r.model == Model::kJagged) CHECK(r.km1 < 0);
  }
  const std::string text = json.str();
  CHECK(text.find("\"model\":\"jagged\"") != std::string::npos);
  CHECK(text.find("\"li_true\":null") == std::string::npos);
  CHECK(std::count(text.begin(), text.end(), '\n') == 12);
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

TEST_CASE("Cluster data holds local nodes and cells, the neighbour cluster of every face, and its byte count") {
  const pvr::TetMesh& mesh = scene();
  const Chunks chunks(mesh.numCells(), 2);
  ClusterOptions co;
  co.clusters_per_chunk = 8;
  const Clustering cl = buildClusters(mesh, chunks, co);
  for (ClusterId c = 0; c < cl.numClusters(); c += 3) {
    const ClusterData d = extractClusterData(mesh, cl, c);
    CHECK(d.bytes() == cl.clusters[c].bytes);
    CHECK(d.cells.mesh.numCells() == static_cast<pvr::CellId>(cl.clusters[c].cells.size()));
    for (pvr::CellId l = 0; l < d.cells.mesh.numCells(); ++l) {
      for (int f = 0; f < 4; ++f) {
        const ClusterId across = d.neighbor_cluster[l][f];
        const bool local_neighbor = d.cells.mesh.neighbor(l, f) != pvr::kNoCell;
        // a face inside the cluster names the cluster; a cut face names another one
        CHECK((local_neighbor ? across == c : across != c));
        if (d.cells.cut_neighbors[l][f] != pvr::kNoCell) CHECK(across == cl.cluster_of_cell[d.cells.cut_neighbors[l][f]]);
      }
    }
  }
  CHECK_THROWS_AS(extractClusterData(mesh, cl, cl.numClusters()), std::invalid_argument);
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
