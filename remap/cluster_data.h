// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The data of one cluster as it is stored and migrated (thesis §3.2.3, figure 3.3): local node and
// cell arrays with local ids (a pvr::SubMesh, which also keeps the maps back to global ids), and
// per cell face the cluster across it, so that a ray leaving the cluster knows where it goes next.
// As in the thesis an internal face names the cluster itself; a face on the mesh boundary names
// kNoCluster. Its size is what migrationBytes() (clusters.h) charges for sending it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "remap/clusters.h"

namespace remap {

struct ClusterData {
  ClusterId id = kNoCluster;
  pvr::SubMesh cells;  // local nodes and cells; cut_neighbors give the global cell across cut faces
  std::vector<std::array<ClusterId, 4>> neighbor_cluster;  // per local cell, per face

  std::int64_t bytes() const {
    return migrationBytes(cells.mesh.numNodes(), cells.mesh.numCells(), !cells.mesh.cellValues().empty());
  }
};

ClusterData extractClusterData(const pvr::TetMesh& mesh, const Clustering& clustering, ClusterId cluster);

}  // namespace remap
