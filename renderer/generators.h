// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Meshes made in code: a box of hexes split into tets (for closed-form tests) and the embedded
// default scene, a thick C-shaped ring (non-convex twice over: the hole in the middle and the gap
// in the ring, so rays leave and re-enter the mesh) carrying three Gaussian blobs. Both come with
// face adjacency built and are conforming by construction (structured grids, cell_split patterns).
#pragma once

#include <functional>
#include <string>

#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr {

using ScalarFunction = std::function<double(const Vec3&)>;

struct BoxMeshOptions {
  int nx = 4;  // hexes along each axis
  int ny = 4;
  int nz = 4;
  Vec3 lo{0.0, 0.0, 0.0};
  Vec3 hi{1.0, 1.0, 1.0};
  HexSplit split = HexSplit::kFive;
  ScalarFunction scalar;  // empty: zero everywhere
  std::string scalar_name = "s";
};

// nx * ny * nz * (5 or 6) tets, (nx+1)(ny+1)(nz+1) nodes numbered i fastest.
TetMesh makeBoxMesh(const BoxMeshOptions& options);

struct DefaultSceneOptions {
  double scale = 1.0;   // multiplies every coordinate (the ring's outer radius is `scale`)
  int resolution = 10;  // hexes across the ring's thickness and height; 8x that around it
};

// resolution^2 * 8 * resolution hexes, 5 tets each (40,000 tets at the default resolution).
TetMesh makeDefaultScene(const DefaultSceneOptions& options = {});
// The transfer function a renderer uses when the user names none: the "scene" preset, made for
// the default scene, without a mesh; "default" for the user's mesh.
inline const char* defaultTransferName(bool user_mesh) { return user_mesh ? "default" : "scene"; }

// The scene's scalar at an unscaled point (so tests can compare interpolated values with it).
double defaultSceneScalar(const Vec3& p);

}  // namespace pvr
