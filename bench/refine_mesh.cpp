// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Larger versions of the shared meshes, for bench/big_mesh_bench.py:
//
//   refine_mesh plot3d XYZ Q FACTOR OUT_PREFIX
//     Trilinear refinement of a single-grid PLOT3D pair: every hexahedron becomes FACTOR^3, the
//     new nodes' coordinates and Q values interpolated trilinearly from the old hexahedron's
//     corners. Writes OUT_PREFIXxyz.bin and OUT_PREFIXq.bin in the input's layout (whole format,
//     no record markers, float32, the input's byte order).
//   refine_mesh tets MESH LEVELS OUT.vtk
//     Each tetrahedron split into 8 (corners and edge midpoints; the inner octahedron cut along
//     one diagonal) LEVELS times; the scalar at a midpoint is the mean of the edge's ends, so the
//     piecewise-linear field is the same as the input's and the exact integrator's image barely
//     changes. Writes a BINARY legacy VTK 5.1 file (int64 offsets and connectivity, as ParaView
//     writes them).
//
// Outputs go to a temporary file renamed into place. Not installed; a benchmark tool.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "renderer/mesh/mesh_io.h"

namespace {

using std::int64_t;

std::vector<char> readAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return bytes;
}

template <class T>
T load(const char* p, bool big) {
  auto v = std::bit_cast<std::array<char, sizeof(T)>>(T{});
  std::memcpy(v.data(), p, sizeof(T));
  if (big != (std::endian::native == std::endian::big)) std::reverse(v.begin(), v.end());
  return std::bit_cast<T>(v);
}

template <class T>
void store(std::vector<char>& out, T value, bool big) {
  auto v = std::bit_cast<std::array<char, sizeof(T)>>(value);
  if (big != (std::endian::native == std::endian::big)) std::reverse(v.begin(), v.end());
  out.insert(out.end(), v.begin(), v.end());
}

void writeReplacing(const std::filesystem::path& file, const std::vector<char>& bytes) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, file);
}

// ---- PLOT3D: trilinear refinement ----

struct Grid {
  int64_t ni = 0, nj = 0, nk = 0;
  int64_t count() const { return ni * nj * nk; }
};

// Refines `arrays` consecutive float arrays of the grid starting at `data`, appending them to out.
void refineArrays(const char* data, int arrays, const Grid& in, const Grid& out_grid, int factor, bool big,
                  std::vector<char>& out) {
  const int64_t n = in.count();
  std::vector<float> src(static_cast<size_t>(n));
  for (int a = 0; a < arrays; ++a) {
    for (int64_t p = 0; p < n; ++p) src[p] = load<float>(data + 4 * (a * n + p), big);
    auto at = [&](int64_t i, int64_t j, int64_t k) { return static_cast<double>(src[i + in.ni * (j + in.nj * k)]); };
    for (int64_t K = 0; K < out_grid.nk; ++K)
      for (int64_t J = 0; J < out_grid.nj; ++J)
        for (int64_t I = 0; I < out_grid.ni; ++I) {
          // The old cell holding the new node, and the node's place in it; the last node of an
          // axis lies at the end of the last cell.
          const int64_t i = std::min(I / factor, in.ni - 2), j = std::min(J / factor, in.nj - 2), k = std::min(K / factor, in.nk - 2);
          const double u = static_cast<double>(I - i * factor) / factor, v = static_cast<double>(J - j * factor) / factor,
                       w = static_cast<double>(K - k * factor) / factor;
          double value = 0.0;
          for (int c = 0; c < 8; ++c) {
            const int a0 = c & 1, b0 = (c >> 1) & 1, d0 = (c >> 2) & 1;
            value += (a0 ? u : 1 - u) * (b0 ? v : 1 - v) * (d0 ? w : 1 - w) * at(i + a0, j + b0, k + d0);
          }
          store<float>(out, static_cast<float>(value), big);
        }
  }
}

void refinePlot3d(const std::filesystem::path& xyz_file, const std::filesystem::path& q_file, int factor,
                  const std::string& prefix) {
  const std::vector<char> xyz = readAll(xyz_file), q = readAll(q_file);
  if (xyz.size() < 12 || q.size() < 28) throw std::runtime_error("PLOT3D files too short");
  // The byte order whose dims match the grid file's size.
  bool big = true;
  Grid in{load<std::int32_t>(xyz.data(), big), load<std::int32_t>(xyz.data() + 4, big), load<std::int32_t>(xyz.data() + 8, big)};
  if (in.ni <= 0 || in.ni > (1 << 20) || 12 + 12 * in.count() > static_cast<int64_t>(xyz.size())) {
    big = false;
    in = {load<std::int32_t>(xyz.data(), big), load<std::int32_t>(xyz.data() + 4, big), load<std::int32_t>(xyz.data() + 8, big)};
  }
  if (in.ni < 2 || in.nj < 2 || in.nk < 2 || 12 + 12 * in.count() > static_cast<int64_t>(xyz.size()) ||
      28 + 20 * in.count() > static_cast<int64_t>(q.size()))
    throw std::runtime_error("not a single-grid PLOT3D pair without record markers");
  const Grid out_grid{(in.ni - 1) * factor + 1, (in.nj - 1) * factor + 1, (in.nk - 1) * factor + 1};
  if (5 * (out_grid.ni - 1) * (out_grid.nj - 1) * (out_grid.nk - 1) >= (int64_t{1} << 31))
    throw std::runtime_error("refined grid has more tets than 32-bit cell ids");

  std::vector<char> out;
  out.reserve(static_cast<size_t>(28 + 20 * out_grid.count()));
  for (int64_t d : {out_grid.ni, out_grid.nj, out_grid.nk}) store<std::int32_t>(out, static_cast<std::int32_t>(d), big);
  refineArrays(xyz.data() + 12, 3, in, out_grid, factor, big, out);
  writeReplacing(prefix + "xyz.bin", out);
  out.clear();
  for (int64_t d : {out_grid.ni, out_grid.nj, out_grid.nk}) store<std::int32_t>(out, static_cast<std::int32_t>(d), big);
  out.insert(out.end(), q.begin() + 12, q.begin() + 28);  // fsmach, alpha, re, time
  refineArrays(q.data() + 28, 5, in, out_grid, factor, big, out);
  writeReplacing(prefix + "q.bin", out);
  std::cout << out_grid.ni << " x " << out_grid.nj << " x " << out_grid.nk << " nodes, "
            << 5 * (out_grid.ni - 1) * (out_grid.nj - 1) * (out_grid.nk - 1) << " tets\n";
}

// ---- tetrahedra: split into 8 ----

struct Tets {
  std::vector<std::array<double, 3>> points;
  std::vector<double> values;
  std::vector<std::array<int64_t, 4>> cells;
};

Tets splitEight(const Tets& in) {
  // Edges as sorted (low, high) node pairs, numbered after the old nodes.
  static constexpr std::array<std::array<int, 2>, 6> kEdges = {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
  std::vector<std::uint64_t> keys;
  keys.reserve(in.cells.size() * 6);
  auto key = [](int64_t a, int64_t b) { return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b)); };
  for (const auto& c : in.cells)
    for (const auto& e : kEdges) keys.push_back(key(c[e[0]], c[e[1]]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const auto old_nodes = static_cast<int64_t>(in.points.size());

  Tets out;
  out.points = in.points;
  out.values = in.values;
  for (std::uint64_t k : keys) {
    const auto a = static_cast<int64_t>(k >> 32), b = static_cast<int64_t>(k & 0xffffffffu);
    out.points.push_back({(in.points[a][0] + in.points[b][0]) / 2, (in.points[a][1] + in.points[b][1]) / 2,
                          (in.points[a][2] + in.points[b][2]) / 2});
    out.values.push_back((in.values[a] + in.values[b]) / 2);
  }
  out.cells.reserve(in.cells.size() * 8);
  for (const auto& c : in.cells) {
    std::array<int64_t, 6> m;  // midpoints of kEdges, in order: 01 02 03 12 13 23
    for (int e = 0; e < 6; ++e) {
      const std::uint64_t k = key(c[kEdges[e][0]], c[kEdges[e][1]]);
      m[e] = old_nodes + (std::lower_bound(keys.begin(), keys.end(), k) - keys.begin());
    }
    out.cells.push_back({c[0], m[0], m[1], m[2]});
    out.cells.push_back({m[0], c[1], m[3], m[4]});
    out.cells.push_back({m[1], m[3], c[2], m[5]});
    out.cells.push_back({m[2], m[4], m[5], c[3]});
    // The octahedron around the diagonal m02-m13, whose ring is m01 m12 m23 m03.
    const std::array<int64_t, 4> ring = {m[0], m[3], m[5], m[2]};
    for (int r = 0; r < 4; ++r) out.cells.push_back({m[1], m[4], ring[r], ring[(r + 1) % 4]});
  }
  return out;
}

void writeLegacyVtk(const std::filesystem::path& file, const Tets& tets, const std::string& scalar) {
  std::vector<char> out;
  auto text = [&out](const std::string& s) { out.insert(out.end(), s.begin(), s.end()); };
  const auto n = tets.points.size(), m = tets.cells.size();
  text("# vtk DataFile Version 5.1\nrefined by bench/refine_mesh\nBINARY\nDATASET UNSTRUCTURED_GRID\n");
  text("POINTS " + std::to_string(n) + " float\n");
  for (const auto& p : tets.points)
    for (double x : p) store<float>(out, static_cast<float>(x), true);
  text("\nCELLS " + std::to_string(m + 1) + " " + std::to_string(4 * m) + "\nOFFSETS vtktypeint64\n");
  for (size_t c = 0; c <= m; ++c) store<int64_t>(out, static_cast<int64_t>(4 * c), true);
  text("\nCONNECTIVITY vtktypeint64\n");
  for (const auto& c : tets.cells)
    for (int64_t v : c) store<int64_t>(out, v, true);
  text("\nCELL_TYPES " + std::to_string(m) + "\n");
  for (size_t c = 0; c < m; ++c) store<std::int32_t>(out, 10, true);
  text("\nPOINT_DATA " + std::to_string(n) + "\nSCALARS " + scalar + " float 1\nLOOKUP_TABLE default\n");
  for (double v : tets.values) store<float>(out, static_cast<float>(v), true);
  text("\n");
  writeReplacing(file, out);
}

void refineTets(const std::filesystem::path& mesh_file, int levels, const std::filesystem::path& out_file) {
  const pvr::TetMesh mesh = pvr::readMesh({mesh_file, {}, {}});
  Tets tets;
  for (const auto& p : mesh.positions()) tets.points.push_back({p.x, p.y, p.z});
  tets.values.assign(mesh.values().begin(), mesh.values().end());
  for (const auto& c : mesh.cells()) tets.cells.push_back({c[0], c[1], c[2], c[3]});
  for (int l = 0; l < levels; ++l) tets = splitEight(tets);
  if (tets.cells.size() >= (size_t{1} << 31)) throw std::runtime_error("refined mesh has more tets than 32-bit cell ids");
  writeLegacyVtk(out_file, tets, mesh.scalarName().empty() ? "scalar" : mesh.scalarName());
  std::cout << tets.points.size() << " nodes, " << tets.cells.size() << " tets\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() == 5 && args[0] == "plot3d") {
      refinePlot3d(args[1], args[2], std::stoi(args[3]), args[4]);
    } else if (args.size() == 4 && args[0] == "tets") {
      refineTets(args[1], std::stoi(args[2]), args[3]);
    } else {
      std::cerr << "usage: refine_mesh plot3d XYZ Q FACTOR OUT_PREFIX | refine_mesh tets MESH LEVELS OUT.vtk\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "refine_mesh: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
