// Edge flip: the diagonal swap of paper section 2.
//
//            c                       c
//           / \                     /|\      .
//          /   \                   / | \     .
//         a--e--b      flip       a  |  b      e = a-b becomes c-d
//          \   /                   \ | /      .
//           \ /                     \|/       .
//            d                       d
//
// The halfedge a->b of the edge lies in triangle (a, b, c); its opposite b->a lies in (b, a, d), both
// counter-clockwise. The flip replaces them by (a, d, c) and (d, b, c). It is valid only when the
// quadrilateral a-d-b-c is strictly convex (orient2d(a, d, c) and orient2d(d, b, c) Positive): that
// check, like every decision here, uses the exact predicates.
//
// The Delaunay swap criterion: swap when d lies strictly inside the circumcircle of (a, b, c)
// (incircle Positive). For a convex quadrilateral this is exactly when the swap raises the minimum of
// its six angles (Lawson); cocircular points (incircle Zero) are never swapped, so swapping cannot
// cycle. Repeated swapping gives the constrained Delaunay triangulation of the points with the
// constrained edges (the boundary and the interfaces, tri_mesh.h) as constraints, from any
// triangulation (paper ref [1]).
#pragma once

#include "common/operation_log.h"
#include "core2d/tri_mesh.h"

namespace evomesh::core2d {

/// Whether e can be flipped at all: not a constrained edge (boundary or interface: never swapped), topologically flippable
/// (OpenMesh's is_flip_ok: the new diagonal c-d is not an edge already) and a strictly convex
/// quadrilateral. Returns Refusal::None when it can.
Refusal can_flip_edge(const TriMesh& mesh, EdgeHandle e);

/// Whether the Delaunay criterion asks for the flip: d strictly inside the circumcircle of (a, b, c).
/// False for constrained edges.
bool violates_delaunay(const TriMesh& mesh, EdgeHandle e);

/// Flips e (precondition: can_flip_edge(mesh, e) == None, asserted). The edge keeps its handle
/// and now joins c and d.
void flip_edge(TriMesh& mesh, EdgeHandle e);

}  // namespace evomesh::core2d
