// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The rendered frame: float RGBA per pixel, row 0 at the top, colour premultiplied by alpha
// (which is also the colour over the black background). Writers: 8-bit PNG (colour clamped to
// [0, 1], no gamma, like the VTK reference images: RGB over a background colour, or RGBA with
// the colour divided by alpha for a transparent background) and PFM (little-endian float RGB over
// the background colour, rows bottom to top as the format requires). Both write to a temporary
// name beside the target and rename, so a reader never sees half a file; failures throw
// ImageError naming the file.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "renderer/output_file.h"

namespace pvr {

// A file that could not be written (output_file.h); also what the image writers throw.
using ImageError = OutputError;

// A per-pixel scalar written beside the colour in a .vti (ParaView shows it as a point array):
// one value per pixel, row 0 at the top as in Image.
struct PixelArray {
  std::string name;
  std::vector<float> values;
};

// The extension of an image path in lower case (".png", ".pfm", ".vti", ...), by which Image::write
// picks the format.
std::string imageExtension(const std::filesystem::path& path);

// What a frame is written over: a colour (black: the premultiplied colour as it is) or nothing
// (transparent: a PNG keeps the opacity as its alpha channel).
struct Background {
  bool transparent = false;
  std::array<float, 3> rgb = {0.0f, 0.0f, 0.0f};
};

// "black", "white", "transparent" or "R,G,B" with each in [0, 1]; nullopt otherwise.
std::optional<Background> parseBackground(std::string_view text);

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

  void writePng(const std::filesystem::path& path, const Background& background = {}) const;
  // The PNG file's bytes, in memory (what writePng writes).
  std::vector<std::uint8_t> encodePng(const Background& background = {}) const;
  // PFM has no alpha: a transparent background writes the colour over black.
  void writePfm(const std::filesystem::path& path, const Background& background = {}) const;
  // VTK XML image data that ParaView opens: one point per pixel (y up, as VTK counts rows), the
  // premultiplied colour as the Float32 array "RGBA" (4 components), inline base64, and each of
  // `arrays` as a one-component Float32 array of its name (ImageError if one has the wrong size).
  void writeVti(const std::filesystem::path& path, std::span<const PixelArray> arrays = {}) const;
  // By extension: .png, .pfm or .vti (else ImageError). The .vti keeps the premultiplied RGBA
  // whatever the background: ParaView composites it over its own.
  void write(const std::filesystem::path& path, const Background& background = {}) const;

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
