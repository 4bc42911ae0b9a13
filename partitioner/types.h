// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Basic vocabulary of the partitioner: ids of vertices, nets and parts, and the 64-bit weight
// type used for vertex weights, net costs and every sum of them (so totals above 2^31 are safe).
#pragma once

#include <cstdint>
#include <limits>

namespace hgp {

using VertexId = std::int32_t;
using NetId = std::int32_t;
using PartId = std::int32_t;
// Vertex weights, net costs and objective values.
using Weight = std::int64_t;

inline constexpr PartId kInvalidPart = -1;  // "free" in a fixed-part array, "unassigned" elsewhere
inline constexpr VertexId kInvalidVertex = -1;
inline constexpr NetId kInvalidNet = -1;
inline constexpr Weight kMaxWeight = std::numeric_limits<Weight>::max();

}  // namespace hgp
