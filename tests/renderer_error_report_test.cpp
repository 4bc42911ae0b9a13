// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The error report: its reference has zero error against itself, samples:N gets closer to it as
// N grows, exact is within the quadrature tolerance, and the CSV and plot come out well formed.
#include "apps/error_report.h"

#include <algorithm>
#include <doctest/doctest.h>

#include <string>

#include "renderer/generators.h"
#include "renderer/render.h"

using namespace pvr;

namespace {

TetMesh smallBox() {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 5;
  o.scalar = [](const Vec3& p) { return p.x * p.x + 0.5 * p.y + 0.3 * p.z * p.x; };
  return makeBoxMesh(o);
}

// Dense enough that cells are optically thick and samples:N differs visibly from exact.
TransferFunction thickTf() {
  return TransferFunction({{0.0, 0.0, 0.0, 1.0, 0.5}, {0.4, 0.0, 1.0, 0.0, 6.0}, {1.0, 1.0, 0.0, 0.0, 2.0}});
}

const ErrorRow& rowNamed(const ErrorReport& report, const std::string& name) {
  const auto it = std::find_if(report.rows.begin(), report.rows.end(),
                               [&](const ErrorRow& r) { return r.setting.name() == name; });
  REQUIRE(it != report.rows.end());
  return *it;
}

}  // namespace

TEST_CASE("The error report's reference has zero error against itself and samples:N error falls with N") {
  const TetMesh mesh = smallBox();
  const Camera camera = Camera::fitted(mesh.bounds(), 48, 40, {30.0, 20.0, 1.0});
  const auto settings = defaultErrorSettings(0.99);
  REQUIRE(settings.size() == 19);
  const ErrorReport report = runErrorReport(mesh, camera, thickTf(), settings, 1, boundaryIsConvex(mesh));
  for (int c = 0; c < 4; ++c) {
    CHECK(report.reference.errors.rmse[c] == 0.0);
    CHECK(report.reference.errors.max_abs[c] == 0.0);
  }
  double previous = 1.0;
  for (int n : {1, 2, 4, 8, 16}) {
    CAPTURE(n);
    const ErrorRow& row = rowNamed(report, "samples:" + std::to_string(n) + " ert=1");
    CHECK(row.errors.worstRmse() > 0.0);
    CHECK(row.errors.worstRmse() < previous);
    previous = row.errors.worstRmse();
  }
  // midpoint is samples:1; exact is the reference up to the quadrature / series tolerance.
  CHECK(rowNamed(report, "midpoint ert=1").errors.worstRmse() == rowNamed(report, "samples:1 ert=1").errors.worstRmse());
  const ErrorRow& exact = rowNamed(report, "exact ert=1");
  for (int c = 0; c < 4; ++c) CHECK(exact.errors.max_abs[c] < 1e-6);
  // With early termination the error can only grow (those rays stop short of the reference).
  CHECK(rowNamed(report, "exact ert=0.99").errors.worstRmse() >= exact.errors.worstRmse());

  // Adaptive: the measured error within the reported bound in every pixel, error falling with T.
  previous = 1.0;
  for (const char* t : {"0.01", "0.001", "0.0001", "1e-05", "1e-06"}) {
    CAPTURE(t);
    const ErrorRow& row = rowNamed(report, std::string("adaptive:") + t + " ert=1");
    CHECK(row.over_bound == 0);
    CHECK(row.errors.worstRmse() <= std::stod(t));
    CHECK(row.errors.worstRmse() <= previous);
    previous = row.errors.worstRmse();
  }

  const std::string csv = errorReportCsv(report);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 21);  // header, reference, 19 settings
  CHECK(csv.rfind("setting,integrator,ert,", 0) == 0);
}

TEST_CASE("The exact integrator's series for thin pieces agrees with the reference quadrature") {
  // Thin cells (the series) and thick ones (the quadrature) in one mesh, sigma rising and falling.
  const TetMesh mesh = smallBox();
  const Camera camera = Camera::fitted(mesh.bounds(), 32, 32, {10.0, 50.0, 1.0});
  for (double scale : {0.01, 0.3, 3.0, 40.0}) {
    CAPTURE(scale);
    const TransferFunction tf = thickTf().scaledExtinction(scale);
    RenderOptions options;
    options.integrator = IntegratorSpec::parse("exact");
    const Image fast = render(mesh, camera, tf, options, PixelSet::fullFrame(32, 32)).image;
    options.integrator = IntegratorSpec::parse("exact-reference");
    const Image reference = render(mesh, camera, tf, options, PixelSet::fullFrame(32, 32)).image;
    CHECK(maxDifference(fast, reference) < 1e-7);
  }
}
