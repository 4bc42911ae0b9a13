// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The one geometric predicate the traversal decides with: on which side of the directed screen
// edge a -> b the ray through q passes. Orthographic rays are parallel, so this 2D orientation of
// projected points is the Plücker side test of ray and edge. It has to be exact and consistent for
// the walk to be watertight: the sign for an edge must be the same in every cell and boundary face
// that shares it, and at every q exactly one of the faces around an edge or vertex may claim the ray.
//
//  * A floating-point filter (Shewchuk's ccwerrboundA) decides almost every call; the rest go to
//    an exact expansion-arithmetic evaluation, so the sign is that of the true determinant of the
//    given doubles, independent of the order the edge is written in.
//  * A determinant of exactly zero (the ray passes through the edge's line) is broken by
//    simulation of simplicity: q is treated as q + (e, e^2) for an infinitesimal e. The result is
//    antisymmetric in a, b and non-zero unless a and b project to the same point (an edge parallel
//    to the rays), which makes every face through that edge a zero-area face no ray is inside.
#pragma once

#include <cmath>

namespace pvr {

// +1 when q + (e, e^2) lies left of a -> b (counter-clockwise), -1 right, 0 only when a == b.
int orient2dSlow(double ax, double ay, double bx, double by, double qx, double qy);

// The same sign; *det gets the floating-point determinant (twice the signed area of a, b, q),
// which callers use as an approximate barycentric weight.
inline int orient2dSign(double ax, double ay, double bx, double by, double qx, double qy, double* det) {
  constexpr double kEpsilon = 0x1p-53;
  constexpr double kErrBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
  const double left = (ax - qx) * (by - qy);
  const double right = (ay - qy) * (bx - qx);
  const double d = left - right;
  *det = d;
  // Shewchuk's filter in one test: |d| above the bound on the rounding error of left - right
  // (when left and right differ in sign that always holds, as no cancellation can occur). Written
  // without a branch on the sign, which was random and mispredicted about every other call; the
  // one branch left almost always goes the same way. left == 0 goes to the exact evaluation, as
  // in Shewchuk's code (an underflowed product), and so does every case the filter cannot decide.
  if (std::abs(d) > kErrBound * (std::abs(left) + std::abs(right)) && left != 0.0) [[likely]]
    return 2 * static_cast<int>(d > 0.0) - 1;
  return orient2dSlow(ax, ay, bx, by, qx, qy);
}

inline double orient2dValue(double ax, double ay, double bx, double by, double qx, double qy) {
  return (ax - qx) * (by - qy) - (ay - qy) * (bx - qx);
}

}  // namespace pvr
