// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The sequential renderer, one call per frame: render() draws a set of pixels of the camera's
// image from a mesh (all of it, or a chunk's SubMesh) and returns the image with the counters
// the load balancer and the benchmarks read. Read render.cpp first: it is the outline
// (project nodes -> scan-convert entry faces -> walk and composite each pixel's ray).
//
// Counters: samples = ray-cell intersections (cell segments handed to the integrator);
// segments = ray segments, i.e. walks started from an entry face (one per pixel for a convex
// mesh, more where a ray leaves and re-enters); steps = exit-face tests; lost_rays = walks that
// hit the step bound or found no exit face (0 for a conforming mesh); recast_rays = pixels with a
// lost walk, drawn again cell by cell (recast.h), whose counters then count the recast.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/integrator.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace pvr {

// Pixels [x0, x1) of row y.
struct PixelSpan {
  int y = 0, x0 = 0, x1 = 0;
};

// The render walks the image in square tiles of this many pixels a side, row of tiles by row of
// tiles: neighbouring rays cross mostly the same cells, so each ray finds in cache what the ray
// before it brought in. (In rows, on a mesh of millions of cells, a row of rays needs more cells
// than the cache holds before the next row comes back to them.)
inline constexpr int kTilePixels = 16;
// The same pixels cut at the tiles' column boundaries and ordered tile by tile, in the render's
// order (rows inside a tile top to bottom), for a PixelSource that hands out spans.
std::vector<PixelSpan> inTileOrder(std::span<const PixelSpan> spans);
// Whether two spans of a list in tile order lie in the same tile.
inline bool sameTile(const PixelSpan& a, const PixelSpan& b) {
  return a.y / kTilePixels == b.y / kTilePixels && a.x0 / kTilePixels == b.x0 / kTilePixels;
}

class PixelSet {
 public:
  static PixelSet fullFrame(int width, int height) { return rectangle(0, 0, width, height); }
  // [x0, x1) x [y0, y1).
  static PixelSet rectangle(int x0, int y0, int x1, int y1);
  static PixelSet fromSpans(std::vector<PixelSpan> spans) { return PixelSet(std::move(spans)); }
  std::span<const PixelSpan> spans() const { return _spans; }
  std::int64_t size() const;

 private:
  explicit PixelSet(std::vector<PixelSpan> spans) : _spans(std::move(spans)) {}
  std::vector<PixelSpan> _spans;
};

// Hands a render its pixels batch by batch, for a caller that decides the order while the frame
// renders: under MPI, ranks that finish early take over pixels other ranks would draw
// (parallel/pixel_sharing.h). Pixels outside the render's PixelSet are skipped; pixels of the set
// a source never hands out stay zero.
class PixelSource {
 public:
  virtual ~PixelSource() = default;
  // The next batch of spans (replacing `batch`'s contents); false when there is none. `samples`
  // is the number of ray-cell intersections rendered so far, so that a source can charge each
  // batch its load.
  virtual bool next(std::int64_t samples, std::vector<PixelSpan>& batch) = 0;
};

struct RenderOptions {
  IntegratorSpec integrator;
  double ert = 1.0;                  // early ray termination threshold; 1 = off
  std::optional<ValueRange> range;   // transfer-function range; default: the mesh's value range
  bool count_intersections = false;  // fill RenderResult::intersections and ::segment_counts
  bool record_depth = false;         // fill RenderResult::entry_depth
  std::optional<bool> convex;        // skip boundaryIsConvex when the caller knows
  // For a volume cut out of a bigger mesh (a rank's clusters): `inverted` replaces
  // invertedCells(mesh), which a cut-out cannot decide alone at its cut faces (give the whole
  // mesh's flags, or an empty span for none); `cut_faces` (4 bytes per cell, non-zero on a face
  // whose neighbour exists in the whole mesh but not here) makes the renderer list every cut face a
  // ray had to cross (RenderResult::cut_crossings): a cell the volume needed but does not hold.
  std::optional<std::span<const std::uint8_t>> inverted;
  std::span<const std::uint8_t> cut_faces;
  // Threads that share the frame's pixel rows; the image and every counter are the same for any
  // number (each pixel is a function of its own ray).
  int threads = 1;
  // Null: every pixel of the set, in blocks of rows shared by the threads. A source is called from
  // one thread only: with one the render uses one thread.
  PixelSource* source = nullptr;
};

struct RenderStats {
  std::int64_t pixels = 0;  // pixels asked for
  std::int64_t rays = 0;    // pixels with at least one entry
  std::int64_t samples = 0;
  std::int64_t segments = 0;
  std::int64_t steps = 0;
  std::int64_t lost_rays = 0;
  std::int64_t recast_rays = 0;
  std::int64_t terminated_rays = 0;  // stopped by ert
  // adaptive integration: segments that took the corrected and the exact rule (the others took
  // midpoint), and the
  // largest of the pixels' error bounds (their mean comes from RenderResult::error_bounds, summed
  // in pixel order, so that it is the same for any number of threads).
  std::int64_t corrected_segments = 0;
  std::int64_t exact_segments = 0;
  double error_bound_max = 0.0;
  bool convex = false;
  double setup_s = 0.0;  // projection + entry faces
  double walk_s = 0.0;   // traversal + compositing

  // Adds the ray counters of more rays (another thread's, or pixels drawn again); pixels asked
  // for, convex and the times stay.
  void addRays(const RenderStats& more) {
    rays += more.rays, samples += more.samples, segments += more.segments, steps += more.steps;
    lost_rays += more.lost_rays, recast_rays += more.recast_rays, terminated_rays += more.terminated_rays;
    exact_segments += more.exact_segments, corrected_segments += more.corrected_segments;
    error_bound_max = std::max(error_bound_max, more.error_bound_max);
  }
};

struct RenderResult {
  Image image;  // the camera's full size; pixels outside the set stay zero
  RenderStats stats;
  std::vector<std::uint32_t> intersections;   // ray-cell intersections per pixel, when asked for
  std::vector<std::uint32_t> segment_counts;  // ray segments (walks) per pixel, when asked for
  // Where each pixel's ray enters the volume, when asked for: its distance from the eye
  // (perspective) or from the plane the rays start on (orthographic); NaN where it misses.
  std::vector<float> entry_depth;
  std::vector<float> error_bounds;            // adaptive integration: each pixel's error bound (per channel)
  std::vector<CellFace> cut_crossings;        // distinct cut faces rays entered or left through, sorted
  std::vector<std::int64_t> cut_pixels;       // the pixels (y · width + x) whose rays did, sorted
};

// The mesh needs face adjacency. Throws std::invalid_argument on bad pixels or options.
RenderResult render(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
                    const PixelSet& pixels);
// The same, drawn in `canvas`'s storage (reset to the camera's size): a caller that renders
// frame after frame passes the last frame's image back and its pages are not faulted in again.
RenderResult render(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
                    const PixelSet& pixels, Image canvas);

}  // namespace pvr
