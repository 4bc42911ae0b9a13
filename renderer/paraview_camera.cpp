// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "renderer/paraview_camera.h"

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>

#include "renderer/mesh/reader_util.h"
#include "renderer/mesh/xml_scanner.h"

namespace pvr {

namespace {

// A finite number, the whole of `text`.
bool parseFinite(const std::string& text, double& value) { return io::parseDouble(text, value) && std::isfinite(value); }

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

// Checks what every camera needs and returns it.
LookAt checked(const LookAt& camera, const std::string& where) {
  const Vec3 direction = camera.focal_point - camera.position;
  if (!(length(direction) > 0.0)) throw CameraError(where + ": the position equals the focal point");
  if (!(length(cross(direction, camera.view_up)) > 1e-12 * length(direction) * length(camera.view_up)))
    throw CameraError(where + ": the view-up is zero or parallel to the view direction");
  if (!camera.parallel && !(camera.view_angle > 0.0 && camera.view_angle < 170.0))
    throw CameraError(where + ": the view angle must be in (0, 170) degrees, got " + std::to_string(camera.view_angle));
  if (camera.parallel && !(camera.parallel_scale > 0.0))
    throw CameraError(where + ": the parallel scale must be > 0, got " + std::to_string(camera.parallel_scale));
  return camera;
}

}  // namespace

LookAt parseLookAt(const std::string& text) {
  const std::string where = "camera '" + text + "'";
  const std::vector<std::string> parts = split(text, ';');
  if (parts.size() < 3 || parts.size() > 4)
    throw CameraError(where + ": expected POSITION;FOCAL_POINT;VIEW_UP[;VIEW_ANGLE], each point x,y,z");
  const char* names[] = {"position", "focal point", "view-up"};
  std::array<Vec3, 3> points;
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::string> xyz = split(parts[i], ',');
    double c[3];
    if (xyz.size() != 3 || !parseFinite(xyz[0], c[0]) || !parseFinite(xyz[1], c[1]) || !parseFinite(xyz[2], c[2]))
      throw CameraError(where + ": the " + names[i] + " must be three finite numbers x,y,z, got '" + parts[i] + "'");
    points[i] = {c[0], c[1], c[2]};
  }
  LookAt camera{points[0], points[1], points[2]};
  if (parts.size() == 4 && !parseFinite(parts[3], camera.view_angle))
    throw CameraError(where + ": the view angle must be a number of degrees, got '" + parts[3] + "'");
  return checked(camera, where);
}

LookAt readPvcc(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CameraError(path.string() + ": cannot open the camera file");
  // A camera file is a few kilobytes; a bigger one is not a camera file.
  constexpr std::streamsize kMaxBytes = 1 << 20;
  std::string text(static_cast<size_t>(kMaxBytes) + 1, '\0');
  in.read(text.data(), kMaxBytes + 1);
  if (in.gcount() > kMaxBytes) throw CameraError(path.string() + ": larger than 1 MiB, not a ParaView camera file");
  text.resize(static_cast<size_t>(in.gcount()));

  // Property name -> its elements by index, and the line each property starts on.
  std::map<std::string, std::map<int, double>> properties;
  std::map<std::string, int> lines;
  io::XmlScanner scanner(text);
  std::string property;
  bool seen_root = false;
  try {
    while (const auto tag = scanner.next()) {
      if (tag->kind == io::XmlTag::Kind::kEnd) {
        if (tag->name == "Property") property.clear();
        continue;
      }
      if (tag->name == "PVCameraConfiguration") seen_root = true;
      if (tag->name == "Property") {
        const std::string* name = tag->attribute("name");
        property = name ? *name : "";
        if (tag->kind == io::XmlTag::Kind::kEmpty) property.clear();
        else if (!property.empty()) lines[property] = scanner.lineOf(tag->begin);
      } else if (tag->name == "Element" && !property.empty()) {
        const std::string* index = tag->attribute("index");
        const std::string* value = tag->attribute("value");
        double i = 0.0, v = 0.0;
        const int line = scanner.lineOf(tag->begin);
        if (!index || !value || !parseFinite(*index, i) || i < 0 || i > 16 || i != std::floor(i) || !parseFinite(*value, v))
          throw CameraError(path.string() + ":" + std::to_string(line) + ": " + property +
                            ": an Element needs index (0, 1, ...) and a finite value");
        properties[property][static_cast<int>(i)] = v;
      }
    }
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const CameraError*>(&e)) throw;
    throw CameraError(path.string() + ": not well-formed XML: " + e.what());
  }
  if (!seen_root) throw CameraError(path.string() + ": no <PVCameraConfiguration>: not a ParaView camera file");

  auto values = [&](const char* name, int count) {
    const auto it = properties.find(name);
    if (it == properties.end() || static_cast<int>(it->second.size()) < count)
      throw CameraError(path.string() + ": property " + name + " is missing or has fewer than " + std::to_string(count) +
                        " elements");
    std::vector<double> out;
    for (int i = 0; i < count; ++i) {
      const auto e = it->second.find(i);
      if (e == it->second.end())
        throw CameraError(path.string() + ":" + std::to_string(lines[name]) + ": property " + name + " has no element " +
                          std::to_string(i));
      out.push_back(e->second);
    }
    return out;
  };
  const std::vector<double> p = values("CameraPosition", 3), f = values("CameraFocalPoint", 3), u = values("CameraViewUp", 3);
  LookAt camera{{p[0], p[1], p[2]}, {f[0], f[1], f[2]}, {u[0], u[1], u[2]}};
  if (properties.count("CameraViewAngle")) camera.view_angle = values("CameraViewAngle", 1)[0];
  if (properties.count("CameraParallelProjection")) camera.parallel = values("CameraParallelProjection", 1)[0] != 0.0;
  if (camera.parallel) camera.parallel_scale = values("CameraParallelScale", 1)[0];
  return checked(camera, path.string());
}

LookAt cameraFromUser(const std::string& text_or_file) {
  std::string extension = std::filesystem::path(text_or_file).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".pvcc" ? readPvcc(text_or_file) : parseLookAt(text_or_file);
}

}  // namespace pvr
