// The prescribed boundary displacement of a mesh movement stage (paper section 6: the displacement u
// is given on the boundary B and extended into the domain by an elliptic solve).
//
// The kinds of motion, the parameter s and what remains of a motion are common to both dimensions
// (common/boundary_motion.h); here is the planar rule: which boundary vertex takes which motion, and
// along what a sliding vertex moves. The tags are those of the boundary edges (TriMesh::tag). A
// sliding vertex's displacement d is reduced to its part along its wall:
//    Segment curve   d -> (d . t) t with t the unit direction of the line (an axis-parallel wall keeps
//                    its constant coordinate bit for bit);
//    Circle curve    x0 + d is projected radially back onto the circle;
//    Polyline curve  d -> (d . t) t with t the chord direction between the two boundary neighbours.
//
// Which motion a boundary vertex takes (the rule, applied to the tags of its two boundary edges)
//   1. If one of the two tags has a moving, non-sliding motion (Rigid, Field or Callback), the vertex
//      takes it. If both do and they differ, the smaller tag number wins (a body and a wall that
//      touch should move alike where they meet).
//   2. Otherwise, a vertex that is not a corner and whose two edges carry the same sliding tag slides
//      (the projection above, on the curve the vertex lies on).
//   3. Otherwise the vertex is fixed. In particular the corners of a sliding wall stay where they are
//      unless a moving tag owns them: a corner cannot slide along two walls at once.
// The vertices of an interface inside the domain (tri_mesh.h) follow the same rule on the tags of
// their interface edges: an interface is held like the boundary, fixed unless its tag is moved (a
// moving inclusion), sliding along itself when its tag slides. An untagged interface (regions only)
// is fixed. A vertex where an interface reaches the boundary follows the boundary's rule.
//
// The exact curves (boundary_curve.h) follow rigid motions: a Segment's two points and a Circle's
// centre are moved by the same rigid map, so a later boundary split puts its point on the moved body.
// A curve of a sliding or fixed tag stays where it is (a sliding wall's line does not move), and a
// Polyline needs nothing (its vertices are its geometry). An exact curve moved by a Field or a
// Callback has no known exact image: it becomes a Polyline (Hermite reconstruction from then on).
#pragma once

#include "common/boundary_motion.h"
#include "core2d/tri_mesh.h"

#include <vector>

namespace evomesh::core2d {

/// The rigid map of a Rigid motion in the plane at parameter s: R(s angle) (p - center) + center +
/// s translation, about the z axis (p + s translation exactly when the angle is 0; z of the result
/// 0). Precondition: motion.kind == Rigid (asserted).
Point3 rigid_map(const TagMotion& motion, const Point3& p, double s);

/// The rule of the header essay applied once to every boundary vertex of a mesh: which motion moves
/// it and along which wall it slides. Evaluating d(s) afterwards costs time proportional to the
/// number of boundary vertices (a movement stage evaluates it once per sub-step attempt). The mesh's
/// connectivity, tags and corners must not change while it is used; `motion` is copied.
/// Throws InputError("", 0, ...) when a Field motion names no field with 2 or 3 components, or a
/// Callback motion has no callback.
class ResolvedBoundaryMotion {
public:
  ResolvedBoundaryMotion(const TriMesh& mesh, const BoundaryMotion& motion);

  /// Writes d(s) relative to the base positions `base` (by vertex idx) at every boundary vertex of
  /// the mesh into out[vertex idx], and nothing else (fixed ones get 0). Precondition: 0 <= s <= 1,
  /// base.size() == out.size() == mesh.n_vertices().
  void displacement(const TriMesh& mesh, double s, const std::vector<Point3>& base, std::vector<Point3>& out) const;
  /// The live constrained vertices (vertex idx): the boundary's in the order of the boundary
  /// halfedges, then the interfaces' inside the domain.
  const std::vector<int>& boundary_vertices() const { return vertex_; }

private:
  NamedMotions motions_;            // the named motions, checked
  std::vector<int> vertex_;         // per boundary vertex: its idx
  std::vector<int> vertex_motion_;  // its motion (index in motions_), -1 when fixed
  std::vector<int> vertex_curve_;   // the curve it slides on, -1 when it does not slide
  std::vector<int> vertex_prev_, vertex_next_;  // its two boundary neighbours (Polyline tangent)
};

/// `curve` carried by `motion` to parameter s (see the header essay): moved by a non-sliding Rigid
/// motion (a sampled Polyline's samples too), unchanged for Fixed or sliding motions and for
/// Polylines without samples, a Polyline without samples for a non-sliding Field or Callback motion
/// of an exact or sampled curve. `motion` may be nullptr (a fixed tag).
BoundaryCurve moved_curve(const BoundaryCurve& curve, const TagMotion* motion, double s);

/// Moves every curve of mesh.curves() with the motion of its tag to parameter s (moved_curve). Call
/// it once per prescribed displacement, on the curves of the positions the motion started from
/// (MeshMover does it itself when MeshMotionOptions::move_curves is set).
void move_curves(TriMesh& mesh, const BoundaryMotion& motion, double s = 1.0);

}  // namespace evomesh::core2d
