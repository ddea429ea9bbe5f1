// The 2-3 face swap (paper section 2, ref [3]): two tetrahedra sharing an interior face become three
// around the new edge joining their opposite vertices.
//
//              d                              d
//             /|\                            /|\  .
//            / | \                          / | \  .
//           a--+--c      swap_23           a  |  c      t = (face abc, d), n = (face abc, e)
//            \ | /       ------->           \ | /       become (a b d e) (b c d e) (c a d e),
//             \|/                            \|/        each oriented positively
//              e                              e
//          (face abc shared,              (edge d-e shared by three)
//           b behind the plane)
//
// Conventions: the swap is named by a tetrahedron t and its local face i (the face opposite corner
// i); its neighbour across the face is n, d = t's corner i and e = n's corner opposite the face. New
// tetrahedron k is t with the face's k-th corner replaced by e, so it keeps t's orientation; the
// swap is valid exactly when all three are Positive by the exact orient3d, i.e. when the segment d-e
// crosses the interior of the shared face (the union of t and n is then convex at that face and the
// three tile it). The reverse is the 3-2 edge swap (core3d/edge_swap.h).
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

#include <array>

namespace evomesh::core3d {

/// Whether face `face` of tetrahedron t can be swapped 2-3 (changes nothing): Boundary when the face
/// is a boundary face, NotConvex when the segment between the opposite vertices does not cross the
/// face's interior (some new tetrahedron would be flat or inverted). None when it can.
Refusal can_swap_23(const TetMesh& mesh, int t, int face);

/// Performs the swap (precondition: can_swap_23 == None, asserted) and returns the three new
/// tetrahedra, in the order of the face's corners kFaceVertices[face] (new k lacks corner k). They take
/// t's region; neighbours and boundary faces are relinked, vertex seeds updated.
std::array<int, 3> swap_23(TetMesh& mesh, int t, int face);

}  // namespace evomesh::core3d
