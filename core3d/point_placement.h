// Point placement in a tetrahedron (paper section 3): where the new point goes when the enricher
// (core3d/enrichment.h) refines a tetrahedron or the sliver remover (core3d/sliver_removal.h)
// inserts a point near a sliver. The 3D counterpart of core2d/point_placement.h, with fewer
// choices: "The Voronoi segment method [7, 8] works extremely well in 2D but does not extend
// readily to 3D. [...] In 3D the CPI method can generate meshes with good element quality provided
// care is taken to remove all slivers [3]." The drivers decide which placement applies; these are
// constructions in plain doubles (STYLE rule 10: where the point lies and what its cavity is are
// decided afterwards by exact predicates).
//
// Conventions: the tetrahedron is x0, x1, x2, x3 (TetMesh::tet_points order).
//
// 1. Circumcenter (CPI): the center of the sphere through the four corners, relative to x0 with
//    u = x1 - x0, v = x2 - x0, w = x3 - x0:
//        o = x0 + (|u|^2 (v x w) + |v|^2 (w x u) + |w|^2 (u x v)) / (2 u . (v x w))
//    (tetrahedron_circumcenter, common/element_quality.h). The tetrahedron's circumsphere holds o,
//    so its cavity contains the tetrahedron and the insertion destroys it. A flat tetrahedron has
//    a far (or infinite) circumcenter: the enricher takes one beyond 1e4 edge lengths as outside,
//    the sliver remover uses it only inside the star of the sliver's worst edge.
// 2. Centroid, the fallback when the circumcenter cannot be used (outside the domain, encroaching
//    on a boundary face, outside the sliver's star):
//        g = (x0 + x1 + x2 + x3) / 4,
//    a quarter of the height from each face, so always inside the tetrahedron and never near its
//    boundary faces. The enricher takes it only for a tetrahedron large by its edges (a flat one,
//    large only by its circumradius, would get flatter ones: it is left to sliver removal).
//
// Every constructed point goes through snap_tiny before an exact predicate sees it: a coordinate
// that should be 0 (a circumcenter on a coordinate plane) comes out as 1e-120 or so, below the
// predicates' supported range (common/predicates.h, kMinCoordinate = 1e-40).
#pragma once

#include "common/point.h"

#include <array>

namespace evomesh::core3d {

/// The centroid g of the tetrahedron x (placement 2), per coordinate (x0 + x1 + x2 + x3) / 4.
Point3 tetrahedron_centroid(const std::array<Point3, 4>& x);

/// p with every coordinate of magnitude below kMinCoordinate (1e-40) set to 0 (see the header essay).
/// It was 1e-30, which flattened a mesh at the scale of 1e-30 (found by fuzz_structure: the boundary
/// points of a move cycle lost coordinates the size of the mesh).
Point3 snap_tiny(Point3 p);

}  // namespace evomesh::core3d
