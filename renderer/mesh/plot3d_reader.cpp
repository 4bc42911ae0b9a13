// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// PLOT3D grid + solution reading (whole or by node planes), scalar derivation from Q, and the
// 5-tet split.
#include "renderer/mesh/plot3d_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "renderer/mesh/cell_split.h"
#include "renderer/mesh/reader_util.h"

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
bool gridByteOrder(const std::filesystem::path& file, const std::string& header, std::uint64_t file_size) {
  for (bool big : {true, false}) {
    const Dims d = readDims(header, big);
    if (plausible(d) && file_size >= static_cast<std::uint64_t>(12 + 12 * d.count())) return big;
  }
  const Dims d = readDims(header, true);
  if (d.ni == 12) {
    throw MeshError(file, 0, "XYZ header", "starts with 12, a Fortran record marker: only files without record markers are supported");
  }
  if (plausible(d)) {
    throw MeshError(file, 0, "XYZ data", "dims " + dimsText(d) + " need 12 + 12*N = " + std::to_string(12 + 12 * d.count()) +
                                             " bytes, the file has " + std::to_string(file_size));
  }
  throw MeshError(file, 0, "XYZ header", "no plausible single-grid 3-D dims (read " + dimsText(d) + " big-endian)");
}

}  // namespace

std::span<const std::string_view> plot3dScalarNames() { return kScalarNames; }

Plot3dPair::Plot3dPair(std::filesystem::path xyz_file, std::filesystem::path q_file, std::string_view scalar)
    : _xyz(std::move(xyz_file)), _q(std::move(q_file)) {
  // ---- sizes and byte order, from the headers alone ----
  const io::FileRange xyz(_xyz);
  if (xyz.size() < 12) throw MeshError(_xyz, 0, "XYZ header", "file has " + std::to_string(xyz.size()) + " bytes, needs 12 for ni, nj, nk");
  const std::string xyz_header = xyz.read(0, 12);
  _big_endian = gridByteOrder(_xyz, xyz_header, xyz.size());
  const Dims dims = readDims(xyz_header, _big_endian);
  const std::int64_t n = dims.count();
  const auto xyz_size = static_cast<std::uint64_t>(12 + 12 * n);
  if (xyz.size() > xyz_size) _warnings.push_back(_xyz.string() + ": " + std::to_string(xyz.size() - xyz_size) + " bytes after the grid data ignored");
  const io::FileRange q(_q);
  if (q.size() < 12) throw MeshError(_q, 0, "Q header", "file has " + std::to_string(q.size()) + " bytes, needs 12 for ni, nj, nk");
  const Dims qdims = readDims(q.read(0, 12), _big_endian);
  if (qdims.ni != dims.ni || qdims.nj != dims.nj || qdims.nk != dims.nk) {
    throw MeshError(_q, 0, "Q header", "dims " + dimsText(qdims) + " differ from the grid's " + dimsText(dims));
  }
  const auto q_size = static_cast<std::uint64_t>(28 + 20 * n);
  if (q.size() < q_size) {
    throw MeshError(_q, 0, "Q data", "file has " + std::to_string(q.size()) + " bytes, needs 28 + 20*N = " + std::to_string(q_size));
  }
  if (q.size() > q_size) {
    // bluntfinq.bin carries 484 zero bytes of padding; anything else is suspicious but harmless.
    const std::string tail = q.read(q_size, q.size() - q_size);
    const bool zeros = std::all_of(tail.begin(), tail.end(), [](char c) { return c == 0; });
    _warnings.push_back(_q.string() + ": " + std::to_string(tail.size()) + (zeros ? " zero" : "") + " bytes after the Q data ignored");
  }
  _ni = dims.ni;
  _nj = dims.nj;
  _nk = dims.nk;
  _hexes = std::max<std::int64_t>(_ni - 1, 0) * std::max<std::int64_t>(_nj - 1, 0) * std::max<std::int64_t>(_nk - 1, 0);
  if (_hexes == 0) throw MeshError(_xyz, 0, "XYZ header", "dims " + dimsText(dims) + " hold no hexahedron");
  if (5 * _hexes > std::numeric_limits<CellId>::max()) throw MeshError(_xyz, 0, "XYZ header", "dims " + dimsText(dims) + " give more tets than 32-bit cell ids");

  // ---- the scalar ----
  _scalar = scalar.empty() ? std::string(kScalarNames[0]) : std::string(scalar);
  _which = -1;
  for (size_t s = 0; s < kScalarNames.size(); ++s) {
    if (kScalarNames[s] == _scalar) _which = static_cast<int>(s);
  }
  if (_which < 0) {
    std::string list;
    for (auto s : kScalarNames) list += (list.empty() ? "" : ", ") + std::string(s);
    throw MeshError(_q, 0, "scalar", "no PLOT3D scalar named '" + _scalar + "'; available: " + list);
  }
}

Plot3dPair::Cells Plot3dPair::readCells(CellId begin, CellId end) const {
  if (begin < 0 || end > numCells() || begin >= end) throw std::invalid_argument("Plot3dPair::readCells: an empty or out-of-range cell range");
  // The node planes k0 .. k1 + 1 hold every node of the hexahedra of planes k0 .. k1.
  const std::int64_t plane_hexes = (_ni - 1) * (_nj - 1), plane_nodes = _ni * _nj, n = _ni * _nj * _nk;
  const std::int64_t k0 = (begin / 5) / plane_hexes, k1 = ((end - 1) / 5) / plane_hexes;
  const std::int64_t first = k0 * plane_nodes, count = (k1 + 2 - k0) * plane_nodes;

  // ---- positions and the scalar of those nodes (the file's bytes freed as soon as they are read) ----
  std::vector<Vec3> plane_positions(static_cast<size_t>(count));
  std::vector<double> plane_values(static_cast<size_t>(count));
  Cells out;
  {
    const io::FileRange xyz(_xyz), q(_q);
    std::array<std::string, 3> axes;
    for (int a = 0; a < 3; ++a) axes[a] = xyz.read(12 + 4 * static_cast<std::uint64_t>(a * n + first), 4 * static_cast<std::uint64_t>(count));
    std::array<std::string, 5> vars;
    for (int v = 0; v < 5; ++v) vars[v] = q.read(28 + 4 * static_cast<std::uint64_t>(v * n + first), 4 * static_cast<std::uint64_t>(count));
    const bool big = _big_endian;
    auto load = [big](const std::string& bytes, std::int64_t at) { return io::loadBytes<float>(bytes.data() + 4 * at, big); };
    for (std::int64_t at = 0; at < count; ++at) {
      const std::int64_t p = first + at;
      plane_positions[at] = {load(axes[0], at), load(axes[1], at), load(axes[2], at)};
      if (!isFinite(plane_positions[at])) {
        const std::int64_t i = p % _ni, j = (p / _ni) % _nj, k = p / (_ni * _nj);
        throw MeshError(_xyz, 0, "XYZ data",
                        "node (i,j,k) = (" + std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) + ") is not finite");
      }
      const double rho = load(vars[0], at);
      const Vec3 m{load(vars[1], at), load(vars[2], at), load(vars[3], at)};
      const double e = load(vars[4], at);
      out.energy_seen = out.energy_seen || e != 0.0;
      if (_which >= 5 && !(rho > 0.0)) {
        throw MeshError(_q, 0, "Q density", "'" + _scalar + "' divides by the density, which is " + std::to_string(rho) + " at node " + std::to_string(p));
      }
      const double pressure = (kGamma - 1.0) * (e - 0.5 * dot(m, m) / rho);
      double v = 0.0;
      switch (_which) {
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
      if (!std::isfinite(v)) throw MeshError(_q, 0, "Q data", "'" + _scalar + "' is not finite at node " + std::to_string(p));
      plane_values[at] = v;
    }
  }

  // ---- 5 tets per hexahedron of those planes, then the requested range ----
  const auto ni = static_cast<int>(_ni), nj = static_cast<int>(_nj);
  auto node_of = [ni, nj](int i, int j, int k) { return static_cast<NodeId>(i + ni * (j + nj * k)); };
  auto in_planes = [k0, k1](int, int, int k) { return k >= k0 && k <= k1; };
  std::vector<std::array<NodeId, 4>> tets = splitStructuredGrid(ni, nj, static_cast<int>(_nk), HexSplit::kFive, node_of, in_planes);
  const std::int64_t offset = 5 * k0 * plane_hexes;
  tets.erase(tets.begin() + (end - offset), tets.end());
  tets.erase(tets.begin(), tets.begin() + (begin - offset));

  // ---- only the nodes those cells use, numbered in increasing global order ----
  std::vector<NodeId> local(static_cast<size_t>(count), -1);
  std::int64_t used = 0;
  for (const auto& t : tets)
    for (NodeId g : t) {
      used += local[g - first] < 0;
      local[g - first] = 0;
    }
  std::vector<Vec3> positions;
  std::vector<double> values;
  if (used == count) {  // every node of the planes (a whole grid): the arrays as they are
    out.global_nodes.resize(static_cast<size_t>(count));
    for (std::int64_t at = 0; at < count; ++at) out.global_nodes[at] = static_cast<NodeId>(first + at);
    positions = std::move(plane_positions);
    values = std::move(plane_values);
    if (first != 0)
      for (auto& t : tets)
        for (NodeId& g : t) g -= static_cast<NodeId>(first);
  } else {
    positions.reserve(static_cast<size_t>(used));
    values.reserve(static_cast<size_t>(used));
    out.global_nodes.reserve(static_cast<size_t>(used));
    for (std::int64_t at = 0; at < count; ++at) {
      if (local[at] < 0) continue;
      local[at] = static_cast<NodeId>(out.global_nodes.size());
      out.global_nodes.push_back(static_cast<NodeId>(first + at));
      positions.push_back(plane_positions[at]);
      values.push_back(plane_values[at]);
    }
    for (auto& t : tets)
      for (NodeId& g : t) g = local[g - first];
  }
  local = {};
  plane_positions = {};
  plane_values = {};
  out.mesh = TetMesh(std::move(positions), std::move(tets), std::move(values), _scalar);
  return out;
}

void Plot3dPair::requireEnergy(bool seen_anywhere) const {
  if (_which >= 7 && !seen_anywhere)
    throw MeshError(_q, 0, "Q energy", "'" + _scalar + "' needs the energy Q[4], which is zero at every node");
}

TetMesh readPlot3d(const std::filesystem::path& xyz_file, const std::filesystem::path& q_file, std::string_view scalar,
                   MeshReport* report_out) {
  const Plot3dPair pair(xyz_file, q_file, scalar);
  Plot3dPair::Cells all = pair.readCells(0, pair.numCells());
  pair.requireEnergy(all.energy_seen);
  MeshReport report;
  report.warnings = pair.warnings();
  TetMesh mesh = std::move(all.mesh);
  io::finishMesh(mesh, report);
  if (report_out) *report_out = std::move(report);
  return mesh;
}

}  // namespace pvr
