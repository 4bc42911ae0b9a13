// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Morton index and the cell/node renumbering built on it.
#include "renderer/mesh/cell_order.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "renderer/thread_ranges.h"

namespace pvr {

namespace {

// The bits of v (below 2^21) spread to every third bit.
std::uint64_t spreadBits(std::uint32_t v) {
  std::uint64_t x = v & 0x1fffffu;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

}  // namespace

std::uint64_t mortonIndex(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spreadBits(x) << 2 | spreadBits(y) << 1 | spreadBits(z);
}

std::vector<CellId> orderAlongCurve(TetMesh& mesh) {
  constexpr int kBits = 11;  // 3 x 11 bits of curve index above the 31 bits of a cell id
  const CellId cells = mesh.numCells();
  const Bounds& box = mesh.bounds();
  const Vec3 extent = box.extent();
  // One scale for all axes keeps the curve's cells cubes, so a flat mesh still gets 2^11 of them
  // along its long side.
  const double side = std::max({extent.x, extent.y, extent.z});
  const double scale = side > 0.0 ? (1 << kBits) / side : 0.0;
  auto grid = [scale](double v) {
    return static_cast<std::uint32_t>(std::clamp(std::floor(v * scale), 0.0, static_cast<double>((1 << kBits) - 1)));
  };
  std::vector<std::uint64_t> keys(static_cast<size_t>(cells));
  runRanges(evenRanges(cells, threadsFor(cells)), [&](int, std::int64_t begin, std::int64_t end) {
    for (auto c = static_cast<CellId>(begin); c < end; ++c) {
      const auto& n = mesh.cellNodes(c);
      const Vec3 centre = 0.25 * (mesh.position(n[0]) + mesh.position(n[1]) + mesh.position(n[2]) + mesh.position(n[3]));
      const Vec3 at = centre - box.lo;
      keys[c] = (mortonIndex(grid(at.x), grid(at.y), grid(at.z)) << 31) | static_cast<std::uint64_t>(c);
    }
  });
  // Least-significant-digit radix sort on the curve index only: stable, so equal indices stay in
  // cell order (which the low 31 bits carry along).
  std::vector<std::uint64_t> buffer(keys.size());
  for (int shift = 31; shift < 31 + 3 * kBits; shift += kBits) {
    std::array<std::int64_t, (1 << kBits) + 1> start{};
    for (std::uint64_t k : keys) ++start[((k >> shift) & ((1u << kBits) - 1)) + 1];
    for (size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (std::uint64_t k : keys) buffer[start[(k >> shift) & ((1u << kBits) - 1)]++] = k;
    keys.swap(buffer);
  }
  buffer = {};
  std::vector<CellId> new_cell(static_cast<size_t>(cells));
  std::vector<NodeId> new_node(static_cast<size_t>(mesh.numNodes()), kNoNode);
  NodeId next_node = 0;
  for (CellId i = 0; i < cells; ++i) {
    const auto c = static_cast<CellId>(keys[i] & 0x7fffffffu);
    new_cell[c] = i;
    for (NodeId n : mesh.cellNodes(c))
      if (new_node[n] == kNoNode) new_node[n] = next_node++;
  }
  keys = {};
  for (NodeId& n : new_node)  // nodes no cell uses go last, in their old order
    if (n == kNoNode) n = next_node++;
  mesh.renumber(new_cell, new_node);
  return new_cell;
}

}  // namespace pvr
