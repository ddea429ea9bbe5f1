// CPU-side geometry batches of the renderer, built without GL so that tests can inspect them.
//   Batch:   x, y, r, g, b per vertex (the 2D view, and the screen-space overlay of the 3D view)
//   Batch3D: x, y, z, nx, ny, nz, r, g, b per vertex (the 3D view: world positions, the flat normal
//            of the face each vertex belongs to, the colour before lighting)
// and the 2D view's batches (build_batches; the 3D view's are in scene3d.h).
#pragma once

#include "viewer/app.h"
#include "viewer/camera.h"

#include <array>
#include <vector>

namespace evomesh::viewer {

/// The highlight colour of the last operation (tests look for it in screenshots).
constexpr Rgb kHighlight{1.0f, 0.0f, 1.0f};
/// The colour of the mesh edges (exact, so that tests can count edge pixels): (0, 0, 51) in 8 bits.
constexpr Rgb kEdgeColor{0.0f, 0.0f, 0.2f};

struct Batch {
  std::vector<float> data;
  void vertex(double x, double y, Rgb c);
  void triangle(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c, Rgb col);
  /// A segment `px` pixels wide, as two triangles.
  void thick_line(const std::array<double, 2>& a, const std::array<double, 2>& b, double px, const Camera2D& cam, Rgb col);
  void square(const std::array<double, 2>& p, double px, const Camera2D& cam, Rgb col);
  void circle(const std::array<double, 2>& c, double r, double px, const Camera2D& cam, Rgb col);
  std::size_t n_vertices() const { return data.size() / 5; }
};

struct Batch3D {
  std::vector<float> data;
  void vertex(const std::array<double, 3>& p, const std::array<double, 3>& n, Rgb c);
  /// A flat triangle: its normal (a, b, c right-handed) on all three vertices.
  void triangle(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c, Rgb col);
  /// A line segment (GL_LINES; the normal is unused).
  void line(const std::array<double, 3>& a, const std::array<double, 3>& b, Rgb col);
  std::size_t n_vertices() const { return data.size() / 9; }
  void clear() { data.clear(); }
};

/// The 2D view: `faces` holds every live triangle as three vertices of its own, all of one colour,
/// the colour map at the App's face_values() over the bar's range (so a per-element quantity, an
/// element field included, is drawn flat; a vertex field is shown by its mean over the corners);
/// `edges` (GL_LINES) every edge in kEdgeColor when show_edges; `highlight` (triangles) the last
/// operation when show_highlight. Empty without a 2D mesh. ColorBy::Region colours each triangle
/// by its region's legend colour; ColorBy::Tag draws the triangles in kTagBackground and the
/// boundary and interface edges 4 pixels wide in their tag's legend colour (first in `highlight`).
void build_batches(const App& app, const Camera2D& cam, Batch& faces, Batch& edges, Batch& highlight);

}  // namespace evomesh::viewer
