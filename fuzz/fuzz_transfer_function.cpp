// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Transfer-function text files; what reads is evaluated across its range, where every sample
// must be a colour in [0, 1] and an extinction between 0 and the largest control point's, up to
// rounding, whichever lookup answers.
#include <algorithm>

#include "fuzz/fuzz_input.h"
#include "fuzz/transfer_oracle.h"
#include "renderer/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::InputFile file(fuzz::bytesOf(data, size), ".txt");
  try {
    const pvr::TransferFunction tf = pvr::TransferFunction::readFile(file.path());
    const pvr::ScalarTransfer transfer(tf, {-2.0, 3.0});
    double most = 0.0;  // the largest extinction of a control point: interpolation stays below it
    for (const pvr::TfPoint& p : tf.points()) most = std::max(most, p.sigma);
    for (int i = 0; i <= 64; ++i) {
      const double t = i / 64.0;
      for (const pvr::TfSample s : {tf.atNormalized(t), transfer.at(-2.0 + 5.0 * t)})
        fuzz::checkTransferSample("transfer function", s, most, t);
    }
  } catch (const pvr::TransferFunctionError&) {
  }
  return 0;
}
