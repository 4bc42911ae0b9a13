// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Emission-absorption along a ray, front to back, from the segments a CellWalker yields. Colour
// is kept premultiplied, so compositing a piece of colour c and opacity alpha behind what the ray
// has gathered so far (C, A) is
//     C += (1 - A) * alpha * c,   A += (1 - A) * alpha,
// which is the thesis's equations 2.6-2.9 without their division by O_{i+1}. Opacity comes from
// the extinction sigma of the transfer function and the length dt of the piece:
// alpha = 1 - exp(-sigma dt). The ray stops once A >= ert (early ray termination; ert = 1 never stops).
//
// Integrators (the scalar is linear along each segment, from s_in to s_out):
//  * midpoint: one sample at the middle of the segment (the thesis's M_s = (P_s + Q_s) / 2).
//  * samples:N: N samples at the middles of N equal pieces; converges to exact as N grows.
//  * exact: splits the segment where the scalar crosses a transfer-function breakpoint, so sigma(x)
//    and c(x) are linear on each piece of length L, and uses
//        C = integral c sigma T dx = c0 (1 - T(L)) + (c1 - c0) (I / L - T(L)),
//        T(x) = exp(-sigma0 x - sigma' x^2 / 2),  I = integral_0^L T(x) dx,
//    (integration by parts: d/dx T = -sigma T). I is closed form for constant sigma and adaptive
//    Simpson otherwise (absolute error 1e-8 per unit length in I, so per colour channel), cut off
//    where the optical depth reaches 50.
#pragma once

#include <string>

#include "renderer/transfer_function.h"
#include "renderer/traversal.h"

namespace pvr {

struct IntegratorSpec {
  enum class Kind { kMidpoint, kSamples, kExact };
  Kind kind = Kind::kMidpoint;
  int samples = 1;  // for kSamples, >= 1

  // "midpoint", "samples:N", "exact"; throws std::invalid_argument naming the text.
  static IntegratorSpec parse(const std::string& text);
  std::string name() const;
};

struct RayColor {
  double r = 0.0, g = 0.0, b = 0.0, a = 0.0;  // premultiplied
};

class Integrator {
 public:
  // ert in (0, 1]; throws std::invalid_argument otherwise.
  Integrator(const ScalarTransfer& transfer, IntegratorSpec spec, double ert);

  // Composites one segment behind `ray`. Returns false once the ray is opaque enough to stop.
  bool add(const Segment& segment, RayColor& ray) const;
  bool terminated(const RayColor& ray) const { return ray.a >= _ert; }

  // Colour and opacity of one segment on its own (exact integrator; for tests and callers that
  // composite themselves).
  RayColor exactSegment(const Segment& segment) const;

 private:
  void compositePiece(double r, double g, double b, double alpha, RayColor& ray) const;
  bool addMidpoint(const Segment& segment, RayColor& ray) const;
  bool addSamples(const Segment& segment, RayColor& ray) const;
  bool addExact(const Segment& segment, RayColor& ray) const;

  const ScalarTransfer* _transfer;
  IntegratorSpec _spec;
  double _ert;
  bool _ert_on;
};

}  // namespace pvr
