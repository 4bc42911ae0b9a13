// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// One frame's remap decision, made by the same code in `pvr --simulate` (remap/simulate.h) and on
// every rank under mpirun (parallel/remap_pipeline.h). From the frame's work load and who holds
// which cluster (remap/replica_window.h):
//  1. formation (t_hf): the screen grid of about target_cells loaded cells, aligned to jagged's
//     cut lines (or, when hp1 starts from bands, to theirs: the bands come first and are charged
//     to t_hp as hp1's jagged start), and the remapping hypergraph on it;
//  2. the model (t_hp): hp1 polished from its warm starts (the two-phase solution and jagged or
//     the bands), hp2, jagged, jagged-grid or bands (models.h, bands.h); with the ranks' measured
//     speeds, the assignment then fitted to them. Or `auto`, which evaluates candidates exactly
//     and takes the cheapest that is balanced well enough (below);
//  3. what it implies: each cluster's coverage (the ranks whose regions its footprint meets), the
//     migration plan from the holders, its volume (TVoC, which hp1's km1 equals) and the
//     estimated load imbalance.
//
// `auto`: every candidate's TVoC is known exactly before anything moves, and its load imbalance
// is estimated on the same load image, so the planner can always take the best: the candidates
// are jagged; hp1 polished from the two-phase solution and jagged; hp1 polished from the last
// remap's regions snapped to the new grid; and the last remap's regions as they are. hp1's
// balance bound is the frame's, jagged's estimated imbalance plus `auto_li_slack`; of the
// candidates within that bound the least TVoC wins (ties to the better balanced), and it replaces
// jagged when it migrates less by `auto_switch_margin`. So the migration is never more than
// jagged's and the estimated imbalance never more than jagged's plus the slack, in every frame.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "remap/metrics.h"
#include "remap/models.h"
#include "remap/remap_hypergraph.h"

namespace remap {

struct PlanOptions {
  Model model = Model::kHp1;
  int target_cells = 450;
  bool refine_grid = true;
  bool align_grid = true;   // jagged's cut lines in the screen grid (remapGrid)
  bool warm_starts = true;  // hp1 polishes the two-phase and jagged solutions (runHp1Warm), else partitions alone
  // auto: how much more estimated load imbalance than jagged's a candidate may have.
  double auto_li_slack = 0.005;
  // auto: another candidate replaces jagged only when jagged would migrate this much more: jagged's
  // regions move little from frame to frame, so its replicas keep fitting, which a choice made
  // frame by frame does not see (docs/remap-model.md).
  double auto_switch_margin = 0.02;
  ModelOptions partition;
};

// What a frame's plan is made from; every reference must outlive the call.
struct FrameInputs {
  const Workload& workload;
  const Clustering& clustering;  // sizes (bytes) and chunks; the cells lists are not read
  const ClusterRanks& holders;   // who holds each cluster as the frame starts
  Rank k;
  std::span<const double> speeds = {};  // relative rendering speed per rank, or empty: all equal
  // The last remap's pixel map (same image size), or empty; auto's candidates start from it.
  std::span<const Rank> last_pixel_rank = {};
};

struct FramePlan {
  RemapHypergraph hypergraph;  // the grid and nets the model saw (pixel models: reported only)
  ScreenAssignment assignment;
  ClusterRanks coverage;       // per cluster, the ranks whose regions its footprint falls in
  ClusterRanks migration;      // per cluster, the ranks it is sent to (coverage less holders)
  std::int64_t tvoc_bytes = 0;
  double li_est = 0.0;         // on the work load's estimate
  double t_hf = 0.0, t_hp = 0.0;
  // auto: every candidate evaluated, in the order above, and the one taken (an index into them).
  struct Candidate {
    std::string name;  // "jagged", "hp1", "hp1-last", "kept"
    std::int64_t tvoc_bytes = 0;
    double li_est = 0.0;
    bool qualifies = false;  // within the frame's balance bound
  };
  std::vector<Candidate> candidates;
  int chosen = -1;
  double li_bound = 0.0;  // auto: the frame's bound
  const char* chosenName() const { return chosen >= 0 ? candidates[chosen].name.c_str() : nullptr; }
};

// Sees the hypergraph a hypergraph model is about to partition, with the holders its processor
// vertices are pinned by (pvr --simulate --dump-hypergraph).
using HypergraphObserver = std::function<void(const RemapHypergraph&, const ClusterRanks& holders)>;

FramePlan planFrame(const FrameInputs& in, const PlanOptions& options, const HypergraphObserver& observe = {});

// The plan's screen cells replaced by `cell_rank`, a partition of the same hypergraph made
// elsewhere (the MPI portfolio's winner), with its km1: the pixel map, coverage, migration, TVoC
// and load imbalance follow from it.
void adoptCells(FramePlan& plan, const FrameInputs& in, std::vector<Rank> cell_rank, hgp::Weight km1);

// Whether a model is a partition of the hypergraph (hp1, hp2) rather than of the pixels; auto's
// choice may be either.
bool partitionsHypergraph(Model model);

}  // namespace remap
