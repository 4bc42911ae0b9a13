// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The transfer function: colour and extinction as piecewise-linear functions of the normalised
// scalar t = (s - min) / (max - min), clamped to [0, 1] (t = 0 when the range is empty). Opacity is
// an extinction coefficient sigma per unit world length, not a per-sample alpha, so images do not
// depend on how finely a ray is sampled: a piece of length dt at constant sigma has
// alpha = 1 - exp(-sigma dt). Outside its first and last control points the function is constant.
//
// Text format (readFile), one control point per line, '#' starts a comment, blank lines ignored:
//     # t    r    g    b    sigma
//     0.0   0    0    1    0
//     1.0   1    0    0    0.6
// t strictly increasing in [0, 1], r g b in [0, 1], sigma in [0, 1e15]; at least one point.
// Errors throw TransferFunctionError "file:line: what".
//
// Presets: "default" is the ramp of datasets/REFERENCE.md (blue, cyan, green, yellow, red at
// t = 0, .25, .5, .75, 1; sigma 0, .02, .10, .60 at t = 0, .05, .25, 1).
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "renderer/fma.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

class TransferFunctionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TfPoint {
  double t = 0.0;
  double r = 0.0, g = 0.0, b = 0.0;
  double sigma = 0.0;
};

// Colour and extinction at one scalar value.
struct TfSample {
  double r = 0.0, g = 0.0, b = 0.0;
  double sigma = 0.0;
};

class TransferFunction {
 public:
  // Throws std::invalid_argument unless the points satisfy the rules of the text format.
  explicit TransferFunction(std::vector<TfPoint> points);

  static TransferFunction preset(const std::string& name);  // throws TransferFunctionError on an unknown name
  static TransferFunction readFile(const std::filesystem::path& path);
  // A preset name (pvr's or ParaView's, paraview_transfer.h), or else a file: ParaView's colour
  // map JSON (.json) or XML (.xml), whose opacities are those of a slab opacity_unit_distance thick,
  // or pvr's text format.
  static TransferFunction load(const std::string& preset_or_path, double opacity_unit_distance = 1.0);
  static std::vector<std::string> presetNames();

  // The largest extinction accepted: optical depths of any mesh stay far from overflow, and no
  // physical medium on any length scale people mesh needs more.
  static constexpr double kMaxSigma = 1e15;

  std::span<const TfPoint> points() const { return _points; }
  TfSample atNormalized(double t) const;
  // Same function with every sigma multiplied by `factor` (>= 0): the image of a mesh scaled by k
  // with extinctions scaled by 1/k is the image of the original.
  TransferFunction scaledExtinction(double factor) const;

 private:
  std::vector<TfPoint> _points;
};

// A transfer function bound to a scalar range: what the integrators evaluate, once or more per
// cell, so evaluation is inline and finds its piece through a table of 64 buckets over t.
class ScalarTransfer {
 public:
  ScalarTransfer(const TransferFunction& tf, ValueRange range);

  double normalize(double s) const {
    const double t = (s - _range.min) * _scale;
    return !(t > 0.0) ? 0.0 : (t > 1.0 ? 1.0 : t);  // NaN maps to 0, never to a bad bucket
  }
  TfSample at(double s) const {
    const double t = normalize(s);
    const std::int16_t piece = _fine_piece[fineBucket(t)];
    if (piece > 0) [[likely]]
      return lerp(static_cast<size_t>(piece), t);
    return atSlow(t);
  }
  // at(s) together with breakpointsBelow(s), sharing the bucket look-up.
  struct Lookup {
    TfSample c;
    int below = -1;
  };
  // Forced inline (with lerp): once or twice per cell of every ray, inside the walk's loop.
  [[gnu::always_inline]] Lookup lookup(double s) const {
    const double t = normalize(s);
    const size_t k = fineBucket(t);
    const std::int16_t piece = _fine_piece[k];
    return {piece > 0 ? lerp(static_cast<size_t>(piece), t) : atSlow(t), _fine_breaks[k]};
  }
  // The number of breakpoints below s when the fine bucket of s holds none (so that it is the same
  // for every value of the bucket and no breakpoint equals s); -1 when unsure.
  int breakpointsBelow(double s) const { return _fine_breaks[fineBucket(normalize(s))]; }
  // Scalar values where the function has a kink (its control points and the range ends, where
  // clamping starts), increasing; the exact integrator splits segments there.
  std::span<const double> breakpoints() const { return _breakpoints; }

 private:
  static constexpr int kBuckets = 64;
  // Fine buckets over t: most hold no control point, and then the piece of every t in them is
  // known without a search (the same arithmetic as atSlow, so the same bits).
  static constexpr int kFineBuckets = 256;
  static size_t fineBucket(double t) { return std::min(static_cast<size_t>(t * kFineBuckets), size_t{kFineBuckets - 1}); }
  // Piece i (between points i - 1 and i) as start and slope, one 72-byte record: a look-up is then
  // bucket -> record -> four multiply-adds, one dependent load fewer than reading both points and
  // the inverse width (the look-up was a fifth of the midpoint walk's time).
  struct PieceLine {
    double t0, r0, g0, b0, s0, dr, dg, db, ds;
  };
  [[gnu::always_inline]] TfSample lerp(size_t i, double t) const {
    const PieceLine& p = _lines[i];
    const double w = t - p.t0;
    return {mulAdd(w, p.dr, p.r0), mulAdd(w, p.dg, p.g0), mulAdd(w, p.db, p.b0), mulAdd(w, p.ds, p.s0)};
  }
  TfSample atSlow(double t) const {
    const TfPoint* p = _points.data();
    const size_t last = _points.size() - 1;
    if (t <= p[0].t) return {p[0].r, p[0].g, p[0].b, p[0].sigma};
    if (t >= p[last].t) return {p[last].r, p[last].g, p[last].b, p[last].sigma};
    // First point at or after t (i >= 1 here), searched within t's bucket.
    const auto b = static_cast<size_t>(t * kBuckets);
    const size_t end = std::min(_bucket[std::min<size_t>(b + 1, kBuckets)] + 1, last);
    const size_t i = static_cast<size_t>(
        std::lower_bound(p + _bucket[b], p + end, t, [](const TfPoint& q, double x) { return q.t < x; }) - p);
    return lerp(i, t);
  }
  std::vector<std::int16_t> _fine_piece;  // the i of lerp for the whole bucket, or 0: use atSlow
  std::vector<std::int8_t> _fine_breaks;  // breakpointsBelow for the whole bucket, or -1
  std::vector<TfPoint> _points;
  std::vector<PieceLine> _lines;       // per piece i >= 1; _lines[0] unused
  std::vector<size_t> _bucket;         // kBuckets + 1 entries: a point index at or before bucket b's first point >= t
  ValueRange _range;
  double _scale;  // 1 / (max - min), 0 for an empty range
  std::vector<double> _breakpoints;
};

}  // namespace pvr
