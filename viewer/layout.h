// The layout of the window, plain C++ (tested without a window): framing the mesh in the part of
// the viewport the panels leave free, the ticks of the plots' axes and of the colour bar, and the
// 3D view's default direction.
#pragma once

#include "viewer/app.h"
#include "viewer/camera.h"

#include <array>
#include <string>
#include <vector>

namespace evomesh::viewer {

/// The pixels the panels take on each side of the viewport.
struct Margins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

/// The 2D camera of a `width` x `height` viewport that centres the box [x0, x1] x [y0, y1] in the
/// free area (the viewport less the margins) and zooms so that it fills `fill` of the free area's
/// limiting side.
Camera2D frame_2d(double x0, double y0, double x1, double y1, double width, double height, const Margins& margins, double fill = 0.96);

/// Frames the box [lo, hi] in the free area with the camera's current direction: the target at the
/// box's centre, the distance at which all eight corners project within `fill` of the free area
/// (exact for the perspective), the target moved to the free area's centre. cam.width and
/// cam.height are the viewport's.
void frame_3d(Camera3D& cam, const Vec3d& lo, const Vec3d& hi, const Margins& margins, double fill = 0.94);

/// The 3D view's default direction (yaw, pitch in degrees): 35, 25 without a clipping plane; with
/// one, from the side of the half it removes, along its normal and 15 degrees above it, so that the
/// cut and what it opens (the body inside) face the eye: x 0, 15; y 90, 15; z (seen from above) 35, 70.
std::array<double, 2> default_orbit(const View3D& view);

/// At most about `max_ticks` round values (1, 2, 5 times a power of ten) within [lo, hi], ascending.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks = 5);
/// A tick's label: short, without trailing zeros ("0.25", "1e+04", "30").
std::string tick_label(double value);

}  // namespace evomesh::viewer
