// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The frame planner and the replica window, the one decision `pvr --simulate` and the MPI pipeline
// share: a plan's migration is its coverage less the holders and costs its TVoC, hp1's km1 is
// that TVoC, adopting cells gives what planning them gives, the window keeps exactly the remaps
// it promises, and a few frames of every model stay bit for bit what they were.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "remap/frame_plan.h"
#include "remap/metrics.h"
#include "remap/replica_window.h"
#include "remap/simulate.h"
#include "renderer/view_path.h"
#include "remap_test_util.h"

using namespace remap;
using namespace remap_test;

namespace {

const std::vector<Model> kEveryModel{Model::kHp1, Model::kHp2, Model::kJagged, Model::kJaggedGrid, Model::kBands};

std::uint64_t hashOf(const std::vector<Rank>& values) {
  std::uint64_t h = 1469598103934665603ull;
  for (Rank v : values) h = (h ^ static_cast<std::uint32_t>(v)) * 1099511628211ull;
  return h;
}

bool contains(std::span<const Rank> ranks, Rank r) { return std::find(ranks.begin(), ranks.end(), r) != ranks.end(); }

}  // namespace

TEST_CASE("A plan sends each cluster to the ranks that cover it and do not hold it, and costs that volume") {
  const Rank k = 4;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 160, 20);
  // Holders beyond the owners: what a frame from another view left behind.
  const Frame other = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 160, 20, Distribution::kSca, {80, 20, 1});
  ReplicaWindow window(f.owner, {true, 1, 0});
  PlanOptions first;
  first.model = Model::kJagged;
  window.advance(planFrame({other.workload, f.clustering, window.holders(), k}, first).coverage);
  for (Model model : kEveryModel) {
    CAPTURE(modelName(model));
    PlanOptions options;
    options.model = model;
    const FrameInputs in{f.workload, f.clustering, window.holders(), k};
    const FramePlan plan = planFrame(in, options);
    REQUIRE(plan.assignment.pixel_rank.size() == static_cast<size_t>(160 * 160));
    std::int64_t volume = 0;
    for (ClusterId c = 0; c < f.clustering.numClusters(); ++c) {
      const auto covers = plan.coverage.of(c), holds = in.holders.of(c), gets = plan.migration.of(c);
      for (Rank r : covers) CHECK(contains(holds, r) != contains(gets, r));
      for (Rank r : gets) CHECK(contains(covers, r));
      volume += f.clustering.clusters[c].bytes * static_cast<std::int64_t>(gets.size());
    }
    CHECK(plan.tvoc_bytes == volume);
    CHECK(plan.li_est <= options.partition.epsilon + 0.05);
    if (model == Model::kHp1) CHECK(plan.assignment.km1 == plan.tvoc_bytes);
    CHECK(plan.hypergraph.numScreenVertices() > 0);
  }
}

TEST_CASE("Adopting another plan's cells gives that plan's pixel map, migration and TVoC") {
  const Rank k = 4;
  const Frame f = makeFrame(scene(), k, WorkloadScheme::kInsideOutside, 160, 20);
  const ClusterRanks holders = holdersFromOwners(f.owner);
  const FrameInputs in{f.workload, f.clustering, holders, k};
  PlanOptions options;
  options.model = Model::kHp2;
  FramePlan mine = planFrame(in, options);
  options.partition.seed = 7;
  const FramePlan theirs = planFrame(in, options);
  adoptCells(mine, in, theirs.assignment.cell_rank, theirs.assignment.km1);
  CHECK(mine.assignment.pixel_rank == theirs.assignment.pixel_rank);
  CHECK(mine.coverage.ranks == theirs.coverage.ranks);
  CHECK(mine.migration.ranks == theirs.migration.ranks);
  CHECK(mine.tvoc_bytes == theirs.tvoc_bytes);
  CHECK(mine.li_est == theirs.li_est);
  CHECK(mine.assignment.km1 == theirs.assignment.km1);
}

TEST_CASE("The replica window counts the last kept remaps as held and keeps the helping ones apart") {
  // Three clusters owned by ranks 0, 1, 2; each remap's coverage gives cluster 0 to a new rank.
  const std::vector<Rank> owners{0, 1, 2};
  auto coverage = [](Rank r) {
    ClusterRanks c;
    c.offsets = {0, 1, 1, 1};
    c.ranks = {r};
    return c;
  };
  ReplicaWindow window(owners, {true, 2, 1});
  CHECK(window.holders().of(0).size() == 1);
  window.advance(coverage(3));  // H_1 = {3}
  window.advance(coverage(4));  // H_1 = {4}, H_2 = {3}
  // After the second remap a rank holds what it and the one before needed (replica_frames = 2).
  CHECK(std::vector<Rank>(window.holders().of(0).begin(), window.holders().of(0).end()) == std::vector<Rank>{0, 3, 4});
  window.advance(coverage(5));  // H_1 = {5}, H_2 = {4}, H_3 = {3} (helping only)
  CHECK(std::vector<Rank>(window.holders().of(0).begin(), window.holders().of(0).end()) == std::vector<Rank>{0, 4, 5});
  CHECK(window.covered(0, 5, 1, 1));
  CHECK(window.covered(0, 3, 3, 3));
  CHECK_FALSE(window.covered(0, 3, 1, 2));
  // The volumes after a remap that needs rank 6: owner, 6, the kept H_1 and the helping H_2.
  const ClusterRanks volumes = window.volumesAfter(coverage(6));
  CHECK(std::vector<Rank>(volumes.of(0).begin(), volumes.of(0).end()) == std::vector<Rank>{0, 4, 5, 6});
  window.advance(coverage(6));  // H_4 = {3} falls out of the window
  CHECK_FALSE(window.covered(0, 3, 1, 10));
  // Replicas dropped: the models see the owners alone, whatever the remaps needed.
  ReplicaWindow dropping(owners, {false, 3, 0});
  dropping.advance(coverage(3));
  CHECK(dropping.keptFrames() == 1);
  CHECK(std::vector<Rank>(dropping.holders().of(0).begin(), dropping.holders().of(0).end()) == std::vector<Rank>{0});
  CHECK_THROWS_AS(dropping.advance(ClusterRanks{}), std::invalid_argument);
}

TEST_CASE("Released owners pass a cluster to the lowest rank whose region needs it; the old owner keeps it only in the window") {
  const std::vector<Rank> owners{0, 0, 1};
  ClusterRanks coverage;  // cluster 0: ranks 1 and 2; cluster 1: its owner and 2; cluster 2: nobody
  coverage.offsets = {0, 2, 4, 4};
  coverage.ranks = {1, 2, 0, 2};
  ReplicaWindow window(owners, {true, 1, 0, true});
  CHECK(window.ownersAfter(coverage) == std::vector<Rank>{1, 0, 1});
  const ClusterRanks volumes = window.volumesAfter(coverage);
  CHECK(std::vector<Rank>(volumes.of(0).begin(), volumes.of(0).end()) == std::vector<Rank>{1, 2});
  window.advance(coverage);
  CHECK(window.owners() == std::vector<Rank>{1, 0, 1});
  CHECK(std::vector<Rank>(window.holders().of(0).begin(), window.holders().of(0).end()) == std::vector<Rank>{1, 2});
  CHECK(std::vector<Rank>(window.holders().of(2).begin(), window.holders().of(2).end()) == std::vector<Rank>{1});
  // With two frames kept, the old owner's copy counts as held while its region needed it then:
  // rank 0 needed cluster 1 in the first remap, not in the second.
  ReplicaWindow kept(owners, {true, 2, 0, true});
  kept.advance(coverage);
  ClusterRanks second;
  second.offsets = {0, 1, 2, 2};
  second.ranks = {2, 2};
  CHECK(kept.ownersAfter(second) == std::vector<Rank>{2, 2, 1});
  kept.advance(second);
  CHECK(std::vector<Rank>(kept.holders().of(1).begin(), kept.holders().of(1).end()) == std::vector<Rank>{0, 2});
  // Without kept replicas nothing is released: the owner is the only holder.
  ReplicaWindow dropping(owners, {false, 1, 0, true});
  CHECK(dropping.ownersAfter(coverage) == owners);
}

// The decision pinned bit for bit (TVoC, km1 and a hash of each pixel map), as the planner gave it
// when it replaced the simulation's and the pipeline's own copies of the decision, whose outputs
// it matched on 18 configurations of pvr --simulate and mpiexec. A change here changes what every
// user gets: make sure it is meant, then pin the new figures.
TEST_CASE("A few frames of every model are what they were") {
  SimulationOptions o = smallSimulation(3);
  o.models = kEveryModel;
  o.keep_regions = true;
  const auto records = simulate(scene(), o);
  REQUIRE(records.size() == 15);
  struct Pin {
    std::int64_t tvoc, km1;
    std::uint64_t regions;
  };
  const Pin pins[15] = {
      {571448, 571448, 9199388125927056019ull},  // frame 0, hp1
      {593728, 263864, 15549929883449796115ull},  // frame 0, hp2
      {571588, -1, 6688815731602501539ull},  // frame 0, jagged
      {600824, -1, 16612723425734862071ull},  // frame 0, jagged-grid
      {722728, -1, 16974131124885063907ull},  // frame 0, bands
      {52360, 52360, 7682931456510912204ull},  // frame 1, hp1
      {45068, 248952, 12048607620164260240ull},  // frame 1, hp2
      {59408, -1, 1461716077415490099ull},  // frame 1, jagged
      {36816, -1, 16612723425734862071ull},  // frame 1, jagged-grid
      {14904, -1, 15369874114189214659ull},  // frame 1, bands
      {66312, 66312, 4912105987206450604ull},  // frame 2, hp1
      {133404, 389416, 7699648177198458845ull},  // frame 2, hp2
      {59124, -1, 2828719563958683635ull},  // frame 2, jagged
      {97600, -1, 16612723425734862071ull},  // frame 2, jagged-grid
      {0, -1, 7143843072047664739ull},  // frame 2, bands
  };
  for (size_t i = 0; i < records.size(); ++i) {
    const SimulationRecord& r = records[i];
    CAPTURE(r.frame);
    CAPTURE(modelName(r.model));
    CHECK(r.tvoc_bytes == pins[i].tvoc);
    CHECK(r.km1 == pins[i].km1);
    CHECK(hashOf(r.pixel_rank) == pins[i].regions);
  }
}

TEST_CASE("Auto never migrates more than jagged and stays within jagged's balance plus the slack, frame by frame") {
  const Rank k = 4;
  ClusterOptions co;
  co.clusters_per_chunk = 20;
  const Clustering clustering = buildClusters(scene(), Chunks(scene().numCells(), k), co);
  const std::vector<Rank> owner = distributeClusters(clustering, k, Distribution::kSca);
  for (const std::string path : {"turntable", "walk:3"}) {
    CAPTURE(path);
    ReplicaWindow window(owner, {true, 1, 0});
    std::vector<Rank> last;
    const auto views = pvr::viewSequence(pvr::parseViewPath(path), {0, 20, 1}, 5, 5.0);
    int taken_not_jagged = 0;
    for (size_t f = 0; f < views.size(); ++f) {
      CAPTURE(f);
      const pvr::Camera camera = pvr::Camera::fitted(scene().bounds(), 140, 140, views[f]);
      const Workload workload = computeWorkload(scene(), clustering, camera, WorkloadScheme::kInsideOutside);
      FrameInputs in{workload, clustering, window.holders(), k};
      in.last_pixel_rank = last;
      PlanOptions options;
      options.model = Model::kAuto;
      options.target_cells = 150;
      // With the default margin a candidate replaces jagged only when it saves that much.
      const FramePlan with_margin = planFrame(in, options);
      if (with_margin.chosen != 0)
        CHECK(with_margin.tvoc_bytes * (1.0 + options.auto_switch_margin) <= with_margin.candidates.front().tvoc_bytes);
      options.auto_switch_margin = 0.0;
      const FramePlan plan = planFrame(in, options);
      REQUIRE(plan.chosen >= 0);
      REQUIRE(plan.candidates.front().name == "jagged");
      CHECK(plan.candidates.size() == (f == 0 ? 2u : 4u));
      // The jagged candidate is jagged, planned alone from the same holders.
      PlanOptions jagged = options;
      jagged.model = Model::kJagged;
      const FramePlan alone = planFrame(in, jagged);
      CHECK(plan.candidates.front().tvoc_bytes == alone.tvoc_bytes);
      CHECK(plan.tvoc_bytes <= alone.tvoc_bytes);
      CHECK(plan.li_est <= alone.li_est + options.auto_li_slack + 1e-12);
      CHECK(plan.li_bound == doctest::Approx(alone.li_est + options.auto_li_slack));
      for (const FramePlan::Candidate& c : plan.candidates)
        if (c.qualifies) CHECK(c.tvoc_bytes >= plan.tvoc_bytes);
      taken_not_jagged += plan.chosen != 0;
      // Planned twice, the same plan.
      const FramePlan again = planFrame(in, options);
      CHECK(again.assignment.pixel_rank == plan.assignment.pixel_rank);
      window.advance(plan.coverage);
      last = plan.assignment.pixel_rank;
    }
    CHECK(taken_not_jagged > 0);  // the other candidates win somewhere on these small steps
  }
}
