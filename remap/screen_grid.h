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
#include <vector>

#include "remap/types.h"

namespace remap {

// Equation 6.1, unrounded. Needs C > 2; A <= 0 gives 1.
double granularity(double area_pixels, int target_cells);

struct ScreenGrid {
  int width = 0, height = 0;  // pixels
  int g = 1;                  // pixels per screen-cell side of the uniform grid it was made from
  int cols = 0, rows = 0;     // ⌈width/g⌉ × ⌈height/g⌉ for a uniform grid (the last row and column may
                              // be narrower); more when lines were added (withLines)
  std::vector<int> col_start, row_start;  // cols + 1 / rows + 1 pixel offsets of the cell boundaries
  std::vector<int> col_of_x, row_of_y;    // per pixel column / row: the cell column / row it is in

  ScreenGrid() = default;
  ScreenGrid(int width, int height, int g);
  // The same grid with extra vertical lines at the given x and horizontal lines at the given y
  // (pixel offsets in (0, width) / (0, height); duplicates and lines already there are ignored).
  ScreenGrid withLines(std::span<const int> xs, std::span<const int> ys) const;
  ScreenCellId numCells() const { return cols * rows; }
  ScreenCellId cellOf(int x, int y) const { return row_of_y[y] * cols + col_of_x[x]; }
};

// Calls f(y, x0, x1, cell) for each run [x0, x1) of row y that lies in one screen cell, rows top
// to bottom and runs left to right: the per-pixel loops of the remap visit pixels in the same
// order as two nested x, y loops would, without two divisions per pixel (cellOf).
template <class F>
void forEachCellRun(const ScreenGrid& grid, F&& f) {
  for (int y = 0; y < grid.height; ++y) {
    const ScreenCellId base = grid.row_of_y[y] * grid.cols;
    for (int c = 0; c < grid.cols; ++c) f(y, grid.col_start[c], grid.col_start[c + 1], base + c);
  }
}

// Loaded pixels: pixel_load[y·width + x] > 0.
std::int64_t loadedPixels(std::span<const double> pixel_load);
// Screen cells holding at least one loaded pixel.
ScreenCellId loadedCells(const ScreenGrid& grid, std::span<const double> pixel_load);

// The grid for one frame from the work-load image. target_cells >= 3.
// xs, ys: lines every grid of the search also gets (ScreenGrid::withLines), counted in the target.
ScreenGrid adaptiveGrid(int width, int height, std::span<const double> pixel_load, int target_cells, bool refine,
                        std::span<const int> xs = {}, std::span<const int> ys = {});

}  // namespace remap
