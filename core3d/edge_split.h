// Edge split (paper section 7, figure 12): an edge a-b is bisected by a new vertex m, and every
// tetrahedron around it is split in two. For a boundary edge the two boundary faces on it are split
// in two as well (each half inherits the face's tag); an interior edge has none.
//
//   the star of a-b (here 4 tetrahedra,            after the split: each (a b r_i r_{i+1}) becomes
//   r0 r3 on the boundary, faces (a b r0) and      (a m r_i r_{i+1}) and (m b r_i r_{i+1}); the
//   (a b r3) boundary faces)                       boundary face (a b r0) becomes (a m r0), (m b r0)
//
//          r1-----r2                                      r1-----r2
//         /  \   /  \                                    /  \ | /  \ .
//        /    \ /    \                                  /    \|/    \ .
//      r0------a-b----r3          a---m---b           r0------a-m-b---r3
//        (a-b seen end on)
//
// Conventions: the edge is named as in core3d/edge_swap.h by a tetrahedron t and its local edge k
// (corners tet_edge_vertices[k]); a = corner tet_edge_vertices[k][0] of t. New tetrahedron "a-half"
// is the old one with b replaced by m, "b-half" with a replaced by m, so each keeps the old
// orientation when m lies on the open segment a-b; for any other m (surface_split_point of
// core3d/boundary_enrichment.h puts m off the chord on a curved boundary: eqs 12-13 or an exact
// shape) can_split_edge decides with the exact orient3d that every half is Positive.
//
// Attributes of m (STYLE rule 9): with s the parameter of m's projection on the segment (clamped to
// [0, 1]; 1/2 at the chord midpoint), rho = (1 - s) rho(a) + s rho(b); Interpolate fields take the
// linear extension of tetrahedron t at m (exact for a linear field also where m lies off the chord,
// on a curved boundary), MoveWithVertex fields (1 - s) f(a) + s f(b), KeepSurvivor the nearer end's
// value, Recompute 0. Both halves take the region of the old tetrahedron.
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

#include <vector>

namespace evomesh::core3d {

/// The tetrahedra around edge k of t (t first), found across the faces that hold the edge and across
/// the interfaces on it (to the twin's tetrahedron); true when the edge is a boundary or interface
/// edge (the walk met a boundary face).
bool edge_star(const TetMesh& mesh, int t, int edge, std::vector<int>& star);

/// Whether edge k of t is an edge of a boundary face.
bool is_boundary_edge(const TetMesh& mesh, int t, int edge);

/// The local edge of t joining vertices u and v (-1 when t does not hold both).
int local_edge(const TetMesh& mesh, int t, int u, int v);

/// Whether edge k of t can be split at `point` (the chord midpoint when null): Inversion when some
/// half would not be Positive by the exact orient3d (only possible for a point off the open chord).
/// Changes nothing.
Refusal can_split_edge(const TetMesh& mesh, int t, int edge, const Point3* point = nullptr);

/// Splits edge k of t at `point` (the chord midpoint when null); precondition (asserted):
/// can_split_edge == None. Returns the new vertex; `new_tets`, when given, receives the 2n new
/// tetrahedra. Neighbours, boundary faces (the two split ones and the outside ones) and vertex seeds
/// are relinked.
int split_edge(TetMesh& mesh, int t, int edge, const Point3* point = nullptr, std::vector<int>* new_tets = nullptr);

}  // namespace evomesh::core3d
