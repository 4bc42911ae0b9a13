// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// One pass over the clusters: front-facing faces give the load, external front-facing faces give
// the footprint (boxes or triangles), and the footprint densities are added to the load image
// through per-row difference arrays, so the cost is Σ footprint rows, not Σ footprint pixels.
#include "remap/workload.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "remap/raster.h"
#include "renderer/traversal.h"

namespace remap {

WorkloadScheme parseWorkloadScheme(const std::string& name) {
  if (name == "cluster-box") return WorkloadScheme::kClusterBox;
  if (name == "cell-box") return WorkloadScheme::kCellBox;
  if (name == "inside-outside") return WorkloadScheme::kInsideOutside;
  if (name == "exact") return WorkloadScheme::kExact;
  throw std::invalid_argument("unknown work-load scheme '" + name +
                              "' (expected cluster-box, cell-box, inside-outside or exact)");
}

const char* workloadSchemeName(WorkloadScheme s) {
  switch (s) {
    case WorkloadScheme::kClusterBox: return "cluster-box";
    case WorkloadScheme::kCellBox: return "cell-box";
    case WorkloadScheme::kInsideOutside: return "inside-outside";
    case WorkloadScheme::kExact: return "exact";
  }
  return "?";
}

double Workload::totalPixelLoad() const {
  double sum = 0.0;
  for (double l : pixel_load) sum += l;
  return sum;
}

namespace {

// One cluster's load and footprint. `cells` lists the cluster's cells as node quadruples indexing
// `px` (the nodes' pixel coordinates); external(i, f) says whether face f of the i-th
// cell lies on the cluster's surface, inverted(i) whether the renderer reads the cell the other
// way round. Shared by the whole-mesh pass and the per-cluster entry point so that both give the
// same doubles in the same order.
template <typename External, typename Inverted>
double measureCluster(std::span<const std::array<pvr::NodeId, 4>> cells, std::span<const PixelPoint> px,
                      External&& external, Inverted&& inverted, WorkloadScheme scheme, int width, int height,
                      std::vector<pvr::PixelSpan>& local) {
  local.clear();
  double load = 0.0;
  double bx_lo = INFINITY, by_lo = INFINITY, bx_hi = -INFINITY, by_hi = -INFINITY;
  const bool cluster_box = scheme == WorkloadScheme::kClusterBox;
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto& cn = cells[i];
    if (cluster_box)
      for (pvr::NodeId v : cn) {
        bx_lo = std::min(bx_lo, px[v].x), bx_hi = std::max(bx_hi, px[v].x);
        by_lo = std::min(by_lo, px[v].y), by_hi = std::max(by_hi, px[v].y);
      }
    for (int f = 0; f < 4; ++f) {
      const pvr::NodeId n0 = cn[pvr::kFaceNodes[f][0]], n1 = cn[pvr::kFaceNodes[f][1]], n2 = cn[pvr::kFaceNodes[f][2]];
      // Front-facing from the face's orientation on the screen, which is the sign of its normal
      // against the view direction for both cameras (pixel rows grow downwards, so a face that
      // looks at the camera, counter-clockwise seen from outside, is clockwise here). It is cheaper
      // than a 3D normal against the view direction, and it is the renderer's test: rays enter faces by the same orientation, read
      // backwards in an inverted cell (workload.h says why that matters).
      const PixelPoint &a = px[n0], &b = px[n1], &d = px[n2];
      const double twice_area = (b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x);
      if (!((inverted(i) ? -twice_area : twice_area) < 0.0)) continue;  // back-facing or edge-on
      load += 0.5 * std::abs(twice_area);
      if (!external(i, f)) continue;
      if (scheme == WorkloadScheme::kCellBox) {
        rasterBox(std::min({a.x, b.x, d.x}), std::min({a.y, b.y, d.y}), std::max({a.x, b.x, d.x}),
                  std::max({a.y, b.y, d.y}), width, height, local);
      } else if (scheme != WorkloadScheme::kClusterBox) {
        rasterTriangle(a, b, d, width, height, local);
      }
    }
  }
  if (cluster_box) rasterBox(bx_lo, by_lo, bx_hi, by_hi, width, height, local);
  mergeSpans(local);
  if (local.empty() && load > 0.0) {
    // Loaded but covering no pixel centre (a sub-pixel cluster): its centroid's pixel. Rare, so
    // the centroid is summed only here.
    double cx = 0.0, cy = 0.0;
    for (const auto& cn : cells)
      for (pvr::NodeId v : cn) cx += px[v].x, cy += px[v].y;
    const double k = 4.0 * static_cast<double>(cells.size());
    const int x = static_cast<int>(std::floor(cx / k)), y = static_cast<int>(std::floor(cy / k));
    if (x >= 0 && x < width && y >= 0 && y < height) local.push_back({y, x, x + 1});
  }
  return load;
}

std::vector<PixelPoint> pixelPoints(std::span<const pvr::Vec3> positions, const pvr::Camera& camera) {
  std::vector<PixelPoint> px(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) {
    const pvr::ScreenPoint s = camera.project(positions[v]);
    px[v] = {camera.pixelX(s.u), camera.pixelY(s.v)};
  }
  return px;
}

}  // namespace

ClusterWorkload clusterWorkload(ClusterId self, std::span<const pvr::Vec3> positions,
                                std::span<const std::array<pvr::NodeId, 4>> cells,
                                std::span<const std::array<ClusterId, 4>> neighbor_cluster,
                                std::span<const std::uint8_t> fold_faces, std::span<const std::uint8_t> inverted,
                                const pvr::Camera& camera, WorkloadScheme scheme) {
  if (scheme == WorkloadScheme::kExact)
    throw std::invalid_argument("clusterWorkload: the exact scheme needs the renderer's intersection counts");
  if (neighbor_cluster.size() != cells.size())
    throw std::invalid_argument("clusterWorkload: " + std::to_string(neighbor_cluster.size()) +
                                " neighbour rows for " + std::to_string(cells.size()) + " cells");
  if (!fold_faces.empty() && fold_faces.size() != 4 * cells.size())
    throw std::invalid_argument("clusterWorkload: " + std::to_string(fold_faces.size()) + " fold flags for " +
                                std::to_string(cells.size()) + " cells");
  if (!inverted.empty() && inverted.size() != cells.size())
    throw std::invalid_argument("clusterWorkload: " + std::to_string(inverted.size()) + " inverted flags for " +
                                std::to_string(cells.size()) + " cells");
  const std::vector<PixelPoint> px = pixelPoints(positions, camera);
  ClusterWorkload out;
  auto surface = [&](size_t i, int f) {
    return neighbor_cluster[i][f] != self || (!fold_faces.empty() && fold_faces[4 * i + static_cast<size_t>(f)] != 0);
  };
  auto flipped = [&](size_t i) { return !inverted.empty() && inverted[i] != 0; };
  out.load = measureCluster(cells, px, surface, flipped, scheme, camera.width(), camera.height(), out.footprint);
  return out;
}

Workload assembleWorkload(int width, int height, WorkloadScheme scheme, std::vector<double> cluster_load,
                          std::vector<std::int64_t> span_offsets, std::vector<pvr::PixelSpan> spans,
                          std::span<const std::uint32_t> intersections, std::vector<double> recycled) {
  const size_t num_pixels = static_cast<size_t>(width) * height;
  if (span_offsets.size() != cluster_load.size() + 1 || span_offsets.back() != static_cast<std::int64_t>(spans.size()))
    throw std::invalid_argument("assembleWorkload: span offsets do not match the clusters and spans");
  if (scheme == WorkloadScheme::kExact && intersections.size() != num_pixels)
    throw std::invalid_argument("computeWorkload: the exact scheme needs " + std::to_string(num_pixels) +
                                " per-pixel intersection counts, got " + std::to_string(intersections.size()));
  Workload w;
  w.width = width;
  w.height = height;
  w.scheme = scheme;
  w.cluster_load = std::move(cluster_load);
  w.span_offsets = std::move(span_offsets);
  w.spans = std::move(spans);
  w.pixel_load = std::move(recycled);
  w.pixel_load.resize(num_pixels);  // old values stay where the buffer was large enough: all are overwritten
  if (scheme == WorkloadScheme::kExact) {
    for (size_t i = 0; i < num_pixels; ++i) w.pixel_load[i] = intersections[i];
    return w;
  }
  // Each footprint spreads its load uniformly over its pixels, added through a difference array per
  // row (cost Σ footprint rows); `cover` counts footprints exactly so that round-off of the running
  // sum cannot leave a ghost load where no footprint is. The spans are first bucketed by row,
  // keeping cluster order within a row, so one row's arrays (in cache) serve at a time and every
  // pixel gets the same additions in the same order as with whole-image arrays.
  struct RowSpan {
    int x0, x1;
    double density;
  };
  std::vector<std::int64_t> row_start(static_cast<size_t>(height) + 1, 0);
  for (const pvr::PixelSpan& s : w.spans) {
    if (s.y < 0 || s.y >= height || s.x0 < 0 || s.x1 > width || s.x0 >= s.x1)
      throw std::invalid_argument("assembleWorkload: a footprint span lies outside the image");
    ++row_start[static_cast<size_t>(s.y) + 1];
  }
  for (int y = 0; y < height; ++y) row_start[y + 1] += row_start[y];
  std::vector<RowSpan> by_row(w.spans.size());
  std::vector<std::int64_t> next(row_start.begin(), row_start.end() - 1);
  for (ClusterId c = 0; c < w.numClusters(); ++c) {
    const auto footprint = w.footprint(c);
    std::int64_t pixels = 0;
    for (const pvr::PixelSpan& s : footprint) pixels += s.x1 - s.x0;
    if (pixels == 0) continue;
    const double density = w.cluster_load[c] / static_cast<double>(pixels);
    for (const pvr::PixelSpan& s : footprint) by_row[next[s.y]++] = {s.x0, s.x1, density};
  }
  // Only [lo, hi) of a row, its spans' extent, can be loaded: left of it no footprint has begun,
  // right of it every one has ended (cover is back to 0), so those pixels are 0 as a scan of the
  // whole row would make them. The arrays are zeroed back where the row touched them.
  std::vector<double> diff(static_cast<size_t>(width) + 1, 0.0);
  std::vector<std::int32_t> cover(diff.size(), 0);
  for (int y = 0; y < height; ++y) {
    double* out = w.pixel_load.data() + static_cast<size_t>(y) * width;
    int lo = width, hi = 0;
    for (std::int64_t i = row_start[y]; i < next[y]; ++i) {
      const RowSpan& r = by_row[i];
      diff[r.x0] += r.density;
      diff[r.x1] -= r.density;
      ++cover[r.x0];
      --cover[r.x1];
      lo = std::min(lo, r.x0), hi = std::max(hi, r.x1);
    }
    if (lo >= hi) {
      std::fill(out, out + width, 0.0);
      continue;
    }
    std::fill(out, out + lo, 0.0);
    double run = 0.0;
    std::int32_t covered = 0;
    for (int x = lo; x < hi; ++x) {
      run += diff[x];
      covered += cover[x];
      out[x] = covered > 0 ? std::max(run, 0.0) : 0.0;
      diff[x] = 0.0;
      cover[x] = 0;
    }
    diff[hi] = 0.0;
    cover[hi] = 0;
    std::fill(out + hi, out + width, 0.0);
  }
  return w;
}

Workload computeWorkload(const pvr::TetMesh& mesh, const Clustering& clustering, const pvr::Camera& camera,
                         WorkloadScheme scheme, std::span<const std::uint32_t> intersections,
                         std::optional<std::span<const std::uint8_t>> inverted) {
  const int width = camera.width(), height = camera.height();
  const size_t num_pixels = static_cast<size_t>(width) * height;
  if (scheme == WorkloadScheme::kExact && intersections.size() != num_pixels)
    throw std::invalid_argument("computeWorkload: the exact scheme needs " + std::to_string(num_pixels) +
                                " per-pixel intersection counts, got " + std::to_string(intersections.size()));
  std::vector<std::uint8_t> own_flags;
  if (!inverted) {
    own_flags = pvr::invertedCells(mesh);
    inverted = std::span<const std::uint8_t>(own_flags);
  }
  if (!inverted->empty() && inverted->size() != static_cast<size_t>(mesh.numCells()))
    throw std::invalid_argument("computeWorkload: " + std::to_string(inverted->size()) + " inverted flags for " +
                                std::to_string(mesh.numCells()) + " cells");
  const ClusterId n = clustering.numClusters();
  std::vector<double> cluster_load(n, 0.0);
  std::vector<std::int64_t> span_offsets(static_cast<size_t>(n) + 1, 0);
  std::vector<pvr::PixelSpan> spans;

  // Project every node once; a cluster reads its cells' nodes by global id.
  const std::vector<PixelPoint> px = pixelPoints(mesh.positions(), camera);
  std::vector<std::array<pvr::NodeId, 4>> cells;
  std::vector<pvr::PixelSpan> local;
  // Fold faces count as cluster surface (see clusterWorkload).
  const std::vector<std::uint8_t> fold = mesh.foldFaceFlags();
  for (ClusterId c = 0; c < n; ++c) {
    const auto& ids = clustering.clusters[c].cells;
    cells.resize(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) cells[i] = mesh.cellNodes(ids[i]);
    auto external = [&](size_t i, int f) {
      const pvr::CellId nb = mesh.neighbor(ids[i], f);
      return nb == pvr::kNoCell || clustering.cluster_of_cell[nb] != c ||
             (!fold.empty() && fold[static_cast<size_t>(ids[i]) * 4 + static_cast<size_t>(f)] != 0);
    };
    auto flipped = [&](size_t i) { return !inverted->empty() && (*inverted)[static_cast<size_t>(ids[i])] != 0; };
    cluster_load[c] = measureCluster(cells, px, external, flipped, scheme, width, height, local);
    spans.insert(spans.end(), local.begin(), local.end());
    span_offsets[c + 1] = static_cast<std::int64_t>(spans.size());
  }
  return assembleWorkload(width, height, scheme, std::move(cluster_load), std::move(span_offsets), std::move(spans),
                          intersections);
}

}  // namespace remap
