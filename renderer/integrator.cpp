// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The three integrators. See integrator.h for the equations.
#include "renderer/integrator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pvr {
namespace {

constexpr double kMaxOpticalDepth = 50.0;  // exp(-50) ~ 2e-22: nothing behind it shows
// Absolute error allowed in I / L, and so in each colour channel of a piece: well inside the
// 1e-7 the exact integrator promises, without refining cells whose T is nearly linear.
constexpr double kQuadratureTolerance = 1e-8;
constexpr double kReferenceTolerance = 1e-12;  // exact-reference

using detail::opacityOf;
using detail::pieceOptics;

// Optical depth tau(x) = s0 x + k x^2 / 2 along a piece with sigma(x) = s0 + k x.
struct LinearSigma {
  double s0, k;
  double tau(double x) const { return x * (s0 + 0.5 * k * x); }
  double transmittance(double x) const { return std::exp(-tau(x)); }
};

double simpson(const LinearSigma& f, double a, double b, double fa, double fm, double fb, double whole, double tol,
               int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f.transmittance(lm), frm = f.transmittance(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double diff = left + right - whole;
  if (depth <= 0 || std::abs(diff) <= 15.0 * tol) return left + right + diff / 15.0;
  return simpson(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         simpson(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

// Integral of T over [0, length] to an absolute tolerance tol per unit length; t_end = T(length),
// which the caller has already.
double integralOfTransmittance(const LinearSigma& f, double length, double t_end, double tol) {
  if (f.k == 0.0) return f.s0 > 0.0 ? -std::expm1(-f.s0 * length) / f.s0 : length;
  double end = length;
  if (f.tau(length) > kMaxOpticalDepth) {
    // Solve s0 x + k x^2 / 2 = kMaxOpticalDepth for the first x > 0 (tau is increasing there).
    const double disc = f.s0 * f.s0 + 2.0 * f.k * kMaxOpticalDepth;
    const double root = 2.0 * kMaxOpticalDepth / (f.s0 + std::sqrt(std::max(disc, 0.0)));
    end = std::clamp(root, 0.0, length);
  }
  const double fa = 1.0, fm = f.transmittance(0.5 * end), fb = end == length ? t_end : f.transmittance(end);
  const double whole = end / 6.0 * (fa + 4.0 * fm + fb);
  return simpson(f, 0.0, end, fa, fm, fb, whole, tol * length, 40);
}

}  // namespace

// The quadrature branch of pieceOptics, out of line so that the series branch inlines.
double detail::quadratureTail(double sigma0, double sigma1, double piece, double opacity, bool reference) {
  const LinearSigma f{sigma0, (sigma1 - sigma0) / piece};
  const double t_end = 1.0 - opacity;
  const double tol = reference ? kReferenceTolerance : kQuadratureTolerance;
  return std::max(0.0, integralOfTransmittance(f, piece, t_end, tol) / piece - t_end);
}


IntegratorSpec IntegratorSpec::parse(const std::string& text) {
  if (text == "midpoint") return {Kind::kMidpoint, 1};
  if (text == "exact") return {Kind::kExact, 1};
  if (text == "exact-reference") return {Kind::kExact, 1, true};
  if (text == "adaptive") return {Kind::kAdaptive, 1, false, kDefaultTolerance};
  if (text.rfind("adaptive:", 0) == 0) {
    const std::string t = text.substr(9);
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == t.size() && !t.empty() && value > 0.0 && value <= 1.0) return {Kind::kAdaptive, 1, false, value};
    throw std::invalid_argument("integrator '" + text + "': the tolerance T must be a number in (0, 1]");
  }
  if (text.rfind("samples:", 0) == 0) {
    const std::string n = text.substr(8);
    size_t used = 0;
    long value = 0;
    try {
      value = std::stol(n, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == n.size() && !n.empty() && value >= 1 && value <= 1000000)
      return {Kind::kSamples, static_cast<int>(value)};
    throw std::invalid_argument("integrator '" + text + "': N must be an integer in [1, 1000000]");
  }
  throw std::invalid_argument("unknown integrator '" + text +
                              "' (expected midpoint, samples:N, exact or exact-reference)");
}

std::string IntegratorSpec::name() const {
  switch (kind) {
    case Kind::kMidpoint:
      return "midpoint";
    case Kind::kSamples:
      return "samples:" + std::to_string(samples);
    case Kind::kExact:
      return reference ? "exact-reference" : "exact";
    case Kind::kAdaptive: {
      char text[32];
      std::snprintf(text, sizeof text, "adaptive:%g", tolerance);
      return text;
    }
  }
  return "?";
}

Integrator::Integrator(const ScalarTransfer& transfer, IntegratorSpec spec, double ert)
    : _transfer(&transfer), _spec(spec), _ert(ert), _ert_on(ert < 1.0) {
  if (!(ert > 0.0 && ert <= 1.0)) throw std::invalid_argument("early ray termination threshold must be in (0, 1]");
  if (spec.kind == IntegratorSpec::Kind::kSamples && spec.samples < 1)
    throw std::invalid_argument("samples:N needs N >= 1");
  if (spec.kind == IntegratorSpec::Kind::kAdaptive && !(spec.tolerance > 0.0 && spec.tolerance <= 1.0))
    throw std::invalid_argument("adaptive integration needs a tolerance in (0, 1]");
}

namespace {

// The linear pieces of a segment that crosses breakpoints: the breakpoints strictly inside
// (s_in, s_out) in ray order cut it; `visit(c0, c1, length, transmitted)` gets each piece with
// some extinction and returns its opacity, and the pieces composite front to back inside the
// segment (`out` gets their colour through visit, its opacity here).
template <typename Visit>
void forEachPiece(const ScalarTransfer& transfer, const Segment& seg, const TfSample& entry, RayColor& out, Visit visit) {
  const double length = seg.t_out - seg.t_in;
  TfSample c0 = entry;
  const double ds = seg.s_out - seg.s_in;
  const auto breaks = transfer.breakpoints();
  std::ptrdiff_t first = 0, count = 0;
  if (ds != 0.0) {
    const double lo = std::min(seg.s_in, seg.s_out), hi = std::max(seg.s_in, seg.s_out);
    first = std::upper_bound(breaks.begin(), breaks.end(), lo) - breaks.begin();
    count = std::max<std::ptrdiff_t>(0, (std::lower_bound(breaks.begin(), breaks.end(), hi) - breaks.begin()) - first);
  }
  double transmitted = 1.0;
  double x0 = 0.0;
  for (std::ptrdiff_t i = 0; i <= count; ++i) {
    double x1 = length, s1 = seg.s_out;
    if (i < count) {
      s1 = breaks[ds > 0.0 ? first + i : first + count - 1 - i];
      x1 = std::clamp((s1 - seg.s_in) / ds * length, x0, length);
    }
    const double piece = x1 - x0;
    const TfSample c1 = transfer.at(s1);
    if (piece > 0.0 && (c0.sigma > 0.0 || c1.sigma > 0.0)) transmitted *= 1.0 - visit(c0, c1, piece, transmitted);
    c0 = c1;
    x0 = x1;
  }
  out.a = 1.0 - transmitted;
}

// One piece's colour, c0 alpha + (c1 - c0) tail, behind what the segment's earlier pieces let through.
void addPiece(const TfSample& c0, const TfSample& c1, double opacity, double tail, double transmitted, RayColor& out) {
  out.r += transmitted * (c0.r * opacity + (c1.r - c0.r) * tail);
  out.g += transmitted * (c0.g * opacity + (c1.g - c0.g) * tail);
  out.b += transmitted * (c0.b * opacity + (c1.b - c0.b) * tail);
}

}  // namespace

RayColor Integrator::exactSegmentSplit(const Segment& seg, const TfSample& entry) const {
  // Step 3, otherwise: each piece in closed form / series / quadrature.
  RayColor out;
  forEachPiece(*_transfer, seg, entry, out, [&](const TfSample& c0, const TfSample& c1, double piece, double transmitted) {
    const auto [opacity, tail] = pieceOptics(c0.sigma, c1.sigma, piece, _spec.reference);  // tail = I / L - T(L)
    addPiece(c0, c1, opacity, tail, transmitted, out);
    return opacity;
  });
  return out;
}

RayColor Integrator::adaptiveSegmentSplit(const Segment& seg, const TfSample& entry, double front, RayColor& ray) const {
  RayColor out;
  int worst = 0;  // the costliest rule a piece took
  forEachPiece(*_transfer, seg, entry, out, [&](const TfSample& c0, const TfSample& c1, double piece, double transmitted) {
    // Every rule's opacity is exact, so the transmittance in front of the piece is too.
    const double opacity = detail::opacityOf(c0.sigma * piece + 0.5 * ((c1.sigma - c0.sigma) * piece));
    const double dc = std::max({std::abs(c1.r - c0.r), std::abs(c1.g - c0.g), std::abs(c1.b - c0.b)});
    const PieceRule rule = adaptivePiece(c0.sigma, c1.sigma, piece, dc, opacity, front * transmitted, ray);
    worst = std::max(worst, rule.rule);
    addPiece(c0, c1, opacity, rule.tail, transmitted, out);
    return opacity;
  });
  ray.corrected_segments += worst == 1;
  ray.exact_segments += worst == 2;
  return out;
}

}  // namespace pvr
