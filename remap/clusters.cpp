// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// METIS on each chunk's dual graph, then the disconnected-cluster elimination. METIS wants
// integer weights: real weights (areas, volumes) are scaled so that their mean becomes
// kWeightScale and rounded up to at least 1, which keeps their ratios to within 1/kWeightScale.
#include "remap/clusters.h"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

namespace remap {
namespace {

constexpr double kWeightScale = 100.0;

double cellArea(const pvr::TetMesh& mesh, pvr::CellId c) {
  double area = 0.0;
  for (int f = 0; f < 4; ++f) {
    const auto n = mesh.faceNodes(c, f);
    area += triangleArea(mesh.position(n[0]), mesh.position(n[1]), mesh.position(n[2]));
  }
  return area;
}

// Real weights → METIS integers with mean ≈ kWeightScale.
std::vector<idx_t> scaleWeights(const std::vector<double>& w) {
  double sum = 0.0;
  for (double x : w) sum += x;
  const double mean = w.empty() ? 1.0 : sum / static_cast<double>(w.size());
  std::vector<idx_t> out(w.size(), 1);
  if (!(mean > 0.0)) return out;
  for (size_t i = 0; i < w.size(); ++i) {
    out[i] = static_cast<idx_t>(std::max(1.0, std::round(w[i] / mean * kWeightScale)));
  }
  return out;
}

// Cluster labels of one chunk's cells, from 0 (METIS's, in [0, nparts), or grown ones: about nparts).
std::vector<idx_t> partitionChunk(const pvr::TetMesh& mesh, pvr::CellId begin, pvr::CellId end,
                                  const ClusterOptions& options) {
  const idx_t n = end - begin;
  idx_t nparts = options.clusters_per_chunk;
  if (options.max_cluster_cells > 0) nparts = std::max<idx_t>(nparts, (n + options.max_cluster_cells - 1) / options.max_cluster_cells);
  nparts = std::min<idx_t>(nparts, n);
  std::vector<idx_t> part(n, 0);
  if (nparts <= 1) return part;
  if (nparts == n) {  // a cluster per cell; METIS, asked for as many parts as vertices, fails noisily
    for (idx_t l = 0; l < n; ++l) part[l] = l;
    return part;
  }

  // ---- dual graph of the chunk: faces shared by two cells of the chunk ----
  std::vector<idx_t> xadj(n + 1, 0), adjncy;
  std::vector<double> edge_w;
  adjncy.reserve(static_cast<size_t>(n) * 4);
  for (idx_t l = 0; l < n; ++l) {
    const pvr::CellId c = begin + l;
    for (int f = 0; f < 4; ++f) {
      const pvr::CellId nb = mesh.neighbor(c, f);
      if (nb == pvr::kNoCell || nb < begin || nb >= end) continue;
      adjncy.push_back(nb - begin);
      if (options.edge == EdgeWeighting::kFaceArea) {
        const auto fn = mesh.faceNodes(c, f);
        edge_w.push_back(triangleArea(mesh.position(fn[0]), mesh.position(fn[1]), mesh.position(fn[2])));
      }
    }
    xadj[l + 1] = static_cast<idx_t>(adjncy.size());
  }
  std::vector<idx_t> adjwgt;
  if (options.edge == EdgeWeighting::kFaceArea) adjwgt = scaleWeights(edge_w);
  std::vector<idx_t> vwgt;
  if (options.vertex != VertexWeighting::kUnit) {
    std::vector<double> w(n);
    for (idx_t l = 0; l < n; ++l) {
      w[l] = options.vertex == VertexWeighting::kCellArea ? cellArea(mesh, begin + l) : mesh.signedVolume(begin + l);
    }
    vwgt = scaleWeights(w);
  }

  idx_t mopts[METIS_NOPTIONS];
  METIS_SetDefaultOptions(mopts);
  mopts[METIS_OPTION_SEED] = options.seed;
  mopts[METIS_OPTION_NUMBERING] = 0;
  idx_t ncon = 1, objval = 0, nv = n;
  idx_t* vw = vwgt.empty() ? nullptr : vwgt.data();
  idx_t* aw = adjwgt.empty() ? nullptr : adjwgt.data();
  idx_t* adj = adjncy.empty() ? nullptr : adjncy.data();
  const int status = options.recursive
                         ? METIS_PartGraphRecursive(&nv, &ncon, xadj.data(), adj, vw, nullptr, aw, &nparts, nullptr,
                                                    nullptr, mopts, &objval, part.data())
                         : METIS_PartGraphKway(&nv, &ncon, xadj.data(), adj, vw, nullptr, aw, &nparts, nullptr,
                                               nullptr, mopts, &objval, part.data());
  if (status != METIS_OK) {
    throw std::invalid_argument("buildClusters: METIS failed with status " + std::to_string(status) + " on a chunk of " +
                                std::to_string(n) + " cells into " + std::to_string(nparts) + " parts");
  }
  // Asked for parts of a few cells, METIS leaves most of them empty (105 cells into 100 parts: 21
  // clusters; 200 into 100: 40). Then the clusters are grown instead: from the first cell not yet
  // taken, breadth-first over the cells not yet taken, until the cluster has its share of what is
  // left, so that every cluster is connected and there are about nparts of them.
  std::vector<char> used(nparts, 0);
  idx_t nonempty = 0;
  for (idx_t l : part) nonempty += used[l] ? 0 : (used[l] = 1);
  if (10 * nonempty < 9 * nparts) {
    std::vector<char> taken(n, 0);
    std::vector<idx_t> queue;
    idx_t label = 0, left = n;
    for (idx_t root = 0; root < n; ++root) {
      if (taken[root]) continue;
      const idx_t clusters_left = std::max<idx_t>(1, nparts - label);
      const idx_t share = std::max<idx_t>(1, (left + clusters_left - 1) / clusters_left);  // rounded up
      queue.assign(1, root);
      taken[root] = 1;
      idx_t size = 0;
      for (size_t head = 0; head < queue.size() && size < share; ++head) {
        const idx_t l = queue[head];
        part[l] = label;
        ++size;
        for (idx_t e = xadj[l]; e < xadj[l + 1]; ++e) {
          if (taken[adjncy[e]]) continue;
          taken[adjncy[e]] = 1;
          queue.push_back(adjncy[e]);
        }
      }
      // Cells queued beyond the share go back to the pool.
      for (size_t i = static_cast<size_t>(size); i < queue.size(); ++i) taken[queue[i]] = 0;
      left -= size;
      ++label;
    }
  }
  return part;
}

// Renumbers labels densely in order of first appearance.
ClusterId compactLabels(std::vector<ClusterId>& labels) {
  ClusterId max_label = -1;
  for (ClusterId l : labels) max_label = std::max(max_label, l);
  std::vector<ClusterId> renumber(static_cast<size_t>(max_label) + 1, kNoCluster);
  ClusterId next = 0;
  for (ClusterId& l : labels) {
    if (l < 0) throw std::invalid_argument("finishClustering: a cell has no cluster");
    if (renumber[l] == kNoCluster) renumber[l] = next++;
    l = renumber[l];
  }
  return next;
}

}  // namespace

double triangleArea(const pvr::Vec3& a, const pvr::Vec3& b, const pvr::Vec3& c) {
  return 0.5 * pvr::length(pvr::cross(b - a, c - a));
}

VertexWeighting parseVertexWeighting(const std::string& name) {
  if (name == "1") return VertexWeighting::kUnit;
  if (name == "CA" || name == "ca") return VertexWeighting::kCellArea;
  if (name == "CV" || name == "cv") return VertexWeighting::kCellVolume;
  throw std::invalid_argument("unknown vertex weighting '" + name + "' (expected 1, CA or CV)");
}

EdgeWeighting parseEdgeWeighting(const std::string& name) {
  if (name == "1") return EdgeWeighting::kUnit;
  if (name == "FA" || name == "fa") return EdgeWeighting::kFaceArea;
  throw std::invalid_argument("unknown edge weighting '" + name + "' (expected 1 or FA)");
}

const char* vertexWeightingName(VertexWeighting w) {
  switch (w) {
    case VertexWeighting::kUnit: return "1";
    case VertexWeighting::kCellArea: return "CA";
    case VertexWeighting::kCellVolume: return "CV";
  }
  return "?";
}

const char* edgeWeightingName(EdgeWeighting w) { return w == EdgeWeighting::kUnit ? "1" : "FA"; }

Clustering buildClusters(const pvr::TetMesh& mesh, const Chunks& chunks, const ClusterOptions& options) {
  if (options.clusters_per_chunk < 1) throw std::invalid_argument("buildClusters: clusters_per_chunk must be >= 1");
  if (!mesh.hasAdjacency()) throw std::invalid_argument("buildClusters: the mesh has no face adjacency");
  if (chunks.end(chunks.count() - 1) != mesh.numCells())
    throw std::invalid_argument("buildClusters: the chunks do not cover the mesh");
  std::vector<ClusterId> labels(mesh.numCells(), kNoCluster);
  ClusterId base = 0;
  for (Rank p = 0; p < chunks.count(); ++p) {
    const std::vector<idx_t> part = partitionChunk(mesh, chunks.begin(p), chunks.end(p), options);
    idx_t top = -1;
    for (size_t l = 0; l < part.size(); ++l) {
      labels[chunks.begin(p) + static_cast<pvr::CellId>(l)] = base + static_cast<ClusterId>(part[l]);
      top = std::max(top, part[l]);
    }
    base += static_cast<ClusterId>(top + 1);
  }
  return finishClustering(mesh, chunks, std::move(labels), options.split_disconnected);
}

Clustering finishClustering(const pvr::TetMesh& mesh, const Chunks& chunks, std::vector<ClusterId> cluster_of_cell,
                            bool split_disconnected) {
  if (static_cast<pvr::CellId>(cluster_of_cell.size()) != mesh.numCells())
    throw std::invalid_argument("finishClustering: one label per cell expected");
  Clustering result;
  ClusterId n = compactLabels(cluster_of_cell);

  std::vector<Rank> chunk_of(n, kNoRank);
  for (pvr::CellId c = 0; c < mesh.numCells(); ++c) {
    const Rank p = chunks.chunkOf(c);
    Rank& q = chunk_of[cluster_of_cell[c]];
    if (q == kNoRank) q = p;
    if (q != p) throw std::invalid_argument("finishClustering: cluster spans chunks " + std::to_string(q) + " and " +
                                            std::to_string(p));
  }

  // ---- disconnected-cluster elimination: BFS per cluster, smaller components per chunk gathered ----
  if (split_disconnected) {
    std::vector<std::vector<pvr::CellId>> cells_of(n);
    for (pvr::CellId c = 0; c < mesh.numCells(); ++c) cells_of[cluster_of_cell[c]].push_back(c);
    std::vector<std::int32_t> component(mesh.numCells(), -1);
    std::vector<std::vector<pvr::CellId>> gathered(chunks.count());
    std::deque<pvr::CellId> queue;
    for (ClusterId k = 0; k < n; ++k) {
      std::vector<std::vector<pvr::CellId>> parts;
      for (pvr::CellId seed : cells_of[k]) {
        if (component[seed] >= 0) continue;
        parts.emplace_back();
        component[seed] = static_cast<std::int32_t>(parts.size()) - 1;
        queue.push_back(seed);
        while (!queue.empty()) {
          const pvr::CellId c = queue.front();
          queue.pop_front();
          parts.back().push_back(c);
          for (int f = 0; f < 4; ++f) {
            const pvr::CellId nb = mesh.neighbor(c, f);
            if (nb == pvr::kNoCell || cluster_of_cell[nb] != k || component[nb] >= 0) continue;
            component[nb] = component[c];
            queue.push_back(nb);
          }
        }
      }
      if (parts.size() <= 1) continue;
      ++result.disconnected_found;
      size_t largest = 0;
      for (size_t i = 1; i < parts.size(); ++i)
        if (parts[i].size() > parts[largest].size()) largest = i;
      for (size_t i = 0; i < parts.size(); ++i) {
        if (i == largest) continue;
        auto& g = gathered[chunk_of[k]];
        g.insert(g.end(), parts[i].begin(), parts[i].end());
      }
    }
    for (Rank p = 0; p < chunks.count(); ++p) {
      if (gathered[p].empty()) continue;
      for (pvr::CellId c : gathered[p]) cluster_of_cell[c] = n;
      chunk_of.push_back(p);
      ++n;
      ++result.gathered_clusters;
    }
  }

  // ---- per-cluster data: cells, distinct nodes, face-area sum, migration bytes ----
  result.clusters.resize(n);
  for (ClusterId k = 0; k < n; ++k) result.clusters[k].chunk = chunk_of[k];
  for (pvr::CellId c = 0; c < mesh.numCells(); ++c) {
    Cluster& cl = result.clusters[cluster_of_cell[c]];
    cl.cells.push_back(c);
    cl.face_area_sum += cellArea(mesh, c);
  }
  for (ClusterId k = 0; k < n; ++k) {
    Cluster& cl = result.clusters[k];
    std::vector<pvr::NodeId> nodes;
    nodes.reserve(cl.cells.size() * 4);
    for (pvr::CellId c : cl.cells)
      for (pvr::NodeId v : mesh.cellNodes(c)) nodes.push_back(v);
    std::sort(nodes.begin(), nodes.end());
    cl.nodes = std::unique(nodes.begin(), nodes.end()) - nodes.begin();
    cl.bytes = migrationBytes(cl.nodes, static_cast<std::int64_t>(cl.cells.size()), !mesh.cellValues().empty());
  }
  result.cluster_of_cell = std::move(cluster_of_cell);
  return result;
}

int componentCount(const pvr::TetMesh& mesh, const Clustering& clustering, ClusterId cluster) {
  const auto& cells = clustering.clusters[cluster].cells;
  std::vector<pvr::CellId> stack;
  std::vector<char> seen(cells.size(), 0);
  auto localOf = [&](pvr::CellId c) { return std::lower_bound(cells.begin(), cells.end(), c) - cells.begin(); };
  int components = 0;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (seen[i]) continue;
    ++components;
    seen[i] = 1;
    stack.push_back(cells[i]);
    while (!stack.empty()) {
      const pvr::CellId c = stack.back();
      stack.pop_back();
      for (int f = 0; f < 4; ++f) {
        const pvr::CellId nb = mesh.neighbor(c, f);
        if (nb == pvr::kNoCell || clustering.cluster_of_cell[nb] != cluster) continue;
        const auto j = localOf(nb);
        if (!seen[j]) {
          seen[j] = 1;
          stack.push_back(nb);
        }
      }
    }
  }
  return components;
}

std::string checkClustering(const pvr::TetMesh& mesh, const Chunks& chunks, const Clustering& clustering) {
  if (static_cast<pvr::CellId>(clustering.cluster_of_cell.size()) != mesh.numCells())
    return "cluster_of_cell has " + std::to_string(clustering.cluster_of_cell.size()) + " entries, mesh has " +
           std::to_string(mesh.numCells()) + " cells";
  std::vector<int> seen(mesh.numCells(), 0);
  for (ClusterId k = 0; k < clustering.numClusters(); ++k) {
    const Cluster& cl = clustering.clusters[k];
    if (cl.cells.empty()) return "cluster " + std::to_string(k) + " is empty";
    std::vector<pvr::NodeId> nodes;
    for (pvr::CellId c : cl.cells) {
      if (c < 0 || c >= mesh.numCells()) return "cluster " + std::to_string(k) + " has cell " + std::to_string(c);
      if (++seen[c] > 1) return "cell " + std::to_string(c) + " is in two clusters";
      if (clustering.cluster_of_cell[c] != k)
        return "cell " + std::to_string(c) + " listed in cluster " + std::to_string(k) + " but labelled " +
               std::to_string(clustering.cluster_of_cell[c]);
      if (chunks.chunkOf(c) != cl.chunk)
        return "cell " + std::to_string(c) + " of cluster " + std::to_string(k) + " is outside chunk " +
               std::to_string(cl.chunk);
      for (pvr::NodeId v : mesh.cellNodes(c)) nodes.push_back(v);
    }
    std::sort(nodes.begin(), nodes.end());
    const auto distinct = std::unique(nodes.begin(), nodes.end()) - nodes.begin();
    if (distinct != cl.nodes)
      return "cluster " + std::to_string(k) + " has " + std::to_string(distinct) + " nodes, recorded " +
             std::to_string(cl.nodes);
    if (cl.bytes != migrationBytes(cl.nodes, static_cast<std::int64_t>(cl.cells.size()), !mesh.cellValues().empty()))
      return "cluster " + std::to_string(k) + " bytes mismatch";
  }
  for (pvr::CellId c = 0; c < mesh.numCells(); ++c)
    if (seen[c] != 1) return "cell " + std::to_string(c) + " is in " + std::to_string(seen[c]) + " clusters";
  return {};
}

}  // namespace remap
