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
// of a bounding box: at 0,0 the camera looks down -z with +y up and +x to the right; azimuth turns
// it about the y axis (90 looks down -x), elevation tilts it over the top (90 looks down -y). The
// window fits the box's projected corners with a 2% margin, then shrinks by the zoom factor.
#pragma once

#include "renderer/tet_mesh.h"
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

struct ViewAngles {
  double azimuth = 0.0;    // degrees
  double elevation = 0.0;  // degrees
  double zoom = 1.0;       // > 1 magnifies
};

class Camera {
 public:
  // view_direction and view_up need not be unit or orthogonal (up is made orthogonal to the
  // direction); they must not be parallel. half_width/half_height: the window in world units.
  // near: how far before the reference point the rays start (t = 0 there). Throws
  // std::invalid_argument on a degenerate setup.
  Camera(const Vec3& view_reference_point, const Vec3& view_direction, const Vec3& view_up, double half_width,
         double half_height, int width, int height, double near);

  static Camera fitted(const Bounds& bounds, int width, int height, const ViewAngles& view = {});

  int width() const { return _width; }
  int height() const { return _height; }
  const Vec3& referencePoint() const { return _vrp; }
  const Vec3& direction() const { return _dir; }
  const Vec3& right() const { return _right; }
  const Vec3& up() const { return _up; }
  double halfWidth() const { return _half_width; }
  double halfHeight() const { return _half_height; }

  // Row 0 is the top of the image.
  ScreenPoint pixelCenter(int x, int y) const { return {_u0 + (x + 0.5) * _du, _v0 - (y + 0.5) * _dv}; }
  ScreenPoint project(const Vec3& p) const { return {dot(p - _vrp, _right), dot(p - _vrp, _up)}; }
  double depth(const Vec3& p) const { return dot(p - _vrp, _dir) + _near; }
  Ray ray(int x, int y) const;
  Vec3 pointAt(const ScreenPoint& q, double t) const { return _vrp + q.u * _right + q.v * _up + (t - _near) * _dir; }

  // Continuous pixel coordinates of a screen point: pixel x covers [x, x + 1), its centre is x + 1/2.
  double pixelX(double u) const { return (u - _u0) / _du; }
  double pixelY(double v) const { return (_v0 - v) / _dv; }

 private:
  Vec3 _vrp, _dir, _right, _up;
  double _half_width, _half_height;
  int _width, _height;
  double _near;
  double _u0, _v0, _du, _dv;
};

}  // namespace pvr
