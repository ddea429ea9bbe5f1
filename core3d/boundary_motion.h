// The prescribed boundary displacement of a 3D mesh movement stage (paper section 6: the displacement
// u = (u_1, u_2, u_3) is given on the boundary B and extended into the domain by an elliptic solve).
// The kinds of motion, the parameter s and what remains of a motion are common to both dimensions
// (common/boundary_motion.h); here is the 3D rule: which boundary vertex takes which motion, and
// along what a sliding vertex moves. The tags are those of the boundary faces (BoundaryFace::tag).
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
//      BoundaryMotion::feature_angle of each other (a faceted smooth surface; never on a Faceted tag,
//      core3d/boundary_surface.h, whose folds are kept: there only exactly coplanar faces are one
//      wall), or when their tags have one and the same Sphere or Cylinder shape.
//   3. Otherwise the vertex is fixed: where a sliding wall meets a fixed one, the line stays put.
//  An axis-parallel plane keeps its constant coordinate bit for bit (its normal is a unit axis, so
//  d - (d . n) n has an exact zero there), and so does an axis-parallel edge for its two coordinates.
//
// The exact shapes (TetMesh::surface, core3d/boundary_surface.h) follow rigid motions: a Plane's
// point and normal, a Sphere's centre, a Cylinder's axis are moved by the same rigid map, so a later
// boundary split puts its point on the moved body. The shape of a sliding or fixed tag stays where
// it is (a sliding wall's plane does not move). An exact shape moved by a Field or a Callback has no
// known exact image: it becomes None (Hermite reconstruction from then on, paper section 7). A
// Faceted tag has no geometry to move: it stays Faceted under every motion (its faces, moved with
// their vertices, are its surface).
#pragma once

#include "common/boundary_motion.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace evomesh::core3d {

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
  NamedMotions motions_;            // the named motions, checked
  std::vector<SurfaceShape> shapes_;    // the curved shapes sliding vertices are projected on
  std::vector<int> vertex_;             // per boundary vertex: its index
  std::vector<int> vertex_motion_;      // its motion (index in motions_), -1 when fixed
  std::vector<Constraint> vertex_constraint_;
  std::vector<Point3> vertex_direction_;  // Plane: the unit normal; Line: the unit direction
  std::vector<int> vertex_shape_;       // Surface: index in shapes_
};

/// `shape` carried by `motion` to parameter s (see the header essay): moved by a non-sliding Rigid
/// motion, unchanged for Fixed or sliding motions and for None, None for a non-sliding Field or
/// Callback motion. `motion` may be nullptr (a fixed tag).
SurfaceShape moved_surface(const SurfaceShape& shape, const TagMotion* motion, double s);

/// Moves every exact shape of mesh.surfaces() with the motion of its tag to parameter s. Call it once
/// per prescribed displacement, on the shapes of the positions the motion started from (MeshMover
/// does it itself when MeshMotionOptions::move_curves is set).
void move_surfaces(TetMesh& mesh, const BoundaryMotion& motion, double s = 1.0);

}  // namespace evomesh::core3d
