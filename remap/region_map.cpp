// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "remap/region_map.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace remap {

std::array<float, 3> rankColour(Rank rank) {
  // HSV with s = 0.65, v = 0.95 and hue rank · 137.5°.
  const double h = std::fmod(rank * 137.50776405, 360.0) / 60.0;
  const double s = 0.65, v = 0.95;
  const double c = v * s, x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  return {static_cast<float>(r + m), static_cast<float>(g + m), static_cast<float>(b + m)};
}

pvr::Image regionMap(std::span<const Rank> pixel_rank, int width, int height, const pvr::Image& shade) {
  if (pixel_rank.size() != static_cast<size_t>(width) * height)
    throw std::invalid_argument("regionMap: " + std::to_string(pixel_rank.size()) + " ranks for a " +
                                std::to_string(width) + "x" + std::to_string(height) + " screen");
  const bool shaded = shade.width() == width && shade.height() == height;
  pvr::Image map(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float* out = map.pixel(x, y);
      out[3] = 1.0f;
      const Rank r = pixel_rank[static_cast<size_t>(y) * width + x];
      if (r == kNoRank) continue;
      const auto colour = rankColour(r);
      const float dim = shaded ? 0.5f + 0.5f * shade.pixel(x, y)[3] : 1.0f;
      for (int i = 0; i < 3; ++i) out[i] = colour[i] * dim;
    }
  }
  return map;
}

pvr::PixelArray rankArray(std::span<const Rank> pixel_rank) {
  pvr::PixelArray array{"rank", std::vector<float>(pixel_rank.size())};
  for (size_t i = 0; i < pixel_rank.size(); ++i)
    array.values[i] = pixel_rank[i] == kNoRank ? -1.0f : static_cast<float>(pixel_rank[i]);
  return array;
}

void writeRegionMap(const std::filesystem::path& path, std::span<const Rank> pixel_rank, int width, int height,
                    const pvr::Image& shade) {
  const pvr::Image map = regionMap(pixel_rank, width, height, shade);
  if (pvr::imageExtension(path) == ".vti") {
    const pvr::PixelArray ranks[] = {rankArray(pixel_rank)};
    map.writeVti(path, ranks);
  } else {
    map.writePng(path);
  }
}

}  // namespace remap
