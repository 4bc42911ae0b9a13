// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Sums of runs of per-pixel loads, for the passes over a frame's load image (1.44 M pixels at
// 1200x1200). Doubles are added in four interleaved partial sums: one running sum is a chain of
// dependent additions, four cycles a pixel, which made these passes a visible part of each
// remap. The order is fixed, so a sum is the same on every run, rank and thread count. Integer
// counts are summed exactly.
#pragma once

#include <cstddef>
#include <cstdint>

namespace remap {

inline double runSum(const double* load, std::size_t n) {
  double lane[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int l = 0; l < 4; ++l) lane[l] += load[i + l];
  for (; i < n; ++i) lane[0] += load[i];
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

inline double runSum(const std::uint32_t* load, std::size_t n) {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += load[i];
  return static_cast<double>(sum);
}

}  // namespace remap
