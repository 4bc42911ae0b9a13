// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Equation 6.1 and the loaded-cell count it aims at.
#include "remap/screen_grid.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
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

namespace {

// Cell boundaries from sorted distinct interior lines: {0, lines..., n}, and the cell of each pixel.
void setAxis(int n, const std::vector<int>& lines, std::vector<int>& start, std::vector<int>& of, int& count) {
  start.assign(1, 0);
  for (int l : lines)
    if (l > start.back() && l < n) start.push_back(l);
  start.push_back(n);
  count = static_cast<int>(start.size()) - 1;
  of.resize(n);
  for (int c = 0; c < count; ++c) std::fill(of.begin() + start[c], of.begin() + start[c + 1], c);
}

std::vector<int> mergeLines(const std::vector<int>& start, std::span<const int> extra) {
  std::vector<int> lines(start.begin() + 1, start.end() - 1);
  lines.insert(lines.end(), extra.begin(), extra.end());
  std::sort(lines.begin(), lines.end());
  lines.erase(std::unique(lines.begin(), lines.end()), lines.end());
  return lines;
}

}  // namespace

ScreenGrid::ScreenGrid(int w, int h, int cell) : width(w), height(h), g(cell) {
  if (w < 1 || h < 1 || cell < 1) throw std::invalid_argument("ScreenGrid: sizes must be >= 1");
  std::vector<int> xs, ys;
  for (int x = g; x < w; x += g) xs.push_back(x);
  for (int y = g; y < h; y += g) ys.push_back(y);
  setAxis(w, xs, col_start, col_of_x, cols);
  setAxis(h, ys, row_start, row_of_y, rows);
}

ScreenGrid ScreenGrid::withLines(std::span<const int> xs, std::span<const int> ys) const {
  ScreenGrid out = *this;
  setAxis(width, mergeLines(col_start, xs), out.col_start, out.col_of_x, out.cols);
  setAxis(height, mergeLines(row_start, ys), out.row_start, out.row_of_y, out.rows);
  return out;
}

std::int64_t loadedPixels(std::span<const double> pixel_load) {
  std::int64_t n = 0;
  for (double l : pixel_load) n += l > 0.0;
  return n;
}

namespace {

// Loaded pixels of every rectangle [0, x) × [0, y), built once per frame, so that counting the
// loaded cells of each grid the search tries costs a few lookups per cell instead of a pass over
// the pixels. Counts, not loads: exactly "some pixel > 0", as loadedCells decides.
// The table lives in a buffer each thread keeps from frame to frame (it only grows): a fresh one
// per frame is megabytes the heap often serves from pages never touched before, a fault each.
class LoadedTable {
 public:
  LoadedTable(int width, int height, std::span<const double> pixel_load)
      : _stride(static_cast<size_t>(width) + 1), _size(_stride * (static_cast<size_t>(height) + 1)) {
    if (live() > 0) throw std::logic_error("LoadedTable: one table at a time per thread");
    thread_local std::vector<std::uint32_t> buffer;
    if (buffer.size() < _size) buffer.resize(_size);
    ++live();  // after the last throw: the destructor undoes it
    _sum = buffer.data();  // not zeroed: row 0 and column 0 are, the rest is written
    std::fill(_sum, _sum + _stride, std::uint32_t{0});
    for (int y = 0; y < height; ++y) {
      const double* row = pixel_load.data() + static_cast<size_t>(y) * width;
      std::uint32_t run = 0;
      const std::uint32_t* above = _sum + static_cast<size_t>(y) * _stride;
      std::uint32_t* here = _sum + static_cast<size_t>(y + 1) * _stride;
      here[0] = 0;
      for (int x = 0; x < width; ++x) {
        run += row[x] > 0.0;
        here[x + 1] = above[x + 1] + run;
      }
    }
  }
  ~LoadedTable() { --live(); }
  LoadedTable(const LoadedTable&) = delete;
  LoadedTable& operator=(const LoadedTable&) = delete;

  std::uint32_t total() const { return _sum[_size - 1]; }
  // Loaded pixels of [x0, x1) × [y0, y1).
  std::uint32_t count(int x0, int x1, int y0, int y1) const {
    const std::uint32_t* a = _sum + static_cast<size_t>(y0) * _stride;
    const std::uint32_t* b = _sum + static_cast<size_t>(y1) * _stride;
    return b[x1] - b[x0] - a[x1] + a[x0];
  }
  ScreenCellId loadedCells(const ScreenGrid& grid) const {
    ScreenCellId n = 0;
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        n += count(grid.col_start[c], grid.col_start[c + 1], grid.row_start[r], grid.row_start[r + 1]) > 0;
    return n;
  }

 private:
  static int& live() {
    thread_local int tables = 0;
    return tables;
  }
  size_t _stride, _size;
  std::uint32_t* _sum;  // this thread's buffer: one table at a time per thread
};

}  // namespace

ScreenCellId loadedCells(const ScreenGrid& grid, std::span<const double> pixel_load) {
  return LoadedTable(grid.width, grid.height, pixel_load).loadedCells(grid);
}

ScreenGrid adaptiveGrid(int width, int height, std::span<const double> pixel_load, int target_cells, bool refine,
                        std::span<const int> xs, std::span<const int> ys) {
  if (static_cast<std::int64_t>(pixel_load.size()) != static_cast<std::int64_t>(width) * height)
    throw std::invalid_argument("adaptiveGrid: the load image has " + std::to_string(pixel_load.size()) +
                                " pixels, expected " + std::to_string(static_cast<std::int64_t>(width) * height));
  if (static_cast<std::uint64_t>(width) * height > UINT32_MAX)
    throw std::invalid_argument("adaptiveGrid: more than 2^32 pixels");
  const LoadedTable table(width, height, pixel_load);
  const double a = static_cast<double>(table.total());
  const int max_g = std::max(width, height);
  int g = std::clamp(static_cast<int>(std::lround(granularity(a, target_cells))), 1, max_g);
  const bool lines = !xs.empty() || !ys.empty();
  auto make = [&](int gg) { return lines ? ScreenGrid(width, height, gg).withLines(xs, ys) : ScreenGrid(width, height, gg); };
  if (!refine) return make(g);
  if (lines) {
    // Equation 6.1 knows nothing of the added lines, so its g is a poor start: bracket around it
    // (the lines add cells, so the answer is rarely below g/2), bisect for the smallest g whose
    // count is at most the target (the count falls with g, nearly monotonically), then take
    // whichever of it and g - 1 is closer.
    int lo = std::max(1, g / 2), hi = std::min(max_g, 2 * g);
    while (hi < max_g && table.loadedCells(make(hi)) > target_cells) hi = std::min(max_g, 2 * hi);
    if (lo > 1 && table.loadedCells(make(lo)) <= target_cells) lo = 1;
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (table.loadedCells(make(mid)) <= target_cells) hi = mid;
      else lo = mid + 1;
    }
    g = lo;
    if (g > 1 && std::abs(table.loadedCells(make(g - 1)) - target_cells) <
                     std::abs(table.loadedCells(make(g)) - target_cells))
      --g;
    return make(g);
  }
  // Loaded-cell count decreases with g: step towards the target while the error shrinks.
  auto error = [&](int gg) { return std::abs(table.loadedCells(make(gg)) - target_cells); };
  int best = error(g);
  for (int step : {-1, +1}) {
    while (g + step >= 1 && g + step <= max_g) {
      const int e = error(g + step);
      if (e >= best) break;
      best = e;
      g += step;
    }
  }
  return make(g);
}

}  // namespace remap
