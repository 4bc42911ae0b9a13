// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What the remap tests share: the small default scene, one frame of it, a short simulation.
#pragma once

#include <vector>

#include "remap/chunks.h"
#include "remap/clusters.h"
#include "remap/distribution.h"
#include "remap/remap_hypergraph.h"
#include "remap/screen_grid.h"
#include "remap/simulate.h"
#include "remap/workload.h"
#include "renderer/generators.h"

namespace remap_test {

using namespace remap;

inline const pvr::TetMesh& scene() {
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

inline Frame makeFrame(const pvr::TetMesh& mesh, Rank k, WorkloadScheme scheme, int size, int clusters_per_chunk,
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
inline SimulationOptions smallSimulation(int frames) {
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

inline pvr::Vec3 centroid(const pvr::TetMesh& mesh, pvr::CellId c) {
  pvr::Vec3 s;
  for (pvr::NodeId v : mesh.cellNodes(c)) s = s + mesh.position(v);
  return 0.25 * s;
}

}  // namespace remap_test
