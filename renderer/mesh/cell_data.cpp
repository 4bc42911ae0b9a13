// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/mesh/cell_data.h"

namespace pvr {

std::optional<CellData> parseCellData(std::string_view name) {
  if (name == "constant") return CellData::kConstant;
  if (name == "to-points") return CellData::kToPoints;
  return std::nullopt;
}

const char* cellDataName(CellData mode) { return mode == CellData::kConstant ? "constant" : "to-points"; }

std::vector<double> cellDataToPoints(std::span<const std::int64_t> offsets, std::span<const std::int64_t> connectivity,
                                     std::span<const double> cell_values, std::size_t num_points) {
  std::vector<double> sum(num_points, 0.0);
  std::vector<std::uint32_t> uses(num_points, 0);
  for (std::size_t c = 0; c + 1 < offsets.size() && c < cell_values.size(); ++c) {
    for (std::int64_t i = offsets[c]; i < offsets[c + 1]; ++i) {
      const std::int64_t id = connectivity[static_cast<std::size_t>(i)];
      if (id < 0 || static_cast<std::uint64_t>(id) >= num_points) continue;  // a skipped cell's ids are not checked
      const auto p = static_cast<std::size_t>(id);
      sum[p] += cell_values[c];
      ++uses[p];
    }
  }
  for (std::size_t p = 0; p < num_points; ++p) sum[p] = uses[p] > 0 ? sum[p] / uses[p] : 0.0;
  return sum;
}

}  // namespace pvr
