// The true geometry of the boundary curves of a planar domain.
//
// Every boundary edge of a TriMesh belongs to one curve, identified by its index in
// TriMesh::curves(). A curve carries either an exact description or a reconstruction:
//
//   Segment   the straight line through `a` and `b`: new points are projected onto it, so a
//             straight wall stays exactly straight through any number of splits.
//   Circle    centre `center`, radius `radius` (a full circle or any arc of it): new points are put
//             on the circle, on the side of the chord the two end points bulge towards.
//   Polyline  no exact shape is known (a mesh read from a file): the curve is its own vertices with
//             their normals, and a new point at an edge's midpoint is placed by cubic Hermite
//             interpolation, the planar form of the paper's eqs (12)-(13) (section 7). When the
//             curve was given densely sampled (`points`: a built-in domain's PlanarDomain samples),
//             the Hermite point is projected onto those samples: without them every generation of
//             split points is interpolated from the previous one, and a body remeshed for thousands
//             of cycles drifts from its shape (the rotating ellipse: its area 1% larger, its
//             boundary 0.009 off after 300 cycles of 15 degrees, issue 24).
//
// Conventions: 2D points are OpenMesh::Vec3d with z = 0; normals are unit outward normals of the
// domain (pointing out of the meshed region).
#pragma once

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <string>
#include <vector>

namespace evomesh::core2d {

using Vec3 = OpenMesh::Vec3d;

enum class CurveKind { Polyline, Segment, Circle };

struct BoundaryCurve {
  int tag = 0;            // the physical tag of the curve's edges (0: untagged)
  CurveKind kind = CurveKind::Polyline;
  Vec3 a{0, 0, 0};        // Segment: two distinct points of the line
  Vec3 b{0, 0, 0};
  Vec3 center{0, 0, 0};   // Circle
  double radius = 0.0;
  std::vector<Vec3> points;  // Polyline: the exact curve densely sampled, in order (empty: unknown)

  static BoundaryCurve polyline(int tag, std::vector<Vec3> points = {}) {
    BoundaryCurve c; c.tag = tag; c.points = std::move(points); return c;
  }
  static BoundaryCurve segment(int tag, Vec3 a, Vec3 b) {
    BoundaryCurve c; c.tag = tag; c.kind = CurveKind::Segment; c.a = a; c.b = b; return c;
  }
  static BoundaryCurve circle(int tag, Vec3 center, double radius) {
    BoundaryCurve c; c.tag = tag; c.kind = CurveKind::Circle; c.center = center; c.radius = radius; return c;
  }
};

const char* to_string(CurveKind kind);

/// The closest point of an exact curve to p (Segment: orthogonal projection on the line; Circle:
/// radial projection; a sampled Polyline: the closest point of its samples' polygon). For a
/// Polyline without samples, p itself.
Vec3 project_to_curve(const BoundaryCurve& curve, const Vec3& p);

/// Planar Hermite interpolation at the midpoint of the boundary edge x0-x1 (paper eqs 12-13 with the
/// plane Gamma the plane of the mesh, unit normal n = -e_z): the cubic through x0 and x1 whose
/// tangents at the ends are t_i = n_i x n (eq 12), perpendicular to the unit vertex normals n0, n1,
/// is evaluated half way, giving the chord midpoint plus (eq 13)
///     c = (m0 - m1) / 8 * n x (x1 - x0),   n x (x1 - x0): the chord turned a quarter turn clockwise,
/// m_i = tan of the angle from the chord to t_i, counted towards n x (x1 - x0). Where a tangent is
/// more than 45 degrees off the chord (|m_i| > 1: a corner), the chord midpoint is returned. Exact
/// to O(h^4) on smooth curves.
Vec3 hermite_midpoint(const Vec3& x0, const Vec3& x1, const Vec3& n0, const Vec3& n1);

/// Where a new boundary point goes when the edge x0-x1 of `curve` is split at its middle: on the
/// exact curve where one is known, else by hermite_midpoint with the vertex normals (projected onto
/// a Polyline's samples when it has them).
Vec3 curve_midpoint(const BoundaryCurve& curve, const Vec3& x0, const Vec3& x1, const Vec3& n0, const Vec3& n1);

}  // namespace evomesh::core2d
