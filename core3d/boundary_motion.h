// The prescribed boundary displacement of a 3D mesh movement stage (paper section 6: the displacement
// u = (u_1, u_2, u_3) is given on the boundary B and extended into the domain by an elliptic solve).
// The 3D counterpart of core2d/boundary_motion.h: the same kinds, rules and parameter s.
//
// What is prescribed
//  A BoundaryMotion maps physical tags (BoundaryFace::tag) to a TagMotion; a tag it does not name is
//  FIXED (zero displacement). A TagMotion is one of
//    Rigid     x -> R(angle, axis) (x - center) + center + translation: a translation, a rotation by
//              an angle (right-handed) about the axis through `center` along `axis`, or both (the
//              rotation first);
//    Field     the displacement is a vector user field of the mesh, found by name (2 components: x, y
//              with u_3 = 0; 3 components: x, y, z);
//    Callback  the displacement is a user function of the stage-start position and the stable id;
//    Fixed     zero (the same as not naming the tag).
//  and may be marked SLIDING: the tag's vertices then move only along their own wall, the motion's
//  displacement d reduced to its part along it (a prescribed tangential displacement, Dirichlet data
//  like any other, not a free-slip condition: the interior solve does not choose it).
//
// Which motion a boundary vertex takes (the rule, applied to the tags of the boundary faces around it)
//   1. If one of the tags has a moving, non-sliding motion (Rigid, Field or Callback), the vertex
//      takes it; among several, the smallest tag number wins (a body and a wall that touch move alike
//      where they meet).
//   2. Otherwise, when every face around the vertex carries a sliding moving tag, the vertex slides
//      with the motion of the smallest of those tags, along the WALLS its faces form:
//        one wall      d -> d - (d . n) n, n the wall's unit normal: the plane's normal when the tag's
//                      shape is a Plane (TetMesh::surface), else the normal of the face itself when
//                      the faces are exactly coplanar (decided by orient3d), else (a faceted curved
//                      wall without an exact shape) their area-weighted mean normal; a Sphere or
//                      Cylinder tag instead projects x0 + d back onto its surface;
//        two walls     d -> (d . t) t, t the unit direction of the line where they meet (n1 x n2): a
//                      vertex on the edge between two sliding planes slides along that edge;
//        three or more the vertex is a corner: fixed.
//      Faces form one wall when they are exactly coplanar, or when their normals are within
//      BoundaryMotion::feature_angle of each other (a faceted smooth surface), or when their tags have
//      one and the same Sphere or Cylinder shape.
//   3. Otherwise the vertex is fixed: where a sliding wall meets a fixed one, the line stays put.
//  An axis-parallel plane keeps its constant coordinate bit for bit (its normal is a unit axis, so
//  d - (d . n) n has an exact zero there), and so does an axis-parallel edge for its two coordinates.
//
// The motion parameter s
//  A movement stage may be cut into sub-steps (mesh_motion.h, paper section 8). The boundary position
//  at parameter s in [0, 1] is x0 + d(s), x0 the stage-start position:
//    Rigid     d(s) follows the rigid path: rotation by s * angle about the axis, translation by
//              s * translation. A rotating body is rigid at every s (a straight-line interpolation of
//              a rotation would shrink it), so its exact shape can be moved with it.
//    Field, Callback   d(s) = s d(1): the straight path.
//  then sliding reduces d(s) as above. s = 1 is the whole prescribed displacement.
//
// The exact shapes (TetMesh::surface, core3d/boundary_surface.h) follow rigid motions: a Plane's
// point and normal, a Sphere's centre, a Cylinder's axis are moved by the same rigid map, so a later
// boundary split puts its point on the moved body. The shape of a sliding or fixed tag stays where
// it is (a sliding wall's plane does not move). An exact shape moved by a Field or a Callback has no
// known exact image: it becomes None (Hermite reconstruction from then on, paper section 7).
#pragma once

#include "common/motion_common.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace evomesh::core3d {

using evomesh::TagMotionKind;  // (common/motion_common.h)
using evomesh::to_string;

/// A user displacement: the full (s = 1) displacement of the vertex with stable id `vertex_id` whose
/// stage-start position is `position`. Must be a pure function: it is evaluated once per boundary
/// vertex each time the boundary displacement is computed.
using DisplacementCallback = std::function<Point3(const Point3& position, std::int64_t vertex_id)>;

/// How the vertices of one tag move (see the header essay).
struct TagMotion {
  TagMotionKind kind = TagMotionKind::Fixed;  // Fixed: zero displacement
  Point3 translation{0, 0, 0};  // Rigid: (dx, dy, dz), applied after the rotation
  double angle = 0.0;           // Rigid: rotation angle in radians, right-handed about `axis`
  Point3 center{0, 0, 0};       // Rigid: a point of the rotation axis
  Point3 axis{0, 0, 1};         // Rigid: the unit direction of the rotation axis
  std::string field_name;       // Field: a user field with 2 or 3 components
  DisplacementCallback callback;  // Callback: must be set
  double scale = 1.0;           // Field, Callback: the displacement is multiplied by this
  bool sliding = false;         // the vertices only move along their walls (rule 2 of the essay)

  static TagMotion fixed() { return TagMotion{}; }
  static TagMotion translation_by(double dx, double dy, double dz);
  /// Rotation by `angle` about the axis through `center` along `axis` (normalised here; asserted
  /// non-zero and finite).
  static TagMotion rotation_by(double angle, const Point3& center, const Point3& axis);
  /// That rotation, then the translation.
  static TagMotion rigid(double angle, const Point3& center, const Point3& axis, const Point3& translation);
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
  double feature_angle = 0.5235987755982988;  // radians (30 degrees): sliding faces whose normals are
                                              // closer than this form one (faceted) wall; exactly
                                              // coplanar faces always do

  BoundaryMotion& set(int tag, const TagMotion& motion) { tags[tag] = motion; return *this; }
  /// The motion of `tag`, or nullptr when the tag is not named (fixed).
  const TagMotion* find(int tag) const;
};

/// What remains of `motion` once the boundary is at parameter s: the motion that takes x0 + d(s) to
/// x0 + d(1), for the next movement stage (whose base positions are x0 + d(s)). Rigid: rotation by
/// (1 - s) angle about the same axis moved by s translation, then translation by (1 - s)
/// translation (exact: rotations about one axis commute). Field, Callback: scale multiplied by
/// (1 - s) (a callback is then evaluated at the new stage's positions). Precondition: 0 <= s <= 1.
BoundaryMotion remaining_motion(const BoundaryMotion& motion, double s);

/// The rotation matrix (row-major) of a Rigid motion at parameter s: R(s angle) about its axis
/// (Rodrigues' formula; the identity exactly when s angle = 0).
std::array<double, 9> rotation_matrix(const TagMotion& motion, double s);

/// The rigid map of a Rigid motion at parameter s: R(s angle) (p - center) + center + s translation
/// (p + s translation exactly when s angle = 0). Precondition: motion.kind == Rigid (asserted).
Point3 rigid_map(const TagMotion& motion, const Point3& p, double s);

/// The rule of the header essay applied once to every boundary vertex of a mesh: which motion moves
/// it and along what it slides (the walls are those of the mesh's points at construction: the stage
/// start). Evaluating d(s) afterwards costs time proportional to the number of boundary vertices. The
/// mesh's connectivity, tags and shapes must not change while it is used; `motion` is copied.
/// Throws InputError("", 0, ...) when a Field motion names no field with 2 or 3 components, or a
/// Callback motion has no callback.
class ResolvedBoundaryMotion {
public:
  ResolvedBoundaryMotion(const TetMesh& mesh, const BoundaryMotion& motion);

  /// Writes d(s) relative to the base positions `base` (by vertex index) at every boundary vertex
  /// into out[vertex], and nothing else (fixed ones get 0). Precondition: 0 <= s <= 1,
  /// base.size() == out.size() == mesh.n_vertices().
  void displacement(const TetMesh& mesh, double s, const std::vector<Point3>& base, std::vector<Point3>& out) const;
  /// The boundary vertices (vertices of boundary faces), increasing index.
  const std::vector<int>& boundary_vertices() const { return vertex_; }

  /// How a boundary vertex moves (for tests and views).
  enum class Constraint { Fixed, Free, Plane, Line, Surface };
  Constraint constraint(std::size_t k) const { return vertex_constraint_[k]; }

private:
  std::vector<TagMotion> motions_;      // the named motions, copied
  std::vector<int> motion_field_;       // per motion: its field index (Field), else -1
  std::vector<SurfaceShape> shapes_;    // the curved shapes sliding vertices are projected on
  std::vector<int> vertex_;             // per boundary vertex: its index
  std::vector<int> vertex_motion_;      // its motion (index in motions_), -1 when fixed
  std::vector<Constraint> vertex_constraint_;
  std::vector<Point3> vertex_direction_;  // Plane: the unit normal; Line: the unit direction
  std::vector<int> vertex_shape_;       // Surface: index in shapes_
};

/// The boundary displacement d(s) of every vertex, indexed by vertex, relative to the base positions
/// `base` (pass the stage-start positions): zero for interior and isolated vertices and for fixed
/// boundary vertices. `out` is resized to mesh.n_vertices(). Throws as ResolvedBoundaryMotion.
/// Precondition: 0 <= s <= 1, base.size() == mesh.n_vertices().
void boundary_displacement(const TetMesh& mesh, const BoundaryMotion& motion, double s, const std::vector<Point3>& base,
                           std::vector<Point3>& out);

/// The same with the mesh's current positions as the base.
std::vector<Point3> boundary_displacement(const TetMesh& mesh, const BoundaryMotion& motion, double s = 1.0);

/// `shape` carried by `motion` to parameter s (see the header essay): moved by a non-sliding Rigid
/// motion, unchanged for Fixed or sliding motions and for None, None for a non-sliding Field or
/// Callback motion. `motion` may be nullptr (a fixed tag).
SurfaceShape moved_surface(const SurfaceShape& shape, const TagMotion* motion, double s);

/// Moves every exact shape of mesh.surfaces() with the motion of its tag to parameter s. Call it once
/// per prescribed displacement, on the shapes of the positions the motion started from (MeshMover
/// does it itself when MeshMotionOptions::move_curves is set).
void move_surfaces(TetMesh& mesh, const BoundaryMotion& motion, double s = 1.0);

}  // namespace evomesh::core3d
