// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// VtkLegacyParts: a binary legacy file read part by part gives exactly the mesh readVtkLegacy
// reads whole (the tets in order, their points, the scalar), the bounds and value range over the
// point ranges, and the whole reader's errors from the part that meets the bad value.
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "renderer/generators.h"
#include "renderer/mesh/mesh_error.h"
#include "renderer/mesh/vtk_legacy_reader.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

template <class T>
void putBig(std::string& out, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// A binary legacy file of the mesh's tets: version 5.1 (OFFSETS / CONNECTIVITY) or 3.0 (classic list).
std::filesystem::path writeBinaryVtk(std::span<const Vec3> positions, std::span<const std::array<NodeId, 4>> tets,
                                     std::span<const double> values, const std::string& name, bool classic) {
  std::string out = std::string("# vtk DataFile Version ") + (classic ? "3.0" : "5.1") + "\ntest\nBINARY\nDATASET UNSTRUCTURED_GRID\n";
  out += "POINTS " + std::to_string(positions.size()) + " double\n";
  for (const Vec3& p : positions) {
    putBig(out, p.x);
    putBig(out, p.y);
    putBig(out, p.z);
  }
  out += "\n";
  const auto cells = static_cast<std::int64_t>(tets.size());
  if (classic) {
    out += "CELLS " + std::to_string(cells) + " " + std::to_string(5 * cells) + "\n";
    for (const auto& c : tets) {
      putBig<std::int32_t>(out, 4);
      for (NodeId n : c) putBig<std::int32_t>(out, n);
    }
  } else {
    out += "CELLS " + std::to_string(cells + 1) + " " + std::to_string(4 * cells) + "\nOFFSETS vtktypeint64\n";
    for (std::int64_t c = 0; c <= cells; ++c) putBig<std::int64_t>(out, 4 * c);
    out += "\nCONNECTIVITY vtktypeint64\n";
    for (const auto& c : tets)
      for (NodeId n : c) putBig<std::int64_t>(out, n);
  }
  out += "\nCELL_TYPES " + std::to_string(cells) + "\n";
  for (std::int64_t c = 0; c < cells; ++c) putBig<std::int32_t>(out, 10);
  out += "\nPOINT_DATA " + std::to_string(positions.size()) + "\nSCALARS s float 1\nLOOKUP_TABLE default\n";
  for (double v : values) putBig(out, static_cast<float>(v));
  out += "\n";
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path, std::ios::binary) << out;
  return path;
}

// The parts of `parts` in `k` ranges, checked against the whole file's mesh.
void checkAgainstWhole(const std::filesystem::path& file, std::string_view scalar, int k) {
  CAPTURE(file.string());
  const TetMesh whole = readVtkLegacy(file, scalar);
  const auto parts = VtkLegacyParts::open(file, scalar);
  REQUIRE(parts.has_value());
  CHECK(parts->scalarName() == whole.scalarName());
  CellId next = 0;
  Bounds bounds;
  ValueRange range{INFINITY, -INFINITY};
  for (int p = 0; p < k; ++p) {
    const std::int64_t n = parts->numFileCells();
    const VtkLegacyParts::Cells part = parts->readCells(p * n / k, (p + 1) * n / k);
    for (CellId c = 0; c < part.mesh.numCells(); ++c, ++next) {
      REQUIRE(next < whole.numCells());
      for (int j = 0; j < 4; ++j) {
        const NodeId local = part.mesh.cellNodes(c)[j], global = whole.cellNodes(next)[j];
        REQUIRE(part.global_nodes[local] == global);
        CHECK(part.mesh.position(local).x == whole.position(global).x);
        CHECK(part.mesh.value(local) == whole.value(global));
      }
    }
    const std::int64_t np = parts->numPoints();
    const VtkLegacyParts::Points points = parts->readPoints(p * np / k, (p + 1) * np / k);
    bounds.extend(points.bounds.lo);
    bounds.extend(points.bounds.hi);
    range.min = std::min(range.min, points.range.min);
    range.max = std::max(range.max, points.range.max);
  }
  CHECK(next == whole.numCells());
  CHECK(bounds.lo.x == whole.bounds().lo.x);
  CHECK(bounds.hi.z == whole.bounds().hi.z);
  CHECK(range.min == whole.valueRange().min);
  CHECK(range.max == whole.valueRange().max);
}

TetMesh testBox() {
  BoxMeshOptions o;
  o.nx = 5, o.ny = 4, o.nz = 3;
  o.scalar = [](const Vec3& p) { return p.x + 2.0 * p.y * p.y - p.z; };
  return makeBoxMesh(o);
}

}  // namespace

TEST_CASE("A binary legacy file read in parts gives the mesh the whole-file reader gives") {
  const TetMesh box = testBox();
  for (const bool classic : {false, true}) {
    CAPTURE(classic);
    const auto file =
        writeBinaryVtk(box.positions(), std::vector<std::array<NodeId, 4>>(box.cells().begin(), box.cells().end()), box.values(),
                       classic ? "pvr_parts_v3.vtk" : "pvr_parts_v51.vtk", classic);
    for (const int k : {1, 2, 3, 7}) checkAgainstWhole(file, "", k);
    std::filesystem::remove(file);
  }
  // A classic list of other cells than tets is read whole: its records are found only by reading
  // them all. (One hexahedron, "8 0 1 2 3 4 5 6 7".)
  {
    std::string out = "# vtk DataFile Version 3.0\nhex\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 float\n";
    for (int c = 0; c < 8; ++c) {
      putBig(out, static_cast<float>(c & 1));
      putBig(out, static_cast<float>((c >> 1) & 1));
      putBig(out, static_cast<float>((c >> 2) & 1));
    }
    out += "\nCELLS 1 9\n";
    putBig<std::int32_t>(out, 8);
    for (int n : {0, 1, 3, 2, 4, 5, 7, 6}) putBig<std::int32_t>(out, n);
    out += "\nCELL_TYPES 1\n";
    putBig<std::int32_t>(out, 12);
    out += "\n";
    const auto hex = std::filesystem::temp_directory_path() / "pvr_parts_hex_v3.vtk";
    std::ofstream(hex, std::ios::binary) << out;
    CHECK(readVtkLegacy(hex).numCells() == 6);
    CHECK_FALSE(VtkLegacyParts::open(hex).has_value());
    std::filesystem::remove(hex);
  }
  // ASCII files are read whole.
  const auto dir = std::filesystem::path(PVR_TEST_DATA_DIR) / "mesh";
  CHECK_FALSE(VtkLegacyParts::open(dir / "two_tets_v3_ascii.vtk").has_value());
  CHECK_FALSE(VtkLegacyParts::open(dir / "hex_wedge_pyramid_v51_ascii.vtk").has_value());
}

TEST_CASE("A binary legacy file whose scalar is a cell array is read whole, not in parts") {
  const TetMesh box = testBox();
  const std::vector<std::array<NodeId, 4>> cells(box.cells().begin(), box.cells().end());
  auto file = writeBinaryVtk(box.positions(), cells, box.values(), "pvr_parts_cells.vtk", false);
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text += "CELL_DATA " + std::to_string(cells.size()) + "\nSCALARS id int 1\nLOOKUP_TABLE default\n";
  for (size_t c = 0; c < cells.size(); ++c) putBig<std::int32_t>(text, static_cast<std::int32_t>(c));
  std::ofstream(file, std::ios::binary) << text;
  // The cell array is asked for: the average to the points needs every cell, so no parts.
  CHECK_FALSE(VtkLegacyParts::open(file, "id").has_value());
  const TetMesh whole = readVtkLegacy(file, "id");
  REQUIRE(whole.cellValues().size() == cells.size());
  CHECK(whole.cellValues().back() == static_cast<double>(cells.size() - 1));
  // The point array still reads in parts.
  checkAgainstWhole(file, "s", 3);
  std::filesystem::remove(file);
}

TEST_CASE("A bad value in a binary legacy file is reported by the part that reads it") {
  const TetMesh box = testBox();
  std::vector<Vec3> positions(box.positions().begin(), box.positions().end());
  std::vector<std::array<NodeId, 4>> cells(box.cells().begin(), box.cells().end());
  // The last cell's first node: only the last part reads that point through its cells.
  const NodeId last_node = cells.back()[0];
  positions[last_node].y = std::nan("");
  const auto file = writeBinaryVtk(positions, cells, box.values(), "pvr_parts_nan.vtk", false);
  const auto parts = VtkLegacyParts::open(file);
  REQUIRE(parts.has_value());
  const std::int64_t n = parts->numFileCells();
  bool first_part_clean = true;
  for (CellId c = 0; c < static_cast<CellId>(n / 4); ++c)
    for (NodeId v : cells[c]) first_part_clean = first_part_clean && v != last_node;
  if (first_part_clean) CHECK_NOTHROW(parts->readCells(0, n / 4));
  try {
    parts->readCells(n - n / 4, n);
    FAIL("no error");
  } catch (const MeshError& e) {
    const std::string what = e.what();
    CHECK(what.find("pvr_parts_nan.vtk") != std::string::npos);
    CHECK(what.find("not finite") != std::string::npos);
  }
  CHECK_THROWS_AS(parts->readPoints(0, parts->numPoints()), MeshError);
  CHECK_THROWS_AS(readVtkLegacy(file), MeshError);
  std::filesystem::remove(file);
}

TEST_CASE("The shared binary legacy meshes read in parts as they read whole") {
  const auto dir = test::datasetsDir();
  if (dir.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  checkAgainstWhole(dir / "tet/comb_density.vtk", "", 3);            // 5.1, tets
  checkAgainstWhole(dir / "unstructured/notch_stress_fixed.vtk", "Nodal Stress-normed", 3);  // 5.1, hexes and wedges
  checkAgainstWhole(dir / "unstructured/lbracket_holes_tet.vtk", "", 2);  // 3.0, classic list of tets
  checkAgainstWhole(dir / "unstructured/post.vtk", "", 4);                // 3.0, tets, FIELD data
}
