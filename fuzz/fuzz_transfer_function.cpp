// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Transfer-function text files; what reads is evaluated across its range, where every sample
// must be a colour in [0, 1] and an extinction between 0 and the largest control point's, up to
// rounding, whichever lookup answers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "renderer/transfer_function.h"

namespace {

[[noreturn]] void fail(const char* what, double value, double t) {
  std::fprintf(stderr, "transfer function: %s %.17g at t = %.17g\n", what, value, t);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::InputFile file(fuzz::bytesOf(data, size), ".txt");
  try {
    const pvr::TransferFunction tf = pvr::TransferFunction::readFile(file.path());
    const pvr::ScalarTransfer transfer(tf, {-2.0, 3.0});
    double most = 0.0;  // the largest extinction of a control point: interpolation stays below it
    for (const pvr::TfPoint& p : tf.points()) most = std::max(most, p.sigma);
    for (int i = 0; i <= 64; ++i) {
      const double t = i / 64.0;
      for (const pvr::TfSample s : {tf.atNormalized(t), transfer.at(-2.0 + 5.0 * t)}) {
        // Interpolation may round a few ulps past its ends, never more.
        for (double c : {s.r, s.g, s.b})
          if (!(c >= -1e-12 && c <= 1.0 + 1e-12)) fail("colour", c, t);
        if (!(s.sigma >= -1e-12 * most && s.sigma <= most * (1.0 + 1e-12))) fail("sigma", s.sigma, t);
      }
    }
  } catch (const pvr::TransferFunctionError&) {
  }
  return 0;
}
