// The prescribed boundary displacement of a movement stage, for both dimensions (paper section 6: the
// displacement u is given on the boundary B and extended into the domain by an elliptic solve).
//
// What is prescribed
//  A BoundaryMotion maps physical tags (the tags of the boundary edges in 2D, of the boundary faces
//  in 3D) to a TagMotion; a tag it does not name is FIXED (zero displacement). A TagMotion is one of
//    Rigid     x -> R(angle, axis) (x - center) + center + translation: a translation, a rotation by
//              an angle (right-handed; counter-clockwise in the plane) about the axis through
//              `center` along `axis` (in 2D always the z axis), or both (the rotation first);
//    Field     the displacement is a vector user field of the mesh, found by name (2 components: x,
//              y with u_3 = 0; 3 components: x, y, z);
//    Callback  the displacement is a user function of the stage-start position and the stable id;
//    Fixed     zero (the same as not naming the tag).
//  and may be marked SLIDING: the tag's vertices then move only along their own wall, the motion's
//  displacement reduced to its part along it (a prescribed tangential displacement, Dirichlet data
//  like any other, not a free-slip condition: the interior solve does not choose it). Which vertex
//  takes which motion, and what "along the wall" means, is each dimension's rule
//  (core2d/boundary_motion.h: curves and corners; core3d/boundary_motion.h: walls, creases and
//  corners of the boundary surface).
//
// The motion parameter s
//  A movement stage may be cut into sub-steps (common/mesh_motion.h, paper section 8). The boundary
//  position at parameter s in [0, 1] is x0 + d(s), x0 the stage-start position:
//    Rigid     d(s) follows the rigid path: rotation by s * angle, translation by s * translation. A
//              rotating body is rigid at every s (a straight-line interpolation of a rotation would
//              shrink it), so its exact boundary shape can be moved with it.
//    Field, Callback   d(s) = s d(1): the straight path.
//  then sliding reduces d(s). s = 1 is the whole prescribed displacement.
#pragma once

#include "common/motion_common.h"
#include "common/point.h"

#include <cstdint>
#include <functional>
#include <map>
#include <string>

namespace evomesh {

/// A user displacement: the full (s = 1) displacement of the vertex with stable id `vertex_id` whose
/// stage-start position is `position` (z = 0 in and out for a planar mesh). Must be a pure function:
/// it is evaluated once per boundary vertex each time the boundary displacement is computed.
using DisplacementCallback = std::function<Point3(const Point3& position, std::int64_t vertex_id)>;

/// How the vertices of one tag move (see the header essay).
struct TagMotion {
  TagMotionKind kind = TagMotionKind::Fixed;  // Fixed: zero displacement
  Point3 translation{0, 0, 0};  // Rigid: applied after the rotation
  double angle = 0.0;           // Rigid: rotation angle in radians, right-handed about `axis`
  Point3 center{0, 0, 0};       // Rigid: a point of the rotation axis
  Point3 axis{0, 0, 1};         // Rigid: the unit direction of the rotation axis (2D: always z)
  std::string field_name;       // Field: a user field with 2 or 3 components
  DisplacementCallback callback;  // Callback: must be set
  double scale = 1.0;           // Field, Callback: the displacement is multiplied by this
  bool sliding = false;         // the vertices only move along their walls

  static TagMotion fixed() { return TagMotion{}; }
  static TagMotion translation_by(double dx, double dy, double dz = 0.0);
  /// Rotation by `angle` about the axis through `center` along `axis` (normalised here; asserted
  /// non-zero and finite). In the plane: about `center`, counter-clockwise (center z = 0).
  static TagMotion rotation_by(double angle, const Point3& center, const Point3& axis = {0, 0, 1});
  /// That rotation, then the translation.
  static TagMotion rigid(double angle, const Point3& center, const Point3& axis, const Point3& translation);
  /// In the plane: rotation about (center x, center y) by `angle`, then translation by (dx, dy).
  static TagMotion rigid(double angle, const Point3& center, double dx, double dy);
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
  double feature_angle = 0.5235987755982988;  // 3D: radians (30 degrees): sliding faces whose normals
                                              // are closer than this form one (faceted) wall; exactly
                                              // coplanar faces always do (2D: the walls are the
                                              // mesh's curves between corners)

  BoundaryMotion& set(int tag, const TagMotion& motion) { tags[tag] = motion; return *this; }
  /// The motion of `tag`, or nullptr when the tag is not named (fixed).
  const TagMotion* find(int tag) const;
};

/// What remains of `motion` once the boundary is at parameter s: the motion that takes x0 + d(s) to
/// x0 + d(1), for the next movement stage (whose base positions are x0 + d(s)). Rigid: rotation by
/// (1 - s) angle about the same axis moved by s translation, then translation by (1 - s)
/// translation (exact: rotations about one axis commute). Field, Callback: scale multiplied by
/// (1 - s) (a callback is then evaluated at the new stage's positions, not at the original ones).
/// Precondition: 0 <= s <= 1.
BoundaryMotion remaining_motion(const BoundaryMotion& motion, double s);

}  // namespace evomesh
