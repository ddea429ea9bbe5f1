// Exact winding numbers of closed oriented boundaries (polygons of the plane, triangulated
// surfaces of space) at points that lie on none of their facets. The validity checkers use them to
// find a part of a mesh lying inside another (a disk component inside a square component: no two
// boundary facets meet, yet the disk is covered twice).
//
// Why a winding number decides it
//  For positively oriented elements, the number of elements covering a point p (off every facet) is
//  the winding number at p of the mesh's boundary, oriented with the elements on its left (2D) or
//  its normals pointing out (3D): each element's own boundary winds once around its inside and
//  never around its outside, and the inner facets cancel in the sum (each is seen from both sides;
//  so do the two sides of a 3D interface). The checkers need it at one point per boundary loop or
//  shell; they add the loop's own share there themselves.
//
// How it is computed: a ray from q, counted with signs
//  2D: the ray from q towards +x; a segment a -> b counts +1 when it crosses the ray going up
//    (a.y <= q.y < b.y) with q on its left, -1 going down (b.y <= q.y < a.y) with q on its right,
//    each side decided by the exact orient2d. The half-open rule is the crossing count of the ray
//    from (q.x, q.y + e) for an infinitesimal e: a ray through a vertex or along a horizontal
//    segment is counted as a slightly higher one would be, consistently for the two segments at the
//    vertex, so the count is exact, not a heuristic.
//  3D: the ray from q towards +x, with q moved in the (y, z) plane by (e, e^2) (simulation of
//    simplicity): a triangle counts sign(n.x) (n its right-hand normal) when the moved point's
//    projection along x lies inside the triangle's projection and the triangle's plane lies ahead
//    of q (orient3d). The inside test is three orient2d in (y, z); when one is zero (the ray meets
//    an edge or a vertex), its sign is that of the first non-zero coefficient of e, then e^2, in the
//    exact expansion orient2d(a, b, q + (e, e^2)) = orient2d(a, b, q) + e (a.z - b.z) + e^2 (b.y - a.y),
//    each a difference of two input coordinates, compared exactly. The moved ray meets no edge and
//    no vertex, and a triangle parallel to x (zero projected area) never, so every crossing is
//    counted once. Nothing is constructed.
//  When q lies on a facet the winding number is not defined there: the query reports the facet
//  instead (the checkers refuse such touching first, so this is a safety net).
//
// Cost: the facets are bucketed once (2D: rows of y; 3D: cells of (y, z); the bucket of a value is
// a monotone function of it, so a facet registered in the buckets from that of its minimum to that
// of its maximum is in the bucket of every point its box covers); a query scans one bucket.
#pragma once

#include "common/point.h"

#include <array>
#include <vector>

namespace evomesh {

/// The signed crossing of the 2D ray described above with segment a -> b (z ignored): +1, -1 or
/// 0; `on` is set when q lies on the closed segment (within its half-open y range).
int ray_crossing_2(const Point3& a, const Point3& b, const Point3& q, bool& on);

/// The signed crossing of the perturbed 3D ray described above with triangle (a, b, c) (its
/// normal the right-hand one): +1, -1 or 0; `on` is set when q lies on the closed triangle.
int ray_crossing_3(const Point3& a, const Point3& b, const Point3& c, const Point3& q, bool& on);

/// One query: the winding number at points[point] of the facets whose label is not `label`.
struct WindingQuery {
  int point = -1;
  int label = -1;
};

/// The answer: the winding number, and a facet the point lies on (-1 when none, the winding then
/// defined and exact).
struct Winding {
  int value = 0;
  int on_facet = -1;
};

/// Winding numbers of oriented segments (indices into points, z ignored; labels[i] the loop of
/// segment i), one per query.
std::vector<Winding> winding_numbers_2(const std::vector<Point3>& points, const std::vector<std::array<int, 2>>& segments,
                                       const std::vector<int>& labels, const std::vector<WindingQuery>& queries);

/// The same for oriented triangles (labels[i] the shell of triangle i).
std::vector<Winding> winding_numbers_3(const std::vector<Point3>& points, const std::vector<std::array<int, 3>>& triangles,
                                       const std::vector<int>& labels, const std::vector<WindingQuery>& queries);

}  // namespace evomesh
