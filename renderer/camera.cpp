// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Orthographic camera setup and the fitted (azimuth, elevation, zoom) view.
#include "renderer/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pvr {
namespace {

constexpr double kFitMargin = 1.02;

// Corner i (0..7) of a box: bit 0 picks x, bit 1 y, bit 2 z.
Vec3 boxCorner(const Bounds& b, int i) {
  return {(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z};
}

Vec3 normalized(const Vec3& a, const char* what) {
  const double len = length(a);
  if (!(len > 0.0) || !std::isfinite(len)) throw std::invalid_argument(std::string("Camera: degenerate ") + what);
  return (1.0 / len) * a;
}

}  // namespace

Camera::Camera(const Vec3& view_reference_point, const Vec3& view_direction, const Vec3& view_up, double half_width,
               double half_height, int width, int height, double near, double eye_distance)
    : _vrp(view_reference_point),
      _half_width(half_width),
      _half_height(half_height),
      _width(width),
      _height(height),
      _near(near),
      _eye_distance(eye_distance) {
  if (!(eye_distance >= 0.0) || !std::isfinite(eye_distance))
    throw std::invalid_argument("Camera: eye distance must be finite and >= 0 (0 = orthographic)");
  if (width < 1 || height < 1) throw std::invalid_argument("Camera: image size must be at least 1x1");
  if (!(half_width > 0.0) || !(half_height > 0.0) || !std::isfinite(half_width) || !std::isfinite(half_height)) {
    throw std::invalid_argument("Camera: window size must be positive and finite");
  }
  if (!isFinite(view_reference_point) || !std::isfinite(near))
    throw std::invalid_argument("Camera: non-finite view reference point");
  _dir = normalized(view_direction, "view direction");
  // Gram-Schmidt: keep the direction, make up orthogonal to it.
  _up = normalized(view_up - dot(view_up, _dir) * _dir, "view-up (parallel to the view direction)");
  _right = cross(_dir, _up);
  _du = 2.0 * half_width / width;
  _dv = 2.0 * half_height / height;
  _u0 = -half_width;
  _v0 = half_height;
}

Ray Camera::ray(int x, int y) const {
  const ScreenPoint q = pixelCenter(x, y);
  if (perspective()) return {eye(), normalized(q.u * _right + q.v * _up + _eye_distance * _dir, "ray")};
  return {_vrp + q.u * _right + q.v * _up - _near * _dir, _dir};
}

Vec3 Camera::pointAt(const ScreenPoint& q, double t) const {
  if (perspective()) return eye() + t * normalized(q.u * _right + q.v * _up + _eye_distance * _dir, "ray");
  return _vrp + q.u * _right + q.v * _up + (t - _near) * _dir;
}

namespace {

// ParaView's camera. Orthographic rays start far enough before the focal plane to cross the whole
// box; a perspective eye must see the whole box in front of it, since the projection divides by
// the depth (a mesh around or behind the eye has no image on the view plane). Throws CameraError.
Camera lookingAt(const Bounds& bounds, int width, int height, const LookAt& camera, double zoom) {
  const Vec3 towards = camera.focal_point - camera.position;
  const double distance = length(towards);
  if (!(distance > 0.0) || !std::isfinite(distance))
    throw CameraError("camera: the position must differ from the focal point");
  const Vec3 dir = (1.0 / distance) * towards;
  const double aspect = static_cast<double>(width) / height;
  const double diagonal = bounds.diagonal();
  const double floor = diagonal > 0.0 ? 1e-9 * diagonal : 1.0;
  if (camera.parallel) {
    if (!(camera.parallel_scale > 0.0) || !std::isfinite(camera.parallel_scale))
      throw CameraError("camera: the parallel scale must be positive");
    const Vec3 centre = 0.5 * (bounds.lo + bounds.hi);
    const double near = std::max(0.0, 0.5 * diagonal * kFitMargin - dot(centre - camera.focal_point, dir)) + floor;
    const double hv = camera.parallel_scale / zoom;
    return Camera(camera.focal_point, dir, camera.view_up, hv * aspect, hv, width, height, near);
  }
  if (!(camera.view_angle > 0.0 && camera.view_angle < 170.0))
    throw CameraError("camera: the view angle must be in (0, 170) degrees");
  for (int corner = 0; corner < 8; ++corner) {
    if (!(dot(boxCorner(bounds, corner) - camera.position, dir) > floor))
      throw CameraError(
          "camera: the mesh is not wholly in front of the eye (a perspective view needs the eye outside the mesh's "
          "bounding box, looking towards it); move the position back or use a parallel projection");
  }
  const double hv = distance * std::tan(0.5 * camera.view_angle * std::numbers::pi / 180.0) / zoom;
  return Camera(camera.focal_point, dir, camera.view_up, hv * aspect, hv, width, height, 0.5 * diagonal * kFitMargin + floor,
                distance);
}

}  // namespace

Camera Camera::fitted(const Bounds& bounds, int width, int height, const ViewAngles& view) {
  if (bounds.empty()) throw std::invalid_argument("Camera::fitted: empty bounds");
  if (!(view.zoom > 0.0) || !std::isfinite(view.zoom))
    throw std::invalid_argument("Camera::fitted: zoom must be positive");
  if (view.look_at) return lookingAt(bounds, width, height, *view.look_at, view.zoom);
  const double az = view.azimuth * std::numbers::pi / 180.0;
  const double el = view.elevation * std::numbers::pi / 180.0;
  // Eye direction (from the centre towards the camera) and its derivative along elevation, which
  // is the view-up: at 0,0 the eye is on +z and up is +y.
  const Vec3 eye{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  const Vec3 up{-std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az)};
  const Vec3 centre = 0.5 * (bounds.lo + bounds.hi);
  const Vec3 dir = -1.0 * eye;
  const Vec3 right = cross(dir, up);

  double hu = 0.0, hv = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p = boxCorner(bounds, corner);
    hu = std::max(hu, std::abs(dot(p - centre, right)));
    hv = std::max(hv, std::abs(dot(p - centre, up)));
  }
  const double diagonal = bounds.diagonal();
  const double floor = diagonal > 0.0 ? 1e-9 * diagonal : 1.0;  // a flat or point-like box still gets a window
  hu = std::max(hu, floor) * kFitMargin;
  hv = std::max(hv, floor) * kFitMargin;
  const double aspect = static_cast<double>(width) / height;
  if (hu / hv > aspect) {
    hv = hu / aspect;
  } else {
    hu = hv * aspect;
  }
  const double near = 0.5 * diagonal * kFitMargin + floor;
  if (view.fov == 0.0) return Camera(centre, dir, up, hu / view.zoom, hv / view.zoom, width, height, near);
  if (!(view.fov > 0.0 && view.fov < 170.0))
    throw std::invalid_argument("Camera::fitted: field of view must be in (0, 170) degrees, or 0 for orthographic");
  // The bounding sphere (radius `near`, margin included) inside the narrower half-angle.
  const double tan_v = std::tan(0.5 * view.fov * std::numbers::pi / 180.0);
  const double tan_narrow = std::min(tan_v, tan_v * aspect);
  const double eye_distance = near * std::sqrt(1.0 + tan_narrow * tan_narrow) / tan_narrow;  // near / sin(angle)
  const double half_v = eye_distance * tan_v;
  return Camera(centre, dir, up, half_v * aspect / view.zoom, half_v / view.zoom, width, height, near, eye_distance);
}

}  // namespace pvr
