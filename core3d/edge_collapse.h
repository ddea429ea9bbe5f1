// Edge collapse in a tetrahedral mesh: the coarsening operation of paper section 2 ("the ring of
// tetrahedra incident to the candidate edge ... disappears from the mesh"), the 3D counterpart of
// core2d/edge_collapse.h, with the same names and API shape.
//
//   the edge v0-v1 seen end on, its ring r0..r3          after the collapse: v0 and the ring go;
//   (tetrahedra (v0 v1 r_i r_i+1))                        every other tetrahedron of v0 now uses v1,
//                                                          which sits at `position` (its own place,
//          r1-------r2                 r1-------r2         or the edge's midpoint)
//          / \     / \                 / \     / \ .
//         /   \   /   \               /   \   /   \ .
//       r0---v0-v1----r3            r0-----v1'-----r3
//
// The names: a collapse removes vertex `removed` (v0) and keeps `survivor` (v1). Each ring tetrahedron
// (v0 v1 x y) goes; its two faces off the edge, (v0 x y) and (v1 x y), become one face (v1 x y), so
// the neighbours across them (tetrahedra or boundary faces) are glued together. Every tetrahedron of
// v0's star outside the ring keeps its slot and its neighbours, with v0 replaced by v1 in place
// (TetMesh::set_tet_vertex). Boundary faces (v0 v1 x) on a collapsed boundary edge are removed. On an
// interface the stars hold both sides (vertex_star steps across), so an interface edge collapses on
// both sides at once and both faces of each pair on it go; its vertices obey the boundary rules.
//
// Validity (can_collapse_edge, which changes nothing; every decision exact or combinatorial):
//   - boundary rules, on the classification of core3d/features.h: a corner never moves or goes; a
//     surface vertex goes only along a boundary edge of its surface (onto a vertex of the same tag
//     surface: its faces have one tag, and it has no feature edge to cross), a feature vertex only
//     along one of its feature edges, and in both cases the survivor stays where it is; an interior
//     vertex may go onto a boundary vertex, which stays; an interior edge joining two boundary
//     vertices is never collapsed (it would pinch the domain). Refusal::Boundary.
//   - topology: the link condition of Dey, Edelsbrunner et al. for 3-manifolds with boundary, with a
//     "ghost" vertex joined to every boundary face (so the boundary is a closed link too): the
//     vertices, edges and triangles common to the links of v0 and v1 must be exactly those of the
//     link of the edge (the ring's vertices and edges, plus the ghost and its edges for a boundary
//     edge; the edge's link has no triangles). This refuses collapses that would pinch the domain,
//     glue two faces, or duplicate a tetrahedron. A feature vertex whose two feature neighbours are
//     already joined by a feature edge (a feature loop of three) is refused too. Refusal::Topology.
//   - boundary shape (curved surfaces): every changed boundary face's normal turns by at most
//     max_normal_turn_deg, and the removed vertex lies within hausdorff (a distance) and within
//     hausdorff_ratio times the longest new edge of the new surface (a surface vertex: of the new
//     faces; a feature vertex: of the new feature edge u-v1, as the 2D curve rule). A flat face stays flat: both are 0. Refusal::Boundary.
//   - geometry: every tetrahedron that survives with a moved or replaced corner is positive by the
//     exact orient3d. Refusal::Inversion.
//   - quality: the changed tetrahedra after the collapse must have every dihedral angle at least
//     min_dihedral_deg and radius ratio R/r at most max_radius_ratio, unless the tetrahedra they
//     replace (the changed ones and the ring) were already at least as bad in that measure; with
//     max_edge_factor, no edge of the survivor that the collapse creates or changes may be longer
//     than max_edge_factor times the mean rho of its ends. Refusal::Quality.
//
// Attributes (STYLE rule 9, common/field_set.h's transfer_on_collapse, shared with 2D): at its own
// place the survivor keeps its rho and fields; at the midpoint rho and the Interpolate fields are
// the mean of the two ends (exact for a linear field), the other rules keep the survivor's value
// (a MoveWithVertex value moves with its vertex). Regions stay with the tetrahedra, tags with the
// boundary faces.
//
// Scratch: the functions take an optional CollapseScratch; a driver keeps one so that a collapse
// allocates nothing once warm (without one, each call allocates its own).
#pragma once

#include "common/operation_log.h"
#include "core3d/features.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace evomesh::core3d {

struct CollapseOptions {
  double min_dihedral_deg = 10.0;     // no changed tetrahedron gets a dihedral angle below this ...
  double max_radius_ratio = 20.0;     // ... or a radius ratio R/r above this (3 is the regular one),
                                      // unless the tetrahedra it replaces were already as bad (on the
                                      // box coarsened 0.1 -> 0.25 these leave 11-157 degrees after
                                      // the swaps, against 6-167 at 5 degrees and R/r 60, for the
                                      // same count)
  double max_normal_turn_deg = 20.0;  // a changed boundary face's normal turns by at most this
  double hausdorff = std::numeric_limits<double>::infinity();  // the removed boundary vertex's
                                      // distance from the new surface, at most this (the Coarsener
                                      // sets 1e-3 of the domain's diagonal when this is infinite) ...
  double hausdorff_ratio = 0.1;       // ... and at most this times the longest new boundary edge
  bool allow_midpoint = true;         // two interior vertices may meet at the edge's midpoint
  double max_edge_factor = 0.0;       // when > 0 and the mesh has rho: no edge the collapse creates
                                      // or stretches is longer than this times the mean rho of its
                                      // ends (so enrichment does not undo the coarsening; the
                                      // Coarsener sets it, see coarsening.h); 0: no length bound
};

/// The worst measures of the tetrahedra a collapse changes, after it.
struct CollapseQuality {
  double min_dihedral_deg = 0.0;  // smallest dihedral angle
  double max_radius_ratio = 0.0;  // largest R / r
};

/// One planned collapse: `removed` goes, `survivor` stays at `position`.
struct CollapsePlan {
  int removed = -1;
  int survivor = -1;
  Point3 position{0, 0, 0};
  CollapseQuality after;  // the measures of the changed tetrahedra after the collapse
};

/// Reusable buffers of the collapse functions (contents are internal).
struct CollapseScratch {
  std::vector<int> star0, star1, ring, faces0, faces1, edge_faces;
  std::vector<int> link_vertices0, link_vertices1, link_vertices_edge, common_vertices;
  std::vector<std::uint64_t> link_edges0, link_edges1, link_edges_edge, common_edges;
  std::vector<std::array<int, 3>> link_triangles0, link_triangles1, common_triangles;
  std::vector<unsigned> stamp;
  unsigned current = 0;
  struct RingLink {
    int n0, back0, n1, back1;  // across (v0 x y) and across (v1 x y); back: their face towards the ring
    int x, y;
  };
  std::vector<RingLink> ring_links;
  std::vector<int> changed_tets, star_survivor;  // the element fields' patch (collapse_edge)
  // plan_collapse tries one edge up to three ways on an unchanged mesh: the stars and link vertices
  // of the pair (cached0, cached1) stay valid while `cache_valid` (set and cleared there only).
  bool cache_valid = false;
  int cached0 = -1, cached1 = -1;
  int cached_link = -1;  // the link condition of the cached pair (symmetric): -1 not yet tested, 0 fails, 1 holds
  bool links_built = false;  // link_vertices0/1 are those of star0/1 (built only for the link condition)
  // The stars of the vertices of one element, kept while the Coarsener plans its edges (its six
  // edges share four vertices): on between EdgeCollapser::begin_element and the next apply.
  struct CachedStar {
    int vertex = -1;
    std::vector<int> star, faces;
  };
  std::array<CachedStar, 4> star_cache;
  int n_star_cache = 0;
  bool star_cache_on = false;
  std::vector<unsigned> vertex_stamp;  // per vertex slot: the length test's marks
  unsigned vertex_current = 0;
};

/// The tetrahedra holding vertex v (its star), found from its seed across the faces holding v and
/// across the interfaces at v (to the twin's tetrahedron: the star of an interface vertex holds both
/// sides); true when v is a boundary or interface vertex (a face of the star holding v is a boundary
/// face). `faces` (when given) receives those boundary faces, both faces of an interface pair.
bool vertex_star(const TetMesh& mesh, int v, std::vector<int>& star, std::vector<int>* faces = nullptr, CollapseScratch* scratch = nullptr);

/// The legality check for collapsing `removed` into `survivor` placed at `position` (changes
/// nothing); the two must be joined by an edge (Topology otherwise). On success stores the measures
/// of the changed tetrahedra in *after.
Refusal can_collapse_edge(const TetMesh& mesh, const BoundaryFeatures& features, int removed, int survivor, const Point3& position,
                          const CollapseOptions& options, CollapseQuality* after = nullptr, CollapseScratch* scratch = nullptr);

/// Chooses how to collapse edge k of tetrahedron t (corners tet_edge_vertices[k], as in
/// core3d/edge_swap.h): both directions and (for two interior vertices) the midpoint, keeping the
/// valid candidate whose changed tetrahedra have the largest smallest dihedral angle. Returns the
/// refusal of the most telling candidate when none is valid (the first that is not Boundary).
Refusal plan_collapse(const TetMesh& mesh, const BoundaryFeatures& features, int t, int edge, const CollapseOptions& options, CollapsePlan* plan,
                      CollapseScratch* scratch = nullptr);

/// Performs a plan made by plan_collapse or checked by can_collapse_edge (asserted, without the
/// quality and boundary-shape bounds). Updates `features` (core3d/features.h), deletes the removed
/// vertex (its slot stays until TetMesh::compact()) and returns the survivor; `changed`, when given,
/// receives the tetrahedra holding the survivor afterwards (for check_local and the driver's queue).
int collapse_edge(TetMesh& mesh, BoundaryFeatures& features, const CollapsePlan& plan, std::vector<int>* changed = nullptr,
                  CollapseScratch* scratch = nullptr);

/// The edge collapse as the coarsening driver (common/coarsening.h) uses it: the six edges of a
/// tetrahedron (local edge k: corners tet_edge_vertices[k]), planned by plan_collapse and applied by
/// collapse_edge, with the boundary classification (computed once, kept current by every collapse)
/// and the scratch buffers they share.
class EdgeCollapser {
public:
  using Plan = CollapsePlan;
  static constexpr int kEdgesPerElement = 6;
  template <class CoarseningOptions>
  EdgeCollapser(TetMesh& mesh, const CoarseningOptions& options)
      : mesh_(mesh), options_(options.collapse), features_(mesh, options.features) {}
  std::array<int, 2> edge(int t, int k) const;
  /// The plans that follow, until apply, are of the edges of one element on an unchanged mesh: they
  /// share its vertices' stars.
  void begin_element() {
    scratch_.n_star_cache = 0;
    scratch_.star_cache_on = true;
  }
  Refusal plan(int t, int k, Plan* plan) { return plan_collapse(mesh_, features_, t, k, options_, plan, &scratch_); }
  int removed(const Plan& plan) const { return plan.removed; }
  int survivor(const Plan& plan) const { return plan.survivor; }
  Point3 position(const Plan& plan) const { return plan.position; }
  /// Collapses; `changed` receives the tetrahedra holding the survivor afterwards; `ring_ids` (when
  /// given) the vertex ids of the ring of tetrahedra around the edge, 4 per tetrahedron, taken before.
  void apply(int t, int k, const Plan& plan, std::vector<int>& changed, std::vector<std::int64_t>* ring_ids);
  /// The boundary classification, as kept by the collapses so far.
  const BoundaryFeatures& features() const { return features_; }

private:
  TetMesh& mesh_;
  CollapseOptions options_;
  BoundaryFeatures features_;
  CollapseScratch scratch_;
  std::vector<int> ring_;
};

}  // namespace evomesh::core3d
