// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// What every transfer function a reader accepts must give across its range, whichever format it
// came from: colours in [0, 1] and extinctions between 0 and `most`, up to the few ulps
// interpolation may round past its control points. Aborts (a finding) otherwise.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "renderer/transfer_function.h"

namespace fuzz {

inline void checkTransferSample(const char* harness, const pvr::TfSample& s, double most, double t) {
  auto fail = [&](const char* what, double value) {
    std::fprintf(stderr, "%s: %s %.17g at t = %.17g\n", harness, what, value, t);
    std::abort();
  };
  for (double c : {s.r, s.g, s.b})
    if (!(c >= -1e-12 && c <= 1.0 + 1e-12)) fail("colour", c);
  if (!(s.sigma >= -1e-12 * most && s.sigma <= most * (1.0 + 1e-12))) fail("sigma", s.sigma);
}

}  // namespace fuzz
