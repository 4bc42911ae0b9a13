// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The sequential renderer's scene: a whole mesh with the cells the transfer function makes fully
// transparent left out (renderer/visibility.h), the camera fitted to the whole mesh's bounds and
// the transfer function spread over its value range, and what depends on the volume but not on
// the view (convexity, inverted cells) decided once. `pvr` without mpirun renders from it, and
// under mpirun --serial-baseline times the same render on each rank in turn.
#pragma once

#include <optional>
#include <vector>

#include "renderer/camera.h"
#include "renderer/render.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace pvr_app {

class SerialScene {
 public:
  // `mesh` must outlive the scene.
  // range: the transfer function's scalar range (default the mesh's value range).
  SerialScene(const pvr::TetMesh& mesh, const pvr::TransferFunction& tf, std::optional<pvr::ValueRange> range = {});
  SerialScene(const SerialScene&) = delete;
  SerialScene& operator=(const SerialScene&) = delete;

  const pvr::TetMesh& mesh() const { return *_mesh; }
  const pvr::ValueRange& range() const { return _range; }  // what the transfer function spans
  const pvr::TetMesh& volume() const { return _visible ? _visible->mesh : *_mesh; }  // the cells rendered
  bool convex() const { return _convex; }
  pvr::Camera camera(const pvr::ViewAngles& view, int width, int height) const {
    return pvr::Camera::fitted(_bounds, width, height, view);
  }
  // The render options of this scene; the caller sets integrator, ert, threads and the like.
  pvr::RenderOptions options() const;
  pvr::RenderResult render(const pvr::Camera& camera, const pvr::RenderOptions& options) const;

 private:
  const pvr::TetMesh* _mesh;
  const pvr::TransferFunction* _tf;
  pvr::Bounds _bounds;
  pvr::ValueRange _range;
  std::optional<pvr::SubMesh> _visible;
  bool _convex = false;
  std::vector<std::uint8_t> _inverted;
};

}  // namespace pvr_app
