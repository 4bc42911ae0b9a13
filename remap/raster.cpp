// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Row-by-row triangle coverage: on the row through pixel centres y + 1/2 the triangle is the
// interval between its leftmost and rightmost edge crossings, and pixel x is inside when
// x + 1/2 lies in it, i.e. x ∈ [⌈x_l − 1/2⌉, ⌊x_r − 1/2⌋].
#include "remap/raster.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>
#include <cmath>

namespace remap {
namespace {

void pushSpan(int y, double x_l, double x_r, int width, std::vector<pvr::PixelSpan>& out) {
  const double lo = std::ceil(x_l - 0.5), hi = std::floor(x_r - 0.5);
  const int x0 = static_cast<int>(std::max(0.0, lo));
  const int x1 = static_cast<int>(std::min(static_cast<double>(width - 1), hi)) + 1;
  if (x1 > x0) out.push_back({y, x0, x1});
}

}  // namespace

void rasterTriangle(const PixelPoint& a, const PixelPoint& b, const PixelPoint& c, int width, int height,
                    std::vector<pvr::PixelSpan>& out) {
  const double y_lo = std::min({a.y, b.y, c.y}), y_hi = std::max({a.y, b.y, c.y});
  const int row0 = std::max(0, static_cast<int>(std::ceil(y_lo - 0.5)));
  const int row1 = std::min(height - 1, static_cast<int>(std::floor(y_hi - 0.5)));
  const PixelPoint v[3] = {a, b, c};
  for (int y = row0; y <= row1; ++y) {
    const double py = y + 0.5;
    double x_l = INFINITY, x_r = -INFINITY;
    for (int e = 0; e < 3; ++e) {
      const PixelPoint& p = v[e];
      const PixelPoint& q = v[(e + 1) % 3];
      if ((p.y <= py && py <= q.y) || (q.y <= py && py <= p.y)) {
        if (p.y == q.y) {  // horizontal edge on the row: both ends count
          x_l = std::min({x_l, p.x, q.x});
          x_r = std::max({x_r, p.x, q.x});
        } else {
          const double x = p.x + (py - p.y) / (q.y - p.y) * (q.x - p.x);
          x_l = std::min(x_l, x);
          x_r = std::max(x_r, x);
        }
      }
    }
    if (x_l <= x_r) pushSpan(y, x_l, x_r, width, out);
  }
}

void rasterBox(double x_lo, double y_lo, double x_hi, double y_hi, int width, int height,
               std::vector<pvr::PixelSpan>& out) {
  const int row0 = std::max(0, static_cast<int>(std::ceil(y_lo - 0.5)));
  const int row1 = std::min(height - 1, static_cast<int>(std::floor(y_hi - 0.5)));
  for (int y = row0; y <= row1; ++y) pushSpan(y, x_lo, x_hi, width, out);
}

namespace {

void mergeBySorting(std::vector<pvr::PixelSpan>& spans) {
  std::sort(spans.begin(), spans.end(), [](const pvr::PixelSpan& a, const pvr::PixelSpan& b) {
    return a.y != b.y ? a.y < b.y : a.x0 < b.x0;
  });
  size_t out = 0;
  for (const pvr::PixelSpan& s : spans) {
    if (s.x1 <= s.x0) continue;
    if (out > 0 && spans[out - 1].y == s.y && s.x0 <= spans[out - 1].x1) {
      spans[out - 1].x1 = std::max(spans[out - 1].x1, s.x1);
    } else {
      spans[out++] = s;
    }
  }
  spans.resize(out);
}

// Sets bits [a, b) of a row of 64-bit words (0 <= a < b).
void setBits(std::uint64_t* row, std::int64_t a, std::int64_t b) {
  const std::int64_t wa = a >> 6, wb = (b - 1) >> 6;
  const std::uint64_t first = ~std::uint64_t{0} << (a & 63), last = ~std::uint64_t{0} >> (63 - ((b - 1) & 63));
  if (wa == wb) {
    row[wa] |= first & last;
    return;
  }
  row[wa] |= first;
  for (std::int64_t w = wa + 1; w < wb; ++w) row[w] = ~std::uint64_t{0};
  row[wb] |= last;
}

// Appends the runs of set bits of one row (words of bits, pixel x_lo + i for bit i) as spans of row y.
void appendRuns(const std::uint64_t* row, std::int64_t words, int y, int x_lo, std::vector<pvr::PixelSpan>& out) {
  bool in_run = false;
  std::int64_t start = 0;
  for (std::int64_t w = 0; w < words; ++w) {
    std::uint64_t word = row[w];
    const std::int64_t base = w << 6;
    // Whole words inside or outside a run need no bit work.
    if (in_run ? word == ~std::uint64_t{0} : word == 0) continue;
    while (true) {
      if (!in_run) {
        if (word == 0) break;
        const int b = std::countr_zero(word);
        start = base + b;
        in_run = true;
        word = ~word & (~std::uint64_t{0} << b);  // the zeros from b on: the first ends the run
      } else {
        word = ~word;
      }
      if (word == 0) break;  // the run goes on into the next word
      const int e = std::countr_zero(word);
      out.push_back({y, static_cast<int>(x_lo + start), static_cast<int>(x_lo + base + e)});
      in_run = false;
      word = ~word & (~std::uint64_t{0} << e);  // back to the set bits, those before e dropped
    }
  }
  if (in_run) out.push_back({y, static_cast<int>(x_lo + start), static_cast<int>(x_lo + (words << 6))});
}

}  // namespace

void mergeSpans(std::vector<pvr::PixelSpan>& spans) {
  // A cluster's footprint is hundreds of overlapping triangles' spans inside a small box: painting
  // them into a bit mask of the box and reading the runs back costs Σ span lengths + box area, in
  // 64-pixel words, where sorting cost a few times more (it was most of the work-load time). A
  // byte per pixel, as this once had, was slower (docs/mpi-pipeline.md). Same result.
  int y_lo = INT_MAX, y_hi = INT_MIN, x_lo = INT_MAX, x_hi = INT_MIN;
  std::int64_t painted = 0;
  for (const pvr::PixelSpan& s : spans) {
    if (s.x1 <= s.x0) continue;
    y_lo = std::min(y_lo, s.y), y_hi = std::max(y_hi, s.y);
    x_lo = std::min(x_lo, s.x0), x_hi = std::max(x_hi, s.x1);
    painted += s.x1 - s.x0;
  }
  if (painted == 0) {
    spans.clear();
    return;
  }
  const std::int64_t cols = static_cast<std::int64_t>(x_hi) - x_lo, rows = static_cast<std::int64_t>(y_hi) - y_lo + 1;
  if (spans.size() < 16 || rows * cols > 4 * painted + 4096) {
    mergeBySorting(spans);
    return;
  }
  const std::int64_t words = (cols + 63) >> 6;
  thread_local std::vector<std::uint64_t> mask;
  mask.assign(static_cast<size_t>(rows * words), 0);
  for (const pvr::PixelSpan& s : spans) {
    if (s.x1 <= s.x0) continue;
    setBits(mask.data() + static_cast<size_t>(s.y - y_lo) * words, s.x0 - x_lo, s.x1 - x_lo);
  }
  spans.clear();
  for (std::int64_t r = 0; r < rows; ++r)
    appendRuns(mask.data() + static_cast<size_t>(r) * words, words, static_cast<int>(y_lo + r), x_lo, spans);
}

}  // namespace remap
