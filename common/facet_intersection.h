// Exact contact tests between boundary facets: segments of the plane (2D) and triangles of space
// (3D), and the search for every pair of facets of a boundary that meet where its topology says they
// should not. The validity checkers (core2d/check.h, core3d/check.h) use them to refuse a mesh
// whose elements are each fine but which covers some region twice.
//
// What "meeting improperly" means
//  Facets are given by vertex indices into a point array. Two distinct facets share 0, 1 or 2 of
//  their vertex indices (a segment 0 or 1); their closed sets may always meet in the closed simplex
//  of the shared vertices (the shared vertex, the shared edge). They meet improperly when their
//  intersection is anything more: a crossing, a vertex of one on the other (touching: two distinct
//  vertices at the same coordinates count too), a collinear or coplanar overlap, two faces folded
//  onto each other about their shared edge, two distinct facets on the same vertex set.
//
// How it is decided (every decision by the exact orient2d / orient3d of common/predicates.h, on
// the input coordinates only: nothing is constructed, so nothing is rounded)
//  2D segments ab, cd: no shared vertex: the classic four orientations (each segment's line
//    separates the other's endpoints, or not), the collinear case by comparing coordinates along the
//    line. Shared vertex v (ab = v b, cd = v d): improper exactly when b, v, d are collinear with b
//    and d on the same side of v.
//  3D triangles: first the plane tests: when the three vertices of one triangle lie strictly on one
//    side of the other's plane (a shared vertex counted as on it), their intersection is at most
//    the shared simplex. Otherwise:
//    - no shared vertex, not coplanar: two closed triangles in different planes meet exactly when an
//      edge of one meets the other (their intersection is a segment of the planes' common line whose
//      ends lie on the triangles' edges); an edge meets a closed triangle when its ends are not
//      strictly on one side of the plane and the three orientations of the edge's line against the
//      triangle's edges agree (zeros allowed: an edge through a vertex or an edge), or, for an edge
//      in the plane, by the planar test below;
//    - coplanar: the triangles are projected on the coordinate plane where their projected area is
//      not zero (dropping a coordinate keeps the orientation of coplanar points up to one sign) and
//      tested there: an edge pair meeting, or a vertex of one inside the other;
//    - one shared vertex v: improper when the edge opposite v of one meets the other triangle, or
//      when an edge from v of one lies in the other's plane inside its angle at v (in the coplanar
//      case the angles at v overlapping is the whole test);
//    - one shared edge uv: improper only when the two triangles are coplanar with their third
//      vertices on the same side of uv (folded onto each other).
//
// The search (improper_segment_pairs, improper_triangle_pairs)
//  A bisection tree over the facets' bounding box: a node holds every facet that meets its closed
//  box (the facet's bounding box overlaps it and the facet's line or plane does not leave the box's
//  corners strictly on one side, decided by orient2d / orient3d), and splits at the midpoint of its
//  longest side until it holds at most 24 facets, or the split separates nothing, or it kept all
//  of its facets through as many splits as there are dimensions (facets crowding at a vertex of
//  high valence: splitting further would only repeat them), or 48 levels.
//  Two facets that meet do so at a point of some leaf's closed box, so both are in that leaf: the
//  search misses nothing. The leaves' pairs whose bounding boxes overlap get the exact test. Cost:
//  about n log n box tests and a few pair tests per facet on a mesh boundary, whose facets are
//  small next to the domain and evenly spread; a cluster of fine facets (a refined small hole in a
//  large domain) is split as deep as it needs, which a uniform grid would not do.
#pragma once

#include "common/point.h"

#include <array>
#include <cstddef>
#include <vector>

namespace evomesh {

enum class FacetContact {
  None,         // the intersection is the shared simplex (or empty)
  Crossing,     // the interiors cross
  Touching,     // a vertex of one lies on the other, or an edge of one lies in the other along a segment
  Overlapping,  // collinear / coplanar with a common part of positive length / area, or the same facet
};

/// How segments s and t (vertex indices into points; z ignored) meet beyond their shared vertices.
FacetContact segment_contact(const std::vector<Point3>& points, const std::array<int, 2>& s, const std::array<int, 2>& t);

/// How triangles s and t (vertex indices into points, non-degenerate) meet beyond their shared
/// vertices.
FacetContact triangle_contact(const std::vector<Point3>& points, const std::array<int, 3>& s, const std::array<int, 3>& t);

/// A pair of facets (indices into the facet list, first < second) and how they meet.
struct FacetPair {
  int first = -1;
  int second = -1;
  FacetContact contact = FacetContact::None;
};

/// Every pair of segments that meet improperly, in increasing (first, second) order, at most
/// max_pairs of them (the search stops there). Segments are indices into points (z ignored).
std::vector<FacetPair> improper_segment_pairs(const std::vector<Point3>& points, const std::vector<std::array<int, 2>>& segments,
                                              std::size_t max_pairs);

/// The same for non-degenerate triangles of space.
std::vector<FacetPair> improper_triangle_pairs(const std::vector<Point3>& points, const std::vector<std::array<int, 3>>& triangles,
                                               std::size_t max_pairs);

}  // namespace evomesh
