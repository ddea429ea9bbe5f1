// Walking point location: from a face near the point (the triangle whose circumcenter is being
// inserted, the last insertion), step across the edge the point lies beyond until the face holding
// it is found. Every step is decided by the exact orient2d.
//
// The walk is a visibility walk: at each face the edges are tried in an order that rotates with a
// deterministic pseudo-random counter, which makes it terminate on any triangulation (a fixed order
// can cycle on non-Delaunay meshes). It stops at the domain boundary: when the point lies beyond a
// boundary edge, the result is Outside with that edge, which is where Delaunay refinement splits
// instead of inserting (the point is outside the domain, or hidden behind a boundary curve from the
// start face). With WalkLimit::Constraints it stops in the same way at an interface edge (the point
// is in another region, or hidden behind an interface). A walk longer than the number of faces
// falls back to a scan.
#pragma once

#include "core2d/tri_mesh.h"

#include <cstdint>

namespace evomesh::core2d {

enum class LocationKind {
  InFace,    // strictly inside `face`
  OnEdge,    // on the interior of edge `halfedge` (whose face is `face`)
  OnVertex,  // equal to `vertex`
  Outside,   // beyond the boundary edge `halfedge` (a halfedge of `face`, the last face visited),
             // or beyond an interface edge with WalkLimit::Constraints; `halfedge` is invalid in the
             // rare case found by the fallback scan
};

/// Where the walk stops: only at the domain boundary, or at every constrained edge.
enum class WalkLimit { Boundary, Constraints };

struct Location {
  LocationKind kind = LocationKind::InFace;
  FaceHandle face;
  HalfedgeHandle halfedge;
  VertexHandle vertex;
  std::size_t steps = 0;
};

/// Locates p starting from `start` (a live face). `seed` varies the edge order deterministically.
Location locate_point(const TriMesh& mesh, const Vec3& p, FaceHandle start, std::uint32_t seed = 0,
                      WalkLimit limit = WalkLimit::Boundary);

}  // namespace evomesh::core2d
