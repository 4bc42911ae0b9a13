// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The remap for K virtual processors in one process, no MPI: the engine behind `pvr --simulate K`.
// Once: K chunks → clusters → static distribution. Per frame f (camera fitted at azimuth
// AZ + f·DEG, the given elevation and zoom): optionally one full render counting ray-cell
// intersections (the true load and the exact scheme's input); then per scheme the work load, the
// screen grid and the remapping hypergraph; then per model the screen assignment and its metrics.
// Records carry the per-frame cost of each step: t_wlc (work load), t_hf (grid + hypergraph
// formation), t_hp (partitioning / stripes + matching).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <ostream>
#include <optional>
#include <vector>

#include "partitioner/hypergraph.h"
#include "remap/clusters.h"
#include "remap/distribution.h"
#include "remap/models.h"
#include "remap/workload.h"
#include "renderer/camera.h"

namespace remap {

struct SimulationOptions {
  Rank k = 4;
  int frames = 1;
  double rotate_deg = 30.0;
  pvr::ViewAngles view;  // frame 0
  int width = 800, height = 800;
  // The box the camera is fitted to; default the mesh's. A caller that simulates only the cells a
  // transfer function can see (renderer/visibility.h) passes the whole mesh's, as the renderer does.
  std::optional<pvr::Bounds> camera_bounds;
  std::vector<Model> models{Model::kHp1, Model::kHp2, Model::kJagged};
  std::vector<WorkloadScheme> schemes{WorkloadScheme::kInsideOutside};
  int target_cells = 450;
  bool refine_grid = true;
  bool align_grid = true;  // add jagged's cut lines to the screen grid (models.h remapGrid)
  ClusterOptions clusters;
  Distribution distribution = Distribution::kSca;
  ModelOptions model;
  bool true_load = true;   // render each frame for li_true (needed by the exact scheme)
  bool warm_starts = true;  // hp1 also refines hp2's and the grid-snapped jagged solution (models.h),
                            // computed even when not requested; its t_hp then includes their time
  bool keep_regions = false;  // fill SimulationRecord::pixel_rank (width × height ints per record)
  // Ranks keep the replicas a frame sent them until the next frame, which then moves only what a
  // rank does not hold (metrics.h nextHolders). (A start of hp1 from the last frame's regions
  // never won and was dropped.)
  bool keep_replicas = true;
  // With keep_replicas: a rank keeps what the last replica_frames frames sent it (1: the last
  // frame's only).
  int replica_frames = 1;
  // hp1 looks ahead this many views of the sequence: a net's pins are the cells of this frame's
  // grid under the cluster's footprint in this view or any of the next look_ahead ones, so that
  // km1 counts the copies the regions would need if they stayed put (it is then not the TVoC).
  // An experiment (`remap_simulate ahead=H`); 0: the thesis's model.
  int look_ahead = 0;
  // Every frame's camera gets the widest window of the sequence's fitted ones (Camera::withWindow)
  // instead of its own fit, which zooms as the bounding box turns. An experiment
  // (`remap_simulate fixzoom=1`); images and work loads change with it.
  bool fixed_zoom = false;
  // Called with the one-phase hypergraph hp1 partitions, per frame and scheme, before it does so
  // (fixed processor vertices included), for `pvr --simulate --dump-hypergraph`. Empty: not built.
  std::function<void(int frame, WorkloadScheme scheme, const hgp::Hypergraph& hg)> on_hp1_hypergraph;
};

struct SimulationRecord {
  int frame = 0;
  Rank k = 0;
  Model model = Model::kHp1;
  WorkloadScheme scheme = WorkloadScheme::kInsideOutside;
  double azimuth = 0.0;
  int g = 0;                       // screen-cell side in pixels
  std::int64_t screen_cells = 0;   // loaded screen cells (hypergraph vertices without processors)
  std::int64_t nets = 0;
  std::int64_t pins = 0;           // screen pins; hp1 adds one processor pin per net on top
  double li_est = 0.0;
  double li_true = -1.0;           // < 0: not measured
  std::int64_t lost_samples = 0;   // true intersections on pixels no rank renders (estimate missed them)
  std::int64_t tvoc_bytes = 0;
  std::int64_t visible_bytes = 0;  // Σ bytes of the clusters some rank needs (the nets' costs)
  std::int64_t local_bytes = 0;    // Σ bytes of the clusters whose owner renders part of them
  // The visible bytes by how many ranks' regions a cluster's footprint falls in: 1, 2, 3, 4, 5 or
  // more. A cluster in r regions is rendered r times whatever the model, so this is what the
  // partition can still change, cluster by cluster, where it moves its region boundaries.
  std::array<std::int64_t, 5> visible_bytes_by_regions{};
  std::int64_t km1 = -1;           // < 0: the model has none (jagged)
  double t_wlc = 0.0, t_hf = 0.0, t_hp = 0.0;
  std::vector<Rank> pixel_rank;    // with keep_regions: who renders each pixel (kNoRank: nobody)
};

struct SimulationSetup {
  Clustering clustering;
  std::vector<Rank> owner;
  double t_cluster = 0.0;
};

// The view-independent part alone (for callers that run many simulations on one clustering).
SimulationSetup prepareSimulation(const pvr::TetMesh& mesh, const SimulationOptions& options);
// The cameras of the sequence's frames: frame g at azimuth AZ + g·DEG, each fitted to `bounds`, or
// with fixed_zoom all given the widest window of those fits.
std::vector<pvr::Camera> sequenceCameras(const SimulationOptions& options, const pvr::Bounds& bounds);
std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options,
                                       const SimulationSetup& setup);
std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options);

// One JSON object on one line; li_true and km1 are null when not measured.
void printJson(std::ostream& out, const SimulationRecord& record);

}  // namespace remap
