// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/visibility.h"

#include <algorithm>
#include <cmath>

namespace pvr {

bool transparentOver(const TransferFunction& tf, double t0, double t1) {
  t0 = std::clamp(t0, 0.0, 1.0);
  t1 = std::clamp(t1, 0.0, 1.0);
  if (tf.atNormalized(t0).sigma != 0.0 || tf.atNormalized(t1).sigma != 0.0) return false;
  for (const TfPoint& p : tf.points())
    if (p.t > t0 && p.t < t1 && p.sigma != 0.0) return false;
  return true;
}

std::vector<CellId> visibleCells(const TetMesh& mesh, const TransferFunction& tf, ValueRange range) {
  // Normalised as ScalarTransfer::normalize does: an empty range maps every value to 0.
  const double span = range.max - range.min;
  const double scale = span > 0.0 ? 1.0 / span : 0.0;
  auto normalized = [&](double s) {
    const double t = (s - range.min) * scale;
    return !(t > 0.0) ? 0.0 : (t > 1.0 ? 1.0 : t);
  };
  std::vector<CellId> visible;
  visible.reserve(static_cast<size_t>(mesh.numCells()));
  const std::span<const double> cell_values = mesh.cellValues();
  for (CellId c = 0; c < mesh.numCells(); ++c) {
    double lo = INFINITY, hi = -INFINITY;
    if (!cell_values.empty()) {
      lo = hi = cell_values[c];
    } else {
      for (NodeId n : mesh.cellNodes(c)) {
        lo = std::min(lo, mesh.value(n));
        hi = std::max(hi, mesh.value(n));
      }
    }
    if (!transparentOver(tf, normalized(lo), normalized(hi))) visible.push_back(c);
  }
  return visible;
}

std::optional<SubMesh> visiblePart(const TetMesh& mesh, const TransferFunction& tf, ValueRange range, size_t min_cells) {
  const std::vector<CellId> visible = visibleCells(mesh, tf, range);
  if (visible.size() < std::max<size_t>(min_cells, 1) || visible.size() == static_cast<size_t>(mesh.numCells()))
    return std::nullopt;
  return extractSubMesh(mesh, visible);
}

}  // namespace pvr
