// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Pixel sharing (parallel/pixel_sharing.h) under mpiexec with 1 to 4 ranks: the claim counters
// hand out every unit exactly once however the ranks race, and frames whose shared pixels are all
// drawn by helpers, even from volumes the footprints misjudge (margin 0, so pixels go back to
// their owners), and with stale replicas kept 0, 1 or 3 remaps, are the sequential image bit for bit.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <vector>

#include "parallel/pixel_sharing.h"
#include "parallel/remap_pipeline.h"
#include "renderer/generators.h"
#include "renderer/mesh/plot3d_reader.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "mpi_test_util.h"
#include "renderer_test_util.h"

namespace {

using pvr::test::worldRank;
using pvr::test::worldSize;

// Units in list (owner, helper): different for every pair, some empty.
std::int64_t unitsOf(int owner, int helper) { return owner == helper ? 0 : (owner * 7 + helper * 3) % 11; }

// The plan as SharePlanner::plan defines it, pixel by pixel: a pixel is shareable with the ranks
// that hold every cluster whose footprint comes within `margin` pixels (Chebyshev), if it has
// load; its helper is the first such rank after its owner; units fill in row order while below
// unit_load; the exclusive pixels and each unit's are then listed tile by tile (pvr::inTileOrder).
par::SharePlan referencePlan(const remap::Workload& w, const std::vector<remap::Rank>& pixel_rank,
                             const remap::ClusterRanks& holders, int k, int me, int margin, int units_per_rank) {
  const int width = w.width, height = w.height;
  const std::uint64_t all = k >= 64 ? ~0ull : (1ull << k) - 1;
  std::vector<std::uint64_t> able(static_cast<size_t>(width) * height, all);
  for (remap::ClusterId c = 0; c < w.numClusters(); ++c) {
    std::uint64_t mask = 0;
    for (remap::Rank r : holders.of(c)) mask |= 1ull << r;
    for (const pvr::PixelSpan& s : w.footprint(c))
      for (int x = s.x0; x < s.x1; ++x)
        for (int y = std::max(0, s.y - margin); y <= std::min(height - 1, s.y + margin); ++y)
          for (int xx = std::max(0, x - margin); xx <= std::min(width - 1, x + margin); ++xx)
            able[static_cast<size_t>(y) * width + xx] &= mask;
  }
  double total = 0.0;
  for (double v : w.pixel_load) total += v;
  const double unit_load = total / (static_cast<double>(k) * units_per_rank);
  auto append = [](std::vector<pvr::PixelSpan>& spans, int x, int y) {
    if (!spans.empty() && spans.back().y == y && spans.back().x1 == x) {
      ++spans.back().x1;
    } else {
      spans.push_back({y, x, x + 1});
    }
  };
  par::SharePlan plan;
  plan.ranks = k, plan.me = me;
  std::vector<std::vector<std::pair<std::vector<pvr::PixelSpan>, double>>> lists(static_cast<size_t>(k) * k);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t p = static_cast<size_t>(y) * width + x;
      const remap::Rank owner = pixel_rank[p];
      if (owner == remap::kNoRank) continue;
      int helper = -1;
      for (int step = 1; step < k && helper < 0 && w.pixel_load[p] > 0.0; ++step)
        if (able[p] >> ((owner + step) % k) & 1) helper = (owner + step) % k;
      if (helper < 0) {
        if (owner == me) append(plan.exclusive, x, y);
        continue;
      }
      auto& list = lists[static_cast<size_t>(owner) * k + helper];
      if (list.empty() || list.back().second >= unit_load) list.emplace_back();
      append(list.back().first, x, y);
      list.back().second += w.pixel_load[p];
    }
  plan.exclusive = pvr::inTileOrder(plan.exclusive);
  plan.list_first.assign(static_cast<size_t>(k) * k + 1, 0);
  for (size_t l = 0; l < lists.size(); ++l) {
    for (const auto& unit : lists[l]) {
      const std::vector<pvr::PixelSpan> tiled = pvr::inTileOrder(unit.first);
      plan.spans.insert(plan.spans.end(), tiled.begin(), tiled.end());
      plan.unit_first.push_back(static_cast<std::int64_t>(plan.spans.size()));
    }
    plan.list_first[l + 1] = plan.list_first[l] + static_cast<std::int64_t>(lists[l].size());
  }
  return plan;
}

bool sameSpans(const std::vector<pvr::PixelSpan>& a, const std::vector<pvr::PixelSpan>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const pvr::PixelSpan& u, const pvr::PixelSpan& v) { return u.y == v.y && u.x0 == v.x0 && u.x1 == v.x1; });
}

}  // namespace

TEST_CASE("The share plan is the pixel-by-pixel definition, for narrow and wide rank masks and any margin") {
  std::mt19937 rng(17);
  par::SharePlanner planner;  // one planner for every case: its kept buffers must not leak between frames
  for (const int k : {1, 2, 3, 8, 9, 20}) {
    for (const int margin : {0, 1, 2}) {
      for (int trial = 0; trial < 3; ++trial) {
        CAPTURE(k);
        CAPTURE(margin);
        CAPTURE(trial);
        const int width = 37 + trial * 11, height = 29 + trial * 5, clusters = 23;
        // Footprints: a few rows of random runs per cluster; loads spread over them.
        std::vector<double> cluster_load(clusters);
        std::vector<std::int64_t> offsets{0};
        std::vector<pvr::PixelSpan> spans;
        for (int c = 0; c < clusters; ++c) {
          const int y0 = static_cast<int>(rng() % height), rows = 1 + static_cast<int>(rng() % 9);
          for (int y = y0; y < std::min(height, y0 + rows); ++y) {
            const int x0 = static_cast<int>(rng() % width);
            spans.push_back({y, x0, std::min(width, x0 + 1 + static_cast<int>(rng() % 15))});
          }
          offsets.push_back(static_cast<std::int64_t>(spans.size()));
          cluster_load[c] = c % 7 == 0 ? 0.0 : 1.0 + rng() % 50;
        }
        const remap::Workload w = remap::assembleWorkload(width, height, remap::WorkloadScheme::kInsideOutside,
                                                          cluster_load, offsets, spans);
        // Owners in bands of columns and rows, some pixels unassigned.
        std::vector<remap::Rank> pixel_rank(static_cast<size_t>(width) * height);
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x)
            pixel_rank[static_cast<size_t>(y) * width + x] =
                (x * 3 + y) % 17 == 0 ? remap::kNoRank : static_cast<remap::Rank>((x / 5 + y / 7) % k);
        // Holders: the owner and a random few; every fifth cluster by everyone.
        remap::ClusterRanks holders;
        for (int c = 0; c < clusters; ++c) {
          for (int r = 0; r < k; ++r)
            if (c % 5 == 0 || r == c % k || rng() % 3 == 0) holders.ranks.push_back(r);
          holders.offsets.push_back(static_cast<std::int64_t>(holders.ranks.size()));
        }
        for (int me = 0; me < k; me += std::max(1, k / 3)) {
          const par::SharePlan got = planner.plan(w, pixel_rank, holders, k, me, margin, 4);
          const par::SharePlan want = referencePlan(w, pixel_rank, holders, k, me, margin, 4);
          CHECK(sameSpans(got.exclusive, want.exclusive));
          CHECK(got.list_first == want.list_first);
          CHECK(got.unit_first == want.unit_first);
          CHECK(sameSpans(got.spans, want.spans));
          CHECK(got.sharedPixels() == want.sharedPixels());
        }
      }
    }
  }
}

TEST_CASE("Share counters hand out every unit of every list exactly once, from both ends, frame after frame") {
  const int k = worldSize(), me = worldRank();
  par::ShareCounters counters(MPI_COMM_WORLD);
  for (int round = 0; round < 3; ++round) {
    CAPTURE(round);
    counters.reset();
    MPI_Barrier(MPI_COMM_WORLD);
    // Claims as (owner, helper, unit) triples; the owner takes from the front of its lists while
    // every helper takes from the back of the lists it may help.
    std::vector<std::int64_t> claims;
    bool going = true;
    while (going) {
      going = false;
      for (int other = 0; other < k; ++other) {
        if (other == me) continue;
        for (const bool front : {true, false}) {
          const int owner = front ? me : other, helper = front ? other : me;
          const std::int64_t u = counters.claim(owner, helper, unitsOf(owner, helper), front);
          if (u < 0) continue;
          claims.insert(claims.end(), {owner, helper, u});
          going = true;
        }
      }
    }
    const int n = static_cast<int>(claims.size());
    std::vector<int> counts(k), offsets(k, 0);
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    for (int r = 1; r < k; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    std::vector<std::int64_t> all(me == 0 ? static_cast<size_t>(offsets[k - 1] + counts[k - 1]) : 0);
    MPI_Gatherv(claims.data(), n, MPI_INT64_T, all.data(), counts.data(), offsets.data(), MPI_INT64_T, 0,
                MPI_COMM_WORLD);
    if (me == 0) {
      std::vector<std::vector<int>> taken(static_cast<size_t>(k) * k);
      for (int o = 0; o < k; ++o)
        for (int h = 0; h < k; ++h) taken[o * k + h].assign(static_cast<size_t>(unitsOf(o, h)), 0);
      bool in_range = true;
      for (size_t i = 0; i + 2 < all.size(); i += 3) {
        auto& list = taken[all[i] * k + all[i + 1]];
        if (all[i + 2] < 0 || all[i + 2] >= static_cast<std::int64_t>(list.size())) {
          in_range = false;
          continue;
        }
        ++list[all[i + 2]];
      }
      CHECK(in_range);
      for (const auto& list : taken) CHECK(std::all_of(list.begin(), list.end(), [](int c) { return c == 1; }));
    }
    MPI_Barrier(MPI_COMM_WORLD);  // nobody resets while another still claims
  }
}

TEST_CASE("Frames whose shared pixels are all drawn by helpers are the sequential image bit for bit") {
  const pvr::TetMesh mesh = pvr::makeDefaultScene();
  const pvr::TransferFunction tf = pvr::TransferFunction::load("default");
  const int width = 120, height = 100;
  struct Case {
    int margin, history;
  };
  for (const Case c : {Case{1, 1}, Case{0, 1}, Case{1, 3}, Case{1, 0}}) {
    const int margin = c.margin;
    CAPTURE(margin);
    CAPTURE(c.history);
    par::PipelineOptions options;
    options.clusters.clusters_per_chunk = 20;
    options.plan.target_cells = 80;
    options.sharing = par::PipelineOptions::Sharing::kHelpersOnly;
    options.share_margin = margin;
    options.share_history = c.history;
    par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
    std::int64_t helped = 0, redrawn = 0;
    for (const pvr::ViewAngles& view : {pvr::ViewAngles{20, 10, 1.0}, pvr::ViewAngles{60, 10, 1.0},
                                       pvr::ViewAngles{60, 10, 1.0}, pvr::ViewAngles{135, -40, 1.3},
                                       pvr::ViewAngles{200, 20, 1.0}}) {
      CAPTURE(view.azimuth);
      const par::PipelineFrame frame = pipeline.frame(view, width, height, tf, pvr::RenderOptions{});
      if (worldRank() != 0) continue;
      const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), width, height, view);
      const pvr::Image expected =
          pvr::render(mesh, camera, tf, pvr::RenderOptions{}, pvr::PixelSet::fullFrame(width, height)).image;
      pvr::test::checkMatchesSequential(frame, expected);
      CHECK(frame.helped_pixels == frame.shared_pixels);  // the owners drew none of them first
      helped += frame.helped_pixels;
      redrawn += frame.redrawn_pixels;
    }
    if (worldRank() == 0 && worldSize() > 1) {
      CHECK(helped > 0);
      if (margin == 1) CHECK(redrawn == 0);
      MESSAGE("margin " << margin << ", history " << c.history << ": " << helped << " pixels drawn by helpers, "
                        << redrawn << " redrawn by owners");
    }
  }
}
