// SVG figures of a TriMesh: a small, dependency-free writer for papers, notebooks and bug reports.
//
// Conventions
//  - The figure is `width_px` wide; its height follows from the aspect ratio of the mesh's bounding
//    box (one scale for x and y, so angles look as they are), plus room for the title and the legend.
//    y points up, as in the mesh: a vertex at larger y is drawn higher.
//  - Every live triangle is one <polygon> (nothing else in the figure is a polygon or a path), filled
//    by its colour; interior edges are the polygons' strokes. Boundary edges are <line>s drawn on top,
//    thicker, one group `<g class="boundary tag-T">` per tag T, coloured by tag from a fixed
//    categorical palette (tag 0, untagged, is black), with a legend of the tags and their names.
//  - Colours: a scalar per triangle mapped through viridis (perceptually uniform, legible in grey and
//    for colour-blind readers), tabulated at 9 points and interpolated linearly in sRGB, exactly as the
//    SVG gradient of the colour bar interpolates its 9 stops, so the bar and the triangles agree.
//      MinAngle   (default) each triangle's smallest angle on the fixed scale 0..60 degrees: an
//                 equilateral triangle is the top colour, a sliver the bottom one; a fixed scale
//                 makes figures of different meshes comparable.
//      FaceField  `face_field[f.idx()]` for each face handle f, on [field_min, field_max] (both NaN:
//                 the range of the values on live faces). Values outside the range are clamped, a
//                 NaN value is drawn grey.
//      None       light grey triangles and no colour bar.
//  - Output is deterministic: the same mesh and options give the same bytes (faces and edges in
//    index order, pixel coordinates written as %.2f, no time stamp). The file is written through
//    io_detail::write_file_atomically (a unique temporary beside PATH renamed over it): InputError naming the path when
//    it cannot be written, nothing left behind.
#pragma once

#include "core2d/tri_mesh.h"

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace evomesh::core2d {

/// What fills the triangles (see the header essay).
enum class SvgColouring { MinAngle, FaceField, None };

struct SvgOptions {
  double width_px = 800.0;                    // width of the whole figure, pixels (> 0)
  SvgColouring colouring = SvgColouring::MinAngle;
  std::vector<double> face_field;             // FaceField: one value per face index (size >= n_faces())
  double field_min = std::numeric_limits<double>::quiet_NaN();  // FaceField scale; NaN: from the values
  double field_max = std::numeric_limits<double>::quiet_NaN();
  std::string field_label = "value";          // FaceField: the colour bar's label
  double stroke_width_px = 0.5;               // interior edges (the triangles' outlines)
  double boundary_width_px = 2.0;             // boundary edges
  bool colour_bar = true;                     // draw the colour bar (never with None)
  bool tag_legend = true;                     // draw the legend of boundary tags below the mesh
  std::string title;                          // drawn above the mesh when not empty
  // The part of the plane drawn: {xmin, ymin, xmax, ymax} (NaN: the live vertices' bounding box).
  // Triangles and boundary edges wholly outside it are left out, the rest clipped to it (a
  // <clipPath> rectangle): a zoom on the near wake, the paper's figures 3-6.
  std::array<double, 4> window{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double margin_px = 12.0;                    // empty border around everything
};

/// The viridis colour at t in [0, 1] (clamped; NaN gives t = 0) as 8-bit sRGB.
std::array<std::uint8_t, 3> viridis(double t);
/// The same colour as "#rrggbb".
std::string viridis_hex(double t);

/// The SVG text of the figure (what write_svg writes). Preconditions (asserted): width_px > 0, and
/// for FaceField a face_field with at least n_faces() values.
std::string svg_text(const TriMesh& mesh, const SvgOptions& options = {});

/// Writes the figure to `path` atomically; InputError naming the path on failure.
void write_svg(const std::string& path, const TriMesh& mesh, const SvgOptions& options = {});

}  // namespace evomesh::core2d
