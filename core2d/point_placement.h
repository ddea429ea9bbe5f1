// Point placement for Delaunay refinement in the plane (paper section 3): where the new point goes
// when the enricher (core2d/enrichment.h) refines a triangle. The enricher decides which triangle to
// refine and which placement applies; the functions here only construct the point, in plain doubles
// (STYLE rule 10: where the point lies and what its cavity is are decided afterwards by exact
// predicates).
//
// Section 3 names the candidates: "Several possibilities have been considered for selecting the
// position of point placement (e.g., at element barycenters [4], along edges [5], at element
// circum-centers [6] or along Voronoi segments [7]). The Voronoi segment method [7, 8] works
// extremely well in 2D but does not extend readily to 3D. The circum-center point insertion (CPI)
// method generates provably good quality meshes in 2D [8]." evomesh offers both for triangles
// (PlacementMethod), CPI by default as in the paper's examples, with Üngör's off-centers for badly
// shaped triangles; tetrahedra use the circumcenter only (core3d/point_placement.h).
//
// Conventions: the triangle of face f is (a, b, c) = (from, to, to of the next) of
// halfedge_handle(f), counter-clockwise; points are Vec3 with z = 0. Every placement starts from the
// circumcenter o, computed in that vertex order.
//
// 1. Circumcenter (CPI). The center of the circle through a, b, c, relative to a, with
//    (bx, by) = b - a and (cx, cy) = c - a:
//        d = 2 (bx cy - by cx),   o = a + ((cy |b-a|^2 - by |c-a|^2) / d, (bx |c-a|^2 - cx |b-a|^2) / d)
//    (triangle_circumcenter_2d, common/element_quality.h). The triangle's circumcircle holds o
//    strictly, so the cavity of o always contains the triangle and the insertion destroys it; with
//    Ruppert's encroachment rule (the enricher's) this is the provably good refinement the paper cites.
//
// 2. Off-center (A. Üngör, "Off-centers: a new type of Steiner points for computing size-optimal
//    quality-guaranteed Delaunay triangulations", LATIN 2004). For a badly shaped triangle: its
//    circumradius R over its shortest edge l exceeds the shape bound
//        beta = 1 / (2 sin(min_angle))
//    (the ratio R / l of the isoceles triangle of apex angle min_angle). With e0-e1 the shortest edge
//    (the first of ab, bc, ca of length l) and m its midpoint, o lies on the perpendicular bisector
//    of e0-e1. The point of that bisector at distance
//        off = l (beta + sqrt(beta^2 - 1/4))
//    from m, on o's side, makes the triangle (e0, e1, x) meet the bound exactly (R / l = beta: the
//    circle of radius beta l through e0 and e1 has its center sqrt(beta^2 - 1/4) l from m, and x is its
//    far point). The off-center is that point when o is farther, else o itself:
//        x = m + (off / |o - m|) (o - m)   when |o - m| > off,   else x = o.
//    The new triangle on the shortest edge is then just good enough instead of better than needed,
//    and refinement inserts fewer points for the same angle bound.
//
// 3. Voronoi-segment point (S. Rebay, "Efficient unstructured mesh generation by means of Delaunay
//    triangulation and Bowyer-Watson algorithm", J. Comput. Phys. 106, 1993; the paper's [7, 8]).
//    Refinement advances as a front from the boundary: a front triangle is a too-large triangle with
//    an edge e0 -> e1 (a halfedge of the triangle, its front edge) whose other side is the boundary
//    or an accepted triangle. The perpendicular bisector of the front edge, from its midpoint m into
//    the triangle, carries the Voronoi segment joining the circumcenters of the two triangles at the
//    edge, and Rebay puts the new point x on it at the distance that gives the triangle (e0, e1, x)
//    the circumradius rho / sqrt(3) of the equilateral triangle of edge rho (rho the mean of e0's and
//    e1's). With half = |e1 - e0| / 2, inward the unit normal of the edge into the triangle, and
//    q = (o - m) . inward the signed distance of the circumcenter from the edge:
//        target = max(rho / sqrt(3), half),   and when q > 0:  target = min(target, (half^2 + q^2) / (2 q)),
//        x = m + (target + sqrt(target^2 - half^2)) inward,
//    and x = o when that x is not strictly inside the triangle's circumcircle.
//    x is the far point of the circle of radius target through e0 and e1. The lower clamp is the
//    smallest such circle (the square root stays real); the upper one is Rebay's circle through e0,
//    e1 and o, whose far point is o when q >= half. When q < half (the angle opposite the edge above
//    45 degrees), and always when q <= 0 (above 90), the far point can lie beyond the circumcircle,
//    where the insertion would leave the triangle in place (it was seen to stall refinement at 23
//    degrees): the circumcenter is taken there. So x always lies inside the circumcircle and the
//    insertion destroys the triangle. The points form nearly equilateral triangles behind the front.
#pragma once

#include "core2d/tri_mesh.h"

namespace evomesh::core2d {

enum class PlacementMethod { Circumcenter, VoronoiSegment };

/// The circumcenter o of face f (placement 1 of the header essay), in the vertex order of the essay.
/// Precondition: f has positive area.
Vec3 face_circumcenter(const TriMesh& mesh, FaceHandle f);

/// Üngör's off-center of the triangle (a, b, c) whose circumcenter is `center` (placement 2), for
/// the shape bound beta = `shape_bound` (> 1/2): on the bisector of the shortest edge at distance
/// off = l (beta + sqrt(beta^2 - 1/4)) from its midpoint, or `center` when that is closer.
Vec3 off_center(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double shape_bound);

/// Rebay's point on the Voronoi segment of the front edge e0 -> e1 (placement 3): the triangle on
/// the edge's left, the side of the triangle being refined, has circumcenter `center`; rho is the
/// length density at the edge (the mean of its ends). Precondition: e0 != e1.
Vec3 voronoi_segment_point(const Vec3& e0, const Vec3& e1, double rho, const Vec3& center);

/// Where the new point of face f goes: Rebay's point on `front` when that is a valid halfedge of f
/// (the Voronoi-segment method, f a front triangle), else the off-center for `shape_bound` when
/// `use_off_center` (off-centers are on and the triangle is badly shaped), else the circumcenter.
/// rho for the Voronoi-segment point is the mean of the front edge's ends.
Vec3 refinement_point(const TriMesh& mesh, FaceHandle f, HalfedgeHandle front, bool use_off_center, double shape_bound);

}  // namespace evomesh::core2d
