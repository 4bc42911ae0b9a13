// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The real data sets of shared/datasets (README there): counts, ranges, boundary closure and
// conformity as the README states them. Skipped with a MESSAGE when shared/ is absent.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "apps/error_report.h"
#include "renderer/mesh/mesh_io.h"
#include "renderer/render.h"
#include "renderer/traversal.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

struct Loaded {
  TetMesh mesh;
  MeshReport report;
  double ms = 0.0;
};

Loaded load(const MeshSource& source) {
  Loaded l;
  const auto t0 = std::chrono::steady_clock::now();
  l.mesh = readMesh(source, &l.report);
  l.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE(source.path.filename().string() << ": " << l.mesh.numNodes() << " nodes, scalar '" << l.mesh.scalarName() << "' "
                                          << l.mesh.valueRange().min << " .. " << l.mesh.valueRange().max << ", "
                                          << l.report.summary() << ", read in " << l.ms << " ms");
  return l;
}

}  // namespace

TEST_CASE("The PLOT3D Blunt Fin and Combustion chamber give the thesis counts and closed boundaries") {
  const auto dir = test::datasetsDir();
  if (dir.empty()) {
    MESSAGE("shared/datasets not found: skipping the real-data tests");
    return;
  }
  SUBCASE("Blunt Fin") {
    const Loaded l = load({dir / "plot3d/bluntfinxyz.bin", dir / "plot3d/bluntfinq.bin", ""});
    CHECK(l.mesh.numNodes() == 40960);
    CHECK(l.mesh.numCells() == 187395);
    CHECK(l.report.zero_volume_cells == 77);
    CHECK(l.report.boundary_faces == 13516);
    CHECK(l.report.flipped_cells == 0);
    CHECK(l.report.conforming());
    CHECK(test::openBoundaryEdges(l.mesh) == 0);
    CHECK(test::facesNotPointingBack(l.mesh) == 0);
    CHECK(test::totalVolume(l.mesh) == doctest::Approx(931.1627).epsilon(1e-6));
    CHECK(l.mesh.valueRange().min == doctest::Approx(0.1926).epsilon(1e-4));
    CHECK(l.mesh.valueRange().max == doctest::Approx(4.9775).epsilon(1e-4));
    CHECK(l.mesh.value(0) == doctest::Approx(2.171).epsilon(1e-4));
    REQUIRE(l.report.warnings.size() == 1);
    CHECK(l.report.warnings[0].find("484 zero bytes") != std::string::npos);
    // The README's cell (0,0,0) split.
    CHECK(l.mesh.cellNodes(0) == std::array<NodeId, 4>{0, 1, 40, 1280});
    CHECK(l.mesh.cellNodes(4) == std::array<NodeId, 4>{1, 40, 1280, 1321});
  }
  SUBCASE("Combustion chamber") {
    const Loaded l = load({dir / "plot3d/combxyz.bin", dir / "plot3d/combq.bin", ""});
    CHECK(l.mesh.numNodes() == 47025);
    CHECK(l.mesh.numCells() == 215040);
    CHECK(l.report.zero_volume_cells == 0);
    CHECK(l.report.boundary_faces == 15616);
    CHECK(l.report.conforming());
    CHECK(test::openBoundaryEdges(l.mesh) == 0);
    CHECK(test::totalVolume(l.mesh) == doctest::Approx(1061.6973).epsilon(1e-6));
    CHECK(l.mesh.valueRange().min == doctest::Approx(0.19781309).epsilon(1e-6));
    CHECK(l.mesh.valueRange().max == doctest::Approx(0.71041924).epsilon(1e-6));
    CHECK(l.report.warnings.empty());
    CHECK_THROWS_AS(readMesh({dir / "plot3d/combxyz.bin", dir / "plot3d/combq.bin", "pressure"}), MeshError);
    CHECK(readMesh({dir / "plot3d/combxyz.bin", dir / "plot3d/combq.bin", "velocity_magnitude"}).valueRange().max > 0.0);
  }
}

TEST_CASE("The tetrahedral VTK versions of Blunt Fin and Combustion chamber load with the same counts") {
  const auto dir = test::datasetsDir();
  if (dir.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  // These files use the other parity of the 5-tet split; the report shows where that folds.
  const Loaded fin = load({dir / "tet/bluntfin_density.vtk", "", ""});
  CHECK(fin.mesh.numNodes() == 40960);
  CHECK(fin.mesh.numCells() == 187395);
  CHECK(fin.report.non_manifold_faces == 0);
  CHECK(fin.report.unpaired_boundary_edges == 0);
  CHECK(fin.mesh.scalarName() == "Density");
  const Loaded comb = load({dir / "tet/comb_density.vtk", "", ""});
  CHECK(comb.mesh.numNodes() == 47025);
  CHECK(comb.mesh.numCells() == 215040);
  CHECK(comb.report.non_manifold_faces == 0);
  CHECK(comb.report.boundary_faces == 15616);
}

TEST_CASE("The unstructured VTK example meshes load with the README's counts") {
  const auto dir = test::datasetsDir();
  if (dir.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  SUBCASE("post.vtk: tets, FIELD point data") {
    const Loaded l = load({dir / "unstructured/post.vtk", "", ""});
    CHECK(l.mesh.numNodes() == 2288);
    CHECK(l.mesh.numCells() == 8750);
    CHECK(l.mesh.scalarName() == "Pressure");
    CHECK(l.mesh.valueRange().min == doctest::Approx(0.3553677).epsilon(1e-6));
    CHECK(l.mesh.valueRange().max == doctest::Approx(1.6412405).epsilon(1e-6));
    CHECK(l.report.boundary_faces == 1980);
    CHECK(l.report.conforming());
    CHECK(test::totalVolume(l.mesh) == doctest::Approx(27.795).epsilon(1e-4));
    CHECK(l.mesh.foldFaces().empty());
  }
  SUBCASE("notch_stress_fixed.vtk: hexes and wedges, 5.1 layout") {
    const Loaded l = load({dir / "unstructured/notch_stress_fixed.vtk", "", "Nodal Stress-normed"});
    CHECK(l.mesh.numNodes() == 3537);
    CHECK(l.mesh.numCells() == 2188 * 6 + 4 * 3);
    CHECK(l.mesh.valueRange().min == doctest::Approx(3206.6137).epsilon(1e-6));
    CHECK(l.mesh.valueRange().max == doctest::Approx(8109795.9).epsilon(1e-6));
    CHECK(l.report.conforming());
    CHECK(l.report.boundary_faces == 2 * 2520 + 4);  // 2,524 boundary faces, four of them triangles
    CHECK(l.report.unused_nodes == 0);
    CHECK(readMesh({dir / "unstructured/notch_stress_fixed.vtk", "", ""}).scalarName() == "Nodal Stress-0");
  }
  SUBCASE("can.vtu: hexes, appended raw, vector point data") {
    const Loaded l = load({dir / "unstructured/can.vtu", "", "VEL"});
    CHECK(l.mesh.numNodes() == 6724);
    CHECK(l.mesh.numCells() == 4800 * 6);
    CHECK(l.mesh.scalarName() == "|VEL|");
    CHECK(l.mesh.valueRange().min == doctest::Approx(2006.4177).epsilon(1e-6));
    CHECK(l.mesh.valueRange().max == doctest::Approx(5221.3289).epsilon(1e-6));
    CHECK(l.report.boundary_faces == 2 * 3680);
    CHECK(l.report.non_manifold_faces == 0);
    CHECK(l.report.unpaired_boundary_edges == 0);
    // The crushed can's warped hexes leave some tets inverted whatever split is chosen; the
    // report says so instead of hiding it.
    MESSAGE("can.vtu: " << l.report.flipped_cells << " tets reoriented, " << l.report.overlapping_faces << " overlapping faces, "
                        << l.mesh.foldFaces().size() << " fold faces");
    CHECK(!l.mesh.foldFaces().empty());  // it folds: the renderer recasts the rays through the folds
    const TetMesh displ = readMesh({dir / "unstructured/can.vtu", "", ""});
    CHECK(displ.scalarName() == "|DISPL|");
    CHECK(displ.valueRange().max == doctest::Approx(18.594444).epsilon(1e-6));
  }
  SUBCASE("lbracket_holes_tet.vtk: 225,871 gmsh tets") {
    const Loaded l = load({dir / "unstructured/lbracket_holes_tet.vtk", "", ""});
    CHECK(l.mesh.numNodes() == 43509);
    CHECK(l.mesh.numCells() == 225871);
    CHECK(l.report.boundary_faces == 28952);
    CHECK(l.report.conforming());
    CHECK(l.report.flipped_cells == 0);
    CHECK(l.mesh.valueRange().min == doctest::Approx(0.000253383).epsilon(1e-5));
    CHECK(l.mesh.valueRange().max == doctest::Approx(1.22188).epsilon(1e-5));
    CHECK(test::totalVolume(l.mesh) == doctest::Approx(1.589094).epsilon(1e-6));
    CHECK(l.mesh.foldFaces().empty());
  }
}

// The accuracy target on the real data: the exact integrator within 1e-3 RMSE of
// samples:64 (and, tighter, within 1e-7 of the converged quadrature reference), with no lost ray,
// on an oblique view where rays cross the grids' faces at every angle. 160x160 keeps samples:64
// to a second or two.
TEST_CASE("On Blunt Fin and the Combustion chamber exact agrees with samples:64 and the converged reference") {
  const auto dir = test::datasetsDir();
  if (dir.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  for (const std::string name : {"bluntfin", "comb"}) {
    CAPTURE(name);
    TetMesh mesh = readMesh({dir / "plot3d" / (name + "xyz.bin"), dir / "plot3d" / (name + "q.bin"), ""});
    CHECK(mesh.foldFaces().empty());  // collapsed and flat cells are not folds
    const Camera camera = Camera::fitted(mesh.bounds(), 160, 160, ViewAngles{30.0, 20.0, 1.0});
    const TransferFunction tf = TransferFunction::preset("default");
    auto renderWith = [&](const char* integrator) {
      RenderOptions options;
      options.integrator = IntegratorSpec::parse(integrator);
      return render(mesh, camera, tf, options, PixelSet::fullFrame(160, 160));
    };
    const RenderResult exact = renderWith("exact");
    const RenderResult samples = renderWith("samples:64");
    const RenderResult reference = renderWith("exact-reference");
    CHECK(exact.stats.lost_rays == 0);
    CHECK(exact.stats.rays > 5000);  // about 9,300 of the 25,600 pixels see the mesh
    const double vs_samples = imageErrors(exact.image, samples.image).worstRmse();
    const double vs_reference = imageErrors(exact.image, reference.image).worstRmse();
    MESSAGE(name << ": exact vs samples:64 RMSE " << vs_samples << ", vs exact-reference " << vs_reference);
    CHECK(vs_samples < 1e-3);
    CHECK(vs_samples > 0.0);  // two different integrators: equal images would mean one was not run
    CHECK(vs_reference < 1e-7);
  }
}

// can.vtu is a crushed can: warped hexahedra whose split leaves 77 tets inside out, walls pressed
// into each other. The cell walk gets lost or runs backwards in about 8% of its rays there (before
// the recast, the image was 1.6e-3 to 4.1e-3 RMSE from every cell composited in depth order at
// these views); those pixels are recast cell by cell and the image is then that composite.
TEST_CASE("can.vtu, a mesh that folds over itself, renders as all of its cells in depth order") {
  const auto dir = test::datasetsDir();
  if (dir.empty()) {
    MESSAGE("shared/datasets not found: skipping");
    return;
  }
  const TetMesh mesh = readMesh({dir / "unstructured/can.vtu", "", ""});
  const TransferFunction tf = TransferFunction::preset("default");
  const ScalarTransfer transfer(tf, mesh.valueRange());
  RenderOptions options;
  options.integrator = IntegratorSpec::parse("midpoint");
  const Integrator integrator(transfer, options.integrator, 1.0);
  for (const ViewAngles& view : {ViewAngles{0, 0, 1}, ViewAngles{90, 45, 1}}) {
    CAPTURE(view.azimuth);
    const Camera camera = Camera::fitted(mesh.bounds(), 64, 64, view);
    const RenderResult r = render(mesh, camera, tf, options, PixelSet::fullFrame(64, 64));
    CHECK(r.stats.recast_rays > 20);
    double worst = 0.0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        RayColor c;
        for (const Segment& s : bruteForceSegments(mesh, camera.ray(x, y))) integrator.add(s, c);
        const float* p = r.image.pixel(x, y);
        worst = std::max({worst, std::fabs(p[0] - c.r), std::fabs(p[1] - c.g), std::fabs(p[2] - c.b), std::fabs(p[3] - c.a)});
      }
    MESSAGE("can.vtu " << view.azimuth << "," << view.elevation << ": " << r.stats.recast_rays << " rays recast, worst difference " << worst);
    CHECK(worst < 1e-5);
  }
}
