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
#include <vector>

#include "parallel/pixel_sharing.h"
#include "parallel/remap_pipeline.h"
#include "renderer/generators.h"
#include "renderer/plot3d_reader.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "mpi_test_util.h"
#include "renderer_test_util.h"

namespace {

using pvr::test::worldRank;
using pvr::test::worldSize;

// Units in list (owner, helper): different for every pair, some empty.
std::int64_t unitsOf(int owner, int helper) { return owner == helper ? 0 : (owner * 7 + helper * 3) % 11; }

}  // namespace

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
    options.target_cells = 80;
    options.sharing = par::PipelineOptions::Sharing::kHelpersOnly;
    options.share_margin = margin;
    options.share_history = c.history;
    par::RemapPipeline pipeline(MPI_COMM_WORLD, worldRank() == 0 ? &mesh : nullptr, options);
    std::int64_t helped = 0, redrawn = 0;
    for (const pvr::ViewAngles view : {pvr::ViewAngles{20, 10, 1.0}, pvr::ViewAngles{60, 10, 1.0},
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
