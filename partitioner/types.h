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
// The largest total vertex weight and total net cost a hypergraph may have. Far below 2^63, so
// that a part weight plus a vertex weight, (1 + eps) times a part's share, the flow network's
// infinity (kMaxWeight / 4) above any cut, and sums of a few objectives never overflow.
inline constexpr Weight kMaxTotalWeight = Weight{1} << 60;

}  // namespace hgp
