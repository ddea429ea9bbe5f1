// The validity checker that every test runs after every operator.
//
// A TriMesh is valid when
//   1. it is conforming and manifold: every live face has three distinct live vertices, the
//      half-edge links are consistent (next/prev/opposite/face/to-vertex), and every live vertex is
//      manifold and belongs to at least one triangle;
//   2. every triangle is positively oriented, decided by the exact orient2d (never by a tolerance);
//   3. the boundary edges are exactly the edges with one triangle; each carries a curve index into
//      curves(), and interior edges carry tag 0 and no curve;
//   4. no two live vertices have the same coordinates, all coordinates are finite, z == 0. Two
//      boundary vertices at the same coordinates are reported as a slit: a zero-width crack whose
//      two sides are meshed with duplicated nodes, common in fracture meshes. evomesh does not
//      support it (its boundary touches itself, so items 7-8 and every operator that walks or
//      projects on the boundary would see two curves through one point); the message points to
//      what does the same job, an interface: the crack path as an internal line with a physical
//      tag, whose nodes both sides share (README, "A user's mesh: regions, interfaces, sizes");
//   5. the Euler characteristic V - E + F equals 2C - L (C connected components, L boundary loops),
//      which holds for any triangulated planar domain with holes;
//   6. every triangle is usable by the operators' floating-point arithmetic: its doubled area as
//      they compute it, the double cross product (q - p) x (r - p) of two edge vectors, is positive
//      from each of its corners p (length_density.cpp and mesh_motion.cpp assert it, and divide by
//      it), and its normalised area 2A / l_max^2 (l_max its longest edge; 0.866 for an equilateral
//      triangle) is at least kMinNormalizedArea = 1e-10. Why that floor: an operator's constructed
//      point (a midpoint, a moved vertex) is rounded by about eps |x| (eps = 2.2e-16, |x| the
//      coordinates' size), which changes a triangle of size l by eps |x| / l relative to its size,
//      so a triangle whose normalised area is near eps |x| / l can be inverted by rounding alone;
//      the floor keeps a margin of about 50 for |x| / l up to 1e4 (a domain 1e4 times the
//      element). A boundary layer of aspect ratio 1e6 (normalised area 1e-6, 2e-6 for a right
//      triangle) is 1e4 times above it; only elements flatter than an aspect ratio of about 1e10
//      are refused. The 2D operators leave no such triangle after any of the tests' operations, so
//      check_mesh holds item 6 by default (CheckOptions relaxes it; 3D holds it on input only, see
//      core3d/check.h, item 6), and check_local holds its double-precision part;
//   7. the boundary loops are disjoint simple polygons: no two boundary edges cross, overlap or
//      touch, except two consecutive edges of a loop at their shared vertex (a boundary vertex on
//      another boundary edge is touching and refused), decided exactly (common/facet_intersection.h);
//   8. no part of the mesh lies on another: the number of triangles covering a point is the
//      winding number there of the boundary loops (oriented with the mesh on their left), so with
//      item 7 the mesh covers the plane at most once exactly when, beside every loop, the covering
//      on the mesh side is 1. That is checked at the lexicographically largest vertex v of each
//      loop: the exact winding number of the other loops at v (common/facet_winding.h), plus the
//      loop's own share, 1 for a counter-clockwise loop (a component's outer boundary) and 0 for a
//      clockwise one (a hole), its orientation being orient2d of v and its two neighbours, exact
//      at that vertex. Items 2 and 7 alone do not suffice: two components overlapping, a strip wound
//      over itself (each triangle positive, the region covered twice: its boundary crosses itself,
//      item 7), a disk component inside a square one (no edge meets another: item 8).
// `check_mesh` checks everything; `check_local` only what an operation touched (its faces and their
// vertices: items 1 to 3, and the double-precision area of item 6, not the floor: cheap, and an
// operator may leave a flat triangle for a later pass, never one its own arithmetic cannot use),
// so a property test can check after each of thousands of operations.
// Cost of items 6-8 (check_mesh, Release, CPU time of one core): on the 1e6 triangles of a
// 707 x 707 rectangle_mesh (2828 boundary edges), 251 ms before them and 266 ms with them (+6%):
// items 7-8 see only the boundary (a bisection tree and a row bucketing over its edges, O(n log n)
// in the number of boundary edges); item 6 is three products a triangle.
// Problems are returned, not thrown: each names the element or vertex (by stable id) and what is
// wrong, and the report is empty for a valid mesh.
#pragma once

#include "common/check_report.h"
#include "core2d/tri_mesh.h"

#include <string>
#include <vector>

namespace evomesh::core2d {

using evomesh::CheckReport;

/// Item 6: the smallest normalised area 2A / l_max^2 of a triangle of an input mesh.
constexpr double kMinNormalizedArea = 1e-10;

struct CheckOptions {
  /// Item 6: below 0 not checked; 0: the double-precision area must be positive; above 0: and
  /// 2A / l_max^2 must reach this floor.
  double min_normalized_area = kMinNormalizedArea;
  /// The check of a mesh read from a file (the default, in 2D; the same name as core3d's, whose
  /// default differs).
  static CheckOptions input() { return CheckOptions{kMinNormalizedArea}; }
};

/// Full check of the whole mesh (items 1-8 above).
CheckReport check_mesh(const TriMesh& mesh, const CheckOptions& options = {});

/// Local check of the faces an operation created or changed, their edges and their vertices
/// (items 1-3 and the double-precision area of item 6). Deleted faces in the list are skipped.
CheckReport check_local(const TriMesh& mesh, const std::vector<FaceHandle>& faces);

}  // namespace evomesh::core2d
