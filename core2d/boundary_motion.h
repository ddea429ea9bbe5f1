// The prescribed boundary displacement of a mesh movement stage (paper section 6: the displacement u
// is given on the boundary B and extended into the domain by an elliptic solve).
//
// What is prescribed
//  A BoundaryMotion maps physical tags (TriMesh::tag of the boundary edges) to a TagMotion; a tag it
//  does not name is FIXED (zero displacement). A TagMotion is one of
//    Rigid     x -> R(angle) (x - center) + center + translation: a translation, a rotation about a
//              point, or both (the rotation first);
//    Field     the displacement is a vector user field of the mesh, found by name (x, y used);
//    Callback  the displacement is a user function of the stage-start position and the stable id;
//    Fixed     zero (the same as not naming the tag).
//  and may be marked SLIDING: the tag's vertices then move only along their own wall. The motion's
//  displacement d is reduced to its part along the wall:
//    Segment curve   d -> (d . t) t with t the unit direction of the line (an axis-parallel wall keeps
//                    its constant coordinate bit for bit);
//    Circle curve    x0 + d is projected radially back onto the circle;
//    Polyline curve  d -> (d . t) t with t the chord direction between the two boundary neighbours.
//  Sliding is a PRESCRIBED tangential displacement (Dirichlet data like any other), not a free-slip
//  condition: the interior solve does not choose it.
//
// Which motion a boundary vertex takes (the rule, applied to the tags of its two boundary edges)
//   1. If one of the two tags has a moving, non-sliding motion (Rigid, Field or Callback), the vertex
//      takes it. If both do and they differ, the smaller tag number wins (a body and a wall that
//      touch should move alike where they meet).
//   2. Otherwise, a vertex that is not a corner and whose two edges carry the same sliding tag slides
//      (the projection above, on the curve the vertex lies on).
//   3. Otherwise the vertex is fixed. In particular the corners of a sliding wall stay where they are
//      unless a moving tag owns them: a corner cannot slide along two walls at once.
//
// The motion parameter s
//  A movement stage may be cut into sub-steps (mesh_motion.h, paper section 8). The boundary position
//  at parameter s in [0, 1] is x0 + d(s), x0 the stage-start position:
//    Rigid     d(s) follows the rigid path: rotation by s * angle about `center`, translation by
//              s * translation. A rotating body is rigid at every s (a straight-line interpolation
//              of a rotation would shrink it), so the exact curves can be moved with it.
//    Field, Callback   d(s) = s d(1): the straight path.
//  then sliding reduces d(s) as above. s = 1 is the whole prescribed displacement.
//
// The exact curves (boundary_curve.h) follow rigid motions: a Segment's two points and a Circle's
// centre are moved by the same rigid map, so a later boundary split puts its point on the moved body.
// A curve of a sliding or fixed tag stays where it is (a sliding wall's line does not move), and a
// Polyline needs nothing (its vertices are its geometry). An exact curve moved by a Field or a
// Callback has no known exact image: it becomes a Polyline (Hermite reconstruction from then on).
#pragma once

#include "common/motion_common.h"
#include "core2d/tri_mesh.h"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace evomesh::core2d {

/// A user displacement: the full (s = 1) displacement of the vertex with stable id `vertex_id` whose
/// stage-start position is `position` (z = 0 in and out). Must be a pure function: it is evaluated
/// once per boundary vertex each time the boundary displacement is computed.
using DisplacementCallback = std::function<Vec3(const Vec3& position, std::int64_t vertex_id)>;

using evomesh::TagMotionKind;  // (common/motion_common.h)
using evomesh::to_string;

/// How the vertices of one tag move (see the header essay).
struct TagMotion {
  TagMotionKind kind = TagMotionKind::Fixed;  // Fixed: zero displacement
  Vec3 translation{0, 0, 0};  // Rigid: (dx, dy, 0), applied after the rotation
  double angle = 0.0;         // Rigid: rotation angle in radians, counter-clockwise
  Vec3 center{0, 0, 0};       // Rigid: the fixed point of the rotation
  std::string field_name;     // Field: a user field with 2 or 3 components
  DisplacementCallback callback;  // Callback: must be set
  double scale = 1.0;         // Field, Callback: the displacement is multiplied by this
  bool sliding = false;       // the vertices only move along their wall (rule 2 of the essay)

  static TagMotion fixed() { return TagMotion{}; }
  static TagMotion translation_by(double dx, double dy);
  static TagMotion rotation_by(double angle, const Vec3& center);
  /// Rotation about `center` by `angle`, then translation by (dx, dy).
  static TagMotion rigid(double angle, const Vec3& center, double dx, double dy);
  static TagMotion from_field(const std::string& name);
  static TagMotion from_callback(DisplacementCallback callback);
  /// This motion, marked sliding.
  TagMotion slide() const { TagMotion m = *this; m.sliding = true; return m; }

  /// True for Rigid, Field and Callback (a motion that may move a vertex).
  bool moves() const { return kind != TagMotionKind::Fixed; }
};

/// The prescribed boundary displacement: per tag a motion; tags not named are fixed.
struct BoundaryMotion {
  std::map<int, TagMotion> tags;

  BoundaryMotion& set(int tag, const TagMotion& motion) { tags[tag] = motion; return *this; }
  /// The motion of `tag`, or nullptr when the tag is not named (fixed).
  const TagMotion* find(int tag) const;
};

/// What remains of `motion` once the boundary is at parameter s: the motion that takes x0 + d(s) to
/// x0 + d(1), for the next movement stage (whose base positions are x0 + d(s)). Rigid: rotation by
/// (1 - s) angle about center + s translation, then translation by (1 - s) translation (exact).
/// Field, Callback: scale multiplied by (1 - s) (a callback is then evaluated at the new stage's
/// positions, not at the original ones). Precondition: 0 <= s <= 1.
BoundaryMotion remaining_motion(const BoundaryMotion& motion, double s);

/// The rigid map of a Rigid motion at parameter s: R(s angle) (p - center) + center + s translation.
/// Precondition: motion.kind == Rigid (asserted).
Vec3 rigid_map(const TagMotion& motion, const Vec3& p, double s);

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
  void displacement(const TriMesh& mesh, double s, const std::vector<Vec3>& base, std::vector<Vec3>& out) const;
  /// The live boundary vertices (vertex idx), in the order of the boundary halfedges.
  const std::vector<int>& boundary_vertices() const { return vertex_; }

private:
  std::vector<TagMotion> motions_;  // the named motions, copied
  std::vector<int> motion_field_;   // per motion: its field index (Field), else -1
  std::vector<int> vertex_;         // per boundary vertex: its idx
  std::vector<int> vertex_motion_;  // its motion (index in motions_), -1 when fixed
  std::vector<int> vertex_curve_;   // the curve it slides on, -1 when it does not slide
  std::vector<int> vertex_prev_, vertex_next_;  // its two boundary neighbours (Polyline tangent)
};

/// The boundary displacement d(s) of every vertex, indexed by vertex idx, relative to the base
/// positions `base` (indexed by vertex idx; pass the stage-start positions): zero for interior,
/// isolated and deleted vertices and for fixed boundary vertices. `out` is resized to
/// mesh.n_vertices(). The tags and corners are read from the mesh, the positions only from `base`.
/// Throws as ResolvedBoundaryMotion. Precondition: 0 <= s <= 1, base.size() == mesh.n_vertices().
void boundary_displacement(const TriMesh& mesh, const BoundaryMotion& motion, double s, const std::vector<Vec3>& base,
                           std::vector<Vec3>& out);

/// The same with the mesh's current positions as the base.
std::vector<Vec3> boundary_displacement(const TriMesh& mesh, const BoundaryMotion& motion, double s = 1.0);

/// The current positions of all vertices, indexed by vertex idx (a flat copy of mesh.points()).
std::vector<Vec3> vertex_positions(const TriMesh& mesh);

/// `curve` carried by `motion` to parameter s (see the header essay): moved by a non-sliding Rigid
/// motion, unchanged for Fixed or sliding motions and for Polylines, a Polyline for a non-sliding
/// Field or Callback motion of an exact curve. `motion` may be nullptr (a fixed tag).
BoundaryCurve moved_curve(const BoundaryCurve& curve, const TagMotion* motion, double s);

/// Moves every curve of mesh.curves() with the motion of its tag to parameter s (moved_curve). Call
/// it once per prescribed displacement, on the curves of the positions the motion started from
/// (MeshMover does it itself when MeshMotionOptions::move_curves is set).
void move_curves(TriMesh& mesh, const BoundaryMotion& motion, double s = 1.0);

}  // namespace evomesh::core2d
