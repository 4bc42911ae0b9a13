// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The coarse screen grid (thesis §3.3.1, §6.2.1, appendix A): g × g pixel screen cells, g chosen
// per frame so that about C screen cells carry load. Appendix A approximates the projection by an
// n × n square (n = √A, A = covered pixels): at best it needs n²/g² cells, at worst
// (n−2)²/g² + (4n−8)/g + 4; setting their mean to C gives (2−C)g² + (2n−4)g + n² − 2n + 2 = 0
// (the thesis prints this with every coefficient doubled except the first; its root, equation
// 6.1, is the root of the equation above), whose positive root is
//   g = (√A − 2 + √((C−1)A − 2C√A + 2C)) / (C − 2).                                        (6.1)
// adaptiveGrid rounds g, and optionally (`refine`) steps g by ±1 while the count of loaded cells
// gets closer to C, because real projections are not squares.
#pragma once

#include <cstdint>
#include <span>

#include "remap/types.h"

namespace remap {

// Equation 6.1, unrounded. Needs C > 2; A <= 0 gives 1.
double granularity(double area_pixels, int target_cells);

struct ScreenGrid {
  int width = 0, height = 0;  // pixels
  int g = 1;                  // pixels per screen-cell side
  int cols = 0, rows = 0;     // ⌈width/g⌉ × ⌈height/g⌉ (the last row and column may be narrower)

  ScreenGrid() = default;
  ScreenGrid(int width, int height, int g);
  ScreenCellId numCells() const { return cols * rows; }
  ScreenCellId cellOf(int x, int y) const { return (y / g) * cols + x / g; }
};

// Calls f(y, x0, x1, cell) for each run [x0, x1) of row y that lies in one screen cell, rows top
// to bottom and runs left to right: the per-pixel loops of the remap visit pixels in the same
// order as two nested x, y loops would, without two divisions per pixel (cellOf).
template <class F>
void forEachCellRun(const ScreenGrid& grid, F&& f) {
  for (int y = 0; y < grid.height; ++y) {
    const ScreenCellId base = (y / grid.g) * grid.cols;
    for (int c = 0, x0 = 0; c < grid.cols; ++c, x0 += grid.g) f(y, x0, x0 + grid.g < grid.width ? x0 + grid.g : grid.width, base + c);
  }
}

// Loaded pixels: pixel_load[y·width + x] > 0.
std::int64_t loadedPixels(std::span<const double> pixel_load);
// Screen cells holding at least one loaded pixel.
ScreenCellId loadedCells(const ScreenGrid& grid, std::span<const double> pixel_load);

// The grid for one frame from the work-load image. target_cells >= 3.
ScreenGrid adaptiveGrid(int width, int height, std::span<const double> pixel_load, int target_cells, bool refine);

}  // namespace remap
