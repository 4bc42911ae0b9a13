// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/serial_scene.h"

#include "renderer/traversal.h"
#include "renderer/visibility.h"

namespace pvr_app {

SerialScene::SerialScene(const pvr::TetMesh& mesh, const pvr::TransferFunction& tf, std::optional<pvr::ValueRange> range)
    : _mesh(&mesh), _tf(&tf), _bounds(mesh.bounds()), _range(range.value_or(mesh.valueRange())) {
  _visible = pvr::visiblePart(mesh, tf, _range);
  // Properties of the volume, not of the view: decided once, outside the timed render calls.
  _convex = pvr::boundaryIsConvex(volume());
  _inverted = pvr::invertedCells(volume());
}

pvr::RenderOptions SerialScene::options() const {
  pvr::RenderOptions options;
  options.range = _range;
  options.convex = _convex;
  options.inverted = std::span<const std::uint8_t>(_inverted);
  return options;
}

pvr::RenderResult SerialScene::render(const pvr::Camera& camera, const pvr::RenderOptions& options) const {
  return pvr::render(volume(), camera, *_tf, options, pvr::PixelSet::fullFrame(camera.width(), camera.height()));
}

}  // namespace pvr_app
