// The true geometry of the boundary surfaces of a tetrahedral domain (the 3D counterpart of
// core2d/boundary_curve.h).
//
// Every boundary face of a TetMesh carries a tag; a tag may carry an exact shape, set by the built-in
// domains (core3d/solid_domain.h) or by the caller (TetMesh::set_surface):
//
//   Plane     the plane through `point` with unit normal `axis`: new points are projected onto it,
//             so a flat face stays exactly flat through any number of splits.
//   Sphere    centre `point`, radius `radius`: new points are projected radially.
//   Cylinder  the infinite cylinder of axis through `point` along unit `axis`, radius `radius`: new
//             points are projected radially from the axis.
//   Faceted   the tag's faces as they are are the surface (a user's triangulated surface meshed by
//             core3d/surface_tetrahedralization.h, kept polyhedral): a new point is the chord
//             midpoint of the split edge, which lies on the faces holding that edge, and no operator
//             moves a vertex off them (a vertex moves only inside an exactly coplanar fan, an edge
//             between faces that are not coplanar is a crease). It has no geometry to project on: the
//             projection and the distance below are those of None.
//   None      no exact shape is known (a mesh read from a file): a new point at an edge's midpoint is
//             placed by Hermite interpolation from the vertex normals (paper eqs 12-13, section 7,
//             core3d/boundary_enrichment.h).
//
// A rigid motion of a tagged boundary (core3d/boundary_motion.h) moves its shape with it (a Faceted
// tag has nothing to move: its faces move with their vertices).
#pragma once

#include "core3d/tet_mesh.h"

namespace evomesh::core3d {

/// The closest point of an exact surface to p (None, Faceted: p itself). A point on a Sphere's centre or a
/// Cylinder's axis has no unique projection: p itself is returned.
Point3 project_to_surface(const SurfaceShape& shape, const Point3& p);

/// Signed distance of p from the surface (positive on the side the normal / the outside of the
/// sphere or cylinder points to); 0 for None and Faceted.
double surface_distance(const SurfaceShape& shape, const Point3& p);

/// The shape moved by the rigid motion x -> R x + t (R a rotation, row-major).
SurfaceShape moved_surface(const SurfaceShape& shape, const std::array<double, 9>& rotation, const Point3& translation);

}  // namespace evomesh::core3d
