// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Chunks, clusters and the static distribution: chunks are contiguous, clusters cover every cell
// once, disconnected clusters are split, NCA and SCA keep their rules, and a cluster's packed data
// holds its cells, nodes and face neighbours.
#include <doctest/doctest.h>

#include <cmath>

#include "remap/chunks.h"
#include "remap/cluster_data.h"
#include "remap/clusters.h"
#include "remap/distribution.h"
#include "remap/metrics.h"
#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/face_adjacency.h"
#include "renderer/generators.h"
#include "remap_test_util.h"

using namespace remap;
using namespace remap_test;

TEST_CASE("Chunks are contiguous cell ranges of almost equal size") {
  const Chunks chunks(10, 4);
  CHECK(chunks.count() == 4);
  CHECK(chunks.begin(0) == 0);
  CHECK(chunks.end(3) == 10);
  for (Rank p = 0; p < 4; ++p) {
    CHECK(chunks.size(p) >= 2);
    CHECK(chunks.size(p) <= 3);
    for (pvr::CellId c = chunks.begin(p); c < chunks.end(p); ++c) CHECK(chunks.chunkOf(c) == p);
  }
  CHECK_THROWS_AS(Chunks(10, 0), std::invalid_argument);
}

TEST_CASE("Clusters cover every cell exactly once under all six weighting schemes") {
  const pvr::TetMesh& mesh = scene();
  const Chunks chunks(mesh.numCells(), 3);
  for (VertexWeighting vw : {VertexWeighting::kUnit, VertexWeighting::kCellArea, VertexWeighting::kCellVolume}) {
    for (EdgeWeighting ew : {EdgeWeighting::kUnit, EdgeWeighting::kFaceArea}) {
      CAPTURE(vertexWeightingName(vw));
      CAPTURE(edgeWeightingName(ew));
      ClusterOptions co;
      co.clusters_per_chunk = 20;
      co.vertex = vw;
      co.edge = ew;
      const Clustering cl = buildClusters(mesh, chunks, co);
      CHECK(checkClustering(mesh, chunks, cl) == "");
      CHECK(cl.numClusters() >= 3 * 20);
      CHECK(cl.numClusters() <= 3 * 20 + 3);
      // After elimination at most the one gathered cluster per chunk may be disconnected.
      std::vector<int> disconnected(3, 0);
      for (ClusterId c = 0; c < cl.numClusters(); ++c)
        if (componentCount(mesh, cl, c) > 1) ++disconnected[cl.clusters[c].chunk];
      for (int d : disconnected) CHECK(d <= 1);
    }
  }
}

// The default scene in chunks of about cells_per_chunk cells, 100 clusters asked for per chunk;
// checked to cover every cell once.
Clustering hundredClustersPerChunkOf(int cells_per_chunk) {
  const pvr::TetMesh& mesh = scene();
  const Chunks chunks(mesh.numCells(), static_cast<Rank>(mesh.numCells() / cells_per_chunk));
  ClusterOptions co;
  co.clusters_per_chunk = 100;
  Clustering cl = buildClusters(mesh, chunks, co);
  CHECK(checkClustering(mesh, chunks, cl) == "");
  return cl;
}

TEST_CASE("A chunk with no more cells than the clusters asked for gets a cluster per cell") {
  // K large against the mesh (4096 ranks on the Combustion chamber: 52 cells a chunk, 100
  // clusters asked for): METIS is not asked for as many parts as vertices.
  const pvr::TetMesh& mesh = scene();
  const Clustering cl = hundredClustersPerChunkOf(5);
  CHECK(cl.numClusters() == mesh.numCells());
  for (ClusterId c = 0; c < cl.numClusters(); ++c) CHECK(cl.clusters[c].cells.size() == 1);
}

TEST_CASE("A chunk of about two cells a cluster still gets about the clusters asked for") {
  // METIS asked for 100 parts of 200 cells leaves most empty (40 clusters); grown clusters give
  // each chunk about its 100 (a few more where growing hits a pocket), each one connected.
  const pvr::TetMesh& mesh = scene();
  const Rank k = static_cast<Rank>(mesh.numCells() / 200);
  const Clustering cl = hundredClustersPerChunkOf(200);
  std::vector<int> per_chunk(k, 0);
  for (const Cluster& c : cl.clusters) ++per_chunk[c.chunk];
  for (Rank p = 0; p < k; ++p) {
    CAPTURE(p);
    CHECK(per_chunk[p] >= 90);
    CHECK(per_chunk[p] <= 110);
  }
  CHECK(cl.disconnected_found == 0);
  for (ClusterId c = 0; c < cl.numClusters(); c += 7) CHECK(componentCount(mesh, cl, c) == 1);
}

TEST_CASE("A chunk of more than C clusters of max_cluster_cells gets one cluster per max_cluster_cells cells") {
  // The cluster count follows the mesh size: 3 clusters asked for, at most 100 cells each.
  const pvr::TetMesh& mesh = scene();
  ClusterOptions options;
  options.clusters_per_chunk = 3;
  options.max_cluster_cells = 100;
  const Rank k = 2;
  const Clustering cl = buildClusters(mesh, Chunks(mesh.numCells(), k), options);
  std::vector<int> per_chunk(k, 0);
  std::size_t largest = 0;
  for (const Cluster& c : cl.clusters) {
    ++per_chunk[c.chunk];
    largest = std::max(largest, c.cells.size());
  }
  const Chunks chunks(mesh.numCells(), k);
  for (Rank p = 0; p < k; ++p) {
    CAPTURE(p);
    const int wanted = (chunks.end(p) - chunks.begin(p) + 99) / 100;
    CHECK(per_chunk[p] >= wanted);
    CHECK(per_chunk[p] <= wanted + wanted / 5 + 2);
  }
  CHECK(largest <= 130);  // METIS balances within a few per cent; split-off components are small
  options.max_cluster_cells = 0;  // off: C clusters whatever the size
  const Clustering three = buildClusters(mesh, Chunks(mesh.numCells(), k), options);
  CHECK(three.numClusters() <= 2 * 3 + 2);
}

TEST_CASE("Disconnected clusters are split and their smaller components gathered into one cluster per chunk") {
  pvr::BoxMeshOptions bo;
  bo.nx = 8;
  bo.ny = 2;
  bo.nz = 2;
  const pvr::TetMesh mesh = pvr::makeBoxMesh(bo);
  const Chunks chunks(mesh.numCells(), 1);
  // Label by the parity of the x slab: two clusters of four slabs each, none of them touching.
  std::vector<ClusterId> labels(mesh.numCells());
  for (pvr::CellId c = 0; c < mesh.numCells(); ++c)
    labels[c] = static_cast<int>(std::floor(centroid(mesh, c).x * 8)) % 2;
  const Clustering unsplit = finishClustering(mesh, chunks, labels, false);
  REQUIRE(unsplit.numClusters() == 2);
  CHECK(componentCount(mesh, unsplit, 0) == 4);

  const Clustering cl = finishClustering(mesh, chunks, labels, true);
  CHECK(checkClustering(mesh, chunks, cl) == "");
  CHECK(cl.disconnected_found == 2);
  CHECK(cl.gathered_clusters == 1);
  REQUIRE(cl.numClusters() == 3);
  CHECK(componentCount(mesh, cl, 0) == 1);
  CHECK(componentCount(mesh, cl, 1) == 1);
  // The gathered cluster holds the six smaller slabs (here they touch, so it is even connected).
  CHECK(cl.clusters[2].cells.size() == 6 * cl.clusters[0].cells.size());
  // Bytes follow the documented formula.
  CHECK(cl.clusters[0].bytes == kNodeBytes * cl.clusters[0].nodes + kCellBytes * 20);
}

TEST_CASE("NCA keeps clusters with their chunk and SCA respects the cap and balances face area") {
  const pvr::TetMesh& mesh = scene();
  const Rank k = 5;
  ClusterOptions co;
  co.clusters_per_chunk = 12;
  const Clustering cl = buildClusters(mesh, Chunks(mesh.numCells(), k), co);
  const auto nca = distributeClusters(cl, k, Distribution::kNca);
  for (ClusterId c = 0; c < cl.numClusters(); ++c) CHECK(nca[c] == cl.clusters[c].chunk);
  const auto sca = distributeClusters(cl, k, Distribution::kSca);
  std::vector<int> count(k, 0);
  std::vector<double> area(k, 0.0);
  for (ClusterId c = 0; c < cl.numClusters(); ++c) ++count[sca[c]], area[sca[c]] += cl.clusters[c].face_area_sum;
  const int cap = (cl.numClusters() + k - 1) / k;
  for (Rank p = 0; p < k; ++p) CHECK(count[p] <= cap);
  CHECK(loadImbalance(area) < 0.1);
}

TEST_CASE("Cluster data holds local nodes and cells, the neighbour cluster of every face, and its byte count") {
  const pvr::TetMesh& mesh = scene();
  const Chunks chunks(mesh.numCells(), 2);
  ClusterOptions co;
  co.clusters_per_chunk = 8;
  const Clustering cl = buildClusters(mesh, chunks, co);
  for (ClusterId c = 0; c < cl.numClusters(); c += 3) {
    const ClusterData d = extractClusterData(mesh, cl, c);
    CHECK(d.bytes() == cl.clusters[c].bytes);
    CHECK(d.cells.mesh.numCells() == static_cast<pvr::CellId>(cl.clusters[c].cells.size()));
    for (pvr::CellId l = 0; l < d.cells.mesh.numCells(); ++l) {
      for (int f = 0; f < 4; ++f) {
        const ClusterId across = d.neighbor_cluster[l][f];
        const bool local_neighbor = d.cells.mesh.neighbor(l, f) != pvr::kNoCell;
        // a face inside the cluster names the cluster; a cut face names another one
        CHECK((local_neighbor ? across == c : across != c));
        if (d.cells.cut_neighbors[l][f] != pvr::kNoCell) CHECK(across == cl.cluster_of_cell[d.cells.cut_neighbors[l][f]]);
      }
    }
  }
  CHECK_THROWS_AS(extractClusterData(mesh, cl, cl.numClusters()), std::invalid_argument);
}
