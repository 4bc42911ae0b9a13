// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// ParaView cameras (renderer/paraview_camera.h): the first byte picks the form (even: the text
// of --camera, odd: a .pvcc file), the rest is the input. Oracle: it either fails with
// CameraError or gives a camera of finite numbers with distinct position and focal point, and a
// camera fitted from it to a unit box either is built or fails with CameraError.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_input.h"
#include "renderer/camera.h"
#include "renderer/paraview_camera.h"

namespace {

bool finite(const pvr::Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool text = data[0] % 2 == 0;
  try {
    pvr::LookAt camera;
    if (text) {
      camera = pvr::parseLookAt(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
    } else {
      const fuzz::InputFile file(fuzz::bytesOf(data + 1, size - 1), ".pvcc");
      camera = pvr::readPvcc(file.path());
    }
    if (!finite(camera.position) || !finite(camera.focal_point) || !finite(camera.view_up) ||
        !std::isfinite(camera.view_angle) || !std::isfinite(camera.parallel_scale) ||
        !(pvr::length(camera.focal_point - camera.position) > 0.0)) {
      std::fprintf(stderr, "camera: accepted a camera with a non-finite number or no view direction\n");
      std::abort();
    }
    try {
      pvr::Bounds box;
      box.lo = {-1, -1, -1};
      box.hi = {1, 1, 1};
      const pvr::Camera fitted = pvr::Camera::fitted(box, 8, 6, pvr::ViewAngles{.look_at = camera});
      if (!std::isfinite(fitted.halfWidth()) || !std::isfinite(fitted.halfHeight())) {
        std::fprintf(stderr, "camera: a fitted window is not finite\n");
        std::abort();
      }
    } catch (const pvr::CameraError&) {
    } catch (const std::invalid_argument&) {  // Camera's own checks (a window too small or too large)
    }
  } catch (const pvr::CameraError&) {
  }
  return 0;
}
