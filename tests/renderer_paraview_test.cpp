// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// ParaView's colour maps: a JSON map renders the same image as the equivalent native file; the
// colour spaces (Lab, Diverging, Step) and the opacity curve (midpoint, sharpness) give the values
// ParaView's definitions do; opacity becomes extinction over the unit distance; the XML presets and
// the named presets load; bad files are refused with the file and line.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/generators.h"
#include "renderer/paraview_transfer.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"
#include "renderer_test_util.h"

using namespace pvr;

namespace {

std::filesystem::path writeFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("pvr_paraview_test_" + name);
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("A ParaView JSON colour map renders the image of the equivalent native file") {
  // Data-space positions 10 .. 30 (ParaView exports them so); a constant opacity 0.3 per unit
  // distance 0.5, which is sigma = -ln(0.7) / 0.5 everywhere.
  const std::filesystem::path json = writeFile("map.json", R"([{
    "Name": "test", "ColorSpace": "RGB", "NanColor": [1, 1, 0],
    "RGBPoints": [10, 0, 0, 1,  15, 0, 1, 1,  30, 1, 0.5, 0],
    "Points": [10, 0.3, 0.5, 0,  30, 0.3, 0.5, 0]
  }])");
  const double sigma = -std::log(0.7) / 0.5;
  const std::filesystem::path native = writeFile(
      "map.txt", "0 0 0 1 " + std::to_string(sigma) + "\n0.25 0 1 1 " + std::to_string(sigma) + "\n1 1 0.5 0 " +
                     std::to_string(sigma) + "\n");
  const TransferFunction a = TransferFunction::load(json.string(), 0.5);
  const TransferFunction b = TransferFunction::load(native.string());
  REQUIRE(a.points().size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(a.points()[i].t == doctest::Approx(b.points()[i].t));
    CHECK(a.points()[i].sigma == doctest::Approx(b.points()[i].sigma).epsilon(1e-6));
  }
  const TetMesh mesh = makeDefaultScene();
  const Camera camera = Camera::fitted(mesh.bounds(), 64, 64, {30, 20, 1});
  RenderOptions options;
  options.integrator = IntegratorSpec::parse("exact");
  const PixelSet all = PixelSet::fullFrame(64, 64);
  const Image ia = render(mesh, camera, a, options, all).image, ib = render(mesh, camera, b, options, all).image;
  double worst = 0.0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 4; ++c) worst = std::max(worst, static_cast<double>(std::abs(ia.pixel(x, y)[c] - ib.pixel(x, y)[c])));
  CHECK(worst < 1e-5);  // sigma printed to six digits in the native file
}

TEST_CASE("ParaView's colour spaces and opacity curve give ParaView's values") {
  // Lab halfway between black and white is L* = 50, sRGB 0.466.
  ParaViewColorMap gray{"g", "Lab", {0, 0, 0, 0, 1, 1, 1, 1}, {0, 1, 0.5, 0, 1, 1, 0.5, 0}};
  const TransferFunction lab = fromParaView(gray, 1.0, "lab");
  CHECK(lab.atNormalized(0.5).r == doctest::Approx(0.4663).epsilon(2e-3));
  CHECK(lab.atNormalized(0.5).g == doctest::Approx(lab.atNormalized(0.5).b).epsilon(1e-3));
  // Cool to Warm passes through its grey middle; its quarter is bluish and lighter than the ends.
  const TransferFunction cool = TransferFunction::load("Cool to Warm");
  CHECK(cool.atNormalized(0.5).r == doctest::Approx(0.865003).epsilon(1e-4));
  CHECK(cool.atNormalized(0.0).b == doctest::Approx(0.752941).epsilon(1e-4));
  const TfSample quarter = cool.atNormalized(0.25);
  CHECK(quarter.b > quarter.r);
  CHECK(quarter.r > 0.231373);
  // Step: the left point's colour up to the next point.
  ParaViewColorMap step{"s", "Step", {0, 1, 0, 0, 0.5, 0, 1, 0, 1, 0, 0, 1}, {}};
  const TransferFunction stepped = fromParaView(step, 1.0, "step");
  CHECK(stepped.atNormalized(0.49).r == doctest::Approx(1.0));
  CHECK(stepped.atNormalized(0.51).g == doctest::Approx(1.0));
  // Opacity: a midpoint of 0.25 puts the halfway opacity a quarter of the way; sharpness 1 a step.
  ParaViewColorMap mid{"m", "RGB", {0, 1, 1, 1, 1, 1, 1, 1}, {0, 0.0, 0.25, 0, 1, 0.5, 0.5, 0}};
  const TransferFunction m = fromParaView(mid, 2.0, "mid");
  CHECK(m.atNormalized(0.25).sigma == doctest::Approx(-std::log1p(-0.25) / 2.0).epsilon(1e-3));
  ParaViewColorMap sharp{"x", "RGB", {0, 1, 1, 1, 1, 1, 1, 1}, {0, 0.0, 0.5, 1, 1, 0.5, 0.5, 0}};
  const TransferFunction x = fromParaView(sharp, 1.0, "sharp");
  CHECK(x.atNormalized(0.4).sigma == doctest::Approx(0.0));
  CHECK(x.atNormalized(0.6).sigma == doctest::Approx(-std::log1p(-0.5)).epsilon(1e-3));
  // Full opacity is the largest extinction, and the unit distance scales sigma.
  ParaViewColorMap opaque{"o", "RGB", {0, 1, 1, 1, 1, 1, 1, 1}, {0, 1, 0.5, 0, 1, 1, 0.5, 0}};
  CHECK(fromParaView(opaque, 1.0, "o").atNormalized(0.5).sigma == TransferFunction::kMaxSigma);
  // No opacity points: ParaView's ramp from 0 to 1.
  ParaViewColorMap ramp{"r", "RGB", {0, 1, 1, 1, 1, 1, 1, 1}, {}};
  CHECK(fromParaView(ramp, 1.0, "r").atNormalized(0.0).sigma == 0.0);
  CHECK(fromParaView(ramp, 1.0, "r").atNormalized(0.5).sigma == doctest::Approx(std::log(2.0)).epsilon(1e-3));
  for (const std::string& name : paraViewPresetNames()) CHECK_NOTHROW(TransferFunction::load(name));
}

TEST_CASE("ParaView's XML presets load, and bad colour map files name the file and line") {
  const std::filesystem::path xml = writeFile("map.xml", R"(<ColorMaps>
<ColorMap name="two" space="Diverging">
  <Point x="-1" o="0" r="0.2" g="0.3" b="0.8"/>
  <Point x="1" o="0.8" r="0.7" g="0.02" b="0.15"/>
  <NaN r="1" g="1" b="0"/>
</ColorMap>
</ColorMaps>)");
  const ParaViewColorMap map = readParaViewXml(xml);
  CHECK(map.name == "two");
  CHECK(map.color_space == "Diverging");
  CHECK(map.rgb_points.size() == 8);
  CHECK(map.opacity_points.size() == 8);
  CHECK(TransferFunction::load(xml.string()).atNormalized(1.0).sigma == doctest::Approx(-std::log1p(-0.8)).epsilon(1e-9));

  auto refused = [](const std::string& name, const std::string& text, const std::string& expected) {
    CAPTURE(name);
    const std::filesystem::path path = writeFile(name, text);
    try {
      TransferFunction::load(path.string());
      FAIL("accepted");
    } catch (const TransferFunctionError& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(what.find(path.string()) != std::string::npos);
      CHECK(what.find(expected) != std::string::npos);
    }
  };
  refused("bad1.json", "[{\n\"RGBPoints\": [0, 1, 1,\n}]", ":3: not JSON");
  refused("bad2.json", R"({"RGBPoints": [0, 1, 1]})", "not x r g b quadruples");
  refused("bad3.json", R"({"RGBPoints": [1, 0, 0, 0, 0, 1, 1, 1]})", "does not follow");
  refused("bad4.json", R"({"RGBPoints": [0, 0, 0, 2, 1, 1, 1, 1]})", "not in [0, 1]");
  refused("bad5.json", R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "ColorSpace": "Munsell"})", "ColorSpace 'Munsell'");
  refused("bad6.json", "[]", "empty list");
  refused("bad7.json", R"({"Points": [0, 1, 0.5, 0]})", "no \"RGBPoints\"");
  refused("bad8.json", R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, "x"]})", "not a finite number");
  refused("bad9.json", R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "Points": [0, 1.5, 0.5, 0, 1, 1, 0.5, 0]})",
          "opacity of point 0");
  refused("bad1.xml", "<ColorMap name=\"a\">\n<Point x=\"0\" r=\"1\" g=\"q\" b=\"0\"/>\n</ColorMap>", ":2: Point attribute g");
  refused("bad2.xml", "<Nothing/>", "no <ColorMap>");
}
