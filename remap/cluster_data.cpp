// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Cluster extraction on top of pvr::extractSubMesh. The local face f of local cell l is the global
// face f of global_cells[l] (extractSubMesh keeps the node order), so the neighbour cluster comes
// straight from the parent's neighbour table.
#include "remap/cluster_data.h"

#include <stdexcept>
#include <string>

namespace remap {

ClusterData extractClusterData(const pvr::TetMesh& mesh, const Clustering& clustering, ClusterId cluster) {
  if (cluster < 0 || cluster >= clustering.numClusters())
    throw std::invalid_argument("extractClusterData: cluster " + std::to_string(cluster) + " outside [0, " +
                                std::to_string(clustering.numClusters()) + ")");
  ClusterData data;
  data.id = cluster;
  data.cells = pvr::extractSubMesh(mesh, clustering.clusters[cluster].cells);
  data.neighbor_cluster.resize(data.cells.global_cells.size());
  for (size_t l = 0; l < data.cells.global_cells.size(); ++l) {
    const pvr::CellId c = data.cells.global_cells[l];
    for (int f = 0; f < 4; ++f) {
      const pvr::CellId nb = mesh.neighbor(c, f);
      data.neighbor_cluster[l][f] = nb == pvr::kNoCell ? kNoCluster : clustering.cluster_of_cell[nb];
    }
  }
  return data;
}

}  // namespace remap
