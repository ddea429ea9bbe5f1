// The constrained Delaunay triangulation of a user's boundary: segments (a planar straight-line
// graph, PSLG) read from a file become a triangle mesh with no interior vertex, the first step of
// `evomesh mesh FILE` in 2D (the refine pipeline then enriches it to rho, paper section 3).
//
// The input is a MeshData of dim 2 with points and facets (segments, two point indices each, with
// their tags and source lines) and no elements (io/boundary_input.h reads it from .msh, Medit, or
// Triangle's .poly). Points that no segment uses are kept as vertices of the triangulation.
//
//   1. Check the graph, exactly (common/predicates.h): no zero-length segment, no two points at the
//      same coordinates, no segment given twice with different tags (twice with the same tag: one
//      is kept, with a warning), no two segments that cross, touch (a point of one on the other)
//      or overlap (common/facet_intersection.h: improper_segment_pairs), and no segment through an
//      isolated point. Each refusal is an InputError naming the segments or points and their lines.
//   2. Triangulate: every point inserted by Delaunay insertion (the cavity step of vertex_insert.h)
//      inside an enclosing triangle, in the BRIO order (spatial_sort.h), each located by a walk from
//      the last insertion; then every segment forced in by flips (recover_edge,
//      delaunay_mesher.h).
//   3. Components: the triangles, flooded across edges that are not segments, fall into connected
//      components; the one holding the enclosing triangle's vertices is the outside.
//   4. Decide each component (common/region_seeds.h): a hole seed removes the component it lies in,
//      a region seed keeps it with its tag; a seed must lie strictly inside a triangle or on an edge
//      that is not a segment (InputError otherwise: on a segment, at a point, outside every
//      boundary), and two seeds that disagree on one component are refused. Every other component
//      follows the nesting rule: kept when its distance from the outside in the graph of
//      components (two components adjacent across a segment) is odd, removed when even.
//   5. Regions: a kept component takes its seed's tag; without any region seed, one kept component
//      has region 0; otherwise every unseeded kept component gets the next tag above every segment
//      and seed tag (T + 1, T + 2, ... in the order of their first triangle), so that no region
//      takes a boundary's tag and name.
//   6. The result: the kept triangles (counter-clockwise) with their regions, and as facets every
//      segment with a kept triangle on at least one side (the boundary, interfaces between regions,
//      internal curves inside one region), each with its tag and line. A segment with no kept
//      triangle on either side is dropped with a warning; one of those that ends at a point of no
//      other segment (an open chain: a loop that does not close) is an InputError naming the point,
//      and so is a result with no triangle at all, and a kept triangle flatter than the checker's
//      floor (core2d/check.h: a point nearly on a segment or on the line of two others, which no
//      operator could refine), naming its three points.
// Point and facet lines and the file's point ids go through, so TriMesh::from_data's messages
// still name the file's lines.
//
// keep_curves_on_polylines: a mesh built from such a triangulation has Polyline curves with no
// samples, split by Hermite interpolation (eq 13: the boundary the segments approximate, smooth).
// This gives each of them its own vertex chain as samples, so every later split point is projected
// onto the input polyline: the boundary stays the polygon the user gave.
#pragma once

#include "common/region_seeds.h"
#include "core2d/tri_mesh.h"
#include "io/mesh_data.h"

#include <cstddef>
#include <string>
#include <vector>

namespace evomesh::core2d {

struct BoundaryTriangulationReport {
  std::size_t n_points = 0;      // input points
  std::size_t n_segments = 0;    // input segments (duplicates counted once)
  std::size_t n_components = 0;  // components of the plane, the outside included
  std::size_t n_regions = 0;     // kept components
  std::size_t n_triangles = 0;   // kept triangles
};

/// Steps 1-6 on `boundary` (dim 2, facets only). Throws InputError(boundary.source, line, ...) for
/// a graph it cannot triangulate as described above; appends warnings "FILE:LINE: text".
MeshData triangulate_segments(const MeshData& boundary, const RegionSeeds& seeds, std::vector<std::string>& warnings,
                              BoundaryTriangulationReport* report = nullptr);

/// Every Polyline curve of the mesh without samples gets its current vertices, in order along the
/// curve (closed: the first again at the end), as its samples.
void keep_curves_on_polylines(TriMesh& mesh);

}  // namespace evomesh::core2d
