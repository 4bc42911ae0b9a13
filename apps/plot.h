// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// A very small rasterizer for charts, drawing into an Image (white background, opaque colours):
// lines, filled and hollow markers, and text in a built-in 3x5 pixel font (digits, a few letters
// and signs), enough for a log-log scatter plot with decade labels. No dependencies: the error
// report's plot is drawn here and written with Image::writePng.
#pragma once

#include <string>
#include <vector>

#include "renderer/image.h"

namespace pvr {

struct PlotColor {
  float r = 0.0f, g = 0.0f, b = 0.0f;
};

class Canvas {
 public:
  Canvas(int width, int height);  // white
  Image& image() { return _image; }
  const Image& image() const { return _image; }

  void set(int x, int y, PlotColor c);  // ignores pixels outside
  void line(int x0, int y0, int x1, int y1, PlotColor c);  // Bresenham
  void rect(int x0, int y0, int x1, int y1, PlotColor c, bool filled);
  // Marker centred on (x, y), half size r: shape 0 square, 1 circle, 2 triangle, 3 diamond, 4 cross.
  void marker(int x, int y, int r, int shape, PlotColor c, bool filled);
  // Text whose top-left corner is (x, y), each font pixel scale x scale. Unknown characters are blank.
  void text(int x, int y, const std::string& s, PlotColor c, int scale = 2);
  static int textWidth(const std::string& s, int scale = 2) { return static_cast<int>(s.size()) * 4 * scale; }

 private:
  Image _image;
};

struct ScatterPoint {
  double x = 0.0, y = 0.0;
  int shape = 0;
  PlotColor color;
  bool filled = true;
  std::string label;  // legend text; points with equal labels share one legend entry
};

// Log-log scatter plot with decade grid lines and labels; x and y must be > 0 (others are drawn
// on the lower edge). Axis titles under the x axis and at the top of the y axis.
Image logLogScatter(const std::vector<ScatterPoint>& points, const std::string& x_title, const std::string& y_title,
                    int width, int height);

}  // namespace pvr
