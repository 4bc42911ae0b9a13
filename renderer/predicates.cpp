// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Exact 2D orientation by expansion arithmetic (Shewchuk, "Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", 1997): every difference and product is kept
// as an exact sum of doubles, and the sign of the exact sum is the sign of the largest component
// of its non-overlapping expansion. Only reached when the filter in predicates.h cannot decide.
// Assumes no underflow (coordinates far above 1e-150 in magnitude differences).
#include "renderer/predicates.h"

#include <cmath>

namespace pvr {
namespace {

inline void twoSum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

inline void twoDiff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

inline void twoProduct(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Sign of the exact sum of `n` doubles: Grow-Expansion with zero elimination, in place.
int expansionSign(const double* terms, int n) {
  double e[40];
  int size = 0;
  for (int k = 0; k < n; ++k) {
    double q = terms[k];
    int m = 0;
    for (int i = 0; i < size; ++i) {
      double sum, err;
      twoSum(q, e[i], sum, err);
      if (err != 0.0) e[m++] = err;
      q = sum;
    }
    if (q != 0.0) e[m++] = q;
    size = m;
  }
  return size == 0 ? 0 : (e[size - 1] > 0.0 ? 1 : -1);
}

}  // namespace

namespace {

// Perturbed sign for an exactly zero determinant: q becomes q + (e, e^2), and
// d det / d qx = ay - by, d det / d qy = bx - ax.
int tieBreak(double ax, double ay, double bx, double by) {
  if (ay != by) return ay > by ? 1 : -1;
  if (ax != bx) return bx > ax ? 1 : -1;
  return 0;
}

int sign(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

}  // namespace

int orient2dSlow(double ax, double ay, double bx, double by, double qx, double qy) {
  // Cheap exact cases first; axis-parallel and point-like edges are common in structured grids
  // seen along an axis. Differences of doubles keep their sign exactly.
  if (ax == bx) {  // det = (ax - qx)(by - ay)
    const int s = sign(ax - qx) * sign(by - ay);
    return s != 0 ? s : tieBreak(ax, ay, bx, by);
  }
  if (ay == by) {  // det = (ay - qy)(ax - bx)
    const int s = sign(ay - qy) * sign(ax - bx);
    return s != 0 ? s : tieBreak(ax, ay, bx, by);
  }
  // det = (ax - qx)(by - qy) - (ay - qy)(bx - qx), each difference an exact pair hi + lo.
  double d[4][2];
  twoDiff(ax, qx, d[0][0], d[0][1]);
  twoDiff(by, qy, d[1][0], d[1][1]);
  twoDiff(ay, qy, d[2][0], d[2][1]);
  twoDiff(bx, qx, d[3][0], d[3][1]);
  double terms[16];
  int n = 0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      twoProduct(d[0][i], d[1][j], terms[n], terms[n + 1]);
      n += 2;
      twoProduct(d[2][i], d[3][j], terms[n], terms[n + 1]);
      terms[n] = -terms[n];
      terms[n + 1] = -terms[n + 1];
      n += 2;
    }
  }
  const int s = expansionSign(terms, n);
  return s != 0 ? s : tieBreak(ax, ay, bx, by);
}

}  // namespace pvr
