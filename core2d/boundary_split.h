// Boundary split: a constrained edge (on the boundary or on an interface, tri_mesh.h) is split at
// its midpoint on the true curve (paper section 7 in the plane; the refinement of boundary edges in
// section 3), through the constrained cavity of vertex_insert.h in its split mode, so the new
// point's triangles are Delaunay and the two new edges inherit the edge's tag and curve.
//
// Where the point goes: on the exact curve (segment: the chord midpoint; circle: its radial
// projection) when the curve is known; else the planar Hermite midpoint of eqs (12)-(13) with the
// vertex normals (at a corner, the edge's own normal: the curve has no tangent there). When that
// point cannot be reached from the edge's triangles (no valid cavity: a strongly curved
// reconstruction on a coarse mesh), the chord midpoint is used instead.
#pragma once

#include "core2d/tri_mesh.h"
#include "core2d/vertex_insert.h"

namespace evomesh::core2d {

/// The point on the curve at the middle of the constrained edge of `h` (a halfedge with a face whose
/// edge is on the boundary or an interface).
Vec3 boundary_split_point(const TriMesh& mesh, HalfedgeHandle h);

/// The legality check: finds the cavity for splitting the edge of `h` (changes nothing); on success
/// *point is where the new vertex goes (insert it with inserter.insert(*point)).
Refusal find_boundary_split(const TriMesh& mesh, CavityInserter& inserter, HalfedgeHandle h, Vec3* point);

}  // namespace evomesh::core2d
