// Vertex smoothing: a vertex moved to raise the worst dihedral angle of its star. An extension of
// the paper's sliver removal (section 2, ref [3]: swaps, then a point inserted inside the ensemble),
// for the slivers that neither reaches (swaps and smoothing together, as in Freitag and
// Ollivier-Gooch, "Tetrahedral mesh improvement using swapping and smoothing", IJNME 1997).
//
// The quality raised is the dihedral score of a tetrahedron,
//     score = min(smallest dihedral angle, (180 - largest dihedral angle) / 2)     (degrees),
// 54.7 for the regular tetrahedron (every dihedral 70.5), 45 for a Kuhn tetrahedron of a box
// (45, 60, 90), 0 for a flat one; score >= s exactly when every dihedral angle
// lies in [s, 180 - 2 s] (score >= 5: within [5, 170], the bound of sliver removal). The worst score
// of the star (the tetrahedra holding the vertex) is the objective, maximized by a compass search:
//   1. the start is the current position; the centroid of the vertex's link (the other vertices of
//      its star) is tried first, and taken when it is better;
//   2. from the best position so far, 14 directions (the 6 axes and the 8 cube diagonals; in a
//      plane, 8 directions in it) are polled at step h, h = initial_step * the shortest edge at the
//      vertex to begin with; the best improving one is taken, or h is halved when none improves,
//      until h < final_step * that edge or max_iterations polls;
//   3. a position counts only when every tetrahedron of the star is Positive there by the exact
//      orient3d; the move is done only when the worst score rises by more than min_improvement.
//
// The same search serves the smoothing to rho (core3d/size_smoothing.h) with objective Size: the
// sum of log(length / rho)^2 over the vertex's edges minimized instead, spring positions (every edge
// pulled towards rho) tried first, a position counting only when the star's worst score stays at
// least min(its score at the start, size_quality_floor) and no edge exceeds max(size_max_ratio rho,
// the longest at the start); the move is done when the cost falls by more than size_min_gain.
//
// Boundary vertices (options.move_boundary): a vertex on the boundary moves only when all its
// boundary faces have one tag and lie in one plane (exact orient3d == Zero for every vertex of them
// against one of them) or on one curved exact shape (below), and then only within that plane or on
// that shape. When the plane is a coordinate plane (every such vertex shares one coordinate exactly)
// that coordinate is kept, so every position is exactly coplanar; on another plane a position counts only when orient3d says it is exactly coplanar (rare
// in doubles: such vertices are in practice refused, Quality). A vertex on an edge or corner of the
// boundary (faces of two planes or two tags) is refused (Boundary). This is what keeps a Faceted tag
// (core3d/boundary_surface.h: the input's polyhedral surface) on its facets: the vertex moves only
// inside an exactly coplanar fan, within the polygon its link bounds (the star stays positive), so
// the surface as a set does not change.
//
// Curved boundary vertices (options.move_curved_boundary): when the one tag of the boundary faces
// at the vertex has an exact Sphere or Cylinder shape (TetMesh::surface) and the vertex lies on it
// (|surface_distance| <= 1e-9 radius), the vertex moves on that surface: the 8 poll directions lie in
// the tangent plane at the start, and every position (the link centroid too) is projected onto the
// shape (project_to_surface) before it is scored. A position counts only when, besides the star's
// exact orientation, every boundary face at the vertex sees the shape's reference point (the sphere's
// centre; the cylinder's axis point nearest the vertex) on the same side as before, by the exact
// orient3d: the boundary does not fold over. The surface stays the chordal triangulation of points on
// the exact shape, as boundary enrichment makes it (core3d/boundary_surface.h).
//
// Attributes (STYLE rule 9): rho and the Interpolate fields are sampled at the new position, linear
// in the tetrahedron of the old star that holds it (barycentric coordinates; a tetrahedron flat in
// doubles, 6V / l_max^3 <= 1e-10, is never the holder, so nothing is divided by a volume that is
// rounding, and when all are the vertex keeps its values); KeepSurvivor, MoveWithVertex and
// Recompute fields keep the vertex's values (Recompute stays stale for its owner). No tetrahedron changes, so regions, neighbours and boundary faces stay as they are.
//
// The smoother keeps its scratch arrays (the star, the link) between calls: a search allocates
// nothing once warm. A search scores at most 1 + 14 max_iterations positions (a constant, whatever
// the mesh's scale: every step is relative to the shortest edge at the vertex), each over the star,
// and stops scoring a position at the first tetrahedron at or below the best so far; a tetrahedron
// is scored (two acos) only when its dihedral cosines say it may lower the worst score so far
// (the result is the plain minimum; the margin is far above rounding).
#pragma once

#include "common/operation_log.h"
#include "common/predicates.h"
#include "core3d/tet_mesh.h"

#include <array>

#include <cstddef>
#include <vector>

namespace evomesh::core3d {

/// What a smoothing search improves: the star's worst dihedral score (Quality, the sliver
/// remover's), or how far its edges are from rho (Size: the sum over the vertex's edges of
/// log(length / rho)^2, rho the mean of the edge's ends), with the star's worst score kept at least
/// min(its score before, size_quality_floor) and no edge of the vertex made longer than
/// size_max_ratio rho (nor its longest longer than it was).
enum class SmoothingObjective { Quality, Size };

struct SmoothingOptions {
  SmoothingObjective objective = SmoothingObjective::Quality;
  double size_quality_floor = 25.0;  // Size: the worst score may drop to this, never below it or below the start's
  double size_max_ratio = 1.3;       // Size: no edge made longer than this times rho
  double size_min_gain = 0.01;       // Size: the move is done when the cost falls by more than this share
  int size_spring_steps = 3;         // Size: spring positions tried first (each from the best so far)
  bool move_boundary = true;      // a vertex on one flat boundary face (one tag, one plane) moves in it
  bool move_curved_boundary = true;  // ... and a vertex on one Sphere or Cylinder tag moves on it
  int max_iterations = 60;        // compass-search polls at most
  double initial_step = 0.2;      // the first step, times the shortest edge at the vertex
  double final_step = 1e-3;       // the search ends below this step, times the shortest edge
  double min_improvement = 1e-9;  // degrees: the worst score must rise by more than this
  std::size_t max_star = 512;     // a vertex in more tetrahedra is refused (Topology)
};

/// The dihedral score of tetrahedron (a, b, c, d), see the header: min(smallest dihedral,
/// (180 - largest dihedral) / 2), degrees; 0 when a face has zero area. A construction that ranks
/// shapes (orientation is not looked at: decide validity with orient3d).
double dihedral_score(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// The outcome of a search: None with the position found, or why not (Boundary: a boundary vertex
/// that may not move, see the header; Topology: a star larger than options.max_star; Quality: no
/// position raises the worst score).
struct VertexSmoothing {
  Refusal refusal = Refusal::None;
  int vertex = -1;
  int n_star = 0;            // tetrahedra around the vertex
  bool on_boundary = false;  // the vertex moves within its boundary plane (or on its curved shape)
  double old_quality = 0.0;  // worst dihedral score of the star at the current position
  double new_quality = 0.0;  // at `point` (== old_quality when nothing better was found)
  double old_size_cost = 0.0;  // Size: the cost at the current position ...
  double new_size_cost = 0.0;  // ... and at `point`
  Point3 point{0, 0, 0};     // the best position found
};

class VertexSmoother {
public:
  explicit VertexSmoother(const SmoothingOptions& options = {});

  /// The legality check and the search (changes nothing in the mesh). v must be a vertex of a live
  /// tetrahedron.
  const VertexSmoothing& find_position(const TetMesh& mesh, int v);
  /// Moves v to the position of the last find_position(mesh, v) (precondition: it was None (legal) and
  /// the mesh has not changed since; asserted, the star's orientation exactly re-checked) and
  /// transfers its attributes.
  void smooth(TetMesh& mesh, int v);
  /// Makes `plan`, a legal result of an earlier find_position on this mesh unchanged since, the
  /// position found again without searching (its vertex's star collected anew), so that
  /// smooth(mesh, plan.vertex) may follow: the caller that searched several vertices moves the best
  /// without a second search. Asserts that the star is the one the plan was found on.
  const VertexSmoothing& adopt_position(const TetMesh& mesh, const VertexSmoothing& plan);
  /// The tetrahedra of the last vertex's star (valid until the next call).
  const std::vector<int>& star() const { return star_; }
  const SmoothingOptions& options() const { return options_; }

private:
  bool collect_star(const TetMesh& mesh, int v);
  bool classify_boundary(const TetMesh& mesh, int v);
  double worst_score(const TetMesh& mesh, const Point3& p, double bound) const;
  bool admissible(const TetMesh& mesh, const Point3& p) const;
  Point3 in_plane(const Point3& p) const;

  SmoothingOptions options_;
  VertexSmoothing result_;
  std::vector<int> star_;        // tetrahedra holding the vertex
  std::vector<int> star_local_;  // the vertex's corner in each
  std::vector<int> link_;        // the other vertices of the star, each once
  std::vector<int> boundary_link_;  // the other vertices of the boundary faces at the vertex
  bool tags_agree_ = true;       // the boundary faces at the vertex have one tag
  int fixed_axis_ = -1;          // boundary vertex on a coordinate plane: the coordinate kept
  Point3 plane_[3]{};            // boundary vertex: three points of its plane (current position first)
  Point3 plane_u_{0, 0, 0}, plane_w_{0, 0, 0};  // orthonormal directions in it (curved: the tangent plane)
  std::vector<std::array<int, 3>> boundary_faces_;  // the boundary faces at the vertex (outward)
  int boundary_tag_ = 0;         // their tag (when tags_agree_)
  bool curved_ = false;          // the vertex moves on a Sphere or Cylinder (surface_)
  SurfaceShape surface_;         // that shape
  Point3 reference_{0, 0, 0};    // its centre, or the axis point nearest the vertex
  std::vector<Orientation> face_sides_;  // orient3d(boundary face k, reference_) at the start
};

/// can_X / X pair over a temporary smoother (allocates; the SliverRemover keeps a VertexSmoother).
VertexSmoothing can_smooth_vertex(const TetMesh& mesh, int v, const SmoothingOptions& options = {});
/// Precondition (asserted): can_smooth_vertex(mesh, v, options).refusal == None. Returns the plan.
VertexSmoothing smooth_vertex(TetMesh& mesh, int v, const SmoothingOptions& options = {});

}  // namespace evomesh::core3d
