// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The vocabulary of the remap layer: ids of clusters, processors (ranks) and screen cells, and
// their sentinels. The names say what an integer means in a signature; they are aliases, not
// distinct types (the ids index arrays everywhere), so the compiler does not keep a cluster id
// from being passed as a rank.
#pragma once

#include <cstdint>

namespace remap {

using ClusterId = std::int32_t;
using Rank = std::int32_t;
// A cell of the coarse screen grid (row-major), not a mesh cell.
using ScreenCellId = std::int32_t;

inline constexpr ClusterId kNoCluster = -1;
inline constexpr Rank kNoRank = -1;  // a pixel nobody renders: no load there
inline constexpr ScreenCellId kNoScreenCell = -1;

}  // namespace remap
