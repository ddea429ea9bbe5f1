// The validity checker of the tetrahedral mesh, as in 2D (core2d/check.h).
//
// A TetMesh is valid when
//   1. it is conforming: every live tetrahedron has four distinct live (not deleted) vertices, every
//      boundary face three live vertices, and a tetrahedron's neighbour
//      across face i either is a tetrahedron that names it back across the same three vertices, or is
//      a boundary face that names it back (tet, local face) with the same three vertices;
//   2. every tetrahedron is positive, decided by the exact orient3d;
//   3. the boundary of each region is a closed, consistently oriented surface: every boundary face is
//      outward for its tetrahedron, and every directed boundary edge of a region has its reverse in
//      exactly one other face of that region (no non-manifold edge); an interface face has a twin
//      that names it back, with the same vertices in the opposite order and the same tag, bounding
//      a tetrahedron of another region, and two tetrahedra of different regions are never
//      neighbours (the interface between them is cut, core3d/tet_mesh.h);
//   4. no two live vertices have the same coordinates, every coordinate is finite;
//   5. every live vertex belongs to a tetrahedron (deleted vertices, slots an edge collapse leaves
//      until TetMesh::compact(), are skipped).
// `check_mesh` checks all; `check_local` items 1-2 on the tetrahedra an operation touched.
#pragma once

#include "common/check_report.h"
#include "core3d/tet_mesh.h"

#include <vector>

namespace evomesh::core3d {

using evomesh::CheckReport;

CheckReport check_mesh(const TetMesh& mesh);
CheckReport check_local(const TetMesh& mesh, const std::vector<int>& tets);

}  // namespace evomesh::core3d
