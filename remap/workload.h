// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The view-dependent work load (thesis §3.3.2, equation 3.2). The load of a cluster C is the
// screen area, in pixels, of the front-facing faces of its cells:
//   Load(C) = Σ_{cells c ∈ C} Σ_{faces f of c, n_f · d < 0} area_px(f)
// which is Σ_c (projected area of c) = the expected number of ray-cell intersections of C when one
// ray goes through each pixel centre, i.e. what the renderer's sample counter measures. The load is
// spread uniformly over the cluster's footprint, which each scheme estimates differently:
//   kClusterBox    the box around the projection of all the cluster's nodes;
//   kCellBox       the union of the boxes of its external front-facing faces (faces whose
//                  neighbour is in another cluster or outside the mesh);
//   kInsideOutside the exact pixel coverage of those faces (the cluster's true projection);
//   kExact         the inside-outside footprint for the pins, but the load image is the renderer's
//                  true per-pixel ray-cell intersection count (the reference).
// A cluster whose footprint holds no pixel centre puts its load on the pixel under its projected
// centroid (when on screen), so that Σ pixel load = Σ Load(C) for the estimating schemes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "remap/clusters.h"
#include "renderer/camera.h"
#include "renderer/render.h"

namespace remap {

enum class WorkloadScheme { kClusterBox, kCellBox, kInsideOutside, kExact };

// "cluster-box", "cell-box", "inside-outside", "exact"; throws std::invalid_argument.
WorkloadScheme parseWorkloadScheme(const std::string& name);
const char* workloadSchemeName(WorkloadScheme s);

struct Workload {
  int width = 0, height = 0;
  WorkloadScheme scheme = WorkloadScheme::kInsideOutside;
  std::vector<double> cluster_load;           // Load(C), pixels
  std::vector<std::int64_t> span_offsets{0};  // footprint of cluster c: spans[span_offsets[c] .. [c+1])
  std::vector<pvr::PixelSpan> spans;          // sorted, disjoint per cluster
  std::vector<double> pixel_load;             // width × height, row-major, row 0 at the top

  std::span<const pvr::PixelSpan> footprint(ClusterId c) const {
    return {spans.data() + span_offsets[c], static_cast<size_t>(span_offsets[c + 1] - span_offsets[c])};
  }
  ClusterId numClusters() const { return static_cast<ClusterId>(cluster_load.size()); }
  double totalPixelLoad() const;
};

// One cluster's share of the work load, from the cluster's own data alone: what the processor
// holding it computes in parallel with the others. `cells` index `positions`; neighbor_cluster
// gives per cell face the cluster across it (kNoCluster on the mesh boundary), so a face is on the
// cluster's surface when it names another cluster. `fold_faces` (4 per cell, or empty when the
// cluster has none) marks its faces that are fold faces of the mesh (pvr::TetMesh::foldFaces).
// `inverted` (1 per cell, or empty when none is) marks the cells the renderer reads the other way
// round (pvr::invertedCells of the whole mesh). The estimating schemes only (not kExact).
//
// Why folds count as surface: a ray through a cell of the cluster, followed backwards, stays in
// the cluster from cell to cell until it leaves through a surface face, which faces the camera
// and so covers the pixel; but where the mesh folds over itself the cell behind a face lies on
// the same side of it, and the chain ends at that fold face instead. So the footprint takes the
// front-facing fold faces too, or a rank would not receive a cluster its recast rays cross.
// Front-facing is the renderer's test, inverted cells read backwards: rays enter a flat cell on
// the mesh boundary (which only invertedCells' vote orients) through a face that looks back-facing
// as listed, and a cluster entered only there would have no footprint under those rays, so a rank
// drawing them could lack it with no cut face to tell.
struct ClusterWorkload {
  double load = 0.0;                     // Load(C), pixels
  std::vector<pvr::PixelSpan> footprint;  // sorted, disjoint
};
ClusterWorkload clusterWorkload(ClusterId self, std::span<const pvr::Vec3> positions,
                                std::span<const std::array<pvr::NodeId, 4>> cells,
                                std::span<const std::array<ClusterId, 4>> neighbor_cluster,
                                std::span<const std::uint8_t> fold_faces, std::span<const std::uint8_t> inverted,
                                const pvr::Camera& camera, WorkloadScheme scheme);

// The frame's Workload from every cluster's load and footprint (cluster c's spans are
// spans[span_offsets[c] .. [c+1])): builds the load image. Given the shares clusterWorkload
// computes, the result equals computeWorkload's bit for bit (same doubles, summed in cluster
// order). `intersections` as for computeWorkload. `recycled` may hand in an earlier frame's load
// image to be overwritten (every pixel is written: no pass to zero it first). Throws
// std::invalid_argument on inconsistent input.
Workload assembleWorkload(int width, int height, WorkloadScheme scheme, std::vector<double> cluster_load,
                          std::vector<std::int64_t> span_offsets, std::vector<pvr::PixelSpan> spans,
                          std::span<const std::uint32_t> intersections = {}, std::vector<double> recycled = {});

// `intersections` (width × height, from pvr::render with count_intersections) is needed by kExact
// only. `inverted` as pvr::RenderOptions::inverted: the mesh's invertedCells (or an empty span for
// none), computed here when not given. Throws std::invalid_argument when kExact has no or wrongly
// sized intersections, or `inverted` the wrong size.
Workload computeWorkload(const pvr::TetMesh& mesh, const Clustering& clustering, const pvr::Camera& camera,
                         WorkloadScheme scheme, std::span<const std::uint32_t> intersections = {},
                         std::optional<std::span<const std::uint8_t>> inverted = std::nullopt);

}  // namespace remap
