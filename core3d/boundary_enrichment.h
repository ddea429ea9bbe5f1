// Boundary enrichment (paper section 7, eqs 12-13, figures 12-13): the boundary surface of a
// tetrahedral mesh is refined by bisecting boundary edges, and each new point is put on the true
// surface, or close to it, before the volume is enriched.
//
// Terms
//  - The fan of a boundary vertex v: the boundary faces holding v, in order around it (each edge of
//    the surface is shared by exactly two boundary faces on a valid mesh). Faces across a boundary
//    edge are found by rotating through the tetrahedra around it (no adjacency is stored).
//  - A crease is a boundary edge whose two faces carry different tags, or whose face normals differ
//    by more than SurfacePointOptions::salient_angle_deg (a salient edge). The creases through v cut
//    its fan into sectors (one sector, the whole fan, at a smooth vertex; several at a corner).
//  - The normal of v seen from face f is the normalized weighted sum of the unit normals of the faces
//    of f's sector (paper: "averaging the normals of the incident boundary faces"). The weight of a
//    face is, by SurfacePointOptions::weighting, its angle at v (the default, Thuermer and Wuethrich),
//    its area, 1, or Max's sin(angle) / (|e1| |e2|) (exact for vertices whose neighbours lie on a
//    sphere). Averaging per sector keeps one side of a crease from bending the other.
//
// Where the new point Q of edge x0-x1 goes (surface_split_point), in order:
//   0. either face carries a Faceted tag (the input's polyhedral surface kept, boundary_surface.h):
//      the chord midpoint, which lies on that face (and on the other face too: both hold the edge),
//      whatever the other tag is;
//   1. both faces carry the same tag and the tag an exact shape (TetMesh::surface, boundary_surface.h):
//      the chord midpoint projected on it;
//   2. the tags differ and both carry a shape: the point of their intersection nearest the chord
//      midpoint (plane-plane: the chord midpoint; plane-sphere and sphere-sphere: the nearest point of
//      their circle; a plane across a cylinder's axis: the circle; other pairs by Gauss-Newton);
//   3. otherwise the Hermite midpoint of eqs 12-13 from the mesh alone (hermite_edge_point), then,
//      where exactly one of the two tags has a shape, projected on it:
//        - every face of the sectors at both ends exactly coplanar with the edge's face (exact
//          orient3d; on both sides of a crease): the chord midpoint, so flat faces and straight
//          creases stay exactly flat and straight;
//        - a smooth edge: Gamma is the plane through the edge bisecting the dihedral angle of its two
//          faces, normal n = (x1 - x0) x (nA + nB) normalized; the vertex normals n0, n1 give the
//          tangents t_i = n_i x n (eq 12);
//        - a crease (figure 13's "corners or salient edges"): Gamma is the plane of one of its two
//          faces (a face whose tag is a Plane, else a side whose sectors are exactly flat, else the
//          side whose sector normals stay closest to its face normal), and the tangents are the
//          crease's own, t_i = nA_i x nB_i from the sector normals of the two sides, projected on
//          Gamma (where the two sides' normals are parallel, a crease fading out, the edge is
//          treated as smooth);
//        - then eq (13): with m_i = tan of the angle between t_i and the chord in Gamma,
//              Q = (x0 + x1) / 2 + c,   c = (m0 - m1) / 8 * n x (x1 - x0),
//          the midpoint of the cubic in Gamma through x0, x1 with tangents t0, t1. A tangent more
//          than atan(max_slope) off the chord (default 45 degrees) makes the cubic meaningless: the
//          chord midpoint is used.
//   4. when Q is off the chord and some half of a tetrahedron around the edge would not be positive
//      by the exact orient3d (can_split_edge in edge_split.h: a flat tetrahedron along the boundary
//      near the edge), the point goes 1/2, 1/4 or 1/8 of the way from the chord midpoint to Q, the
//      first that is legal, else to the chord midpoint.
// The placement says which case applied (SplitPlacement, reported as OperationEvent::detail).
//
// The driver (BoundaryEnricher), section 7: a boundary face is marked when its longest edge exceeds
// ratio (2) times its shortest (in the first pass only, by default: see below), or, when the mesh
// has rho and use_rho, when its longest edge exceeds boundary_factor times the mean rho of that
// edge's ends. The marked faces are ordered by aspect ratio
// (circumradius over inradius), largest first, and each in turn has its longest edge bisected
// (core3d/edge_split.h: both boundary faces on the edge and every tetrahedron around it split in two),
// the point placed as above. Where that edge is not also the longest edge of the face across it, the
// bisection would cut that face across a shorter edge, making a worse face; that face's longest edge
// is bisected first, and so on (Rivara's longest-edge propagation path: the lengths grow along it, so
// it ends at an edge that is the longest of both its faces). Without it, repeated passes never settle:
// on an icosphere of level 2 at rho 0.12 the worst ratio grew from 2.1 to 14 over 20 passes and
// 116,000 splits. A marked face already split by an earlier bisection no longer exists and is
// skipped. One pass is the paper's procedure; the driver marks again after each pass, up to
// max_passes, until no face is marked, but by the ratio rule only in the first ratio_passes passes:
// bisection does not make a needle's children less needle-like (its children are similar to it or
// flat), so the ratio rule repeated never settles on a stretched surface (an icosphere stretched 4x:
// faces still marked after 20 passes and 1,247 splits), while the size rule ends (every bisection
// shortens the longest edges). Then (enrich_surface_then_volume in enrichment.h) rho is
// recomputed on the boundary and spread by the Laplace solve, and the volume is enriched.
#pragma once

#include "common/operation_log.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace evomesh::core3d {

enum class NormalWeighting {
  Angle,    // the face's angle at the vertex
  Area,     // the face's area
  Uniform,  // 1
  Max,      // sin(angle) / (|e1| |e2|), e1 e2 the face's edges at the vertex (N. Max, 1999)
};

const char* to_string(NormalWeighting weighting);

struct SurfacePointOptions {
  double salient_angle_deg = 45.0;  // an edge whose face normals differ by more is a crease (a cube's
                                    // edges: 90; the icosahedron's: 41.8, smooth)
  NormalWeighting weighting = NormalWeighting::Angle;  // how vertex normals average face normals
  bool fit_normals = true;  // then tilted to the sphere through the vertex that best fits its
                            // fan's vertices (least squares: exact on a sphere and on a plane; a
                            // user's gmsh sphere r = 0.25 refined to 0.08 has its interface within
                            // 1.9e-3 of the sphere with the mean normals alone); false: the mean
  double max_slope = 1.0;  // a Hermite tangent more than atan(max_slope) off the chord (45 degrees):
                           // the chord midpoint instead
};

/// How a boundary split point was placed (surface_split_point), in the order tried.
enum class SplitPlacement {
  Faceted,            // the chord midpoint: a face on the edge has a Faceted tag
  ExactSurface,       // the chord midpoint projected on the tag's exact shape
  ShapeIntersection,  // on both exact shapes of the two tags meeting at the edge
  Flat,               // the chord midpoint: the faces around both ends are exactly coplanar (or two
                      // exactly flat sides meet at a straight crease)
  Hermite,            // eqs 12-13 in the plane bisecting the dihedral angle at the edge
  HermiteCrease,      // eqs 12-13 in the plane of one face of a crease, with the crease's tangents
  ChordSteep,         // a tangent too steep for the cubic: the chord midpoint
  PartInversion,      // the surface point would invert a tetrahedron: 1/2, 1/4 or 1/8 of the way
                      // from the chord midpoint to it, the largest that does not
  ChordInversion,     // even 1/8 of the way would: the chord midpoint
};
constexpr std::size_t kSplitPlacements = 9;  // the number of SplitPlacement values

/// "faceted", "exact surface", "shape intersection", "flat", "hermite", "hermite crease", "chord: tangent too
/// steep", "part way: would invert", "chord: would invert" (static strings, for
/// OperationEvent::detail).
const char* to_string(SplitPlacement placement);

struct SplitPoint {
  Point3 point{0, 0, 0};
  SplitPlacement placement = SplitPlacement::Flat;
};

// --- boundary surface queries --------------------------------------------------------------------

/// The unit outward normal of boundary face f ((v1 - v0) x (v2 - v0) normalized; 0 when degenerate).
Point3 boundary_face_normal(const TetMesh& mesh, int f);

/// The other boundary face on the boundary edge u-w of boundary face f (found by rotating through the
/// tetrahedra around the edge). Precondition (asserted): u and w are vertices of f.
int adjacent_boundary_face(const TetMesh& mesh, int f, int u, int w);

/// The two boundary faces on edge k of t; false (and -1, -1) for an interior edge.
bool edge_boundary_faces(const TetMesh& mesh, int t, int edge, int* face_a, int* face_b);

/// Whether the boundary edge between faces f and g is a crease: different tags, or face normals
/// differing by more than options.salient_angle_deg.
bool is_crease(const TetMesh& mesh, int f, int g, const SurfacePointOptions& options = {});

/// The unit normal at vertex v of boundary face f: the weighted mean of the unit normals of the faces
/// of f's sector of v's fan (see the header essay). Precondition: v is a vertex of f.
Point3 boundary_vertex_normal(const TetMesh& mesh, int f, int v, const SurfacePointOptions& options = {});

// --- eqs 12-13 -----------------------------------------------------------------------------------

/// The Hermite midpoint of eq (13) from tangents: the cubic in the plane Gamma (unit normal n, through
/// x0 and x1; n is made orthogonal to the chord first) with tangents t0 at x0 and t1 at x1 (projected
/// on Gamma; their length and sense do not matter) is evaluated half way:
///     Q = (x0 + x1) / 2 + (m0 - m1) / 8 * n x (x1 - x0),   m_i = tan(angle(t_i, x1 - x0)) in Gamma.
/// *ok is false (and the chord midpoint returned) when a tangent is more than atan(max_slope) off the
/// chord or degenerate.
Point3 hermite_midpoint_from_tangents(const Point3& x0, const Point3& x1, const Point3& t0, const Point3& t1, const Point3& n,
                                      double max_slope, bool* ok);

/// The same from the vertex normals n0, n1 (eq 12: t_i = n_i x n / |n_i x n|).
Point3 hermite_midpoint(const Point3& x0, const Point3& x1, const Point3& n0, const Point3& n1, const Point3& n, double max_slope,
                        bool* ok);

/// Case 3 of the header essay on boundary edge k of t, from the mesh alone (no exact shape, no
/// inversion check): Flat, Hermite, HermiteCrease or ChordSteep. `prefer_face`, when one of the two
/// faces of the edge, is the face whose plane is Gamma at a crease. Precondition: a boundary edge.
SplitPoint hermite_edge_point(const TetMesh& mesh, int t, int edge, const SurfacePointOptions& options = {}, int prefer_face = -1);

/// The point of both surfaces a and b nearest `near` (case 2 of the essay); *ok false (near returned)
/// when a shape is None or Faceted (no geometry to intersect), the surfaces do not meet near there, or Gauss-Newton does not converge.
Point3 shape_intersection_point(const SurfaceShape& a, const SurfaceShape& b, const Point3& near, bool* ok);

/// Where the new vertex goes when boundary edge k of t is split (the header essay, cases 0-4). Changes
/// nothing. The point is a legal split point (can_split_edge == None) unless even the chord
/// midpoint is not (a tetrahedron around the edge already flat to rounding): callers check. Precondition
/// (asserted): a boundary edge.
SplitPoint surface_split_point(const TetMesh& mesh, int t, int edge, const SurfacePointOptions& options = {});

// --- the driver ----------------------------------------------------------------------------------

struct BoundaryEnrichmentOptions {
  double ratio = 2.0;             // a face is marked when its longest edge exceeds ratio * shortest
  int ratio_passes = 1;           // ... in the first ratio_passes passes only (the paper's one)
  bool use_rho = true;            // ... or, when the mesh has rho, when its longest edge exceeds
  double boundary_factor = 1.35;  //     boundary_factor * the mean rho of that edge's ends (the
                                  //     volume Enricher's boundary rule)
  double guard_fraction = 0.05;   // with rho: no edge shorter than 2 guard_fraction * rho is split
                                  // (TooSmall), as in the volume Enricher
  int max_passes = 50;            // marking passes (1: the paper's single pass); each marks afresh
  std::size_t max_splits = 1000000;  // cap on the splits of one run
  SurfacePointOptions surface;    // where the new points go
};

/// Whether boundary face f is marked for refinement under the options (the essay's rule; by_ratio
/// false leaves the ratio rule out, as in the passes after ratio_passes).
bool is_marked_face(const TetMesh& mesh, int f, const BoundaryEnrichmentOptions& options = {}, bool by_ratio = true);

/// Puts back on its exact shape every boundary vertex of one tag that lies off it (a split point
/// that fell back part way or to the chord because the exact point would have inverted a
/// tetrahedron, PartInversion / ChordInversion): it moves to project_to_surface when every
/// tetrahedron of its star stays Positive by the exact orient3d and the star's worst dihedral score
/// (vertex_smoothing.h: min(smallest, (180 - largest) / 2)) stays at least min(before, floor_deg).
/// Vertices on two tags, on tags without a shape or Faceted, or within 1e-12 of the shape are left
/// alone. Run
/// after the volume around them was refined or reshaped (the 3D cycle does after its enrichment),
/// when the move that was refused at the split may have become valid. Returns the vertices moved.
std::size_t snap_to_exact_surfaces(TetMesh& mesh, double floor_deg = 10.0);

class BoundaryEnricher {
public:
  /// Marks the first pass. With use_rho and mesh.has_rho(), rho must be positive at every boundary
  /// vertex (asserted).
  BoundaryEnricher(TetMesh& mesh, const BoundaryEnrichmentOptions& options = {}, OperationObserver* observer = nullptr,
                   const char* stage = "boundary");
  /// One bisection attempt (OperationKind::BoundarySplit, applied, or refused as TooSmall), or Done.
  StepStatus step();
  void run();
  std::size_t n_splits() const { return n_splits_; }
  std::size_t n_refused() const { return n_refused_; }
  /// Passes begun so far (the first is begun by the constructor when something is marked).
  int n_passes() const { return n_passes_; }
  /// Splits whose point was placed by `placement`.
  std::size_t n_placed(SplitPlacement placement) const { return placed_[static_cast<std::size_t>(placement)]; }

private:
  struct Marked {
    double aspect;            // circumradius / inradius when marked
    int face;
    std::array<int, 3> v;     // the face's vertices when marked (a later change makes it stale)
  };
  bool mark();  // begins a pass; false when nothing is marked or the pass limit is reached
  int terminal_face(int f, int* u, int* w) const;  // the end of f's longest-edge path, its edge u-w
  StepStatus split(int f, int u, int w);

  TetMesh& mesh_;
  BoundaryEnrichmentOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  std::vector<Marked> marked_;
  std::size_t next_ = 0;
  int n_passes_ = 0;
  std::size_t n_splits_ = 0;
  std::size_t n_refused_ = 0;
  std::array<std::size_t, kSplitPlacements> placed_{};
  std::vector<int> new_tets_;
};

}  // namespace evomesh::core3d
