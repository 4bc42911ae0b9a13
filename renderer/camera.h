// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The view: an orthographic camera given by a view reference point (the centre of the image
// window), a view direction and a view-up vector, plus the window size in world units and in
// pixels. Everything downstream works in the camera's own frame: a point's screen coordinates
// (u, v) are its offsets from the reference point along right() and up(), and its ray parameter t
// is its distance along direction() from the plane the rays start on. Pixel centres sit on an
// exact grid (u = u0 + (x + 1/2) du), so that with dyadic window sizes rays can be aimed exactly at
// mesh edges and vertices in tests.
//
// Camera::fitted builds the usual view from (azimuth, elevation, zoom) in degrees about the centre
// of a bounding box (or, given a LookAt, ParaView's camera, checked against the box): at 0,0 the camera looks down -z with +y up and +x to the right; azimuth turns
// it about the y axis (90 looks down -x), elevation tilts it over the top (90 looks down -y). The
// window fits the box's projected corners with a 2% margin, then shrinks by the zoom factor.
//
// Perspective (eye_distance > 0): the eye sits eye_distance behind the reference point and every
// ray starts there and passes through its pixel centre on the view plane (the plane through the
// reference point, normal to the direction, where the window is). project() then divides by the
// eye-space depth z = depth(p), so (u, v) is where the line from the eye through p meets the view
// plane: straight lines and planes stay straight and flat, and the cell walk's 2D tests work
// unchanged on the projected nodes. Only depth and the scalar along a ray are not affine in
// (u, v); 1/z and s/z are, which is what perspective-correct interpolation uses (traversal.h).
// A fitted perspective view (ViewAngles::fov > 0) puts the eye where the bounding sphere of the
// box fills the narrower field of view, with the same margin.
#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>

#include "renderer/mesh/tet_mesh.h"
#include "renderer/vec3.h"

namespace pvr {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
};

// A point on the view plane in world units, relative to the view reference point.
struct ScreenPoint {
  double u = 0.0;
  double v = 0.0;
};

// A camera the user gave that cannot be used (the message says why); see LookAt.
class CameraError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A camera as ParaView gives it (renderer/paraview_camera.h reads one): the eye at `position`
// looking at `focal_point`, in perspective with a vertical view angle in degrees, or parallel
// (orthographic) with `parallel_scale` the half height of the window in world units.
struct LookAt {
  Vec3 position, focal_point, view_up;
  double view_angle = 30.0;
  bool parallel = false;
  double parallel_scale = 1.0;
};

struct ViewAngles {
  double azimuth = 0.0;    // degrees
  double elevation = 0.0;  // degrees
  double zoom = 1.0;       // > 1 magnifies
  double fov = 0.0;        // vertical field of view in degrees, (0, 170); 0 = orthographic
  // When set, this camera instead of the angles and the field of view (zoom still divides its window).
  std::optional<LookAt> look_at = std::nullopt;
};

class Camera {
 public:
  // view_direction and view_up need not be unit or orthogonal (up is made orthogonal to the
  // direction); they must not be parallel. half_width/half_height: the window in world units.
  // near: how far before the reference point the rays start (t = 0 there). Throws
  // std::invalid_argument on a degenerate setup.
  // eye_distance > 0 makes it a perspective camera (see the top of this file); near is then unused.
  Camera(const Vec3& view_reference_point, const Vec3& view_direction, const Vec3& view_up, double half_width,
         double half_height, int width, int height, double near, double eye_distance = 0.0);

  static Camera fitted(const Bounds& bounds, int width, int height, const ViewAngles& view = {});
  // The same camera with another window (half extents in world units), e.g. the widest of a view
  // sequence, so that the mesh keeps its size on screen from view to view.
  Camera withWindow(double half_width, double half_height) const {
    return Camera(_vrp, _dir, _up, half_width, half_height, _width, _height, _near, _eye_distance);
  }

  int width() const { return _width; }
  int height() const { return _height; }
  const Vec3& referencePoint() const { return _vrp; }
  const Vec3& direction() const { return _dir; }
  const Vec3& right() const { return _right; }
  const Vec3& up() const { return _up; }
  double halfWidth() const { return _half_width; }
  double halfHeight() const { return _half_height; }

  bool perspective() const { return _eye_distance > 0.0; }
  double eyeDistance() const { return _eye_distance; }
  Vec3 eye() const { return _vrp - _eye_distance * _dir; }

  // Row 0 is the top of the image.
  ScreenPoint pixelCenter(int x, int y) const { return {_u0 + (x + 0.5) * _du, _v0 - (y + 0.5) * _dv}; }
  ScreenPoint project(const Vec3& p) const {
    const Vec3 r = p - _vrp;
    if (_eye_distance <= 0.0) return {dot(r, _right), dot(r, _up)};
    const double scale = _eye_distance / (dot(r, _dir) + _eye_distance);
    return {dot(r, _right) * scale, dot(r, _up) * scale};
  }
  // Orthographic: the ray parameter (distance from the plane the rays start on). Perspective: the
  // eye-space depth z along direction(), > 0 in front of the eye.
  double depth(const Vec3& p) const { return dot(p - _vrp, _dir) + (_eye_distance > 0.0 ? _eye_distance : _near); }
  // Perspective: distance along the ray through q per unit of eye-space depth (1 for orthographic).
  double rayLengthScale(const ScreenPoint& q) const {
    return _eye_distance > 0.0 ? std::sqrt(1.0 + (q.u * q.u + q.v * q.v) / (_eye_distance * _eye_distance)) : 1.0;
  }
  // Where the rays look at p: direction() for orthographic, from the eye to p for perspective.
  // (A face is front-facing when its outward normal has a negative dot product with it.)
  Vec3 viewDirectionAt(const Vec3& p) const { return _eye_distance > 0.0 ? p - eye() : _dir; }
  // The ray of pixel (x, y): t is the distance from the origin (for perspective, the eye).
  Ray ray(int x, int y) const;
  Vec3 pointAt(const ScreenPoint& q, double t) const;

  // Continuous pixel coordinates of a screen point: pixel x covers [x, x + 1), its centre is x + 1/2.
  double pixelX(double u) const { return (u - _u0) / _du; }
  double pixelY(double v) const { return (_v0 - v) / _dv; }

 private:
  Vec3 _vrp, _dir, _right, _up;
  double _half_width, _half_height;
  int _width, _height;
  double _near;
  double _eye_distance = 0.0;
  double _u0, _v0, _du, _dv;
};

}  // namespace pvr
