// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Scan conversion in continuous pixel coordinates (pvr::Camera::pixelX/pixelY: pixel x covers
// [x, x+1), its centre is x + 1/2). A pixel belongs to a shape when its centre lies inside or on
// the shape; that is the inside-outside test of the thesis, done a row at a time. Shapes are
// emitted as row spans and unions of spans are merged into a sorted, disjoint list, which is how
// the work-load schemes store a cluster's footprint.
#pragma once

#include <vector>

#include "renderer/render.h"

namespace remap {

struct PixelPoint {
  double x = 0.0, y = 0.0;
};

// Appends the spans of pixels whose centres lie in triangle (a, b, c), clipped to the image.
void rasterTriangle(const PixelPoint& a, const PixelPoint& b, const PixelPoint& c, int width, int height,
                    std::vector<pvr::PixelSpan>& out);
// Appends the spans of pixels whose centres lie in the box [x_lo, x_hi] × [y_lo, y_hi].
void rasterBox(double x_lo, double y_lo, double x_hi, double y_hi, int width, int height,
               std::vector<pvr::PixelSpan>& out);
// Sorts by (row, x0) and merges overlapping or touching spans in place; drops empty spans.
void mergeSpans(std::vector<pvr::PixelSpan>& spans);

}  // namespace remap
