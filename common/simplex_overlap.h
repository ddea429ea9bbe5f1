// The overlap of two simplices: the measure and the first moment of the intersection of two triangles
// (2D) or of two tetrahedra (3D), the kernel of a conservative field transfer.
//
// Why these two integrals
//  A conserved field (a mass, an amount of species) travels from the old elements T_i of a cavity to
//  the new elements T'_j by integrating over their intersections. With u_i the old cell value,
//    first order:   u'_j = sum_i u_i |T_i ∩ T'_j| / |T'_j|
//    second order:  the same with u_i replaced by its linear reconstruction u_i + g_i . (x - c_i),
//                   whose integral over T_i ∩ T'_j needs the first moment, integral of x over it.
//  The transfer conserves the total exactly when, for every old element, its overlaps with the new
//  elements that cover it sum to its own measure and moment (and likewise for every new element).
//  The kernels below are written for that sum, in the configurations remeshing produces all the
//  time: shared vertices, edges and faces, coplanar faces, an element inside another, identical ones.
//
// Conventions
//  - A triangle is three Point3 of the plane z = 0 (z is read as 0 whatever it holds, and the moment's
//    z is 0); a tetrahedron is four Point3. Either orientation is accepted; a simplex of zero signed
//    measure (exactly) overlaps nothing.
//  - Overlap.measure >= 0 is the area (volume) of the intersection; Overlap.moment is the integral
//    of x over it, so that its centroid is moment / measure when measure > 0. An empty or flat
//    intersection gives measure 0 and moment 0.
//
// Method (the same in both dimensions)
//  0. Preparation (prepare_simplex, once per simplex): the corners in positive order (counter-
//     clockwise, right-handed: two corners swapped when the given order is negative, never corner 0),
//     the same relative to corner 0 (the simplex's "local" frame), the unit outward face normals
//     computed in that frame, the axis-aligned box, the tolerance below and the simplex's own
//     integrals. Exactly zero signed measure (or a face normal of zero length) marks it degenerate.
//     prepared_overlap(a, b) then costs no square root and no division until the clipping.
//  1. Rejection: a degenerate simplex overlaps nothing; the boxes must overlap by more than the
//     tolerance along every axis (inline in the header; a quarter of a patch's pairs stop there).
//  2. Each vertex of either simplex is classified once against each face plane of the other, as
//     Inside, On (|signed distance| <= tolerance) or Outside. A vertex of one simplex equal to a
//     vertex of the other (==, coordinate by coordinate) is On every face plane through that vertex
//     whatever its computed distance: that is the exact truth, which the distance (a rounding error,
//     some eps L, but many tolerances for a needle face, whose computed normal is ill-conditioned)
//     only approximates; the test "vertices shared exactly" has a pair of tetrahedra on either side
//     of a shared needle face, which the tolerance alone found overlapping by a sliver. A plane with no
//     vertex of the other simplex strictly Inside separates them: overlap 0. When no vertex of a is
//     Outside any plane of b, a lies in b and its own integrals are returned (and symmetrically for b
//     in a): identical elements, and an element inside another with coplanar faces, never reach the
//     clipping.
//     The planes are examined in decreasing order of their shared vertices (those through the vertex
//     off the face first) and the first separating one ends the test. That is the full
//     classification's answer (one separating plane means 0 whatever the others say; when none
//     separates, all are examined), only cheaper: two tetrahedra sharing a face with their fourth
//     vertices on opposite sides cost one signed distance (the shared face's plane, whose other three
//     vertices are On by the rule above), two triangles sharing an edge likewise.
//  3. Clipping: a is clipped by the half-spaces of b, one plane at a time. A vertex of a kept by the
//     clipping is classified against the next plane by the table of step 2 (so the classification
//     and the clipping agree, shared vertices included); only the crossing points are measured anew.
//     2D: Sutherland-Hodgman on a polygon held in a fixed stack buffer (at most 6 vertices in exact
//     arithmetic, room for 12). Vertices On the line are kept and make no intersection point.
//     3D: the convex polyhedron is a vertex array and a list of faces, each a cycle of vertex
//     indices, outward oriented. Each face is clipped as a polygon; the point where an edge crosses
//     the plane is made once and shared by the edge's two faces; each clipped face records the
//     "cut" edge it gained on the plane, from the last point it keeps before its outside run to the
//     first one after it, and the cap face on the plane is those cut edges reversed, chained into
//     cycles. The chaining needs no sort by angle and no merging of near duplicates: the surface is
//     closed by construction (every edge piece appears twice, once in each direction), whatever the
//     classification decided for a point near the plane.
//         a face (counter-clockwise seen from outside)     the same face clipped: v0 v1 Q P
//            v2 (out)                                         with the cut edge Q -> P on the plane
//            / \                                               P<------Q
//     ------P---Q------ plane                                 /         \       the cap gets P -> Q
//          /     \                                           v0-------->v1
//        v0------>v1  (inside)
//  4. Integrals: 2D, a fan of triangles from the polygon's first vertex (area and area * centroid of
//     each); 3D, the divergence theorem as a sum of signed tetrahedra from the mean of the
//     polyhedron's vertices (inside it, so no term is negative) to a fan of each face (volume V_t and
//     V_t * centroid of each). A result below 0 (rounding of a flat intersection) is returned as 0.
//  Steps 2 to 4 run in a's local frame (b's corners are moved into it, a's are already there), the
//  moment being shifted back at the end: the crossing points are then rounded to the elements' size,
//  not to their distance from the origin (in absolute coordinates an element of size 1e-2 at 1e3 lost
//  1e-10 of relative accuracy). The subtraction of a nearby coordinate is exact, so shared vertices
//  stay shared. b's normals come from b's own frame (a direction does not depend on the frame's
//  origin, but its rounding does: before prepared simplices existed they were computed in a's frame,
//  and about 1 pair in 100 of a patch differed from today's result in the last bits, < 2e-15 of the
//  smaller measure). The box test runs on absolute coordinates.
//
// Use
//  simplex_overlap<Dim>(a, b) prepares both simplices for the one pair (after a rejection by boxes
//  that prepares nothing). A caller that meets each simplex in many pairs prepares it once:
//      std::vector<PreparedSimplex<3>> old_prepared;     // prepare_simplex<3>(x) of each old element
//      const PreparedSimplex<3> t = prepare_simplex<3>(x_new);
//      for (const auto& o : old_prepared) use(prepared_overlap(o, t));
//  and gets the same bits as simplex_overlap<3>(o.corners, x_new) for each pair.
//
// Tolerance and accuracy
//  A vertex within 1e-14 * L of a plane is On it, with L the largest extent of the two boxes; that is
//  some tens of rounding errors of a distance, so exactly coplanar faces are recognised (and shared
//  vertices, which step 2 recognises by equality first), while a vertex that is truly off a plane by
//  more than that is clipped. Choosing On instead of Outside changes the result by at most a slab of
//  that thickness (relative error about 1e-14 * L * area / volume). Since the surface is closed for every classification, the
//  overlaps of one element with a partition of the domain sum to its integrals to about 1e-15
//  relative for well-shaped elements of comparable sizes (measured: < 2e-15 on perturbed Kuhn grids,
//  near the origin or at 1e3; <= 2e-13 on random pairs of shape >= 0.1 whose vertices nearly
//  coincide, within 1e-17..1e-11 of each other). The error grows as eps * L^3 / |T| for slivers,
//  and with the ratio of the two elements' sizes. The moment is that of absolute coordinates: its
//  centroid moment / measure carries the rounding eps * |x| of the coordinates themselves.
//
// Cost: no heap allocation (fixed-size stack buffers, checked by EVOMESH_ASSERT), no state: reentrant
// and thread-safe (a PreparedSimplex is only read). A buffer overflow would be a bug (the bounds
// above have wide margins). Measured (Release, one core) on the insertion cavities of a perturbed
// grid, 30 old x 32 new tetrahedra a patch, 22% of the pairs overlapping: 130 ns a pair with
// prepared simplices (prepare_simplex 40 ns, once per simplex), 210 by simplex_overlap; 3 ns when
// the boxes are apart, 25 to 35 for touching neighbours (a shared face, edge or vertex), 430 for a
// pair that is clipped.
#pragma once

#include "common/point.h"

#include <array>

namespace evomesh {

/// The integrals of 1 and of x over a convex region: its measure and its first moment
/// (centroid = moment / measure when measure > 0).
struct Overlap {
  double measure = 0.0;
  Point3 moment{0.0, 0.0, 0.0};
};

/// A simplex (triangle for Dim 2, tetrahedron for Dim 3) with what every overlap query needs computed
/// once, for a caller that meets it in many pairs (the old and new elements of a patch). Made by
/// prepare_simplex; its members are read-only results (fixed-size, no heap: copy it freely).
template <int Dim>
struct PreparedSimplex {
  static_assert(Dim == 2 || Dim == 3, "a PreparedSimplex is a triangle or a tetrahedron");
  static constexpr int kCorners = Dim + 1;
  /// The corners as given (in 2D their z is kept here and ignored everywhere else).
  std::array<Point3, Dim + 1> corners{};
  /// The corners in positive order (2D counter-clockwise, corners 1 and 2 swapped when the given
  /// order is clockwise; 3D right-handed, corners 2 and 3 swapped when left-handed), z = 0 in 2D.
  /// vertex[0] is corners[0] (with z = 0 in 2D).
  std::array<Point3, Dim + 1> vertex{};
  /// vertex[i] - vertex[0]: the simplex's local frame, where it is clipped.
  std::array<Point3, Dim + 1> local{};
  /// The unit outward normal of face k, computed in the local frame. 3D: the face opposite vertex
  /// k, through vertex 1 for k = 0 and vertex 0 otherwise; 2D: the edge from vertex k to k + 1 mod 3,
  /// through vertex k.
  std::array<Point3, Dim + 1> normal{};
  /// The bounding box of vertex (z from 0 to 0 in 2D).
  Point3 low{0.0, 0.0, 0.0}, high{0.0, 0.0, 0.0};
  /// 1e-14 times the box's largest extent: the pair's On tolerance is the larger of the two.
  double tolerance = 0.0;
  /// triangle_integrals / tetrahedron_integrals of the corners.
  Overlap integrals;
  /// Zero signed measure (exactly), or a face normal of zero length: overlaps nothing.
  bool degenerate = true;
};

/// Prepares x (Dim not deduced: prepare_simplex<3>(x)). Either orientation accepted.
template <int Dim>
PreparedSimplex<Dim> prepare_simplex(const std::array<Point3, Dim + 1>& x);

namespace detail {
/// prepared_overlap past the rejection by boxes: the classification and the clipping.
template <int Dim>
Overlap prepared_overlap_unboxed(const PreparedSimplex<Dim>& a, const PreparedSimplex<Dim>& b, double tolerance);

/// True when the boxes overlap by more than `tolerance` along every axis: a thinner overlap is a slab
/// the On classification would neglect anyway.
template <int Dim>
inline bool prepared_boxes_overlap(const Point3& a_low, const Point3& a_high, const Point3& b_low,
                                   const Point3& b_high, double tolerance) {
  for (int d = 0; d < Dim; ++d)
    if (a_high[d] <= b_low[d] + tolerance || b_high[d] <= a_low[d] + tolerance) return false;
  return true;
}
}  // namespace detail

/// The overlap of two prepared simplices: the same result, to the bit, as
/// simplex_overlap<Dim>(a.corners, b.corners) (which is this on freshly prepared arguments).
/// Disjoint boxes and degenerate simplices are rejected inline.
template <int Dim>
inline Overlap prepared_overlap(const PreparedSimplex<Dim>& a, const PreparedSimplex<Dim>& b) {
  if (a.degenerate || b.degenerate) return {};
  const double tolerance = a.tolerance < b.tolerance ? b.tolerance : a.tolerance;
  if (!detail::prepared_boxes_overlap<Dim>(a.low, a.high, b.low, b.high, tolerance)) return {};
  return detail::prepared_overlap_unboxed<Dim>(a, b, tolerance);
}

// Defined for Dim 2 and 3 in simplex_overlap.cpp.
extern template PreparedSimplex<2> prepare_simplex<2>(const std::array<Point3, 3>& x);
extern template PreparedSimplex<3> prepare_simplex<3>(const std::array<Point3, 4>& x);
namespace detail {
extern template Overlap prepared_overlap_unboxed<2>(const PreparedSimplex<2>&, const PreparedSimplex<2>&, double);
extern template Overlap prepared_overlap_unboxed<3>(const PreparedSimplex<3>&, const PreparedSimplex<3>&, double);
}  // namespace detail

/// The intersection of two triangles of the plane z = 0 (z ignored; either orientation accepted).
/// prepared_overlap of the two prepared, with the boxes rejected before anything is prepared.
Overlap triangle_overlap(const std::array<Point3, 3>& a, const std::array<Point3, 3>& b);

/// The intersection of two tetrahedra (either orientation accepted). prepared_overlap of the two
/// prepared, with the boxes rejected before anything is prepared.
Overlap tetrahedron_overlap(const std::array<Point3, 4>& a, const std::array<Point3, 4>& b);

/// Dimension-generic entry for templated callers: Dim 2 -> triangle_overlap, Dim 3 ->
/// tetrahedron_overlap. Dim is not deduced from the arguments: call simplex_overlap<Dim>(a, b).
template <int Dim>
Overlap simplex_overlap(const std::array<Point3, Dim + 1>& a, const std::array<Point3, Dim + 1>& b);

template <>
inline Overlap simplex_overlap<2>(const std::array<Point3, 3>& a, const std::array<Point3, 3>& b) {
  return triangle_overlap(a, b);
}

template <>
inline Overlap simplex_overlap<3>(const std::array<Point3, 4>& a, const std::array<Point3, 4>& b) {
  return tetrahedron_overlap(a, b);
}

/// The area and first moment of a whole triangle (z ignored, moment z = 0; either orientation).
Overlap triangle_integrals(const std::array<Point3, 3>& a);

/// The volume and first moment of a whole tetrahedron (either orientation).
Overlap tetrahedron_integrals(const std::array<Point3, 4>& a);

}  // namespace evomesh
