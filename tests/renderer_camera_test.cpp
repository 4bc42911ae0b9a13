// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// ParaView's camera: the same view given as a LookAt (text or .pvcc file) renders the image of
// the fitted view it describes, in perspective and in parallel projection; cameras that cannot
// see the mesh and malformed camera text or files are refused, naming the part or the property.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/camera.h"
#include "renderer/generators.h"
#include "renderer/paraview_camera.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"

using namespace pvr;

namespace {

RenderResult renderView(const TetMesh& mesh, const Camera& camera) {
  RenderOptions options;
  return render(mesh, camera, TransferFunction::preset("scene"), options, PixelSet::fullFrame(camera.width(), camera.height()));
}

std::string xyz(const Vec3& p) {
  char text[128];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", p.x, p.y, p.z);
  return text;
}

std::filesystem::path writeFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("pvr_camera_test_" + name);
  std::ofstream(path) << text;
  return path;
}

// A camera file laid out as ParaView 5.11's "Save Camera" writes it.
std::string pvcc(const Vec3& position, const Vec3& focal, const Vec3& up, double angle, int parallel, double scale) {
  auto property = [](const char* name, std::initializer_list<double> values) {
    std::string s = std::string("    <Property name=\"") + name + "\" id=\"5000." + name + "\" number_of_elements=\"" +
                    std::to_string(values.size()) + "\">\n";
    int i = 0;
    for (double v : values) {
      char e[96];
      std::snprintf(e, sizeof e, "      <Element index=\"%d\" value=\"%.17g\"/>\n", i++, v);
      s += e;
    }
    return s + "    </Property>\n";
  };
  return "<?xml version=\"1.0\"?>\n<PVCameraConfiguration description=\"ParaView camera configuration\" version=\"1.0\">\n"
         "  <Proxy group=\"views\" type=\"RenderView\" id=\"5000\" servers=\"21\">\n" +
         property("CameraPosition", {position.x, position.y, position.z}) +
         property("CameraFocalPoint", {focal.x, focal.y, focal.z}) + property("CameraViewUp", {up.x, up.y, up.z}) +
         property("CenterOfRotation", {0, 0, 0}) + property("RotationFactor", {1}) +
         property("CameraViewAngle", {angle}) + property("CameraParallelScale", {scale}) +
         property("CameraParallelProjection", {static_cast<double>(parallel)}) + "  </Proxy>\n</PVCameraConfiguration>\n";
}

}  // namespace

TEST_CASE("ParaView's camera renders the image of the fitted view it describes, as text and as a .pvcc file") {
  const TetMesh mesh = makeDefaultScene();
  const int w = 80, h = 60;
  // Perspective: the fitted view at 30,20 with a 30-degree field of view (ParaView's default angle).
  const Camera fitted = Camera::fitted(mesh.bounds(), w, h, ViewAngles{30, 20, 1, 30});
  REQUIRE(fitted.perspective());
  const std::string text = xyz(fitted.eye()) + ";" + xyz(fitted.referencePoint()) + ";" + xyz(fitted.up());
  const LookAt from_text = parseLookAt(text);
  CHECK(from_text.view_angle == 30.0);
  const Camera looking = Camera::fitted(mesh.bounds(), w, h, ViewAngles{.look_at = from_text});
  CHECK(looking.perspective());
  CHECK(looking.eyeDistance() == doctest::Approx(fitted.eyeDistance()));
  CHECK(looking.halfHeight() == doctest::Approx(fitted.halfHeight()));
  CHECK(looking.halfWidth() == doctest::Approx(fitted.halfWidth()));
  const RenderResult want = renderView(mesh, fitted);
  const RenderResult got = renderView(mesh, looking);
  CHECK(got.stats.lost_rays == 0);
  CHECK(maxDifference(want.image, got.image) < 1e-5);

  const std::filesystem::path file = writeFile("view.pvcc", pvcc(fitted.eye(), fitted.referencePoint(), fitted.up(), 30, 0, 1));
  const LookAt from_file = cameraFromUser(file.string());
  CHECK(!from_file.parallel);
  CHECK(maxDifference(want.image, renderView(mesh, Camera::fitted(mesh.bounds(), w, h, {.look_at = from_file})).image) < 1e-5);

  // Parallel projection: the fitted orthographic view, its half height as ParaView's parallel scale.
  const Camera ortho = Camera::fitted(mesh.bounds(), w, h, ViewAngles{30, 20, 1});
  const Vec3 far_eye = ortho.referencePoint() - 10.0 * ortho.direction();
  const std::filesystem::path parallel =
      writeFile("parallel.pvcc", pvcc(far_eye, ortho.referencePoint(), ortho.up(), 30, 1, ortho.halfHeight()));
  const LookAt flat = readPvcc(parallel);
  CHECK(flat.parallel);
  const Camera flat_camera = Camera::fitted(mesh.bounds(), w, h, {.look_at = flat});
  CHECK(!flat_camera.perspective());
  CHECK(maxDifference(renderView(mesh, ortho).image, renderView(mesh, flat_camera).image) < 1e-5);
}

TEST_CASE("Cameras that cannot see the mesh, and malformed camera text and files, are refused with the reason") {
  const TetMesh mesh = makeDefaultScene();
  const Bounds b = mesh.bounds();
  const Vec3 centre = 0.5 * (b.lo + b.hi);
  // An eye inside the mesh's box, and one behind the mesh looking away from it.
  CHECK_THROWS_AS(Camera::fitted(b, 8, 8, {.look_at = LookAt{centre, centre + Vec3{0, 0, 1}, {0, 1, 0}}}), CameraError);
  CHECK_THROWS_AS(Camera::fitted(b, 8, 8, {.look_at = LookAt{centre + Vec3{0, 0, 10}, centre + Vec3{0, 0, 20}, {0, 1, 0}}}),
                  CameraError);
  CHECK_NOTHROW(Camera::fitted(b, 8, 8, {.look_at = LookAt{centre + Vec3{0, 0, 10}, centre, {0, 1, 0}}}));

  auto text_error = [](const std::string& text) {
    try {
      parseLookAt(text);
    } catch (const CameraError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(text_error("1,2,3;0,0,0").find("expected POSITION;FOCAL_POINT;VIEW_UP") != std::string::npos);
  CHECK(text_error("1,2;0,0,0;0,1,0").find("the position must be three finite numbers") != std::string::npos);
  CHECK(text_error("1,2,3;0,0,x;0,1,0").find("the focal point") != std::string::npos);
  CHECK(text_error("1,2,3;0,0,0;0,1,nan").find("the view-up") != std::string::npos);
  CHECK(text_error("1,1,1;1,1,1;0,1,0").find("the position equals the focal point") != std::string::npos);
  CHECK(text_error("0,0,5;0,0,0;0,0,1").find("parallel to the view direction") != std::string::npos);
  CHECK(text_error("0,0,5;0,0,0;0,1,0;180").find("view angle") != std::string::npos);
  CHECK(text_error("0,0,5;0,0,0;0,1,0;wide").find("view angle") != std::string::npos);
  CHECK(text_error("0,0,5;0,0,0;0,1,0;45") == "no error");

  auto file_error = [](const std::string& name, const std::string& contents) {
    const std::filesystem::path path = writeFile(name, contents);
    try {
      readPvcc(path);
    } catch (const CameraError& e) {
      const std::string message = e.what();
      CHECK(message.find(path.string()) == 0);
      return message;
    }
    return std::string("no error");
  };
  const std::string good = pvcc({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30, 0, 1);
  CHECK(file_error("good.pvcc", good) == "no error");
  CHECK(file_error("not_camera.pvcc", "<VTKFile type=\"UnstructuredGrid\"/>").find("no <PVCameraConfiguration>") != std::string::npos);
  std::string no_up = good;
  no_up.replace(no_up.find("CameraViewUp"), 12, "CameraViewXX");
  CHECK(file_error("no_up.pvcc", no_up).find("CameraViewUp is missing") != std::string::npos);
  std::string bad_value = good;
  bad_value.replace(bad_value.find("value=\"5\""), 9, "value=\"five\"");
  CHECK(file_error("bad_value.pvcc", bad_value).find(":7: CameraPosition") != std::string::npos);
  CHECK(file_error("broken.pvcc", "<PVCameraConfiguration><Property name=\"CameraPosition\"").find("not well-formed XML") !=
        std::string::npos);
  CHECK(file_error("flat_zero.pvcc", pvcc({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30, 1, 0)).find("parallel scale") != std::string::npos);
  CHECK_THROWS_AS(readPvcc("/nonexistent/camera.pvcc"), CameraError);
}
