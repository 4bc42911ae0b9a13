// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The exact integrator's per-piece optics, inline because they run once per cell: opacity
// 1 - T(L) and the tail I / L - T(L) of a piece over which sigma is linear (see integrator.h).
#pragma once

#include <array>
#include <cmath>

#include "renderer/fma.h"

namespace pvr::detail {

// 1 - exp(-tau) without expm1's cost: the Taylor series to tau^7 where it is accurate to a
// relative 1e-11 or better (tau < 1/16, the common case: thin cells, faint transfer functions),
// and 1 - exp(-tau) above, where the subtraction loses nothing that matters.
[[gnu::always_inline]] inline double opacityOf(double tau) {
  if (tau < 0.0625) {
    // tau * q(tau), q = sum_k (-tau)^k / (k + 1)!, evaluated in Estrin form: this sits on the
    // per-cell critical path and a Horner chain of seven dependent steps shows in profiles.
    const double t2 = tau * tau;
    const double t4 = t2 * t2;
    const double a = mulAdd(tau, -1.0 / 2, 1.0);
    const double b = mulAdd(tau, -1.0 / 24, 1.0 / 6);
    const double c = mulAdd(tau, -1.0 / 720, 1.0 / 120);
    const double d = 1.0 / 5040;
    return tau * mulAdd(t4, mulAdd(t2, d, c), mulAdd(t2, b, a));
  }
  return 1.0 - std::exp(-tau);
}


// The tail I / L - T(L) of a thin piece as a double power series. With u = x / L in [0, 1],
// T = exp(-(a u + b u^2)), a = sigma0 L, b = (sigma1 - sigma0) L / 2, and
//     I / L - T(1) = sum_{i,j} (-a)^i (-b)^j / (i! j!) * (1 / (i + 2j + 1) - 1),
// truncated at total degree 7 (4 or 5 for thinner pieces, see pieceOptics). For |a| + |b| <= 1/4
// the truncation error is below 4e-10 (checked
// against composite Gauss-Legendre quadrature over the whole admissible (a, b) region), far inside
// the quadrature tolerance, and it costs no exp and no branch. Thicker pieces take the quadrature.
inline constexpr int kSeriesDegree = 7;
inline constexpr double kSeriesRadius = 0.25;
inline constexpr std::array<std::array<double, kSeriesDegree + 1>, kSeriesDegree + 1> kTailSeries = [] {
  std::array<std::array<double, kSeriesDegree + 1>, kSeriesDegree + 1> c{};
  double fi = 1.0;  // i!
  for (int i = 0; i <= kSeriesDegree; ++i) {
    if (i > 0) fi *= i;
    double fj = 1.0;  // j!
    for (int j = 0; i + j <= kSeriesDegree; ++j) {
      if (j > 0) fj *= j;
      const double sign = (i + j) % 2 ? -1.0 : 1.0;
      c[i][j] = sign / (fi * fj) * (1.0 / (i + 2 * j + 1) - 1.0);
    }
  }
  return c;
}();

template <int kDegree>
[[gnu::always_inline]] inline double tailSeries(double a, double b) {
  double result = 0.0;
  for (int i = kDegree; i >= 0; --i) {
    double p = 0.0;
    for (int j = kDegree - i; j >= 0; --j) p = mulAdd(p, b, kTailSeries[i][j]);
    result = mulAdd(result, a, p);
  }
  return result;
}

// Opacity and tail of one piece over which sigma goes linearly from sigma0 to sigma1.
struct PieceOptics {
  double opacity, tail;
};

// The quadrature branch of pieceOptics, out of line (integrator.cpp).
double quadratureTail(double sigma0, double sigma1, double piece, double opacity, bool reference);

// (Forced inline: returned through memory, the pair cost a store-forwarding stall per cell.)
[[gnu::always_inline]] inline PieceOptics pieceOptics(double sigma0, double sigma1, double piece, bool reference) {
  const double tau = 0.5 * (sigma0 + sigma1) * piece;
  const double opacity = opacityOf(tau);
  const double a = sigma0 * piece, b = 0.5 * (sigma1 - sigma0) * piece;
  const double r = std::abs(a) + std::abs(b);
  if (!reference && r <= kSeriesRadius) [[likely]] {
    // Lower degrees suffice for thinner pieces: 4 for r <= 1/64 (error < 1e-11; about 9 in 10
    // pieces of the data sets), 5 for r <= 1/16 (< 1e-10).
    const double tail = r <= 0.015625 ? tailSeries<4>(a, b)
                        : r <= 0.0625 ? tailSeries<5>(a, b)
                                      : tailSeries<kSeriesDegree>(a, b);
    return {opacity, std::max(0.0, tail)};
  }
  return {opacity, quadratureTail(sigma0, sigma1, piece, opacity, reference)};
}

// A bound on pieceOptics' error in `tail` (not in reference mode): the series' truncation error,
// or the quadrature's tolerance for thicker pieces. A piece's colour error is this times
// |c1 - c0|; its opacity is closed form.
inline double pieceOpticsError(double sigma0, double sigma1, double piece) {
  constexpr double kSeriesError = 4e-10, kQuadratureError = 1e-8;
  const double r = std::abs(sigma0 * piece) + std::abs(0.5 * (sigma1 - sigma0) * piece);
  return r <= kSeriesRadius ? kSeriesError : kQuadratureError;
}

}  // namespace pvr::detail
