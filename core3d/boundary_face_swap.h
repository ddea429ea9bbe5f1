// The 2-2 swap of two flat boundary faces (paper section 2, ref [3]): the boundary counterpart of
// the 4-4 edge removal. A boundary edge a-b held by exactly two tetrahedra, (a b c x) and (a b d x)
// sharing the interior face (a b x), with its two boundary faces (a b c) and (b a d) in one plane
// (exact orient3d(a, b, c, d) == Zero) and of one tag: the planar quadrilateral a c b d takes its
// other diagonal c-d, and the two tetrahedra become (a d c x) and (d b c x).
//
//        boundary plane, seen from outside            the apex x lies inside the domain, off the
//                c                     c              plane; each old tetrahedron is a face of
//              /   \                 / | \            the quad joined to x, each new one too
//             /     \               /  |  \  .
//            a-------b    swap_22  a   |   b          (a b c x) (a b d x)
//             \     /     ------>   \  |  /           become (a d c x) (d b c x)
//              \   /                 \ | /
//                d                     d
//
// Conventions: the swap is named, like the edge operators (core3d/edge_swap.h), by a tetrahedron t
// and its local edge k (corners tet_edge_vertices[k] of common/element_quality.h); a = t's
// corner tet_edge_vertices[k][0], b the other end. The new tetrahedra are t1 = the tetrahedron
// holding c with b replaced by d, and t1 with a replaced by d; they keep t1's orientation exactly
// when both are Positive by the exact orient3d, i.e. when the quadrilateral is strictly convex (c and
// d strictly on either side of the line a b ... seen from x, and a, b on either side of c d). The
// boundary faces keep their slots and their tag: the face on (a b c) becomes (a d c), the face on
// (b a d) becomes (d b c), both still outward. Nothing moves, so the surface is the same plane and no
// field rule applies; the domain's surface shape per tag (TetMesh::surface) is unaffected.
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

#include <array>

namespace evomesh::core3d {

/// Whether edge k of t can be swapped 2-2 on the boundary (changes nothing, allocates nothing):
/// Topology when the edge is not a boundary edge held by exactly two tetrahedra, or when these lie
/// in different regions; Boundary when its two boundary faces have different tags, are not exactly
/// coplanar, or one lies on an interface and the other not; NotConvex when the quadrilateral is not
/// strictly convex (a new tetrahedron would be flat or inverted). None when it can. On an interface
/// the quadrilateral is swapped on both sides at once, so the other side must allow it too (two
/// tetrahedra on the twin faces, convex there as well; Topology otherwise).
Refusal can_swap_22(const TetMesh& mesh, int t, int edge);

/// The two tetrahedra the swap would create (vertex lists, positive when can_swap_22 == None) and
/// the quad's corners {a, b, c, d} (old diagonal a-b first). For ranking a swap before doing it.
/// Precondition: the edge is a boundary edge held by exactly two tetrahedra (asserted).
struct BoundarySwap22 {
  std::array<int, 4> corners{};                // a, b (the old diagonal), c, d (the new one)
  std::array<std::array<int, 4>, 2> old_tets{};  // (a b c x) and (a b d x) as stored
  std::array<std::array<int, 4>, 2> new_tets{};  // (a d c x) and (d b c x) in t1's orientation
  bool both_sides = false;                       // an interface quadrilateral: the other side too
  std::array<std::array<int, 4>, 2> other_old_tets{}, other_new_tets{};
};
BoundarySwap22 plan_swap_22(const TetMesh& mesh, int t, int edge);

/// Performs the swap (precondition: can_swap_22 == None, asserted) and returns the two new
/// tetrahedra, (a d c x) first. They take the old region; the outside neighbours, the two boundary
/// faces (relabelled in place) and the vertex seeds are relinked. On an interface the other side is
/// swapped too (its two new tetrahedra in `other` when given) and the four faces paired as twins.
std::array<int, 2> swap_22(TetMesh& mesh, int t, int edge, std::array<int, 2>* other = nullptr);

}  // namespace evomesh::core3d
