// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The simulation end to end: replicas kept send only what a rank lacks, and every model and the
// exact scheme run on the default scene.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <sstream>

#include "remap/metrics.h"
#include "remap/models.h"
#include "remap/simulate.h"
#include "remap/workload.h"
#include "remap_test_util.h"

using namespace remap;
using namespace remap_test;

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

TEST_CASE("Held bytes are each rank's owned clusters and the copies its regions needed; released owners hold less") {
  SimulationOptions o = smallSimulation(4);
  o.keep_regions = true;
  o.models = {Model::kHp1};
  const pvr::TetMesh& mesh = scene();
  const SimulationSetup setup = prepareSimulation(mesh, o);
  const auto kept = simulate(mesh, o, setup);
  o.release_owned = true;
  const auto released = simulate(mesh, o, setup);
  REQUIRE(kept.size() == released.size());
  std::int64_t mesh_bytes = 0;
  for (const Cluster& c : setup.clustering.clusters) mesh_bytes += c.bytes;
  // Frame 0 from the static owners, replicas kept one frame: a rank holds its own clusters and
  // those its frame-0 region covers.
  pvr::ViewAngles view = o.view;
  const Workload w = computeWorkload(mesh, setup.clustering, pvr::Camera::fitted(mesh.bounds(), 120, 120, view),
                                     WorkloadScheme::kInsideOutside);
  const ClusterRanks cover = clusterCoverage(w, kept[0].pixel_rank, o.k);
  std::vector<std::int64_t> expected(static_cast<size_t>(o.k), 0);
  for (ClusterId c = 0; c < setup.clustering.numClusters(); ++c)
    for (Rank p = 0; p < o.k; ++p) {
      const auto covers = cover.of(c);
      if (p == setup.owner[c] || std::find(covers.begin(), covers.end(), p) != covers.end())
        expected[p] += setup.clustering.clusters[c].bytes;
    }
  CHECK(kept[0].mesh_bytes == mesh_bytes);
  CHECK(kept[0].held_bytes == expected);
  std::int64_t sum_kept = 0, sum_released = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    const std::int64_t a = std::accumulate(kept[i].held_bytes.begin(), kept[i].held_bytes.end(), std::int64_t{0});
    const std::int64_t b = std::accumulate(released[i].held_bytes.begin(), released[i].held_bytes.end(), std::int64_t{0});
    CHECK(a >= mesh_bytes);  // every cluster is held somewhere
    CHECK(b >= mesh_bytes);
    sum_kept += a;
    sum_released += b;
  }
  CHECK(sum_released < sum_kept);
}
