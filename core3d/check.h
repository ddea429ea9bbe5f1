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
//   4. no two live vertices have the same coordinates, every coordinate is finite. Two vertices of
//      the outer boundary at the same coordinates are reported as a slit: a zero-width crack whose
//      two sides are meshed with duplicated nodes. evomesh does not support it (its boundary
//      touches itself); what does the same job is an interface, here between two regions that
//      share the crack's nodes (3D holds interfaces between regions only; README, "A user's mesh:
//      regions, interfaces, sizes");
//   5. every live vertex belongs to a tetrahedron (deleted vertices, slots an edge collapse leaves
//      until TetMesh::compact(), are skipped);
//   6. (on input: CheckOptions::input(), a mesh read from a file) every tetrahedron is usable by
//      the operators' floating-point arithmetic: six times its volume as they compute it, the
//      double triple product of its three edge vectors from a corner, is positive from each corner
//      (mesh_motion.cpp asserts it and divides by it), and its normalised volume 6V / l_max^3
//      (l_max its longest edge; 0.707 for a regular tetrahedron) is at least
//      kMinNormalizedVolume = 1e-10, for the reasons given in 2D (core2d/check.h, item 6): a
//      constructed point is rounded by eps |x|, which moves a tetrahedron of size l by eps |x| / l
//      relative to its size, and the floor keeps a margin of about 50 for |x| / l up to 1e4. A
//      boundary layer tetrahedron of aspect ratio 1e6 (edges 1, 1, 1e-6: 6V / l_max^3 about
//      3.5e-7) is 3500 times above it. It holds after every operator too (issue 27): each refuses
//      to make a tetrahedron below it (usable_tetrahedron: the cavity of an insertion shrinks, a
//      swap, collapse, split or smoothing move is refused), so the default check has the floor. It
//      used to be checked on input only: the insertion of enrichment left a sliver of 6V / l_max^3 =
//      2e-16 inside the moving-inclusion cycle of tests/core3d/element_fields_test.cpp, and the 2-2
//      swaps on the faces of a Kuhn box of side 1/3 (tests/core3d/sliver_test.cpp) made a
//      tetrahedron whose exact volume is positive only through the rounding of 1/3 and whose double
//      triple product is 0, which stayed to the end;
//   7. every vertex is manifold: (a) the tetrahedra holding it are connected through the faces
//      around it, an interface pair counting as a face (the star walks of the operators cross
//      interfaces the same way), so two tetrahedra touching at one vertex only, the 3D bow-tie, are
//      refused; (b) the faces of the outer boundary around it (interface faces are inside the
//      mesh) form one closed fan, so the boundary does not touch itself at a vertex (a cavity
//      touching the outer surface at a point, two parts meeting along an edge only). A region may
//      still be pinched at a vertex inside the mesh (two balls of one region touching at a point
//      inside another): the mesh is manifold there, as in 2D;
//   8. the outer boundary is a disjoint union of embedded closed surfaces: no two of its faces
//      cross, overlap or touch except along the vertex or edge they share (a boundary vertex on
//      another boundary face is touching and refused), decided exactly with orient3d, coplanar
//      contacts included (common/facet_intersection.h);
//   9. no part of the mesh lies on another: the number of tetrahedra covering a point is the winding
//      number there of the outer boundary (interface pairs and inner faces cancel), so with items
//      7-8 the mesh covers space at most once exactly when, beside every shell (connected surface)
//      of the outer boundary, the covering on the mesh side is 1. That is checked at the
//      lexicographically largest vertex v of each shell: the exact winding number of the other
//      shells at v (a perturbed ray, common/facet_winding.h), plus the shell's own share there, 1
//      when it bounds the mesh from outside (its normals point to the unbounded side) and 0 when it
//      bounds a cavity. The own share is decided from the fan of v alone, exactly: seen from v
//      along -d*, d* = (1, e, e^2) (e infinitesimal: the direction in which v is the largest vertex),
//      the fan's link vertices lie in the open half-space below v, so their central projection on a
//      plane across -d* is a simple polygon bounding the shell's inside, and its orientation is the
//      turn orient3d(v, previous, a, next) at its extreme vertex a (the largest in the projection,
//      compared exactly: gnomonic_compare in check.cpp), Negative for an outward shell.
// `check_mesh` checks all (item 6 with CheckOptions::input()); `check_local` items 1-2 on the
// tetrahedra an operation touched.
// Cost of items 7-9 (check_mesh, Release, CPU time of one core): on the 998250 tetrahedra of a
// 55^3 Kuhn box (36300 boundary faces), 93 ms before them and 172 ms with them: the union-find over
// the tetrahedra's corners of item 7a (about 30 ms, linear in the tetrahedra) and the pair search
// of item 8 (about 40 ms: a box's sides are flat, so most neighbouring faces are exactly
// coplanar and take the planar tests) are most of it; items 7b and 9 see only the outer boundary
// (a sort of its corners, a (y, z) bucketing). Item 6, on input, adds about 20 ms.
#pragma once

#include "common/check_report.h"
#include "core3d/tet_mesh.h"

#include <vector>

namespace evomesh::core3d {

using evomesh::CheckReport;

/// Item 6: the smallest normalised volume 6V / l_max^3 of a tetrahedron of an input mesh.
constexpr double kMinNormalizedVolume = 1e-10;

struct CheckOptions {
  /// Item 6: below 0 not checked; 0: the double-precision volume must be positive; above 0: and
  /// 6V / l_max^3 must reach this floor (by default the input's: every operator keeps it).
  double min_normalized_volume = kMinNormalizedVolume;
  /// The check of a mesh read from a file: the floor kMinNormalizedVolume.
  static CheckOptions input() { return CheckOptions{kMinNormalizedVolume}; }
};

CheckReport check_mesh(const TetMesh& mesh, const CheckOptions& options = {});
/// Item 6 for one tetrahedron (a, b, c, d), positive by orient3d: its double triple product positive
/// from every corner and 6V / l_max^3 at least kMinNormalizedVolume. Every operator refuses to make a
/// tetrahedron that fails it, so a mesh that passes the input check passes it after every operator.
bool usable_tetrahedron(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
/// Item 7a alone: the tetrahedra around every vertex connected through faces (a vertex where
/// tetrahedra touch only at that point is not manifold), appended to `report`. TetMesh::from_data
/// refuses such a mesh with it.
void check_vertex_manifold(const TetMesh& mesh, CheckReport& report);
CheckReport check_local(const TetMesh& mesh, const std::vector<int>& tets);

}  // namespace evomesh::core3d
