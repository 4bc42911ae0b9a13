// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// a * b + c as one fused instruction where the target has FMA (one rounding instead of two), and
// as a multiply and an add elsewhere. The build turns off the compiler's own contraction (see the
// top-level CMakeLists.txt), so a fused operation happens only where the code asks for it: in the
// integrators' series and look-ups, whose results no other code has to reproduce bit for bit.
// (std::fma without hardware support is a slow library call, hence the fallback.)
#pragma once

#include <cmath>

namespace pvr {

[[gnu::always_inline]] inline double mulAdd(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

}  // namespace pvr
