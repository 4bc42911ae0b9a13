// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Canvas primitives and the log-log scatter plot. Pixel (0, 0) is the top-left corner.
#include "apps/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace pvr {
namespace {

// 3x5 glyphs, five rows top to bottom of three columns ('#' set). Lower case draws as upper case.
struct Glyph {
  char c;
  const char* rows[5];
};
constexpr Glyph kFont[] = {
    {'0', {"###", "#.#", "#.#", "#.#", "###"}}, {'1', {".#.", "##.", ".#.", ".#.", "###"}},
    {'2', {"###", "..#", "###", "#..", "###"}}, {'3', {"###", "..#", "###", "..#", "###"}},
    {'4', {"#.#", "#.#", "###", "..#", "..#"}}, {'5', {"###", "#..", "###", "..#", "###"}},
    {'6', {"###", "#..", "###", "#.#", "###"}}, {'7', {"###", "..#", "..#", "..#", "..#"}},
    {'8', {"###", "#.#", "###", "#.#", "###"}}, {'9', {"###", "#.#", "###", "..#", "###"}},
    {'A', {".#.", "#.#", "###", "#.#", "#.#"}}, {'B', {"##.", "#.#", "##.", "#.#", "##."}},
    {'C', {"###", "#..", "#..", "#..", "###"}}, {'D', {"##.", "#.#", "#.#", "#.#", "##."}},
    {'E', {"###", "#..", "##.", "#..", "###"}}, {'F', {"###", "#..", "##.", "#..", "#.."}},
    {'G', {"###", "#..", "#.#", "#.#", "###"}}, {'H', {"#.#", "#.#", "###", "#.#", "#.#"}},
    {'I', {"###", ".#.", ".#.", ".#.", "###"}}, {'J', {"..#", "..#", "..#", "#.#", "###"}},
    {'K', {"#.#", "#.#", "##.", "#.#", "#.#"}}, {'L', {"#..", "#..", "#..", "#..", "###"}},
    {'M', {"#.#", "###", "###", "#.#", "#.#"}}, {'N', {"##.", "#.#", "#.#", "#.#", "#.#"}},
    {'O', {"###", "#.#", "#.#", "#.#", "###"}}, {'P', {"###", "#.#", "###", "#..", "#.."}},
    {'Q', {"###", "#.#", "#.#", "###", "..#"}}, {'R', {"##.", "#.#", "##.", "#.#", "#.#"}},
    {'S', {"###", "#..", "###", "..#", "###"}}, {'T', {"###", ".#.", ".#.", ".#.", ".#."}},
    {'U', {"#.#", "#.#", "#.#", "#.#", "###"}}, {'V', {"#.#", "#.#", "#.#", "#.#", ".#."}},
    {'W', {"#.#", "#.#", "###", "###", "#.#"}}, {'X', {"#.#", "#.#", ".#.", "#.#", "#.#"}},
    {'Y', {"#.#", "#.#", ".#.", ".#.", ".#."}}, {'Z', {"###", "..#", ".#.", "#..", "###"}},
    {'-', {"...", "...", "###", "...", "..."}}, {'.', {"...", "...", "...", "...", ".#."}},
    {':', {"...", ".#.", "...", ".#.", "..."}}, {'(', {".#.", "#..", "#..", "#..", ".#."}},
    {')', {".#.", "..#", "..#", "..#", ".#."}}, {'=', {"...", "###", "...", "###", "..."}},
    {'+', {"...", ".#.", "###", ".#.", "..."}}, {'/', {"..#", "..#", ".#.", "#..", "#.."}},
    {'_', {"...", "...", "...", "...", "###"}}, {',', {"...", "...", "...", ".#.", "#.."}},
};

const Glyph* glyphFor(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont) {
    if (g.c == c) return &g;
  }
  return nullptr;
}

constexpr PlotColor kBlack{0.0f, 0.0f, 0.0f};
constexpr PlotColor kGrid{0.85f, 0.85f, 0.85f};

}  // namespace

Canvas::Canvas(int width, int height) : _image(width, height) {
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float* p = _image.pixel(x, y);
      p[0] = p[1] = p[2] = p[3] = 1.0f;
    }
  }
}

void Canvas::set(int x, int y, PlotColor c) {
  if (x < 0 || y < 0 || x >= _image.width() || y >= _image.height()) return;
  float* p = _image.pixel(x, y);
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
  p[3] = 1.0f;
}

void Canvas::line(int x0, int y0, int x1, int y1, PlotColor c) {
  const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
  const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    set(x0, y0, c);
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void Canvas::rect(int x0, int y0, int x1, int y1, PlotColor c, bool filled) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (filled || y == y0 || y == y1 || x == x0 || x == x1) set(x, y, c);
    }
  }
}

void Canvas::marker(int x, int y, int r, int shape, PlotColor c, bool filled) {
  switch (shape % 5) {
    case 0:
      rect(x - r, y - r, x + r, y + r, c, filled);
      return;
    case 1:
      for (int j = -r; j <= r; ++j) {
        for (int i = -r; i <= r; ++i) {
          const int d2 = i * i + j * j;
          if (d2 <= r * r && (filled || d2 >= (r - 1) * (r - 1))) set(x + i, y + j, c);
        }
      }
      return;
    case 2:  // triangle pointing up
      for (int j = 0; j <= 2 * r; ++j) {
        const int half = j / 2;
        for (int i = -half; i <= half; ++i) {
          if (filled || j == 2 * r || i == -half || i == half) set(x + i, y - r + j, c);
        }
      }
      return;
    case 3:  // diamond
      for (int j = -r; j <= r; ++j) {
        const int half = r - std::abs(j);
        for (int i = -half; i <= half; ++i) {
          if (filled || i == -half || i == half) set(x + i, y + j, c);
        }
      }
      return;
    default:  // cross, thicker when filled
      for (int k = -r; k <= r; ++k) {
        set(x + k, y + k, c);
        set(x + k, y - k, c);
        if (filled) {
          set(x + k + 1, y + k, c);
          set(x + k + 1, y - k, c);
        }
      }
  }
}

void Canvas::text(int x, int y, const std::string& s, PlotColor c, int scale) {
  for (size_t k = 0; k < s.size(); ++k) {
    const Glyph* g = glyphFor(s[k]);
    if (!g) continue;
    const int gx = x + static_cast<int>(k) * 4 * scale;
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col < 3; ++col) {
        if (g->rows[row][col] != '#') continue;
        rect(gx + col * scale, y + row * scale, gx + (col + 1) * scale - 1, y + (row + 1) * scale - 1, c, true);
      }
    }
  }
}

Image logLogScatter(const std::vector<ScatterPoint>& points, const std::string& x_title, const std::string& y_title,
                    int width, int height) {
  Canvas canvas(width, height);
  // ---- axis ranges in whole decades over the positive values ----
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const ScatterPoint& p : points) {
    if (p.x > 0.0 && std::isfinite(p.x)) xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x);
    if (p.y > 0.0 && std::isfinite(p.y)) ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
  }
  if (!(xlo <= xhi)) xlo = 0.1, xhi = 1.0;
  if (!(ylo <= yhi)) ylo = 1e-6, yhi = 1.0;
  const int dx0 = static_cast<int>(std::floor(std::log10(xlo))), dx1 = std::max(dx0 + 1, static_cast<int>(std::ceil(std::log10(xhi))));
  const int dy0 = static_cast<int>(std::floor(std::log10(ylo))) - 1;  // one decade below for zero errors
  const int dy1 = std::max(dy0 + 1, static_cast<int>(std::ceil(std::log10(yhi))));

  // ---- frame: plot box on the left, legend on the right ----
  const int legend_w = 200;
  const int left = 70, right = width - legend_w, top = 30, bottom = height - 50;
  auto px = [&](double x) { return left + static_cast<int>(std::lround((std::log10(x) - dx0) / (dx1 - dx0) * (right - left))); };
  auto py = [&](double y) { return bottom - static_cast<int>(std::lround((std::log10(y) - dy0) / (dy1 - dy0) * (bottom - top))); };
  for (int d = dx0; d <= dx1; ++d) {
    for (int m = 1; m < 10 && (d < dx1 || m == 1); ++m) {
      const int x = px(m * std::pow(10.0, d));
      canvas.line(x, top, x, bottom, m == 1 ? kGrid : PlotColor{0.94f, 0.94f, 0.94f});
    }
    const std::string label = "1e" + std::to_string(d);
    canvas.text(px(std::pow(10.0, d)) - Canvas::textWidth(label) / 2, bottom + 8, label, kBlack);
  }
  for (int d = dy0; d <= dy1; ++d) {
    const int y = py(std::pow(10.0, d));
    canvas.line(left, y, right, y, kGrid);
    const std::string label = "1e" + std::to_string(d);
    canvas.text(left - 6 - Canvas::textWidth(label), y - 5, label, kBlack);
  }
  canvas.rect(left, top, right, bottom, kBlack, false);
  canvas.text((left + right - Canvas::textWidth(x_title)) / 2, bottom + 28, x_title, kBlack);
  canvas.text(left, top - 18, y_title, kBlack);

  // ---- markers, then the legend (one entry per distinct label) ----
  std::vector<const ScatterPoint*> legend;
  for (const ScatterPoint& p : points) {
    const double x = p.x > 0.0 ? p.x : xlo;
    const double y = p.y > 0.0 ? p.y : std::pow(10.0, dy0);  // zero error: on the lower edge
    canvas.marker(px(x), py(y), 5, p.shape, p.color, p.filled);
    const bool seen = std::any_of(legend.begin(), legend.end(), [&](const ScatterPoint* q) { return q->label == p.label; });
    if (!seen && !p.label.empty()) legend.push_back(&p);
  }
  int ly = top + 6;
  for (const ScatterPoint* p : legend) {
    canvas.marker(right + 18, ly + 4, 5, p->shape, p->color, p->filled);
    canvas.text(right + 30, ly, p->label, kBlack);
    ly += 20;
  }
  return std::move(canvas.image());
}

}  // namespace pvr
