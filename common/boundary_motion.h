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

#include "common/error.h"
#include "common/field_set.h"
#include "common/motion_common.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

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

  int cut_tag = kNoCutTag;                     // a part of a distributed mesh (common/motion_exchange.h):
                                              // the tag of its facets to the other parts, which the
                                              // dimension's rule does not count as boundary (MeshMover
                                              // sets it from its exchange)
  static constexpr int kNoCutTag = -2147483647 - 1;

  BoundaryMotion& set(int tag, const TagMotion& motion) { tags[tag] = motion; return *this; }
  /// The motion of `tag`, or nullptr when the tag is not named (fixed).
  const TagMotion* find(int tag) const;
  /// The tags moved rigidly (TagMotionKind::Rigid, sliding or not), ascending.
  std::vector<int> rigid_tags() const;
};

/// The named motions of a BoundaryMotion checked against a mesh (the part of resolving a motion that
/// is the same in both dimensions): a Field motion must name a user field of 2 or 3 components, a
/// Callback motion must have its callback (InputError("", 0, ...) otherwise).
struct NamedMotions {
  std::vector<TagMotion> motions;  // the named motions, copied, in tag order
  std::vector<int> field;          // per motion: its field index (Field), else -1
  std::map<int, int> tag2motion;   // tag -> index in motions
  /// The index of the motion of `tag`, or -1 when the tag is not named (fixed).
  int find(int tag) const {
    const auto it = tag2motion.find(tag);
    return it == tag2motion.end() ? -1 : it->second;
  }
  const TagMotion& operator[](int m) const { return motions[static_cast<std::size_t>(m)]; }
  /// A moving, non-sliding motion (rule 1 of both dimensions: it pushes the vertices it owns).
  bool pushes(int m) const { return m >= 0 && (*this)[m].moves() && !(*this)[m].sliding; }
};

template <class Mesh>
NamedMotions named_motions(const Mesh& mesh, const BoundaryMotion& motion) {
  NamedMotions named;
  for (const auto& [tag, m] : motion.tags) {
    int field = -1;
    if (m.kind == TagMotionKind::Field) {
      field = mesh.find_field(m.field_name);
      if (field < 0 || mesh.field_info(field).components < 2 || mesh.field_info(field).components > 3)
        throw InputError("", 0, "no vector field '" + m.field_name + "' for the motion of tag " + std::to_string(tag) + field_list(mesh));
    } else if (m.kind == TagMotionKind::Callback && !m.callback) {
      throw InputError("", 0, "the motion of tag " + std::to_string(tag) + " has no callback");
    }
    named.tag2motion[tag] = static_cast<int>(named.motions.size());
    named.motions.push_back(m);
    named.field.push_back(field);
  }
  return named;
}

/// The boundary displacement d(s) of every vertex, indexed by vertex, relative to the base positions
/// `base` (pass the stage-start positions): zero for interior, isolated and deleted vertices and for
/// fixed boundary vertices. `out` is resized to the vertex slots. Which vertex moves how is the
/// dimension's rule (MeshTraits<Mesh>::ResolvedBoundaryMotion). Precondition: 0 <= s <= 1,
/// base.size() == the vertex slots.
template <class Mesh>
void boundary_displacement(const Mesh& mesh, const BoundaryMotion& motion, double s, const std::vector<Point3>& base,
                           std::vector<Point3>& out) {
  const typename MeshTraits<Mesh>::ResolvedBoundaryMotion resolved(mesh, motion);
  out.assign(mesh.n_vertex_slots(), Point3{0, 0, 0});
  resolved.displacement(mesh, s, base, out);
}

/// The same with the mesh's current positions as the base.
template <class Mesh>
std::vector<Point3> boundary_displacement(const Mesh& mesh, const BoundaryMotion& motion, double s = 1.0) {
  std::vector<Point3> out;
  boundary_displacement(mesh, motion, s, positions(mesh), out);
  return out;
}

/// What remains of `motion` once the boundary is at parameter s: the motion that takes x0 + d(s) to
/// x0 + d(1), for the next movement stage (whose base positions are x0 + d(s)). Rigid: rotation by
/// (1 - s) angle about the same axis moved by s translation, then translation by (1 - s)
/// translation (exact: rotations about one axis commute). Field, Callback: scale multiplied by
/// (1 - s) (a callback is then evaluated at the new stage's positions, not at the original ones).
/// Precondition: 0 <= s <= 1.
BoundaryMotion remaining_motion(const BoundaryMotion& motion, double s);

}  // namespace evomesh
