// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The rendered frame: float RGBA per pixel, row 0 at the top, colour premultiplied by alpha
// (which is also the colour over the black background). Writers: 8-bit RGB PNG (colour clamped to
// [0, 1], no gamma, like the VTK reference images) and PFM (little-endian float RGB, rows bottom
// to top as the format requires). Both write to a temporary name beside the target and rename,
// so a reader never sees half a file; failures throw ImageError naming the file.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace pvr {

class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Image {
 public:
  Image() = default;
  Image(int width, int height) : _width(width), _height(height), _rgba(static_cast<size_t>(width) * height * 4, 0.0f) {}

  // Makes this a width x height image of zeros, in the storage it has where that is big enough: a
  // frame drawn into the last frame's image spares the page faults of a fresh one.
  void reset(int width, int height) {
    _width = width;
    _height = height;
    _rgba.assign(static_cast<size_t>(width) * height * 4, 0.0f);
  }

  int width() const { return _width; }
  int height() const { return _height; }
  float* pixel(int x, int y) { return &_rgba[(static_cast<size_t>(y) * _width + x) * 4]; }
  const float* pixel(int x, int y) const { return &_rgba[(static_cast<size_t>(y) * _width + x) * 4]; }
  const std::vector<float>& data() const { return _rgba; }

  void writePng(const std::filesystem::path& path) const;
  void writePfm(const std::filesystem::path& path) const;
  // VTK XML image data that ParaView opens: one point per pixel (y up, as VTK counts rows), the
  // premultiplied colour as the Float32 array "RGBA" (4 components), inline base64.
  void writeVti(const std::filesystem::path& path) const;
  // By extension: .png, .pfm or .vti (else ImageError).
  void write(const std::filesystem::path& path) const;

 private:
  int _width = 0;
  int _height = 0;
  std::vector<float> _rgba;
};

// Largest |a - b| over all channels of all pixels (infinity when the sizes differ).
double maxDifference(const Image& a, const Image& b);

// Two images equal bit for bit (sizes too).
bool sameBits(const Image& a, const Image& b);

}  // namespace pvr
