// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The picture of a screen assignment (thesis figures 5.6 and 5.7): every processor's screen
// region in its own colour, pixels nobody renders black, and the rendered image's opacity
// shading the colours so the data's outline stays visible.
#pragma once

#include <array>
#include <filesystem>
#include <span>

#include "remap/types.h"
#include "renderer/image.h"

namespace remap {

// An opaque colour per rank: hues spaced by the golden angle, so neighbouring ranks differ.
std::array<float, 3> rankColour(Rank rank);

// pixel_rank: width × height (row 0 at the top), kNoRank where nobody renders. `shade` (same
// size, or an empty image) darkens each pixel towards black by (1 − its alpha) / 2.
pvr::Image regionMap(std::span<const Rank> pixel_rank, int width, int height, const pvr::Image& shade);

// The rank of each pixel as a .vti point array "rank" (-1 where nobody renders).
pvr::PixelArray rankArray(std::span<const Rank> pixel_rank);

// Writes the region map to `path`: a PNG, or (.vti) VTK image data with the map's colours as RGBA
// and the point array "rank", which ParaView can colour by or threshold.
void writeRegionMap(const std::filesystem::path& path, std::span<const Rank> pixel_rank, int width, int height,
                    const pvr::Image& shade);

}  // namespace remap
