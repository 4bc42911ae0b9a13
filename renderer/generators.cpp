// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Box and default-scene generators on top of splitStructuredGrid.
#include "renderer/generators.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "renderer/mesh/face_adjacency.h"

namespace pvr {
namespace {

// A structured grid of ni x nj x nk points mapped through `place`, split into tets.
TetMesh structuredMesh(int ni, int nj, int nk, HexSplit split, const std::function<Vec3(int, int, int)>& place,
                       const ScalarFunction& scalar, const std::function<Vec3(const Vec3&)>& scalar_point, std::string name) {
  std::vector<Vec3> positions;
  std::vector<double> values;
  positions.reserve(static_cast<size_t>(ni) * nj * nk);
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const Vec3 p = place(i, j, k);
        positions.push_back(p);
        values.push_back(scalar ? scalar(scalar_point ? scalar_point(p) : p) : 0.0);
      }
    }
  }
  auto node_of = [ni, nj](int i, int j, int k) { return static_cast<NodeId>(i + ni * (j + nj * k)); };
  TetMesh mesh(std::move(positions), splitStructuredGrid(ni, nj, nk, split, node_of), std::move(values), std::move(name));
  buildFaceAdjacency(mesh);
  return mesh;
}

}  // namespace

TetMesh makeBoxMesh(const BoxMeshOptions& o) {
  if (o.nx < 1 || o.ny < 1 || o.nz < 1) throw std::invalid_argument("makeBoxMesh: need at least one hex along each axis");
  const Vec3 step{(o.hi.x - o.lo.x) / o.nx, (o.hi.y - o.lo.y) / o.ny, (o.hi.z - o.lo.z) / o.nz};
  auto place = [&](int i, int j, int k) {
    // The last layer sits exactly on hi, without rounding drift.
    return Vec3{i == o.nx ? o.hi.x : o.lo.x + i * step.x, j == o.ny ? o.hi.y : o.lo.y + j * step.y,
                k == o.nz ? o.hi.z : o.lo.z + k * step.z};
  };
  return structuredMesh(o.nx + 1, o.ny + 1, o.nz + 1, o.split, place, o.scalar, {}, o.scalar_name);
}

double defaultSceneScalar(const Vec3& p) {
  struct Blob {
    double radius, angle_deg, z, sigma, amplitude;
  };
  static constexpr Blob kBlobs[] = {{0.72, 90.0, 0.0, 0.18, 1.0}, {0.60, 200.0, 0.12, 0.12, 0.8}, {0.85, 290.0, -0.10, 0.10, 0.6}};
  double s = 0.1 * (p.z + 0.3) / 0.6;  // faint background so the whole ring is visible
  for (const Blob& b : kBlobs) {
    const double a = b.angle_deg * std::numbers::pi / 180.0;
    const Vec3 c{b.radius * std::cos(a), b.radius * std::sin(a), b.z};
    s += b.amplitude * std::exp(-dot(p - c, p - c) / (2.0 * b.sigma * b.sigma));
  }
  return s;
}

TetMesh makeDefaultScene(const DefaultSceneOptions& o) {
  if (o.resolution < 1 || !(o.scale > 0.0)) throw std::invalid_argument("makeDefaultScene: resolution >= 1 and scale > 0 required");
  // Ring: radius 0.45 .. 1, height -0.3 .. 0.3, angle 35 .. 325 degrees (the gap faces +x).
  constexpr double kInner = 0.45, kOuter = 1.0, kHalfHeight = 0.3;
  constexpr double kFrom = 35.0 * std::numbers::pi / 180.0, kTo = 325.0 * std::numbers::pi / 180.0;
  const int nr = o.resolution, nz = o.resolution, nt = 8 * o.resolution;
  auto place = [&](int i, int j, int k) {
    const double t = kFrom + (kTo - kFrom) * i / nt;
    const double r = kInner + (kOuter - kInner) * j / nr;
    const double z = -kHalfHeight + 2.0 * kHalfHeight * k / nz;
    return Vec3{o.scale * r * std::cos(t), o.scale * r * std::sin(t), o.scale * z};
  };
  const double inv = 1.0 / o.scale;
  return structuredMesh(nt + 1, nr + 1, nz + 1, HexSplit::kFive, place, defaultSceneScalar,
                        [inv](const Vec3& p) { return inv * p; }, "blobs");
}

}  // namespace pvr
