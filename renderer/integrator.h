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
//    (integration by parts: d/dx T = -sigma T). I is closed form for constant sigma; for a thin
//    piece (sigma0 L + |sigma1 - sigma0| L / 2 <= 1/4, nearly every cell of the data sets) I / L - T(L)
//    is a double power series in sigma0 L and (sigma1 - sigma0) L / 2 truncated at degree 7 (error
//    < 4e-10); otherwise adaptive Simpson (absolute error 1e-8 per unit length in I, so per colour
//    channel), cut off where the optical depth reaches 50. exact-reference always takes the
//    quadrature, to 1e-12.
//  * adaptive (tolerance T): per segment the cheapest of three rules that keeps the ray's error
//    bound within T. On one linear piece (no breakpoint inside), with a = sigma0 L and
//    d = (sigma1 - sigma0) L, every rule has the exact opacity (sigma is linear, so the optical
//    depth is a + d/2) and differs only in the tail I / L - T(L), the colour being
//    c0 alpha + (c1 - c0) tail:
//      - midpoint, tail = alpha / 2 (c_mid alpha). Its colour error is c' times
//        integral (x - L/2) (w(x) - w(L/2)) dx with w = sigma T, |w'| <= |sigma'| + sigma^2 and
//        integral (x - L/2)^2 dx = L^3 / 12, so at most |c1 - c0| (|d| + m^2) / 12, m = max sigma L.
//      - corrected: tail = alpha / 2 + ((a + d) T(L) - a) / 12, the trapezoid rule for
//        integral T du with its Euler-Maclaurin end correction (T'(0) = -a, T'(1) = -(a + d) T(L)).
//        Its remainder is at most max |T''''| / 720 <= (m^4 + 6 m^2 |d| + 3 d^2) / 720, times |c1 - c0|.
//      - exact (the series or the quadrature), its own error 4e-10 or 1e-8 times |c1 - c0|.
//    Opacities being exact, the transmittance in front of each segment is exact, so the pixel's
//    error is at most the sum over segments of transmittance times segment error: front to back,
//    each segment takes the first rule whose error keeps that sum within T. A segment that crosses
//    a breakpoint is cut there into linear pieces, each choosing its rule the same way with the
//    transmittance in front of it. Early ray termination adds what it leaves out, 1 - A.
//    RayColor::bound is the per-pixel result. (samples:N would cost N exponentials for midpoint's
//    error / N^2; the corrected rule costs a few multiplications for a fourth-order one.)
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "renderer/exact_series.h"
#include "renderer/transfer_function.h"
#include "renderer/traversal.h"

namespace pvr {

struct IntegratorSpec {
  enum class Kind { kMidpoint, kSamples, kExact, kAdaptive };
  Kind kind = Kind::kMidpoint;
  int samples = 1;  // for kSamples, >= 1
  // kExact only: the converged reference, adaptive quadrature to 1e-12 on every piece with no
  // series shortcut ("exact-reference"; slow, for error reports and tests).
  bool reference = false;
  // kAdaptive only: the bound on every pixel's error, per premultiplied channel, in (0, 1].
  double tolerance = kDefaultTolerance;
  static constexpr double kDefaultTolerance = 1e-4;

  // "midpoint", "samples:N", "exact", "exact-reference", "adaptive" (default tolerance) or
  // "adaptive:T"; throws std::invalid_argument naming the text.
  static IntegratorSpec parse(const std::string& text);
  std::string name() const;
};

struct RayColor {
  double r = 0.0, g = 0.0, b = 0.0, a = 0.0;  // premultiplied
  // adaptive only: the bound on this ray's error so far (each channel), and how many of its
  // segments took the corrected and the exact rule.
  double bound = 0.0;
  std::int32_t corrected_segments = 0;
  std::int32_t exact_segments = 0;
};

// What the exact integrator remembers from one segment to the next along a walk: the exit of a
// cell is the entry of the next, so the transfer function there is looked up once.
struct ExactCarry {
  double s = std::numeric_limits<double>::quiet_NaN();
  ScalarTransfer::Lookup at;
};

class Integrator {
 public:
  // ert in (0, 1]; throws std::invalid_argument otherwise.
  Integrator(const ScalarTransfer& transfer, IntegratorSpec spec, double ert);

  // Composites one segment behind `ray`. Returns false once the ray is opaque enough to stop.
  bool add(const Segment& segment, RayColor& ray) const;
  // The same for a kind known at compile time (the render loop dispatches once per frame).
  template <IntegratorSpec::Kind K>
  [[gnu::always_inline]] bool addAs(const Segment& segment, RayColor& ray, ExactCarry& carry) const {
    if constexpr (K == IntegratorSpec::Kind::kMidpoint) return addMidpoint(segment, ray);
    if constexpr (K == IntegratorSpec::Kind::kSamples) return addSamples(segment, ray);
    if constexpr (K == IntegratorSpec::Kind::kExact) return addExact(segment, ray, &carry);
    if constexpr (K == IntegratorSpec::Kind::kAdaptive) return addAdaptive(segment, ray, carry);
  }
  IntegratorSpec::Kind kind() const { return _spec.kind; }
  bool terminated(const RayColor& ray) const { return ray.a >= _ert; }

  // Colour and opacity of one segment on its own (exact integrator; for tests and callers that
  // composite themselves).
  // carry: the previous segment's exit along the same walk, or null.
  RayColor exactSegment(const Segment& segment, ExactCarry* carry = nullptr) const;
  // The general case of exactSegment: breakpoints inside the segment (out of line).
  RayColor exactSegmentSplit(const Segment& segment, const TfSample& entry) const;

 private:
  void compositePiece(double r, double g, double b, double alpha, RayColor& ray) const;
  bool addMidpoint(const Segment& segment, RayColor& ray) const;
  bool addSamples(const Segment& segment, RayColor& ray) const;
  bool addExact(const Segment& segment, RayColor& ray, ExactCarry* carry = nullptr) const;
  bool addAdaptive(const Segment& segment, RayColor& ray, ExactCarry& carry) const;
  // adaptive: the tail of one linear piece (extinction sigma0 to sigma1 over `length`, colour
  // change dc, exact opacity `opacity`) by the cheapest rule whose error bound, weighted by the
  // transmittance `front` before the piece, keeps ray.bound within the tolerance: midpoint, the
  // corrected trapezoid, or exact. Adds that bound to ray.bound; returns the tail and the rule
  // (0 midpoint, 1 corrected, 2 exact).
  struct PieceRule {
    double tail;
    int rule;
  };
  PieceRule adaptivePiece(double sigma0, double sigma1, double length, double dc, double opacity, double front,
                          RayColor& ray) const;
  // adaptive across breakpoints: each linear piece by adaptivePiece, composited inside the segment.
  RayColor adaptiveSegmentSplit(const Segment& segment, const TfSample& entry, double front, RayColor& ray) const;
  // Composites a segment's own colour and opacity `c` behind `ray`.
  static void compositeSegment(const RayColor& c, RayColor& ray);

  const ScalarTransfer* _transfer;
  IntegratorSpec _spec;
  double _ert;
  bool _ert_on;
};


[[gnu::always_inline]] inline void Integrator::compositePiece(double r, double g, double b, double alpha, RayColor& ray) const {
  const double w = (1.0 - ray.a) * alpha;
  ray.r = mulAdd(w, r, ray.r);
  ray.g = mulAdd(w, g, ray.g);
  ray.b = mulAdd(w, b, ray.b);
  ray.a += w;
}

inline bool Integrator::add(const Segment& segment, RayColor& ray) const {
  switch (_spec.kind) {
    case IntegratorSpec::Kind::kMidpoint:
      return addMidpoint(segment, ray);
    case IntegratorSpec::Kind::kSamples:
      return addSamples(segment, ray);
    case IntegratorSpec::Kind::kExact:
      return addExact(segment, ray);
    case IntegratorSpec::Kind::kAdaptive: {
      ExactCarry carry;
      return addAdaptive(segment, ray, carry);
    }
  }
  return true;
}

[[gnu::always_inline]] inline bool Integrator::addMidpoint(const Segment& seg, RayColor& ray) const {
  const double dt = seg.t_out - seg.t_in;
  if (dt > 0.0) {
    const TfSample c = _transfer->at(0.5 * (seg.s_in + seg.s_out));
    if (c.sigma > 0.0) compositePiece(c.r, c.g, c.b, detail::opacityOf(c.sigma * dt), ray);
  }
  return !(_ert_on && ray.a >= _ert);
}

inline bool Integrator::addSamples(const Segment& seg, RayColor& ray) const {
  const double dt = (seg.t_out - seg.t_in) / _spec.samples;
  if (!(dt > 0.0)) return !(_ert_on && ray.a >= _ert);
  const double ds = (seg.s_out - seg.s_in) / _spec.samples;
  for (int k = 0; k < _spec.samples; ++k) {
    const TfSample c = _transfer->at(seg.s_in + (k + 0.5) * ds);
    if (c.sigma > 0.0) compositePiece(c.r, c.g, c.b, detail::opacityOf(c.sigma * dt), ray);
    if (_ert_on && ray.a >= _ert) return false;
  }
  return true;
}

// (Forced inline, as the walk's other steps are: called once per cell.)
[[gnu::always_inline]] inline RayColor Integrator::exactSegment(const Segment& seg, ExactCarry* carry) const {
  RayColor out;
  // Step 1: the transfer function at both ends (the entry usually carried over from the last cell).
  const ScalarTransfer::Lookup in = carry && carry->s == seg.s_in ? carry->at : _transfer->lookup(seg.s_in);
  // A constant segment (cell data) looks the transfer function up once.
  const ScalarTransfer::Lookup exit = seg.s_out == seg.s_in ? in : _transfer->lookup(seg.s_out);
  if (carry) *carry = {seg.s_out, exit};
  const double length = seg.t_out - seg.t_in;
  if (!(length > 0.0)) return out;
  // Step 2, the common case: both ends in the same clean stretch between breakpoints, one piece.
  if (in.below >= 0 && in.below == exit.below) [[likely]] {
    const TfSample& c0 = in.c;
    const TfSample& c1 = exit.c;
    if (c0.sigma > 0.0 || c1.sigma > 0.0) {
      const auto [opacity, tail] = detail::pieceOptics(c0.sigma, c1.sigma, length, _spec.reference);
      out = {mulAdd(c0.r, opacity, (c1.r - c0.r) * tail), mulAdd(c0.g, opacity, (c1.g - c0.g) * tail),
             mulAdd(c0.b, opacity, (c1.b - c0.b) * tail), 1.0 - (1.0 - opacity)};
    }
    return out;
  }
  return exactSegmentSplit(seg, in.c);
}

[[gnu::always_inline]] inline void Integrator::compositeSegment(const RayColor& c, RayColor& ray) {
  if (c.a > 0.0) {
    const double w = 1.0 - ray.a;
    ray.r = mulAdd(w, c.r, ray.r);
    ray.g = mulAdd(w, c.g, ray.g);
    ray.b = mulAdd(w, c.b, ray.b);
    ray.a = mulAdd(w, c.a, ray.a);
  }
}

[[gnu::always_inline]] inline bool Integrator::addExact(const Segment& seg, RayColor& ray, ExactCarry* carry) const {
  compositeSegment(exactSegment(seg, carry), ray);
  return !(_ert_on && ray.a >= _ert);
}

// (Forced inline, as the walk's other integrators are: called once per cell.)
[[gnu::always_inline]] inline bool Integrator::addAdaptive(const Segment& seg, RayColor& ray, ExactCarry& carry) const {
  const ScalarTransfer::Lookup in = carry.s == seg.s_in ? carry.at : _transfer->lookup(seg.s_in);
  const ScalarTransfer::Lookup exit = seg.s_out == seg.s_in ? in : _transfer->lookup(seg.s_out);
  carry = {seg.s_out, exit};
  const double length = seg.t_out - seg.t_in;
  if (!(length > 0.0)) return !(_ert_on && ray.a >= _ert);
  const double front = 1.0 - ray.a;  // transmittance in front of the segment, exact
  RayColor c;
  if (in.below >= 0 && in.below == exit.below) [[likely]] {
    const TfSample& c0 = in.c;
    const TfSample& c1 = exit.c;
    if (c0.sigma > 0.0 || c1.sigma > 0.0) {
      const double opacity = detail::opacityOf(c0.sigma * length + 0.5 * ((c1.sigma - c0.sigma) * length));
      const double dc = std::max(std::max(std::abs(c1.r - c0.r), std::abs(c1.g - c0.g)), std::abs(c1.b - c0.b));
      const PieceRule piece = adaptivePiece(c0.sigma, c1.sigma, length, dc, opacity, front, ray);
      ray.corrected_segments += piece.rule == 1;
      ray.exact_segments += piece.rule == 2;
      const double tail = piece.tail;
      c = {mulAdd(c0.r, opacity, (c1.r - c0.r) * tail), mulAdd(c0.g, opacity, (c1.g - c0.g) * tail),
           mulAdd(c0.b, opacity, (c1.b - c0.b) * tail), opacity};
    }
  } else {
    c = adaptiveSegmentSplit(seg, in.c, front, ray);
  }
  compositeSegment(c, ray);
  if (_ert_on && ray.a >= _ert) {
    ray.bound += 1.0 - ray.a;  // what the rest of the ray could still have added
    return false;
  }
  return true;
}

[[gnu::always_inline]] inline Integrator::PieceRule Integrator::adaptivePiece(double sigma0, double sigma1,
                                                                             double length, double dc, double opacity,
                                                                             double front, RayColor& ray) const {
  // With a = sigma0 L and d = (sigma1 - sigma0) L, the colour is c0 alpha + (c1 - c0) tail.
  const double a = sigma0 * length, d = (sigma1 - sigma0) * length;
  const double thick = std::max(a, a + d);  // max sigma L
  const double thick2 = thick * thick, spread = std::abs(d);
  const double midpoint_error = dc * (spread + thick2) * (1.0 / 12.0);
  if (ray.bound + front * midpoint_error <= _spec.tolerance) [[likely]] {
    ray.bound += front * midpoint_error;
    return {0.5 * opacity, 0};  // c0 alpha + (c1 - c0) alpha / 2 = c_mid alpha
  }
  const double corrected_error = dc * (thick2 * (thick2 + 6.0 * spread) + 3.0 * d * d) * (1.0 / 720.0);
  if (ray.bound + front * corrected_error <= _spec.tolerance) {
    ray.bound += front * corrected_error;
    return {mulAdd((a + d) * (1.0 - opacity) - a, 1.0 / 12.0, 0.5 * opacity), 1};
  }
  ray.bound += front * dc * detail::pieceOpticsError(sigma0, sigma1, length);
  return {detail::pieceOptics(sigma0, sigma1, length, false).tail, 2};
}

}  // namespace pvr
