// The constrained Delaunay mesher: a planar domain (planar_domain.h) becomes a TriMesh.
//
//   1. Discretize: every boundary piece is cut into pieces of length at most `boundary_size`
//      (equal steps along the segment or arc), points exactly on the true curve.
//   2. Triangulate the boundary points: incremental Delaunay insertion (the cavity step of
//      vertex_insert.h) inside a large enclosing triangle, each point located by a walk from the
//      last insertion (the points come in boundary order, so walks are short).
//   3. Recover the constraints: every boundary segment that is not an edge is forced in by flipping
//      the edges that cross it (Sloan's method: flip a crossing edge whose quadrilateral is convex,
//      keep the new diagonal in the list while it still crosses).
//   4. Remove the exterior and the holes: a flood fill from the enclosing triangle and from the
//      right-hand side of every oriented boundary segment (the domain lies on the left), stopping at
//      the boundary segments; then the enclosing triangle's vertices go.
//   5. Attach the geometry: tags, one exact BoundaryCurve per piece (segment, circle, or polyline),
//      corners where pieces meet.
//   6. Enrich to the target size (enrichment.h), so every triangle meets the size and shape bounds;
//      the result is constrained Delaunay.
#pragma once

#include "common/operation_log.h"
#include "core2d/enrichment.h"
#include "core2d/planar_domain.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <functional>
#include <map>

namespace evomesh::core2d {

struct MesherOptions {
  MesherOptions(double h = 0.0, double boundary_h = 0.0, bool run_enrichment = true, EnrichmentOptions how = {})
      : size(h), boundary_size(boundary_h), enrich(run_enrichment), enrichment(how) {}
  double size = 0.0;           // target edge length H (0: the domain's default size)
  double boundary_size = 0.0;  // boundary spacing (0: the target size)
  bool enrich = true;          // run enrichment to the size after the boundary triangulation
  EnrichmentOptions enrichment;  // how
  std::map<int, double> tag_size;  // boundary spacing of these tags instead of boundary_size
  bool rho_from_boundary = false;  // rho from the boundary spacing (means, Laplace) instead of H:
                                   // a graded mesh, fine where the boundary is fine (section 3)
};

/// The constrained Delaunay triangulation of the domain's discretized boundary (steps 1-5): no
/// interior vertex, every boundary edge tagged and on its curve. rho is set to `boundary_size`.
TriMesh triangulate_boundary(const PlanarDomain& domain, double boundary_size, const std::map<int, double>& tag_size = {});

/// The whole mesher (steps 1-6): rho = size everywhere, enriched.
TriMesh mesh_domain(const PlanarDomain& domain, const MesherOptions& options = {}, OperationObserver* observer = nullptr);

/// Step 2's start: the triangle that encloses the box [lo, hi] with a margin of 20 times its extent,
/// added to an empty mesh (its edges untagged, on no curve); returns its vertices. RequestError when
/// the triangle's coordinates would overflow.
std::array<VertexHandle, 3> add_enclosing_triangle(TriMesh& mesh, const double lo[2], const double hi[2]);

/// Forces the segment u-v into the mesh by flips (step 3). Returns false when it cannot (the
/// segment passes through a vertex, or a flip is impossible), leaving a valid mesh.
bool recover_edge(TriMesh& mesh, VertexHandle u, VertexHandle v);

}  // namespace evomesh::core2d
