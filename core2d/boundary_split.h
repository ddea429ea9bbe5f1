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
//
// Concentric shells (J. Ruppert, "A Delaunay refinement algorithm for quality 2-dimensional mesh
// generation", J. Algorithms 18, 1995, section 4; J. R. Shewchuk, "Delaunay refinement algorithms
// for triangular mesh generation", Comput. Geom. 22, 2002, section 5): where two constrained edges
// meet at a small input angle, midpoint splits ping-pong, each split point on one side encroaching
// the other side's edge at a smaller scale, without end. An edge with one end at such an apex is
// instead split at the power of two of a unit length (1, in the coordinates' units) from the apex
// nearest half its length (between 0.35 and 0.71 of it): the edges of the apex are then cut on the
// same circles around it, and a split point on one side never lies in the diametral circle of the
// other side's edge of the same shell:
//
//            apex  --1/4---1/2------1-----   a side cut at 1/4, 1/2, 1 from the apex; a point at
//                \                          distance d on one side is outside the diametral circle
//                 `-1/4---1/2------1-----   of the other side's [0, d] for every angle > 0.
//
// Only straight edges take shells (a Segment curve, or a Polyline edge whose Hermite midpoint is
// its chord midpoint within 1e-9 of its length): on a circle or a bent reconstruction the split stays at the middle.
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
/// The same with a point of the caller's (a shell split point): `at` first, then the chord midpoint.
Refusal find_boundary_split(const TriMesh& mesh, CavityInserter& inserter, HalfedgeHandle h, Vec3* point, const Vec3* at);

/// The concentric-shell split of a straight edge of `length` from the apex: the power of two
/// unit * 2^k nearest (in ratio) to length / 2.
double shell_split_distance(double length, double unit = 1.0);

/// The point of the constrained edge of h at shell_split_distance from its apex end (`apex_is_from`:
/// the from vertex of h, else its to vertex): true and *point set when the edge is straight (see
/// above), false otherwise.
bool shell_split_point(const TriMesh& mesh, HalfedgeHandle h, bool apex_is_from, Vec3* point);

}  // namespace evomesh::core2d
