// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Equation 6.1 and the loaded-cell count it aims at.
#include "remap/screen_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace remap {

double granularity(double area_pixels, int target_cells) {
  if (target_cells <= 2) throw std::invalid_argument("granularity: the target cell count must be > 2");
  if (area_pixels <= 0.0) return 1.0;
  const double c = target_cells, a = area_pixels, n = std::sqrt(a);
  const double disc = std::max(0.0, (c - 1.0) * a - 2.0 * c * n + 2.0 * c);
  return std::max(1.0, (n - 2.0 + std::sqrt(disc)) / (c - 2.0));
}

ScreenGrid::ScreenGrid(int w, int h, int cell) : width(w), height(h), g(cell) {
  if (w < 1 || h < 1 || cell < 1) throw std::invalid_argument("ScreenGrid: sizes must be >= 1");
  cols = (w + g - 1) / g;
  rows = (h + g - 1) / g;
}

std::int64_t loadedPixels(std::span<const double> pixel_load) {
  std::int64_t n = 0;
  for (double l : pixel_load) n += l > 0.0;
  return n;
}

ScreenCellId loadedCells(const ScreenGrid& grid, std::span<const double> pixel_load) {
  std::vector<char> loaded(grid.numCells(), 0);
  forEachCellRun(grid, [&](int y, int x0, int x1, ScreenCellId cell) {
    if (loaded[cell]) return;
    const double* row = pixel_load.data() + static_cast<size_t>(y) * grid.width;
    for (int x = x0; x < x1; ++x) {
      if (row[x] > 0.0) {
        loaded[cell] = 1;
        return;
      }
    }
  });
  ScreenCellId n = 0;
  for (char l : loaded) n += l;
  return n;
}

ScreenGrid adaptiveGrid(int width, int height, std::span<const double> pixel_load, int target_cells, bool refine) {
  if (static_cast<std::int64_t>(pixel_load.size()) != static_cast<std::int64_t>(width) * height)
    throw std::invalid_argument("adaptiveGrid: the load image has " + std::to_string(pixel_load.size()) +
                                " pixels, expected " + std::to_string(static_cast<std::int64_t>(width) * height));
  const double a = static_cast<double>(loadedPixels(pixel_load));
  const int max_g = std::max(width, height);
  int g = std::clamp(static_cast<int>(std::lround(granularity(a, target_cells))), 1, max_g);
  if (!refine) return ScreenGrid(width, height, g);
  // Loaded-cell count decreases with g: step towards the target while the error shrinks.
  auto error = [&](int gg) { return std::abs(loadedCells(ScreenGrid(width, height, gg), pixel_load) - target_cells); };
  int best = error(g);
  for (int step : {-1, +1}) {
    while (g + step >= 1 && g + step <= max_g) {
      const int e = error(g + step);
      if (e >= best) break;
      best = e;
      g += step;
    }
  }
  return ScreenGrid(width, height, g);
}

}  // namespace remap
