// The geometry of the 3D view, built without GL (tested without a window).
//
// What is drawn, from the App's tetrahedral mesh and its View3D:
//  - the boundary surface: every boundary face, flat-shaded by the renderer's head light, coloured
//    by its tag (tag_color) or by the measure of the tetrahedron it bounds;
//  - with the clipping plane on (axis a, position c = App::clip_value()): what lies in front of it
//    (x_a > c) is removed, and every tetrahedron the plane cuts (min x_a <= c < max x_a over its
//    corners: a plane through a layer of vertices shows the layer in front of it) is drawn whole,
//    shaded, coloured by the chosen measure (the minimum dihedral angle by default): its faces not
//    shared with another cut tetrahedron (the others are hidden inside the slab). A boundary face is drawn when its tetrahedron lies behind the plane (max x_a <= c); the
//    boundary faces of cut tetrahedra are drawn as the tetrahedra's faces;
//  - the edges of every face drawn, each once, in kEdgeColor;
//  - the last operation (App::last_event(), resolved): its tetrahedra (the cavity of an insertion,
//    the ring of a swap, the star of a boundary split's new vertex, the tetrahedron of a refused
//    attempt) shaded in pink over everything (`highlight`), and in the screen-space overlay their
//    edges in orange with the operation's own element in magenta (kHighlight): the inserted point
//    and the outline of its circumsphere, the removed edge of an edge removal, the face of a 2-3
//    swap, a split edge and its midpoint, the tetrahedron a refused attempt was about; a locator
//    ring of 16 pixels around the point of interest.
#pragma once

#include "viewer/app.h"
#include "viewer/batch.h"
#include "viewer/camera.h"

namespace evomesh::viewer {

/// The pink of the last operation's tetrahedra (before shading).
constexpr Rgb kHighlightFill{1.0f, 0.78f, 0.93f};
/// The orange of the edges of the last operation's tetrahedra.
constexpr Rgb kHighlightOther{1.0f, 0.55f, 0.0f};

struct Scene3D {
  Batch3D faces;      // shaded triangles: the surface behind the plane and the cut tetrahedra
  Batch3D edges;      // GL_LINES: the edges of those faces, each once
  Batch3D highlight;  // shaded triangles: the tetrahedra of the last operation
  std::size_t n_surface_faces = 0;  // boundary faces drawn as surface
  std::size_t n_cut_tets = 0;       // tetrahedra cut by the plane (0 without it)
  std::size_t n_cut_faces = 0;      // faces of cut tetrahedra drawn
};

/// Builds the world-space batches (they do not depend on the camera). Empty without a 3D mesh.
void build_scene_3d(const App& app, Scene3D& scene);

/// A Camera2D whose world coordinates are pixels, origin at the bottom left, y up (the overlay's).
Camera2D pixel_camera(double width, double height);

/// The screen-space overlay of the last operation for the camera (pixel coordinates of
/// pixel_camera(cam.width, cam.height)). Empty when there is none or the highlight is off.
void build_overlay_3d(const App& app, const Camera3D& cam, Batch& overlay);

}  // namespace evomesh::viewer
