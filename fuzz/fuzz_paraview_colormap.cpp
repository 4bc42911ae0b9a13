// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// ParaView colour maps (renderer/paraview_transfer.h): the first byte picks the format (even: JSON,
// odd: XML), the rest is the file. Oracle: a map either fails with TransferFunctionError or gives a
// transfer function that converting again gives point for point, whose control points' extinctions
// are at most kMaxSigma, and whose samples pass the oracle every transfer function does
// (transfer_oracle.h).
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_input.h"
#include "fuzz/transfer_oracle.h"
#include "renderer/paraview_transfer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool json = data[0] % 2 == 0;
  const fuzz::InputFile file(fuzz::bytesOf(data + 1, size - 1), json ? ".json" : ".xml");
  try {
    const pvr::ParaViewColorMap map = json ? pvr::readParaViewJson(file.path()) : pvr::readParaViewXml(file.path());
    const pvr::TransferFunction tf = pvr::fromParaView(map, 0.5, "fuzz");
    const pvr::TransferFunction again = pvr::fromParaView(map, 0.5, "fuzz");
    bool same = tf.points().size() == again.points().size();
    for (size_t i = 0; same && i < tf.points().size(); ++i)
      same = tf.points()[i].t == again.points()[i].t && tf.points()[i].sigma == again.points()[i].sigma;
    if (!same) {
      std::fprintf(stderr, "paraview colour map: a second conversion gave other control points\n");
      std::abort();
    }
    double most = 0.0;
    for (const pvr::TfPoint& p : tf.points()) most = std::max(most, p.sigma);
    if (!(most <= pvr::TransferFunction::kMaxSigma)) {
      std::fprintf(stderr, "paraview colour map: extinction %.17g above the largest allowed\n", most);
      std::abort();
    }
    for (int i = 0; i <= 64; ++i) fuzz::checkTransferSample("paraview colour map", tf.atNormalized(i / 64.0), most, i / 64.0);
  } catch (const pvr::TransferFunctionError&) {
  }
  return 0;
}
