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

Workload computeWorkload(const pvr::TetMesh& mesh, const Clustering& clustering, const pvr::Camera& camera,
                         WorkloadScheme scheme, std::span<const std::uint32_t> intersections) {
  const int width = camera.width(), height = camera.height();
  const size_t num_pixels = static_cast<size_t>(width) * height;
  if (scheme == WorkloadScheme::kExact && intersections.size() != num_pixels)
    throw std::invalid_argument("computeWorkload: the exact scheme needs " + std::to_string(num_pixels) +
                                " per-pixel intersection counts, got " + std::to_string(intersections.size()));
  Workload w;
  w.width = width;
  w.height = height;
  w.scheme = scheme;
  const ClusterId n = clustering.numClusters();
  w.cluster_load.assign(n, 0.0);
  w.span_offsets.assign(static_cast<size_t>(n) + 1, 0);

  // ---- project every node once ----
  std::vector<PixelPoint> px(mesh.numNodes());
  for (pvr::NodeId v = 0; v < mesh.numNodes(); ++v) {
    const pvr::ScreenPoint s = camera.project(mesh.position(v));
    px[v] = {camera.pixelX(s.u), camera.pixelY(s.v)};
  }
  const pvr::Vec3 dir = camera.direction();
  const bool estimate = scheme != WorkloadScheme::kExact;
  std::vector<double> diff(estimate ? static_cast<size_t>(width + 1) * height : 0, 0.0);
  std::vector<std::int32_t> cover(diff.size(), 0);  // footprints over each pixel, exact
  std::vector<pvr::PixelSpan> local;

  for (ClusterId c = 0; c < n; ++c) {
    local.clear();
    double load = 0.0;
    double bx_lo = INFINITY, by_lo = INFINITY, bx_hi = -INFINITY, by_hi = -INFINITY;
    double cx = 0.0, cy = 0.0;
    for (pvr::CellId cell : clustering.clusters[c].cells) {
      for (pvr::NodeId v : mesh.cellNodes(cell)) {
        bx_lo = std::min(bx_lo, px[v].x), bx_hi = std::max(bx_hi, px[v].x);
        by_lo = std::min(by_lo, px[v].y), by_hi = std::max(by_hi, px[v].y);
        cx += px[v].x, cy += px[v].y;
      }
      for (int f = 0; f < 4; ++f) {
        const auto fn = mesh.faceNodes(cell, f);
        const pvr::Vec3& p0 = mesh.position(fn[0]);
        const pvr::Vec3 normal = pvr::cross(mesh.position(fn[1]) - p0, mesh.position(fn[2]) - p0);
        if (!(pvr::dot(normal, dir) < 0.0)) continue;  // back-facing or edge-on
        const PixelPoint &a = px[fn[0]], &b = px[fn[1]], &d = px[fn[2]];
        load += 0.5 * std::abs((b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x));
        const pvr::CellId nb = mesh.neighbor(cell, f);
        const bool external = nb == pvr::kNoCell || clustering.cluster_of_cell[nb] != c;
        if (!external) continue;
        if (scheme == WorkloadScheme::kCellBox) {
          rasterBox(std::min({a.x, b.x, d.x}), std::min({a.y, b.y, d.y}), std::max({a.x, b.x, d.x}),
                    std::max({a.y, b.y, d.y}), width, height, local);
        } else if (scheme != WorkloadScheme::kClusterBox) {
          rasterTriangle(a, b, d, width, height, local);
        }
      }
    }
    if (scheme == WorkloadScheme::kClusterBox) rasterBox(bx_lo, by_lo, bx_hi, by_hi, width, height, local);
    mergeSpans(local);
    if (local.empty() && load > 0.0) {
      const double k = 4.0 * static_cast<double>(clustering.clusters[c].cells.size());
      const int x = static_cast<int>(std::floor(cx / k)), y = static_cast<int>(std::floor(cy / k));
      if (x >= 0 && x < width && y >= 0 && y < height) local.push_back({y, x, x + 1});
    }
    w.cluster_load[c] = load;
    std::int64_t pixels = 0;
    for (const pvr::PixelSpan& s : local) pixels += s.x1 - s.x0;
    if (estimate && pixels > 0) {
      const double density = load / static_cast<double>(pixels);
      for (const pvr::PixelSpan& s : local) {
        diff[static_cast<size_t>(s.y) * (width + 1) + s.x0] += density;
        diff[static_cast<size_t>(s.y) * (width + 1) + s.x1] -= density;
        ++cover[static_cast<size_t>(s.y) * (width + 1) + s.x0];
        --cover[static_cast<size_t>(s.y) * (width + 1) + s.x1];
      }
    }
    w.spans.insert(w.spans.end(), local.begin(), local.end());
    w.span_offsets[c + 1] = static_cast<std::int64_t>(w.spans.size());
  }

  // ---- the load image ----
  w.pixel_load.assign(num_pixels, 0.0);
  if (estimate) {
    for (int y = 0; y < height; ++y) {
      double run = 0.0;
      std::int32_t covered = 0;
      for (int x = 0; x < width; ++x) {
        run += diff[static_cast<size_t>(y) * (width + 1) + x];
        covered += cover[static_cast<size_t>(y) * (width + 1) + x];
        // Round-off of the running sum must not leave a ghost load where no footprint is.
        w.pixel_load[static_cast<size_t>(y) * width + x] = covered > 0 ? std::max(run, 0.0) : 0.0;
      }
    }
  } else {
    for (size_t i = 0; i < num_pixels; ++i) w.pixel_load[i] = intersections[i];
  }
  return w;
}

}  // namespace remap
