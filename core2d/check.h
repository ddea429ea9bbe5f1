// The validity checker that every test runs after every operator.
//
// A TriMesh is valid when
//   1. it is conforming and manifold: every live face has three distinct live vertices, the
//      half-edge links are consistent (next/prev/opposite/face/to-vertex), and every live vertex is
//      manifold and belongs to at least one triangle;
//   2. every triangle is positively oriented, decided by the exact orient2d (never by a tolerance);
//   3. the boundary edges are exactly the edges with one triangle; each carries a curve index into
//      curves(), and interior edges carry tag 0 and no curve;
//   4. no two live vertices have the same coordinates, all coordinates are finite, z == 0;
//   5. the Euler characteristic V - E + F equals 2C - L (C connected components, L boundary loops),
//      which holds for any triangulated planar domain with holes.
// `check_mesh` checks everything; `check_local` only what an operation touched (its faces and their
// vertices: items 1 to 3 there), so a property test can check after each of thousands of operations.
// Problems are returned, not thrown: each names the element or vertex (by stable id) and what is
// wrong, and the report is empty for a valid mesh.
#pragma once

#include "common/check_report.h"
#include "core2d/tri_mesh.h"

#include <string>
#include <vector>

namespace evomesh::core2d {

using evomesh::CheckReport;

/// Full check of the whole mesh (items 1-5 above).
CheckReport check_mesh(const TriMesh& mesh);

/// Local check of the faces an operation created or changed, their edges and their vertices
/// (items 1-3). Deleted faces in the list are skipped.
CheckReport check_local(const TriMesh& mesh, const std::vector<FaceHandle>& faces);

}  // namespace evomesh::core2d
