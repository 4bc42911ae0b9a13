// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The frame driver: the steps of Koyamada's algorithm in order, each under its banner.
#include "renderer/render.h"

#include <algorithm>
#include <limits>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "renderer/recast.h"
#include "renderer/thread_ranges.h"
#include "renderer/traversal.h"

namespace pvr {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The recast grid, built by the first thread whose pixel needs it (most frames: none).
class SharedRecast {
 public:
  explicit SharedRecast(const ProjectedMesh& projected) : _projected(projected) {}
  const RecastGrid& get() {
    std::call_once(_once, [this] { _grid.emplace(_projected); });
    return *_grid;
  }

 private:
  const ProjectedMesh& _projected;
  std::once_flag _once;
  std::optional<RecastGrid> _grid;
};

// Tiles of kTilePixels handed out to the rendering threads in turn.
class TileQueue final : public PixelSource {
 public:
  TileQueue(int width, int height) : _width(width), _height(height), _tiles_x((width + kTilePixels - 1) / kTilePixels) {}
  bool next(std::int64_t, std::vector<PixelSpan>& batch) override {
    const std::int64_t tile = _next.fetch_add(1, std::memory_order_relaxed);
    const int y0 = static_cast<int>(tile / _tiles_x) * kTilePixels, x0 = static_cast<int>(tile % _tiles_x) * kTilePixels;
    batch.clear();
    if (y0 >= _height) return false;
    for (int y = y0; y < std::min(_height, y0 + kTilePixels); ++y) batch.push_back({y, x0, std::min(_width, x0 + kTilePixels)});
    return true;
  }

 private:
  const int _width, _height;
  const std::int64_t _tiles_x;
  std::atomic<std::int64_t> _next{0};
};

// What the per-pixel loops share.
struct FrameContext {
  const Camera& camera;
  const ProjectedMesh& projected;
  const EntryTable& entries;
  const Integrator& integrator;
  const std::vector<std::uint8_t>& mask;
  bool count_intersections;
  bool record_depth;
  const std::uint8_t* cut_faces;  // nullptr: the volume is the whole mesh
  const std::vector<std::uint8_t>& fold_pixels;  // foldPixels (recast.h); empty when the mesh does not fold
  SharedRecast& recast;
  const double* cell_values;  // cell data rendered constant (TetMesh::cellValues); nullptr: per node

  // Cell data rendered constant: the segment's scalar is its cell's own value at both ends, not
  // the node values the walk interpolated.
  void takeCellValue(Segment& segment) const { segment.s_in = segment.s_out = cell_values[segment.cell]; }

  // A straight line crosses each convex cell at most once.
  std::int64_t maxSteps() const { return static_cast<std::int64_t>(projected.mesh().numCells()) + 1; }
};

// What one thread adds up; the image and the per-pixel counts it writes in place (its own pixels).
struct ThreadTally {
  RenderStats stats;
  std::vector<CellFace> cut_crossings;
  std::vector<std::int64_t> cut_pixels;
};

void finishPixel(const FrameContext& frame, std::int64_t pixel, const RayColor& colour, std::int64_t crossed,
                 std::int64_t walks, RenderResult& result, RenderStats& stats) {
  stats.samples += crossed;
  stats.segments += walks;
  if (!result.error_bounds.empty()) {
    // Rounded up, so the float never claims less than the ray's bound.
    const auto bound = static_cast<float>(colour.bound);
    result.error_bounds[pixel] = static_cast<double>(bound) < colour.bound ? std::nextafter(bound, 1.0f) : bound;
    stats.exact_segments += colour.exact_segments;
    stats.corrected_segments += colour.corrected_segments;
    stats.error_bound_max = std::max(stats.error_bound_max, colour.bound);
  }
  if (frame.count_intersections) {
    result.intersections[pixel] = static_cast<std::uint32_t>(crossed);
    result.segment_counts[pixel] = static_cast<std::uint32_t>(walks);
  }
  const int width = frame.camera.width();
  float* out = result.image.pixel(static_cast<int>(pixel % width), static_cast<int>(pixel / width));
  out[0] = static_cast<float>(colour.r);
  out[1] = static_cast<float>(colour.g);
  out[2] = static_cast<float>(colour.b);
  out[3] = static_cast<float>(colour.a);
}

// One ray at a time, each of its walks to the end, in the source's order (tiles: consecutive rays
// reuse the cells the previous one brought into cache). (Interleaving several rays to overlap
// their dependent loads was tried and was slower: the meshes fit in cache and the walker's
// state then lives in memory instead of registers.)
template <IntegratorSpec::Kind kKind, bool kPerspective, bool kCellValues>
void walkOneByOne(const FrameContext& frame, PixelSource& source, RenderResult& result, ThreadTally& tally) {
  RenderStats& stats = tally.stats;
  const int width = frame.camera.width();
  const std::vector<std::uint8_t>& fold_pixels = frame.fold_pixels;
  std::vector<Segment> recast_segments;
  std::vector<PixelSpan> batch;
  while (source.next(stats.samples, batch)) {
    for (const PixelSpan& span : batch) {
      const int y = span.y;
      if (y < 0 || y >= frame.camera.height() || span.x0 < 0 || span.x1 > width)
        throw std::invalid_argument("render: the pixel source handed out a span outside the image (row " +
                                    std::to_string(y) + ")");
      for (int x = span.x0; x < span.x1; ++x) {
        const std::int64_t pixel = static_cast<std::int64_t>(y) * width + x;
        if (!frame.mask[pixel]) continue;
        const auto hits = frame.entries.at(pixel);
        if (hits.empty()) continue;
        ++stats.rays;
        const ScreenPoint q = frame.camera.pixelCenter(x, y);
        const double length_scale = kPerspective ? frame.camera.rayLengthScale(q) * frame.camera.eyeDistance() : 1.0;
        RayColor colour;
        std::int64_t crossed = 0, walks = 0;
        const size_t cuts_before = tally.cut_crossings.size();
        // recast: the ray crosses a fold of the mesh, a walk got lost or went back, or it began
        // before the last one ended (parts of the mesh pressed through each other: the two walks'
        // cells interleave in depth, and compositing them one walk after the other gets the order
        // wrong).
        bool going = true, recast_pixel = !fold_pixels.empty() && fold_pixels[pixel];
        double walk_end = -INFINITY;  // the furthest t a walk reached, in the walk's units
        for (const EntryHit& hit : hits) {
          if (!going) break;
          ++walks;
          if (walks > 1 && hit.t < walk_end - 1e-9 * std::fabs(walk_end)) recast_pixel = true;
          CellWalker walker(frame.projected, q, hit, frame.maxSteps());
          Segment segment;
          ExactCarry carry;
          while (walker.next(segment)) {
            ++crossed;
            if constexpr (kPerspective) perspectiveSegment(segment, length_scale);
            if constexpr (kCellValues) frame.takeCellValue(segment);
            if (!frame.integrator.addAs<kKind>(segment, colour, carry)) {
              going = false;
              ++stats.terminated_rays;
              break;
            }
          }
          stats.steps += walker.steps();
          stats.lost_rays += walker.lost();
          walk_end = std::max(walk_end, walker.depth());
          recast_pixel = recast_pixel || walker.lost() || walker.backward();
          if (frame.cut_faces) {
            // The ray came in from, or goes on into, a cell this volume does not hold.
            if (frame.cut_faces[hit.cell * 4 + hit.face]) tally.cut_crossings.push_back({hit.cell, hit.face});
            const CellFace out = walker.exitFace();
            if (going && !walker.lost() && out.cell != kNoCell && frame.cut_faces[out.cell * 4 + out.face])
              tally.cut_crossings.push_back(out);
          }
        }
        if (recast_pixel) {  // the whole ray again, cell by cell (recast.h)
          const RecastGrid& recast = frame.recast.get();
          recast.segments(q, x, y, recast_segments);
          if (frame.cut_faces) recast.cutCrossings(q, x, y, frame.cut_faces, tally.cut_crossings);
          colour = RayColor{};
          crossed = 0;
          walks = 1;
          ++stats.recast_rays;
          if (!going) --stats.terminated_rays;
          for (Segment segment : recast_segments) {
            ++crossed;
            if constexpr (kPerspective) perspectiveSegment(segment, length_scale);
            if constexpr (kCellValues) frame.takeCellValue(segment);
            ExactCarry carry;  // segments may overlap: none continues another
            if (!frame.integrator.addAs<kKind>(segment, colour, carry)) {
              ++stats.terminated_rays;
              break;
            }
          }
        }
        if (tally.cut_crossings.size() != cuts_before) tally.cut_pixels.push_back(pixel);
        // The first entry's t as the walk has it (-1/depth in perspective, traversal.h); the table
        // keeps no t for a pixel of one entry, so it is recomputed, only when asked for.
        if (frame.record_depth) {
          const double t = entryDepth(frame.projected, q, *hits.begin());
          result.entry_depth[pixel] = static_cast<float>(kPerspective ? length_scale * (-1.0 / t) : t);
        }
        finishPixel(frame, pixel, colour, crossed, walks, result, stats);
      }
    }
  }
}

// The walk loop compiled for the frame's integrator, camera and kind of scalar, so that the walk
// of node data does not test for cell values at every segment.
template <IntegratorSpec::Kind kKind>
void walkFor(const FrameContext& frame, bool perspective, PixelSource& source, RenderResult& result, ThreadTally& tally) {
  const bool cells = frame.cell_values != nullptr;
  if (perspective) {
    if (cells) walkOneByOne<kKind, true, true>(frame, source, result, tally);
    else walkOneByOne<kKind, true, false>(frame, source, result, tally);
  } else {
    if (cells) walkOneByOne<kKind, false, true>(frame, source, result, tally);
    else walkOneByOne<kKind, false, false>(frame, source, result, tally);
  }
}

}  // namespace

std::vector<PixelSpan> inTileOrder(std::span<const PixelSpan> spans) {
  std::vector<PixelSpan> pieces;
  pieces.reserve(spans.size());
  for (const PixelSpan& s : spans) {
    for (int x = s.x0; x < s.x1;) {
      const int end = std::min(s.x1, (x / kTilePixels + 1) * kTilePixels);
      pieces.push_back({s.y, x, end});
      x = end;
    }
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const PixelSpan& a, const PixelSpan& b) {
    const int ta = a.y / kTilePixels, tb = b.y / kTilePixels;
    if (ta != tb) return ta < tb;
    const int ca = a.x0 / kTilePixels, cb = b.x0 / kTilePixels;
    if (ca != cb) return ca < cb;
    return a.y != b.y ? a.y < b.y : a.x0 < b.x0;
  });
  return pieces;
}

PixelSet PixelSet::rectangle(int x0, int y0, int x1, int y1) {
  std::vector<PixelSpan> spans;
  if (x1 > x0) {
    for (int y = y0; y < y1; ++y) spans.push_back({y, x0, x1});
  }
  return PixelSet(std::move(spans));
}

std::int64_t PixelSet::size() const {
  std::int64_t n = 0;
  for (const PixelSpan& s : _spans) n += std::max(0, s.x1 - s.x0);
  return n;
}

RenderResult render(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
                    const PixelSet& pixels) {
  return render(mesh, camera, tf, options, pixels, Image());
}

RenderResult render(const TetMesh& mesh, const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
                    const PixelSet& pixels, Image canvas) {
  if (!mesh.hasAdjacency())
    throw std::invalid_argument("render: the mesh has no face adjacency (run buildFaceAdjacency)");
  const int width = camera.width(), height = camera.height();
  RenderResult result;
  canvas.reset(width, height);
  result.image = std::move(canvas);
  RenderStats& stats = result.stats;
  const auto start = std::chrono::steady_clock::now();

  // ---- 1. the pixels to render --------------------------------------------------------------
  std::vector<std::uint8_t> mask(static_cast<size_t>(width) * height, 0);
  for (const PixelSpan& s : pixels.spans()) {
    if (s.y < 0 || s.y >= height || s.x0 < 0 || s.x1 > width) {
      throw std::invalid_argument("render: pixel span (row " + std::to_string(s.y) + ", " + std::to_string(s.x0) +
                                  ".." + std::to_string(s.x1) + ") outside the " + std::to_string(width) + "x" +
                                  std::to_string(height) + " image");
    }
    for (int x = s.x0; x < s.x1; ++x) {
      std::uint8_t& m = mask[static_cast<size_t>(s.y) * width + x];
      stats.pixels += m == 0;
      m = 1;
    }
  }

  // ---- 2. nodes in the camera frame, entry faces scan-converted ---------------------------------
  if (!options.cut_faces.empty() && options.cut_faces.size() != static_cast<size_t>(mesh.numCells()) * 4)
    throw std::invalid_argument("render: cut_faces needs 4 entries per cell");
  std::vector<std::uint8_t> inverted;
  if (!options.inverted) {
    inverted = invertedCells(mesh);
  } else if (!options.inverted->empty()) {
    if (options.inverted->size() != static_cast<size_t>(mesh.numCells()))
      throw std::invalid_argument("render: inverted needs one entry per cell");
    inverted.assign(options.inverted->begin(), options.inverted->end());
  }
  const ProjectedMesh projected(mesh, camera, std::move(inverted));
  stats.convex = options.convex ? *options.convex : boundaryIsConvex(mesh);
  EntryTable entries;
  entries.build(projected, mask);
  const ScalarTransfer transfer(tf, options.range ? *options.range : mesh.valueRange());
  const Integrator integrator(transfer, options.integrator, options.ert);
  if (integrator.kind() == IntegratorSpec::Kind::kAdaptive) result.error_bounds.assign(mask.size(), 0.0f);
  if (options.count_intersections) {
    result.intersections.assign(mask.size(), 0);
    result.segment_counts.assign(mask.size(), 0);
  }
  if (options.record_depth) result.entry_depth.assign(mask.size(), std::numeric_limits<float>::quiet_NaN());
  stats.setup_s = secondsSince(start);

  // ---- 3. per pixel: walk from each entry, front to back, and composite ------------------------
  // Every pixel is a function of its own ray only, so rows can go to any thread in any order: the
  // image and the counts are the same for any number of threads.
  const auto walk_start = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> fold_pixels = foldPixels(projected);
  SharedRecast recast(projected);
  const FrameContext frame{camera,
                           projected,
                           entries,
                           integrator,
                           mask,
                           options.count_intersections,
                           options.record_depth,
                           options.cut_faces.empty() ? nullptr : options.cut_faces.data(),
                           fold_pixels,
                           recast,
                           mesh.cellValues().empty() ? nullptr : mesh.cellValues().data()};
  const bool perspective = camera.perspective();
  TileQueue tiles(width, height);
  PixelSource& source = options.source ? *options.source : tiles;
  auto walk = [&](ThreadTally& tally) {
    switch (integrator.kind()) {
      case IntegratorSpec::Kind::kMidpoint: walkFor<IntegratorSpec::Kind::kMidpoint>(frame, perspective, source, result, tally); break;
      case IntegratorSpec::Kind::kSamples: walkFor<IntegratorSpec::Kind::kSamples>(frame, perspective, source, result, tally); break;
      case IntegratorSpec::Kind::kExact: walkFor<IntegratorSpec::Kind::kExact>(frame, perspective, source, result, tally); break;
      case IntegratorSpec::Kind::kAdaptive: walkFor<IntegratorSpec::Kind::kAdaptive>(frame, perspective, source, result, tally); break;
    }
  };
  const int threads = options.source ? 1 : std::clamp(options.threads, 1, std::max(1, height));
  std::vector<ThreadTally> tallies(static_cast<size_t>(threads));
  runOnThreads(threads, [&](int t) { walk(tallies[t]); });
  for (const ThreadTally& t : tallies) {
    stats.addRays(t.stats);
    result.cut_crossings.insert(result.cut_crossings.end(), t.cut_crossings.begin(), t.cut_crossings.end());
    result.cut_pixels.insert(result.cut_pixels.end(), t.cut_pixels.begin(), t.cut_pixels.end());
  }
  stats.walk_s = secondsSince(walk_start);
  auto& cuts = result.cut_crossings;
  std::sort(cuts.begin(), cuts.end(), [](const CellFace& a, const CellFace& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.face < b.face;
  });
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::sort(result.cut_pixels.begin(), result.cut_pixels.end());
  return result;
}

}  // namespace pvr
