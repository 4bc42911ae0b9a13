// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Helpers for the renderer tests: a temporary directory, byte builders for binary fixtures
// (written by the tests, never committed), and mesh checks computed independently of
// face_adjacency.cpp (boundary edge closure, total volume, neighbour symmetry).
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include "renderer/image.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/tet_mesh.h"

namespace pvr::test {

using pvr::sameBits;  // renderer/image.h

inline std::filesystem::path testDataDir() { return std::filesystem::path(PVR_TEST_DATA_DIR) / "mesh"; }

// The datasets folder, or empty when this machine has no shared/ (the caller skips with a MESSAGE).
inline std::filesystem::path datasetsDir() {
  const std::filesystem::path d = std::filesystem::path(PVR_SHARED_DIR) / "datasets";
  return std::filesystem::exists(d / "README.md") ? d : std::filesystem::path();
}

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    _path = std::filesystem::temp_directory_path() /
            ("pvr_renderer_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(_path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(_path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path file(const std::string& name) const { return _path / name; }

 private:
  std::filesystem::path _path;
};

inline void writeFile(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Appends values in a chosen byte order.
struct Bytes {
  std::string data;
  bool big_endian = true;

  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    data.append(b, sizeof(T));
    return *this;
  }
  Bytes& text(const std::string& s) {
    data += s;
    return *this;
  }
};

inline double totalVolume(const TetMesh& m) {
  double v = 0.0;
  for (CellId c = 0; c < m.numCells(); ++c) v += m.signedVolume(c);
  return v;
}

// Boundary edges used by a number of boundary faces other than two (0 for a closed surface).
inline std::int64_t openBoundaryEdges(const TetMesh& m) {
  std::map<std::pair<NodeId, NodeId>, int> uses;
  for (const CellFace& b : m.boundaryFaces()) {
    const auto v = m.faceNodes(b.cell, b.face);
    for (int e = 0; e < 3; ++e) ++uses[{std::min(v[e], v[(e + 1) % 3]), std::max(v[e], v[(e + 1) % 3])}];
  }
  std::int64_t open = 0;
  for (const auto& [edge, n] : uses) open += n != 2;
  return open;
}

// Every neighbour points back through the matching face; returns the number of faces that do not.
inline std::int64_t facesNotPointingBack(const TetMesh& m) {
  std::int64_t bad = 0;
  for (CellId c = 0; c < m.numCells(); ++c) {
    for (int f = 0; f < 4; ++f) {
      const CellId d = m.neighbor(c, f);
      if (d == kNoCell) continue;
      const int g = m.neighborFace(c, f);
      bad += m.neighbor(d, g) != c || m.neighborFace(d, g) != f;
    }
  }
  return bad;
}

// True when p lies in some cell (brute force over all cells, with a small tolerance).
inline bool insideAnyCell(const TetMesh& m, const Vec3& p) {
  for (CellId c = 0; c < m.numCells(); ++c) {
    const auto& n = m.cellNodes(c);
    const double v = orient3d(m.position(n[0]), m.position(n[1]), m.position(n[2]), m.position(n[3]));
    if (v <= 0.0) continue;
    bool in = true;
    for (int f = 0; f < 4 && in; ++f) {
      const auto t = m.faceNodes(c, f);
      in = orient3d(m.position(t[0]), m.position(t[1]), m.position(t[2]), p) <= 1e-12 * v;
    }
    if (in) return true;
  }
  return false;
}

// The MeshError that f() throws; fails the test when it throws none.
template <class F>
MeshError meshErrorOf(F f) {
  try {
    f();
  } catch (const MeshError& e) {
    return e;
  }
  FAIL("no MeshError thrown");
  return MeshError("", 0, "", "");
}

inline std::filesystem::path fixture(const char* name) { return testDataDir() / name; }

}  // namespace pvr::test
