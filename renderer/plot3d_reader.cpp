// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// PLOT3D grid + solution reading, scalar derivation from Q, and the 5-tet split.
#include "renderer/plot3d_reader.h"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "renderer/cell_split.h"
#include "renderer/reader_util.h"

namespace pvr {
namespace {

constexpr double kGamma = 1.4;
constexpr std::array<std::string_view, 9> kScalarNames = {
    "density", "x_momentum", "y_momentum", "z_momentum", "momentum_magnitude", "velocity_magnitude", "energy", "pressure", "mach"};

struct Dims {
  std::int64_t ni = 0, nj = 0, nk = 0;
  std::int64_t count() const { return ni * nj * nk; }
};

Dims readDims(const std::string& bytes, bool big_endian) {
  return {io::loadBytes<std::int32_t>(bytes.data(), big_endian), io::loadBytes<std::int32_t>(bytes.data() + 4, big_endian),
          io::loadBytes<std::int32_t>(bytes.data() + 8, big_endian)};
}

bool plausible(const Dims& d) {
  return d.ni > 0 && d.nj > 0 && d.nk > 0 && d.ni < (1 << 20) && d.nj < (1 << 20) && d.nk < (1 << 20) &&
         d.count() < std::numeric_limits<NodeId>::max() / 2;
}

std::string dimsText(const Dims& d) {
  return std::to_string(d.ni) + " x " + std::to_string(d.nj) + " x " + std::to_string(d.nk);
}

// The grid file decides the byte order: the one whose dims give exactly 12 + 12 N bytes.
bool gridByteOrder(const std::filesystem::path& file, const std::string& bytes) {
  if (bytes.size() < 12) throw MeshError(file, 0, "XYZ header", "file has " + std::to_string(bytes.size()) + " bytes, needs 12 for ni, nj, nk");
  for (bool big : {true, false}) {
    const Dims d = readDims(bytes, big);
    if (plausible(d) && bytes.size() >= static_cast<size_t>(12 + 12 * d.count())) return big;
  }
  const Dims d = readDims(bytes, true);
  if (d.ni == 12) {
    throw MeshError(file, 0, "XYZ header", "starts with 12, a Fortran record marker: only files without record markers are supported");
  }
  if (plausible(d)) {
    throw MeshError(file, 0, "XYZ data", "dims " + dimsText(d) + " need 12 + 12*N = " + std::to_string(12 + 12 * d.count()) +
                                             " bytes, the file has " + std::to_string(bytes.size()));
  }
  throw MeshError(file, 0, "XYZ header", "no plausible single-grid 3-D dims (read " + dimsText(d) + " big-endian)");
}

}  // namespace

std::span<const std::string_view> plot3dScalarNames() { return kScalarNames; }

TetMesh readPlot3d(const std::filesystem::path& xyz_file, const std::filesystem::path& q_file, std::string_view scalar,
                   MeshReport* report_out) {
  MeshReport report;
  const std::string xyz = io::readFileBytes(xyz_file);
  const std::string q = io::readFileBytes(q_file);

  // ---- sizes and byte order ----
  const bool big = gridByteOrder(xyz_file, xyz);
  const Dims dims = readDims(xyz, big);
  const std::int64_t n = dims.count();
  const auto xyz_size = static_cast<size_t>(12 + 12 * n);
  if (xyz.size() > xyz_size) {
    report.warnings.push_back(xyz_file.string() + ": " + std::to_string(xyz.size() - xyz_size) + " bytes after the grid data ignored");
  }
  if (q.size() < 12) throw MeshError(q_file, 0, "Q header", "file has " + std::to_string(q.size()) + " bytes, needs 12 for ni, nj, nk");
  const Dims qdims = readDims(q, big);
  if (qdims.ni != dims.ni || qdims.nj != dims.nj || qdims.nk != dims.nk) {
    throw MeshError(q_file, 0, "Q header", "dims " + dimsText(qdims) + " differ from the grid's " + dimsText(dims));
  }
  const auto q_size = static_cast<size_t>(28 + 20 * n);
  if (q.size() < q_size) {
    throw MeshError(q_file, 0, "Q data", "file has " + std::to_string(q.size()) + " bytes, needs 28 + 20*N = " + std::to_string(q_size));
  }
  if (q.size() > q_size) {
    // bluntfinq.bin carries 484 zero bytes of padding; anything else is suspicious but harmless.
    bool zeros = true;
    for (size_t i = q_size; i < q.size() && zeros; ++i) zeros = q[i] == 0;
    report.warnings.push_back(q_file.string() + ": " + std::to_string(q.size() - q_size) + (zeros ? " zero" : "") +
                              " bytes after the Q data ignored");
  }

  // ---- positions ----
  std::vector<Vec3> positions(static_cast<size_t>(n));
  const char* x = xyz.data() + 12;
  for (std::int64_t p = 0; p < n; ++p) {
    positions[p] = {io::loadBytes<float>(x + 4 * p, big), io::loadBytes<float>(x + 4 * (n + p), big),
                    io::loadBytes<float>(x + 4 * (2 * n + p), big)};
    if (!isFinite(positions[p])) {
      const std::int64_t i = p % dims.ni;
      const std::int64_t j = (p / dims.ni) % dims.nj;
      const std::int64_t k = p / (dims.ni * dims.nj);
      throw MeshError(xyz_file, 0, "XYZ data",
                      "node (i,j,k) = (" + std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) + ") is not finite");
    }
  }

  // ---- scalar from Q ----
  std::string name = scalar.empty() ? std::string(kScalarNames[0]) : std::string(scalar);
  int which = -1;
  for (size_t s = 0; s < kScalarNames.size(); ++s) {
    if (kScalarNames[s] == name) which = static_cast<int>(s);
  }
  if (which < 0) {
    std::string list;
    for (auto s : kScalarNames) list += (list.empty() ? "" : ", ") + std::string(s);
    throw MeshError(q_file, 0, "scalar", "no PLOT3D scalar named '" + name + "'; available: " + list);
  }
  const char* qd = q.data() + 28;
  auto qv = [&](int var, std::int64_t p) { return static_cast<double>(io::loadBytes<float>(qd + 4 * (var * n + p), big)); };
  if (which >= 7) {
    bool any_energy = false;
    for (std::int64_t p = 0; p < n && !any_energy; ++p) any_energy = qv(4, p) != 0.0;
    if (!any_energy) throw MeshError(q_file, 0, "Q energy", "'" + name + "' needs the energy Q[4], which is zero at every node");
  }
  std::vector<double> values(static_cast<size_t>(n));
  for (std::int64_t p = 0; p < n; ++p) {
    const double rho = qv(0, p);
    const Vec3 m{qv(1, p), qv(2, p), qv(3, p)};
    const double e = qv(4, p);
    if (which >= 5 && !(rho > 0.0)) {
      throw MeshError(q_file, 0, "Q density", "'" + name + "' divides by the density, which is " + std::to_string(rho) + " at node " + std::to_string(p));
    }
    const double pressure = (kGamma - 1.0) * (e - 0.5 * dot(m, m) / rho);
    double v = 0.0;
    switch (which) {
      case 0: v = rho; break;
      case 1: v = m.x; break;
      case 2: v = m.y; break;
      case 3: v = m.z; break;
      case 4: v = length(m); break;
      case 5: v = length(m) / rho; break;
      case 6: v = e; break;
      case 7: v = pressure; break;
      default: v = pressure > 0.0 ? (length(m) / rho) / std::sqrt(kGamma * pressure / rho) : 0.0; break;
    }
    if (!std::isfinite(v)) throw MeshError(q_file, 0, "Q data", "'" + name + "' is not finite at node " + std::to_string(p));
    values[p] = v;
  }

  // ---- 5 tets per hexahedron ----
  const auto ni = static_cast<int>(dims.ni);
  const auto nj = static_cast<int>(dims.nj);
  auto node_of = [ni, nj](int i, int j, int k) { return static_cast<NodeId>(i + ni * (j + nj * k)); };
  std::vector<std::array<NodeId, 4>> tets = splitStructuredGrid(ni, nj, static_cast<int>(dims.nk), HexSplit::kFive, node_of);
  if (tets.empty()) throw MeshError(xyz_file, 0, "XYZ header", "dims " + dimsText(dims) + " hold no hexahedron");
  TetMesh mesh(std::move(positions), std::move(tets), std::move(values), name);
  io::finishMesh(mesh, report);
  if (report_out) *report_out = std::move(report);
  return mesh;
}

}  // namespace pvr
