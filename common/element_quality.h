// Per-element quality measures on raw coordinates (paper section 8), shared by core2d and core3d.
//
// Nothing here knows a mesh: every function takes the corner points of one triangle or tetrahedron
// and returns plain doubles, so the 2D core (OpenMesh TriMesh) and the 3D core (flat tet arrays) call the
// same code. These are constructions, not predicates (STYLE rule 10): no combinatorial decision may be
// taken on their sign; use the exact orientation predicates for that.
//
// Conventions
//  - Points are `Point3` = std::array<double,3>. A 2D point has z == 0.
//  - Triangle (a, b, c) = (x0, x1, x2) is positive when counter-clockwise in the xy-plane:
//        signed_area = 1/2 * ((b - a) x (c - a)).z
//  - Tetrahedron (a, b, c, d) = (x0, x1, x2, x3) is positive when d lies on the side of the plane abc
//    towards which (b - a) x (c - a) points (abc is counter-clockwise seen from d):
//        signed_volume = 1/6 * (b - a) . ((c - a) x (d - a)) = det(T_0) / 6
//    (This is the right-handed rule of section 8, under which det T_n > 0. Shewchuk's orient3d has the
//    opposite sign convention.)
//
// Edge matrices, eq (14)
//    tetrahedron:  T_n = (-1)^n (x_{n+1} - x_n, x_{n+2} - x_n, x_{n+3} - x_n),  indices mod 4
//    triangle:     T_n =        (x_{n+1} - x_n, x_{n+2} - x_n),                 indices mod 3
//  The columns are the edge vectors leaving the "corner vertex" n. The factor (-1)^n belongs to
//  tetrahedra only: a cyclic shift of four vertices is an odd permutation, which the sign undoes, while a
//  cyclic shift of three vertices is even and needs no sign. With these definitions every corner gives
//  det T_n = 2 * signed_area (triangle) or 6 * signed_volume (tetrahedron), and T_{n+1} = T_n F (eq 16)
//  with the column exchange matrix F of deformation.h.
//
// The shape measure (the paper's "unitarily invariant matrix norm" measure, refs [19, 20])
//  Let W_n be the edge matrix, with the same corner convention, of the reference equilateral triangle
//  (regular tetrahedron) of unit edge, positively oriented. S = T_n W_n^{-1} maps the reference element
//  onto the element; like the deformation matrix of eq (17)-(18) it does not depend on the corner n,
//  because T_{n+1} W_{n+1}^{-1} = T_n F F^{-1} W_n^{-1}. The shape is the mean ratio
//        shape = d * sign(det S) * |det S|^(2/d) / ||S||_F^2,        d = 2 or 3,
//  which is invariant under rotation, translation and uniform scaling, equals 1 exactly for the
//  equilateral (regular) element, lies in (0, 1] for a positive element, is 0 for a degenerate one and
//  is negative, in [-1, 0), for an inverted one (a mirrored equilateral triangle has shape -1): the sign is
//  kept so that `shape > 0` means "valid and measurable" and larger is better.
//  In closed form (the identities ||S||_F^2 = 2/3 sum l^2 and ||S||_F^2 = 1/2 sum l^2, over all edges):
//        triangle:    shape = 4 sqrt(3) A / (l01^2 + l02^2 + l12^2)
//        tetrahedron: shape = 12 (3 V)^(2/3) / (sum of the six l_ij^2)     (A, V signed)
//  The element functions use the closed forms (fast, valid for a triangle in space too); `mean_ratio`
//  applies the matrix definition to any S, and the tests check that both agree for every corner.
//
// Degenerate elements (zero area or volume, as computed in doubles)
//  - Angles are still computed (atan2 of a cross-product norm and a dot product, never acos), so a flat
//    triangle has angles 0 and 180 and a flat tetrahedron dihedral angles 0 and 180.
//  - circumradius = +infinity, inradius = 0, radius_ratio = mean_edge_over_inradius = radius_edge_ratio =
//    +infinity, shape = 0. No field is NaN, whatever the input (as long as the coordinates are finite).
//  - An angle that has no meaning because an edge at its vertex has zero length is handled as documented
//    per field below.
#pragma once

#include "common/point.h"

#include <array>

#include <Eigen/Core>

namespace evomesh {

// ---------------------------------------------------------------------------------------------------
// Edge matrices, eq (14)
// ---------------------------------------------------------------------------------------------------

/// Edge matrix T_n of the triangle v[0], v[1], v[2] with corner vertex `corner` in {0, 1, 2}
/// (eq 14 without the sign; x, y components only): T_n = (x_{n+1} - x_n, x_{n+2} - x_n), indices mod 3.
/// det T_n = 2 * signed area for every corner. Precondition: 0 <= corner <= 2.
Eigen::Matrix2d edge_matrix_2d(const Point3 (&v)[3], int corner);

/// Edge matrix T_n of the tetrahedron v[0..3] with corner vertex `corner` in {0, 1, 2, 3} (eq 14):
/// T_n = (-1)^n (x_{n+1} - x_n, x_{n+2} - x_n, x_{n+3} - x_n), indices mod 4.
/// det T_n = 6 * signed volume for every corner. Precondition: 0 <= corner <= 3.
Eigen::Matrix3d edge_matrix_3d(const Point3 (&v)[4], int corner);

/// W_n: the edge matrix (same convention as edge_matrix_2d) of the reference equilateral triangle
/// (0,0), (1,0), (1/2, sqrt(3)/2) of unit edge, counter-clockwise; det W_n = sqrt(3)/2.
Eigen::Matrix2d equilateral_edge_matrix_2d(int corner);

/// W_n: the edge matrix (same convention as edge_matrix_3d) of the reference regular tetrahedron
/// (0,0,0), (1,0,0), (1/2, sqrt(3)/2, 0), (1/2, sqrt(3)/6, sqrt(2/3)) of unit edge, positively oriented;
/// det W_n = 1/sqrt(2).
Eigen::Matrix3d regular_edge_matrix_3d(int corner);

/// The mean ratio shape of a map S from the reference element: 2 sign(det S) |det S| / ||S||_F^2.
/// 1 for a similarity (S = scaled rotation), in (0, 1) otherwise when det S > 0, 0 when singular
/// (also for S = 0), negative when det S < 0. Pass S = T_n * W_n^{-1}.
double mean_ratio(const Eigen::Matrix2d& S);

/// The mean ratio shape of a 3x3 map: 3 sign(det S) |det S|^(2/3) / ||S||_F^2 (same range as above).
double mean_ratio(const Eigen::Matrix3d& S);

/// Accepts an Eigen expression (`mean_ratio(T * W.inverse())`), which would otherwise convert to both
/// Matrix2d and Matrix3d and make the call ambiguous; evaluates it and calls the overload of its size.
template <typename Derived>
double mean_ratio(const Eigen::MatrixBase<Derived>& S) {
  return mean_ratio(typename Derived::PlainObject(S));
}

// ---------------------------------------------------------------------------------------------------
// Triangles
// ---------------------------------------------------------------------------------------------------

struct TriangleQuality {
  double signed_area = 0;      ///< 1/2 ((b-a) x (c-a)).z: > 0 counter-clockwise in the xy-plane
  double area = 0;             ///< 1/2 |(b-a) x (c-a)|: the true area (== |signed_area| when z == 0)
  double min_angle_deg = 0;    ///< smallest interior angle, degrees
  double max_angle_deg = 0;    ///< largest interior angle, degrees
  double circumradius = 0;     ///< R = l01 l12 l20 / (4 area); +inf when area == 0
  double inradius = 0;         ///< r = area / semi-perimeter; 0 when area == 0
  double radius_ratio = 0;     ///< R / r: 2 for equilateral, +inf when degenerate
  double mean_edge_over_inradius = 0;  ///< (mean edge length) / r: 2 sqrt(3) for equilateral [11, 18]
  double shortest_edge = 0;
  double longest_edge = 0;
  double radius_edge_ratio = 0;  ///< R / shortest edge: 1/sqrt(3) for equilateral, +inf when degenerate
  double shape = 0;  ///< mean ratio, 1 equilateral, (0,1] valid, 0 degenerate, < 0 when signed_area < 0
  /// Interior angle at a, b, c (index 0, 1, 2), degrees; min_angle_deg and max_angle_deg are their
  /// extremes. They sum to 180 up to rounding (except when all three points coincide: all 0).
  std::array<double, 3> angle_deg{};
};

/// All measures of triangle (a, b, c); see the header essay for conventions and degenerate cases.
/// Angles: computed by atan2 at each vertex. When an edge has zero length the two angles at its ends
/// are undefined; they are reported as 90 degrees each and the angle opposite as 0 (the limit of an
/// isosceles needle, keeping the sum at 180). When all three points coincide every angle is 0.
/// A triangle in space (a boundary face of a tetrahedral mesh) may be passed: all unsigned fields use
/// the true area; only `signed_area` and the sign of `shape` refer to the projection on the xy-plane
/// (shape is negative only when signed_area < 0).
TriangleQuality triangle_quality(const Point3& a, const Point3& b, const Point3& c);

/// Just the shape of triangle_quality (the closed form, no angles): cheap enough to call per element
/// per movement sub-step.
double triangle_shape(const Point3& a, const Point3& b, const Point3& c);

/// 1/2 ((b-a) x (c-a)).z: positive when (a, b, c) is counter-clockwise in the xy-plane.
double triangle_signed_area(const Point3& a, const Point3& b, const Point3& c);

/// Circumcenter of triangle (a, b, c), in the plane of the triangle (works in space too), computed
/// relative to a:  o = a + ((|u|^2 v - |v|^2 u) x (u x v)) / (2 |u x v|^2),  u = b - a, v = c - a.
/// A plain double construction, not exact. When u x v == 0 (collinear or coincident points) there is
/// no circumcenter and every coordinate is +infinity.
Point3 triangle_circumcenter(const Point3& a, const Point3& b, const Point3& c);

/// Circumcenter of triangle (a, b, c) in the xy-plane (z ignored; the result has z = 0), computed
/// relative to a with the planar arithmetic: with (bx, by) = b - a, (cx, cy) = c - a,
///     d = 2 (bx cy - by cx),   o = a + ((cy |b-a|^2 - by |c-a|^2) / d, (bx |c-a|^2 - cx |b-a|^2) / d).
/// The circumcenter of the 2D core (core2d/point_placement.h). triangle_circumcenter of the same
/// points with z = 0 is the same point but rounds differently (its cross products), so each core
/// keeps the arithmetic its meshes are made with. When d == 0 (collinear or coincident points)
/// there is no circumcenter and x and y are +infinity.
Point3 triangle_circumcenter_2d(const Point3& a, const Point3& b, const Point3& c);

// ---------------------------------------------------------------------------------------------------
// Tetrahedra
// ---------------------------------------------------------------------------------------------------

/// The order of the six edges in TetrahedronQuality::dihedral_deg, as vertex pairs of (a,b,c,d) =
/// (0,1,2,3): edge k joins tet_edge_vertices[k][0] and tet_edge_vertices[k][1].
///     k:  0      1      2      3      4      5
///        (0,1)  (0,2)  (0,3)  (1,2)  (1,3)  (2,3)
/// Edge k and edge 5 - k are opposite (disjoint).
constexpr int tet_edge_vertices[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

struct TetrahedronQuality {
  double signed_volume = 0;     ///< (b-a) . ((c-a) x (d-a)) / 6 = det(T_0) / 6
  double min_dihedral_deg = 0;  ///< smallest of dihedral_deg
  double max_dihedral_deg = 0;  ///< largest of dihedral_deg
  double circumradius = 0;      ///< |circumcenter - a|; +inf when volume == 0
  double inradius = 0;          ///< r = 3 |V| / (sum of the four face areas); 0 when volume == 0
  double radius_ratio = 0;      ///< R / r: 3 for regular, +inf when degenerate
  double mean_edge_over_inradius = 0;  ///< (mean edge length) / r: 2 sqrt(6) for regular
  double shortest_edge = 0;
  double longest_edge = 0;
  double radius_edge_ratio = 0;  ///< R / shortest edge: sqrt(6)/4 for regular, +inf when degenerate
  double shape = 0;  ///< mean ratio, 1 regular, (0,1] valid, 0 degenerate, < 0 when inverted
  /// Interior dihedral angle at each edge, degrees, in the order of tet_edge_vertices. The angle at
  /// edge (i,j) is the angle between the half-planes through (i,j) containing the other two vertices
  /// k and l, computed as atan2(|e| |6V|, (e x (x_k - x_i)) . (e x (x_l - x_i))) with e = x_j - x_i; it
  /// is 0 when one of the two faces at the edge has zero area (the angle is undefined there). The
  /// angles do not depend on orientation (an inverted tetrahedron has its mirror image's angles).
  std::array<double, 6> dihedral_deg{};
};

/// All measures of tetrahedron (a, b, c, d); see the header essay for conventions and degenerate cases.
TetrahedronQuality tetrahedron_quality(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// The smallest dihedral angle and R/r of a tetrahedron, equal to tetrahedron_quality's
/// min_dihedral_deg and radius_ratio, with one or two atan2 calls instead of six: the angles are
/// ordered by the sign of a cross product of their (cos, sin) pairs, and only the smallest (and any
/// within rounding of it) is evaluated. For the operators' inner loops (collapse validity).
struct TetrahedronWorst {
  double min_dihedral_deg = 0;
  double radius_ratio = 0;
};
TetrahedronWorst tetrahedron_worst(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Just the shape of tetrahedron_quality (the closed form): cheap, for per-sub-step use.
double tetrahedron_shape(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// (b-a) . ((c-a) x (d-a)) / 6: positive under the right-handed convention of the header essay.
double tetrahedron_signed_volume(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Circumcenter of tetrahedron (a, b, c, d), computed relative to a (u = b-a, v = c-a, w = d-a):
///     o = a + (|u|^2 (v x w) + |v|^2 (w x u) + |w|^2 (u x v)) / (2 u . (v x w)).
/// A plain double construction. When u . (v x w) == 0 (flat tetrahedron) every coordinate is +infinity.
Point3 tetrahedron_circumcenter(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

}  // namespace evomesh
