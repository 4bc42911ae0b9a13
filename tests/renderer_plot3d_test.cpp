// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// PLOT3D reader on small grid + solution pairs written by the tests (big- and little-endian),
// derived scalars against hand computation, and every rejected input.
#include <cmath>

#include "renderer/mesh/mesh_io.h"
#include "renderer/mesh/plot3d_reader.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

constexpr int kNi = 3, kNj = 3, kNk = 2;
constexpr int kN = kNi * kNj * kNk;

Vec3 gridPoint(int n) {
  const int i = n % kNi, j = (n / kNi) % kNj, k = n / (kNi * kNj);
  return {i + 0.1 * j, 1.5 * j, 0.7 * k + 0.05 * i};
}
// Q at node n: rho, rho*u, rho*v, rho*w, rho*E.
double qValue(int var, int n) {
  switch (var) {
    case 0: return 1.0 + 0.1 * n;
    case 1: return 0.5 + 0.01 * n;
    case 2: return -0.2;
    case 3: return 0.03 * n;
    default: return 3.0 + 0.2 * n;
  }
}

struct Pair {
  std::filesystem::path xyz, q;
};

Pair writePair(const test::TempDir& dir, bool big_endian = true, bool zero_energy = false, size_t q_padding = 0) {
  test::Bytes xyz{{}, big_endian};
  xyz.put<std::int32_t>(kNi).put<std::int32_t>(kNj).put<std::int32_t>(kNk);
  for (int axis = 0; axis < 3; ++axis)
    for (int n = 0; n < kN; ++n) xyz.put<float>(static_cast<float>(gridPoint(n)[axis]));
  test::Bytes q{{}, big_endian};
  q.put<std::int32_t>(kNi).put<std::int32_t>(kNj).put<std::int32_t>(kNk);
  q.put<float>(2.95f).put<float>(0.0f).put<float>(2.1e6f).put<float>(1.0f);
  for (int var = 0; var < 5; ++var)
    for (int n = 0; n < kN; ++n) q.put<float>(var == 4 && zero_energy ? 0.0f : static_cast<float>(qValue(var, n)));
  q.data.append(q_padding, '\0');
  Pair p{dir.file(big_endian ? "gridxyz.bin" : "gridxyz_le.bin"), dir.file(big_endian ? "gridq.bin" : "gridq_le.bin")};
  test::writeFile(p.xyz, xyz.data);
  test::writeFile(p.q, q.data);
  return p;
}

using test::meshErrorOf;

}  // namespace

TEST_CASE("A PLOT3D pair becomes 5 tets per hexahedron with density as the default scalar") {
  test::TempDir dir;
  const Pair p = writePair(dir);
  MeshReport report;
  const TetMesh m = readMesh({p.xyz, p.q, ""}, &report);
  CHECK(m.numNodes() == kN);
  CHECK(m.numCells() == 5 * (kNi - 1) * (kNj - 1) * (kNk - 1));
  CHECK(m.scalarName() == "density");
  CHECK(m.value(7) == doctest::Approx(qValue(0, 7)).epsilon(1e-6));
  CHECK(m.position(7).x == doctest::Approx(gridPoint(7).x).epsilon(1e-6));
  CHECK(report.conforming());
  CHECK(report.flipped_cells == 0);
  CHECK(report.warnings.empty());
  CHECK(report.boundary_faces == 2 * 2 * (2 * 2 + 2 * 1 + 2 * 1));
  CHECK(test::openBoundaryEdges(m) == 0);
}

TEST_CASE("PLOT3D derived scalars follow the formulas with gamma 1.4") {
  test::TempDir dir;
  const Pair p = writePair(dir);
  const int n = 11;
  const double rho = qValue(0, n);
  const Vec3 m{qValue(1, n), qValue(2, n), qValue(3, n)};
  const double e = qValue(4, n);
  const double pressure = 0.4 * (e - 0.5 * dot(m, m) / rho);
  const double speed = length(m) / rho;
  auto at = [&](const char* name) { return readPlot3d(p.xyz, p.q, name).value(n); };
  const double tol = 1e-5;
  CHECK(at("pressure") == doctest::Approx(pressure).epsilon(tol));
  CHECK(at("velocity_magnitude") == doctest::Approx(speed).epsilon(tol));
  CHECK(at("momentum_magnitude") == doctest::Approx(length(m)).epsilon(tol));
  CHECK(at("energy") == doctest::Approx(e).epsilon(tol));
  CHECK(at("x_momentum") == doctest::Approx(m.x).epsilon(tol));
  CHECK(at("z_momentum") == doctest::Approx(m.z).epsilon(tol));
  CHECK(at("mach") == doctest::Approx(speed / std::sqrt(1.4 * pressure / rho)).epsilon(tol));
  CHECK(plot3dScalarNames().front() == "density");
}

TEST_CASE("Little-endian PLOT3D files are recognised by their sizes") {
  test::TempDir dir;
  const Pair p = writePair(dir, false);
  const TetMesh m = readPlot3d(p.xyz, p.q);
  CHECK(m.numNodes() == kN);
  CHECK(m.value(3) == doctest::Approx(qValue(0, 3)).epsilon(1e-6));
}

TEST_CASE("Trailing zero bytes after the Q data give a warning and no error") {
  test::TempDir dir;
  const Pair p = writePair(dir, true, false, 484);
  MeshReport report;
  const TetMesh m = readPlot3d(p.xyz, p.q, "", &report);
  CHECK(m.numCells() == 20);
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].find("484 zero bytes") != std::string::npos);
}

TEST_CASE("Bad PLOT3D input throws a MeshError naming the file and the field") {
  test::TempDir dir;
  const Pair p = writePair(dir);
  const std::string q = test::readText(p.q);
  const std::string xyz = test::readText(p.xyz);

  SUBCASE("a Q file shorter than 28 + 20 N bytes") {
    test::writeFile(p.q, q.substr(0, q.size() - 4));
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, p.q); });
    CHECK(e.file() == p.q.string());
    CHECK(e.field() == "Q data");
    CHECK(std::string(e.what()).find("needs 28 + 20*N") != std::string::npos);
  }
  SUBCASE("a grid file shorter than 12 + 12 N bytes") {
    test::writeFile(p.xyz, xyz.substr(0, xyz.size() - 8));
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, p.q); });
    CHECK(e.file() == p.xyz.string());
    CHECK(e.field() == "XYZ data");
  }
  SUBCASE("dims that differ between grid and solution") {
    std::string bad = q;
    bad[3] = 4;  // ni = 4, big-endian
    test::writeFile(p.q, bad);
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, p.q); });
    CHECK(e.field() == "Q header");
    CHECK(std::string(e.what()).find("differ") != std::string::npos);
  }
  SUBCASE("a NaN coordinate") {
    std::string bad = xyz;
    const std::string nan_be("\x7f\xc0\x00\x00", 4);
    bad.replace(12 + 4 * (kN + 5), 4, nan_be);  // y of node 5 = (2, 1, 0)
    test::writeFile(p.xyz, bad);
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, p.q); });
    CHECK(e.field() == "XYZ data");
    CHECK(std::string(e.what()).find("(2,1,0)") != std::string::npos);
  }
  SUBCASE("an unknown scalar name") {
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, p.q, "temperature"); });
    CHECK(e.field() == "scalar");
    CHECK(std::string(e.what()).find("available: density, x_momentum") != std::string::npos);
  }
  SUBCASE("pressure when the energy is zero everywhere") {
    const Pair z = writePair(dir, true, true);
    const MeshError e = meshErrorOf([&] { readPlot3d(z.xyz, z.q, "pressure"); });
    CHECK(e.field() == "Q energy");
    CHECK(readPlot3d(z.xyz, z.q, "density").numCells() == 20);
  }
  SUBCASE("a missing file") {
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, dir.file("nope.bin")); });
    CHECK(e.file() == dir.file("nope.bin").string());
    CHECK(e.field() == "file");
  }
  SUBCASE("a file with Fortran record markers") {
    test::Bytes rec;
    rec.put<std::int32_t>(12).put<std::int32_t>(kNi).put<std::int32_t>(kNj).put<std::int32_t>(kNk).put<std::int32_t>(12);
    test::writeFile(p.xyz, rec.data);
    const MeshError e = meshErrorOf([&] { readPlot3d(p.xyz, p.q); });
    CHECK(std::string(e.what()).find("record marker") != std::string::npos);
  }
  SUBCASE("a grid without the solution file") {
    const MeshError e = meshErrorOf([&] { readMesh({p.xyz, "", ""}); });
    CHECK(std::string(e.what()).find("Q (solution) file") != std::string::npos);
  }
}
