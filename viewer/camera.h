// Camera maths of the views, plain C++ (tested without a window). Screen pixels have y downwards.
//  - Camera2D: a centre in world coordinates and a zoom in pixels per world unit (world y upwards).
//  - Camera3D: an orbit camera, z up: the eye on a sphere of radius `distance` about `target`, at
//    azimuth `yaw` (from +x towards +y) and elevation `pitch`, looking at the target, perspective
//    with vertical field of view `fov_y_deg`.
#pragma once

#include <array>

namespace evomesh::viewer {

struct Camera2D {
  double cx = 0.0, cy = 0.0;  // world point at the centre of the viewport
  double zoom = 100.0;        // pixels per world unit
  double width = 1.0, height = 1.0;  // viewport in pixels

  /// Centres the box [x0,x1] x [y0,y1] and zooms so it fills `fill` of the viewport.
  void fit(double x0, double y0, double x1, double y1, double fill = 0.92);
  std::array<double, 2> to_screen(double x, double y) const;
  std::array<double, 2> to_world(double sx, double sy) const;
  /// Moves the view by a drag of (dx, dy) pixels (the world follows the mouse).
  void pan_pixels(double dx, double dy);
  /// Multiplies the zoom by `factor` keeping the world point under screen pixel (sx, sy) fixed.
  void zoom_at(double sx, double sy, double factor);
  /// Column-major 4x4 matrix taking world (x, y) to OpenGL clip coordinates.
  std::array<float, 16> matrix() const;
};

using Vec3d = std::array<double, 3>;

struct Camera3D {
  Vec3d target{0, 0, 0};
  double distance = 3.0;
  double yaw_deg = 35.0, pitch_deg = 25.0;  // the default view: from the +x, +y, +z octant
  double fov_y_deg = 35.0;
  double width = 1.0, height = 1.0;          // viewport in pixels

  /// Looks at the centre of the box [lo, hi] from the current direction, at the distance where the
  /// box's bounding sphere fills `fill` of the shorter side of the viewport.
  void fit(const Vec3d& lo, const Vec3d& hi, double fill = 0.9);
  /// Back to the default direction (yaw 35, pitch 25), then fit.
  void reset(const Vec3d& lo, const Vec3d& hi);
  Vec3d eye() const;
  /// The camera's unit right, up and forward (towards the target) vectors in world coordinates.
  void basis(Vec3d& right, Vec3d& up, Vec3d& forward) const;
  /// A drag of (dx, dy) pixels turns the camera about the target (0.4 degrees per pixel; the pitch
  /// stays within +-89 degrees).
  void orbit_pixels(double dx, double dy);
  /// A drag of (dx, dy) pixels moves the target so that a point at the target's depth follows the mouse.
  void pan_pixels(double dx, double dy);
  /// Divides the distance by `factor` (> 1 comes closer).
  void zoom(double factor);
  /// World size of one pixel at the target's depth.
  double pixel_size() const;
  double near_plane() const { return distance * 0.01; }
  double far_plane() const { return distance * 100.0; }
  /// Column-major 4x4 view (world to eye) and projection (eye to clip) matrices, and their product.
  std::array<float, 16> view_matrix() const;
  std::array<float, 16> projection_matrix() const;
  std::array<float, 16> matrix() const;
  /// Screen pixel (x right, y down) of world point p; false when p is not in front of the eye.
  bool to_screen(const Vec3d& p, double& sx, double& sy) const;
  /// Depth of p along the view direction (eye coordinates, positive in front).
  double depth(const Vec3d& p) const;
};

}  // namespace evomesh::viewer
