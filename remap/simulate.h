// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The remap for K virtual processors in one process, no MPI: the engine behind `pvr --simulate K`.
// Once: K chunks → clusters → static distribution. Per frame f (camera fitted at azimuth
// AZ + f·DEG, the given elevation and zoom): optionally one full render counting ray-cell
// intersections (the true load and the exact scheme's input); then per scheme the work load, and
// per model the frame planner's decision (frame_plan.h) from what that model's earlier frames
// left where (one replica window per model), and its metrics. Records carry the per-frame cost of
// each step: t_wlc (work load), t_hf (grid + hypergraph formation), t_hp (the model).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <ostream>
#include <optional>
#include <string>
#include <vector>

#include "partitioner/hypergraph.h"
#include "remap/clusters.h"
#include "remap/distribution.h"
#include "remap/frame_plan.h"
#include "remap/models.h"
#include "remap/workload.h"
#include "renderer/camera.h"
#include "renderer/view_path.h"

namespace remap {

struct SimulationOptions {
  Rank k = 4;
  int frames = 1;
  double rotate_deg = 30.0;  // the path's step (renderer/view_path.h)
  pvr::ViewPath path;        // turntable by default
  pvr::ViewAngles view;      // frame 0
  int width = 800, height = 800;
  // The box the camera is fitted to; default the mesh's. A caller that simulates only the cells a
  // transfer function can see (renderer/visibility.h) passes the whole mesh's, as the renderer does.
  std::optional<pvr::Bounds> camera_bounds;
  std::vector<Model> models{Model::kHp1, Model::kHp2, Model::kJagged};
  std::vector<WorkloadScheme> schemes{WorkloadScheme::kInsideOutside};
  // The frame planner's settings (frame_plan.h); its model is each of `models` in turn.
  PlanOptions plan;
  ClusterOptions clusters;
  Distribution distribution = Distribution::kSca;
  bool true_load = true;      // render each frame for li_true (needed by the exact scheme)
  bool keep_regions = false;  // fill SimulationRecord::pixel_rank (width × height ints per record)
  // Ranks keep the replicas a frame sent them until the next frame, which then moves only what a
  // rank does not hold; with replica_frames, what the last that many frames sent (replica_window.h).
  bool keep_replicas = true;
  int replica_frames = 1;
  bool release_owned = false;  // owners pass on clusters their regions no longer need (replica_window.h)
  // Called with the one-phase hypergraph hp1 partitions, per frame and scheme, before it does so
  // (fixed processor vertices included), for `pvr --simulate --dump-hypergraph`. Empty: not built.
  std::function<void(int frame, WorkloadScheme scheme, const hgp::Hypergraph& hg)> on_hp1_hypergraph;
};

struct SimulationRecord {
  int frame = 0;
  Rank k = 0;
  Model model = Model::kHp1;
  WorkloadScheme scheme = WorkloadScheme::kInsideOutside;
  double azimuth = 0.0, elevation = 0.0, zoom = 1.0;  // the frame's view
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
  // auto: the candidate taken and the frame's balance bound (frame_plan.h); else null and < 0.
  std::string chosen;
  double li_bound = -1.0;
  double t_wlc = 0.0, t_hf = 0.0, t_hp = 0.0;
  // Per rank, the bytes of the clusters it holds once the frame's remap is done (its volume as
  // the models count it: ReplicaWindow::volumesAfter), and the bytes of all clusters.
  std::vector<std::int64_t> held_bytes;
  std::int64_t mesh_bytes = 0;
  std::vector<Rank> pixel_rank;    // with keep_regions: who renders each pixel (kNoRank: nobody)
};

struct SimulationSetup {
  Clustering clustering;
  std::vector<Rank> owner;
  double t_cluster = 0.0;
};

// The view-independent part alone (for callers that run many simulations on one clustering).
SimulationSetup prepareSimulation(const pvr::TetMesh& mesh, const SimulationOptions& options);
// The cameras of the sequence's frames (the path from `view` in steps of rotate_deg), each fitted
// to `bounds`.
std::vector<pvr::Camera> sequenceCameras(const SimulationOptions& options, const pvr::Bounds& bounds);
std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options,
                                       const SimulationSetup& setup);
std::vector<SimulationRecord> simulate(const pvr::TetMesh& mesh, const SimulationOptions& options);

// One JSON object on one line; li_true and km1 are null when not measured.
void printJson(std::ostream& out, const SimulationRecord& record);

}  // namespace remap
