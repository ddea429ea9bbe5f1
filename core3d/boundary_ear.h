// Removal of a boundary ear: a tetrahedron two of whose faces are boundary faces of one tag, sharing
// the edge p-q, with tetrahedra behind its other two faces. Removing it makes those two faces the
// boundary: the surface's quadrilateral p x q y (x, y the other corners) takes its other diagonal
// x-y, no vertex moves, and the domain loses the ear's volume.
//
//      the surface before: the ear's          the surface after: the faces
//      faces (p q x) and (q p y)              behind it, (p x y) and (q y x)
//                x                                      x
//              /   \                                  / | \   .
//             p-----q           remove the ear       p  |  q
//              \   /            -------------->      \ | /  .
//                y                                      y
//      (the quadrilateral p x q y: its diagonal p-q becomes x-y; the same four vertices)
//
// On a flat surface this is the 2-2 swap of core3d/boundary_face_swap.h done by deleting a
// tetrahedron instead of replacing two. It is for the slivers of a surface whose vertices the dynamic cycle keeps
// (DynamicCycleOptions::keep_rigid_surfaces): a flat tetrahedron with all four corners on a kept
// sphere is an ear, and no collapse, split, smoothing or coplanar swap may remove it; its removal
// changes the surface by the sliver's own thickness. Element fields lose the ear's share (its
// volume leaves the domain).
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

namespace evomesh::core3d {

/// Whether tetrahedron t is a removable ear: exactly two of its faces are outer boundary faces (no
/// interface) of one tag, its other two faces have two different tetrahedra behind them, and its
/// edge x-y (joining the corners off the shared boundary edge) is not already a boundary edge
/// (Topology: the surface would stop being a manifold); Boundary otherwise.
Refusal can_remove_ear(const TetMesh& mesh, int t);

/// Removes ear t (precondition: can_remove_ear == None, asserted): the two boundary faces keep
/// their slots and tag and take the two faces behind t, outward for the tetrahedra there.
void remove_ear(TetMesh& mesh, int t);

}  // namespace evomesh::core3d
