// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The messages a browser sends `pvr --serve` (apps/viewer_state.h). Oracle: a message either
// fails with ViewerMessageError and leaves the state as it was, or is taken; a taken state
// survives its own encoding (what the other ranks receive), and its transfer function and camera
// are made without error, with finite colours and extinction within bounds.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "apps/viewer_state.h"
#include "renderer/camera.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "viewer message: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pvr::TransferFunction start = pvr::TransferFunction::preset("default");
  pvr_app::ViewerState state;
  const std::string before = pvr_app::encode(state);
  try {
    pvr_app::applyMessage(state, std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const pvr_app::ViewerMessageError&) {
    if (pvr_app::encode(state) != before) fail("a refused message changed the state");
    return 0;
  }
  const std::string encoded = pvr_app::encode(state);
  pvr_app::ViewerState copy;
  pvr_app::applyMessage(copy, encoded);  // throws (and the harness fails) if the encoding is not accepted
  if (pvr_app::encode(copy) != encoded) fail("the state changed through its encoding");
  const pvr::TransferFunction tf = pvr_app::viewerTransfer(state, start, 1.0);
  for (const pvr::TfPoint& p : tf.points())
    if (!std::isfinite(p.r + p.g + p.b) || !(p.sigma >= 0.0 && p.sigma <= pvr::TransferFunction::kMaxSigma))
      fail("a transfer function with a non-finite colour or an extinction out of bounds");
  pvr::Bounds box;
  box.lo = {-1, -1, -1};
  box.hi = {1, 1, 1};
  const pvr::Camera camera = pvr::Camera::fitted(box, 8, 6, state.view);
  if (!std::isfinite(camera.halfWidth()) || !std::isfinite(camera.halfHeight())) fail("a camera window is not finite");
  (void)pvr::IntegratorSpec::parse(state.integrator);
  return 0;
}
