// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What a mesh harness does with a mesh a reader accepted: render a tiny image, so that the walk,
// the integrators and the visibility sort meet every odd mesh a reader lets through.
#pragma once

#include <cmath>
#include <cstdlib>

#include "renderer/camera.h"
#include "renderer/render.h"
#include "renderer/mesh/tet_mesh.h"
#include "renderer/transfer_function.h"

namespace fuzz {

inline void renderTiny(const pvr::TetMesh& mesh) {
  if (mesh.numCells() == 0 || mesh.numCells() > 2000) return;
  const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), 6, 5, {30.0, 20.0, 1.0});
  const pvr::TransferFunction tf = pvr::TransferFunction::preset("scene");
  for (const char* integrator : {"midpoint", "exact"}) {
    pvr::RenderOptions options;
    options.integrator = pvr::IntegratorSpec::parse(integrator);
    const pvr::RenderResult r = pvr::render(mesh, camera, tf, options, pvr::PixelSet::fullFrame(6, 5));
    // A pixel is a colour: finite, premultiplied, within [0, 1].
    for (float v : r.image.data()) {
      if (!(v >= -1e-6f && v <= 1.0f + 1e-6f)) std::abort();
    }
  }
}

}  // namespace fuzz
