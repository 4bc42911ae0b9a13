// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// ParaView colour maps (renderer/paraview_transfer.h): the first byte picks the format (even: JSON,
// odd: XML), the rest is the file. Oracle: a map either fails with TransferFunctionError or gives a
// transfer function whose colours lie in [0, 1] and extinctions in [0, kMaxSigma] everywhere (up to
// rounding), and
// reading it twice gives the same control points.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "renderer/paraview_transfer.h"

namespace {

[[noreturn]] void fail(const char* what, double value, double t) {
  std::fprintf(stderr, "paraview colour map: %s %.17g at t = %.17g\n", what, value, t);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool json = data[0] % 2 == 0;
  const fuzz::InputFile file(fuzz::bytesOf(data + 1, size - 1), json ? ".json" : ".xml");
  try {
    const pvr::ParaViewColorMap map = json ? pvr::readParaViewJson(file.path()) : pvr::readParaViewXml(file.path());
    const pvr::TransferFunction tf = pvr::fromParaView(map, 0.5, "fuzz");
    const pvr::TransferFunction again = pvr::fromParaView(map, 0.5, "fuzz");
    if (tf.points().size() != again.points().size()) fail("point count differs", 0, 0);
    for (size_t i = 0; i < tf.points().size(); ++i)
      if (tf.points()[i].t != again.points()[i].t || tf.points()[i].sigma != again.points()[i].sigma)
        fail("second read differs", tf.points()[i].sigma, tf.points()[i].t);
    for (int i = 0; i <= 64; ++i) {
      const double t = i / 64.0;
      const pvr::TfSample s = tf.atNormalized(t);
      for (double c : {s.r, s.g, s.b})
        if (!(c >= -1e-12 && c <= 1.0 + 1e-12)) fail("colour", c, t);
      // Interpolation between control points may round a few ulps past them, never more.
      if (!(s.sigma >= 0.0 && s.sigma <= pvr::TransferFunction::kMaxSigma * (1.0 + 1e-12))) fail("sigma", s.sigma, t);
    }
  } catch (const pvr::TransferFunctionError&) {
  }
  return 0;
}
