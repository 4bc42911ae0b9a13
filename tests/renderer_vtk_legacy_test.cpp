// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Legacy .vtk reader: hand-written ASCII fixtures (tests/data/mesh), BINARY files in the 3.0 and
// 5.1 layouts written by the test itself, and one fixture per malformed input.
#include "renderer/mesh/mesh_io.h"
#include "renderer/mesh/vtk_legacy_reader.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

using test::fixture;

using test::meshErrorOf;

struct LegacyMesh {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> cells;
  std::vector<int> types;
  std::string scalar_name;
  std::vector<double> scalar;
};

// The two fixtures' meshes, as the binary writer below needs them.
LegacyMesh twoTets() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}},
          {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2}, {4}},
          {10, 10, 5, 1},
          "temperature",
          {10, 11, 12, 13, 14}};
}
LegacyMesh hexWedgePyramid() {
  return {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0, 0.5, 1.5}, {1, 0.5, 1.5}, {1.5, 0.5, 0.5}},
          {{0, 1, 2, 3, 4, 5, 6, 7}, {4, 7, 8, 5, 6, 9}, {1, 2, 6, 5, 10}, {0, 1, 2, 3}},
          {12, 13, 14, 9},
          "Nodal%20Stress",
          {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
}

// BINARY legacy file: big-endian, classic CELLS (3.0) or OFFSETS/CONNECTIVITY (5.1), the
// scalar as SCALARS + LOOKUP_TABLE or as a FIELD array.
std::string legacyBinary(const LegacyMesh& m, bool v51, bool as_field) {
  test::Bytes b;
  b.text(std::string("# vtk DataFile Version ") + (v51 ? "5.1" : "3.0") + "\nwritten by the test\nBINARY\nDATASET UNSTRUCTURED_GRID\n");
  b.text("POINTS " + std::to_string(m.points.size()) + " float\n");
  for (const Vec3& p : m.points) b.put<float>(float(p.x)).put<float>(float(p.y)).put<float>(float(p.z));
  size_t conn = 0;
  for (const auto& c : m.cells) conn += c.size();
  if (v51) {
    b.text("\nCELLS " + std::to_string(m.cells.size() + 1) + " " + std::to_string(conn) + "\nOFFSETS vtktypeint64\n");
    std::int64_t off = 0;
    b.put<std::int64_t>(0);
    for (const auto& c : m.cells) b.put<std::int64_t>(off += static_cast<std::int64_t>(c.size()));
    b.text("\nCONNECTIVITY vtktypeint64\n");
    for (const auto& c : m.cells)
      for (int id : c) b.put<std::int64_t>(id);
  } else {
    b.text("\nCELLS " + std::to_string(m.cells.size()) + " " + std::to_string(conn + m.cells.size()) + "\n");
    for (const auto& c : m.cells) {
      b.put<std::int32_t>(static_cast<std::int32_t>(c.size()));
      for (int id : c) b.put<std::int32_t>(id);
    }
  }
  b.text("\nCELL_TYPES " + std::to_string(m.types.size()) + "\n");
  for (int t : m.types) b.put<std::int32_t>(t);
  b.text("\nPOINT_DATA " + std::to_string(m.points.size()) + "\n");
  if (as_field) {
    b.text("FIELD FieldData 1\n" + m.scalar_name + " 1 " + std::to_string(m.points.size()) + " double\n");
  } else {
    b.text("SCALARS " + m.scalar_name + " double 1\nLOOKUP_TABLE default\n");
  }
  for (double v : m.scalar) b.put<double>(v);
  b.text("\n");
  return b.data;
}

void checkSameMesh(const TetMesh& a, const TetMesh& b) {
  REQUIRE(a.numNodes() == b.numNodes());
  REQUIRE(a.numCells() == b.numCells());
  for (NodeId n = 0; n < a.numNodes(); ++n) {
    CHECK(a.position(n) == b.position(n));
    CHECK(a.value(n) == b.value(n));
  }
  for (CellId c = 0; c < a.numCells(); ++c) CHECK(a.cellNodes(c) == b.cellNodes(c));
  CHECK(a.scalarName() == b.scalarName());
}

}  // namespace

TEST_CASE("An ASCII 3.0 file loads its tets and skips lower-dimensional cells and picks point arrays by name") {
  MeshReport report;
  const TetMesh m = readMesh({fixture("two_tets_v3_ascii.vtk"), "", ""}, &report);
  CHECK(m.numNodes() == 5);
  CHECK(m.numCells() == 2);
  CHECK(report.skipped_cells == 2);
  CHECK(report.interior_faces == 1);
  CHECK(report.boundary_faces == 6);
  CHECK(report.conforming());
  CHECK(m.scalarName() == "temperature");
  CHECK(m.value(3) == 13.0);
  CHECK(test::totalVolume(m) == doctest::Approx(2.0 / 6.0));

  const TetMesh v = readVtkLegacy(fixture("two_tets_v3_ascii.vtk"), "velocity");
  CHECK(v.scalarName() == "|velocity|");
  CHECK(v.value(3) == doctest::Approx(5.0));
  CHECK(readVtkLegacy(fixture("two_tets_v3_ascii.vtk"), "velocity:2").value(2) == 3.0);
  CHECK(readVtkLegacy(fixture("two_tets_v3_ascii.vtk"), "pressure").value(4) == 4.5);
  CHECK(readVtkLegacy(fixture("two_tets_v3_ascii.vtk"), "two words:1").value(1) == 2.0);
  CHECK(readVtkLegacy(fixture("two_tets_v3_ascii.vtk"), "PRESSURE").scalarName() == "pressure");
}

TEST_CASE("An ASCII 5.1 file with OFFSETS and CONNECTIVITY and METADATA splits hex and wedge and pyramid conformingly") {
  MeshReport report;
  const TetMesh m = readVtkLegacy(fixture("hex_wedge_pyramid_v51_ascii.vtk"), {}, &report);
  CHECK(m.numNodes() == 11);
  CHECK((m.numCells() == 6 + 3 + 2 || m.numCells() == 5 + 3 + 2));
  CHECK(report.skipped_cells == 1);
  CHECK(report.conforming());
  CHECK(report.boundary_faces == 8 + 6 + 4);
  CHECK(test::openBoundaryEdges(m) == 0);
  CHECK(test::totalVolume(m) == doctest::Approx(1.0 + 0.25 + 1.0 / 6.0));
  CHECK(m.scalarName() == "Nodal Stress");  // %20 decoded
  const TetMesh t = readVtkLegacy(fixture("hex_wedge_pyramid_v51_ascii.vtk"), "stress tensor:5");
  CHECK(t.value(1) == doctest::Approx(0.5 * 11));
}

TEST_CASE("BINARY files in the 3.0 and 5.1 layouts read the same as their ASCII twins") {
  test::TempDir dir;
  const TetMesh tets_ascii = readVtkLegacy(fixture("two_tets_v3_ascii.vtk"));
  const TetMesh mixed_ascii = readVtkLegacy(fixture("hex_wedge_pyramid_v51_ascii.vtk"));
  for (bool v51 : {false, true}) {
    for (bool as_field : {false, true}) {
      CAPTURE(v51);
      CAPTURE(as_field);
      const auto a = dir.file("tets.vtk");
      test::writeFile(a, legacyBinary(twoTets(), v51, as_field));
      MeshReport report;
      checkSameMesh(readVtkLegacy(a, {}, &report), tets_ascii);
      CHECK(report.skipped_cells == 2);
      const auto b = dir.file("mixed.vtk");
      test::writeFile(b, legacyBinary(hexWedgePyramid(), v51, as_field));
      checkSameMesh(readMesh({b, "", ""}), mixed_ascii);
    }
  }
}

TEST_CASE("Windows line endings in an ASCII file are accepted") {
  test::TempDir dir;
  std::string text = test::readText(fixture("two_tets_v3_ascii.vtk"));
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  test::writeFile(dir.file("crlf.vtk"), crlf);
  checkSameMesh(readVtkLegacy(dir.file("crlf.vtk")), readVtkLegacy(fixture("two_tets_v3_ascii.vtk")));
}

TEST_CASE("A truncated BINARY file is rejected naming the section that ran short") {
  test::TempDir dir;
  const std::string full = legacyBinary(hexWedgePyramid(), true, false);
  const auto p = dir.file("cut.vtk");
  test::writeFile(p, full.substr(0, full.find("CONNECTIVITY") + 40));
  const MeshError e = meshErrorOf([&] { readVtkLegacy(p); });
  CHECK(e.file() == p.string());
  CHECK(e.field() == "CONNECTIVITY");
  CHECK(std::string(e.what()).find("truncated") != std::string::npos);
}

TEST_CASE("Each malformed legacy file gives a MeshError naming the file and line and field") {
  struct Case {
    std::string file;
    const char* field;
    int line;  // 0: do not check
    const char* says;
  };
  const Case cases[] = {
      {"unknown_cell_type.vtk", "CELL_TYPES", 13, "unknown cell type id 99"},
      {"pentagonal_prism_cell.vtk", "CELL_TYPES", 13, "PENTAGONAL_PRISM"},
      {"node_id_out_of_range.vtk", "CELLS", 8, "refers to node 7, but there are 5 points"},
      {"nan_coordinate.vtk", "POINTS", 5, "not finite"},
      {"bad_number.vtk", "POINTS", 7, "expected a number, found 'x'"},
      {"truncated_points.vtk", "POINTS", 0, "file ends after 12 of 15 values"},
      {"cell_types_count_mismatch.vtk", "CELL_TYPES", 13, "3 cell types for 4 cells"},
      {"cell_list_size_mismatch.vtk", "CELLS", 13, "expected an integer, found 'CELL_TYPES'"},
      {"wrong_cell_node_count.vtk", "CELLS", 8, "has 3 nodes, expected 4"},
      {"bad_version_header.vtk", "header", 1, "expected '# vtk DataFile Version x.y'"},
      {"polydata_dataset.vtk", "DATASET", 4, "only UNSTRUCTURED_GRID"},
      {"point_data_count_mismatch.vtk", "POINT_DATA", 22, "4 tuples, but the file has 5 points"},
      {"unknown_keyword.vtk", "keyword", 18, "'POLYGONS'"},
      {"missing_cell_types.vtk", "CELL_TYPES", 0, "no CELL_TYPES section"},
      {"only_surface_cells.vtk", "CELLS", 8, "no volume cells"},
      {"point_count_too_large.vtk", "POINTS", 5, "file ends before 12000000000000 values"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    const auto path = test::testDataDir() / c.file;
    const MeshError e = meshErrorOf([&] { readMesh({path, "", ""}); });
    CHECK(e.file() == path.string());
    CHECK(e.field() == c.field);
    if (c.line != 0) CHECK(e.line() == c.line);
    CHECK(std::string(e.what()).find(c.says) != std::string::npos);
    CHECK(std::string(e.what()).find(c.file) != std::string::npos);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
  }
}

TEST_CASE("A cell array is the scalar: constant over each of its tetrahedra, or averaged to the points") {
  const auto path = fixture("two_tets_v3_ascii.vtk");
  const TetMesh constant = readVtkLegacy(path, "id");
  REQUIRE(constant.cellValues().size() == 2);
  CHECK(constant.cellValues()[0] == 0.0);
  CHECK(constant.cellValues()[1] == 1.0);
  CHECK(constant.valueRange().min == 0.0);
  CHECK(constant.valueRange().max == 1.0);
  CHECK(constant.scalarName() == "id");
  // ParaView's Cell Data to Point Data: each point the mean over every cell that lists it, the
  // skipped triangle (id 2) and vertex (id 3) included.
  const TetMesh averaged = readVtkLegacy(path, "id", nullptr, CellData::kToPoints);
  CHECK(averaged.cellValues().empty());
  const double want[5] = {1.0, 1.0, 1.0, 0.0, 2.0};
  for (NodeId n = 0; n < 5; ++n) {
    CHECK(averaged.value(n) == want[n]);
    CHECK(constant.value(n) == want[n]);  // the nodes carry the same average in constant mode
  }
  CHECK(averaged.valueRange().max == 2.0);
  // A point array stays the default, and is taken as it is whatever the mode.
  CHECK(readVtkLegacy(path).cellValues().empty());
  CHECK(readVtkLegacy(path, "temperature", nullptr, CellData::kToPoints).value(4) == 14.0);
}

TEST_CASE("A cell array of the wrong length or with a non-finite value is an error naming it") {
  test::TempDir dir;
  const std::string head =
      "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
  test::writeFile(dir.file("short.vtk"), head + "CELL_DATA 2\nSCALARS p float 1\nLOOKUP_TABLE default\n1 2\n");
  const MeshError a = meshErrorOf([&] { readVtkLegacy(dir.file("short.vtk"), "p"); });
  CHECK(a.field() == "CELL_DATA");
  CHECK(std::string(a.what()).find("'p' has 2 tuples, but the file has 1 cells") != std::string::npos);
  test::writeFile(dir.file("nan.vtk"), head + "CELL_DATA 1\nSCALARS p float 1\nLOOKUP_TABLE default\nnan\n");
  const MeshError b = meshErrorOf([&] { readVtkLegacy(dir.file("nan.vtk"), "p"); });
  CHECK(b.field() == "cell data");
  CHECK(std::string(b.what()).find("not finite at cell 0") != std::string::npos);
  // Without point data, the cell array is the default.
  test::writeFile(dir.file("only.vtk"), head + "CELL_DATA 1\nSCALARS p float 1\nLOOKUP_TABLE default\n7\n");
  const TetMesh only = readVtkLegacy(dir.file("only.vtk"));
  REQUIRE(only.cellValues().size() == 1);
  CHECK(only.cellValues()[0] == 7.0);
}

TEST_CASE("A missing point scalar is an error that lists every available array") {
  const auto path = fixture("two_tets_v3_ascii.vtk");
  const MeshError e = meshErrorOf([&] { readVtkLegacy(path, "density"); });
  const std::string what = e.what();
  CHECK(e.field() == "point data");
  CHECK(what.find("'density'") != std::string::npos);
  CHECK(what.find("'temperature'") != std::string::npos);
  CHECK(what.find("'velocity' (3 components") != std::string::npos);
  CHECK(what.find("'pressure'") != std::string::npos);
  CHECK(what.find("'two words'") != std::string::npos);
  CHECK(what.find("cell arrays (--cell-data constant|to-points): 'id'") != std::string::npos);
  const MeshError k = meshErrorOf([&] { readVtkLegacy(path, "velocity:3"); });
  CHECK(std::string(k.what()).find("component in [0, 3)") != std::string::npos);
}

TEST_CASE("A missing file or an unknown extension gives a MeshError naming the path") {
  const MeshError e = meshErrorOf([] { readMesh({fixture("does_not_exist.vtk"), "", ""}); });
  CHECK(e.field() == "file");
  CHECK(std::string(e.what()).find("does_not_exist.vtk") != std::string::npos);
  const MeshError x = meshErrorOf([] { readMesh({fixture("mesh.obj"), "", ""}); });
  CHECK(std::string(x.what()).find("unknown mesh format '.obj'") != std::string::npos);
}

TEST_CASE("A BINARY file cut at any byte gives a MeshError and never a crash or a wrong mesh") {
  test::TempDir dir;
  for (bool v51 : {false, true}) {
    const std::string full = legacyBinary(hexWedgePyramid(), v51, true);
    const auto p = dir.file("cut.vtk");
    // The last byte is the newline after the data: without it the file is still complete.
    for (size_t n = 0; n + 1 < full.size(); ++n) {
      CAPTURE(n);
      test::writeFile(p, full.substr(0, n));
      CHECK_THROWS_AS(readVtkLegacy(p, "Nodal Stress"), MeshError);
    }
  }
}
