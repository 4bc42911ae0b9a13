// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Transfer-function text files; what reads is evaluated across its range, where every sample
// must be a colour in [0, 1] and a finite extinction in [0, kMaxSigma], whichever lookup answers.
#include <cmath>
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "renderer/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::InputFile file(fuzz::bytesOf(data, size), ".txt");
  try {
    const pvr::TransferFunction tf = pvr::TransferFunction::readFile(file.path());
    const pvr::ScalarTransfer transfer(tf, {-2.0, 3.0});
    for (int i = 0; i <= 64; ++i) {
      const double t = i / 64.0;
      for (const pvr::TfSample s : {tf.atNormalized(t), transfer.at(-2.0 + 5.0 * t)}) {
        // Interpolation may round a few ulps past its ends, never more.
        for (double c : {s.r, s.g, s.b})
          if (!(c >= -1e-12 && c <= 1.0 + 1e-12)) std::abort();
        if (!(s.sigma >= 0.0 && s.sigma <= pvr::TransferFunction::kMaxSigma * (1.0 + 1e-12))) std::abort();
      }
    }
  } catch (const pvr::TransferFunctionError&) {
  }
  return 0;
}
