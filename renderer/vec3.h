// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The small double-precision 3-vector the mesh layer stores node positions in. Kept to the
// operations the mesh, its readers and generators need; the renderer may grow it.
#pragma once

#include <cmath>

namespace pvr {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  double operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  double& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3 operator*(const Vec3& a, double s) { return s * a; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline bool isFinite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// The largest coordinate magnitude a mesh may have: a product of three coordinate differences
// (orientation tests, volumes) and the camera's window stay far from overflow below it, and no
// length scale anyone meshes comes near it (the observable universe is 1e27 m).
inline constexpr double kMaxCoordinate = 1e50;
// Finite and within +-kMaxCoordinate on every axis: what every reader requires of a node.
inline bool isMeshPosition(const Vec3& a) {
  return isFinite(a) && std::fabs(a.x) <= kMaxCoordinate && std::fabs(a.y) <= kMaxCoordinate && std::fabs(a.z) <= kMaxCoordinate;
}

// det[b-a, c-a, d-a]: six times the signed volume of tet (a, b, c, d); positive when d lies on
// the side of triangle (a, b, c) that its counter-clockwise normal points to.
inline double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(cross(b - a, c - a), d - a);
}

}  // namespace pvr
