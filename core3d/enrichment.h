// Mesh enrichment to the length density rho in 3D (paper sections 3 and 7): Delaunay refinement by
// point insertion through the constrained cavity (core3d/vertex_insert.h), boundary edge splits
// (core3d/edge_split.h), then sliver removal (core3d/sliver_removal.h). The 3D counterpart of
// core2d/enrichment.h.
//
// What is refined, worst first (a priority queue keyed by how far each element is from its target):
//   - a boundary edge longer than boundary_factor * rho (rho the mean of its two ends) is split
//     (before any tetrahedron), the new point on the true surface: on the tag's exact shape where one
//     is set, else by Hermite interpolation (section 7, eqs 12-13: surface_split_point in
//     core3d/boundary_enrichment.h, whose placement each event's detail names);
//   - a tetrahedron is too large when its circumradius exceeds size_factor * rho * sqrt(6) / 4
//     (rho sqrt(6)/4 is the circumradius of the regular tetrahedron of edge rho; rho here is the mean
//     of its four vertices) and its longest edge exceeds size_edge_factor * size_factor * rho: a
//     tetrahedron large by its circumradius only (edges near rho, a flattened shape) is a question of
//     shape, left to the radius-edge bound and the sliver remover; refined for size, its circumcenter
//     lands beside vertices already at spacing rho, and the cycle's coarsening takes it out again
//     (without the edge test a zero-motion 3D cycle collapsed ~8,000 edges and inserted ~6,000 points
//     per cycle on the sphere in its box; with it, and the coarsening's short-edge mark, 65 and 41
//     once settled: tests/core3d/dynamic_cycle_test.cpp, and the README's endurance section);
//   - a tetrahedron is badly shaped when circumradius / shortest edge exceeds max_radius_edge
//     (default 2, Shewchuk's bound for 3D Delaunay refinement).
// How a tetrahedron is refined (the placements: core3d/point_placement.h): its circumcenter c is
// located by a walk from it (locate_point). When the walk leaves the domain (Outside, through a
// boundary face), the longest edge of that boundary face is split instead, when that edge is longer
// than outside_split_fraction * rho (else the attempt is refused, OutsideDomain: a flat tetrahedron
// on the boundary has a far circumcenter and splitting for it cascades along the boundary); a point
// on a vertex is refused (TooSmall). Otherwise the cavity of c is found; when c lies in the
// diametral ball of a boundary face of its cavity (it encroaches on it, Shewchuk), that face's
// longest edge is split instead (same length rule, else Encroachment); else c is inserted, unless
// it would be closer than guard_fraction * rho to a vertex of its cavity (the termination guard,
// refused as TooSmall), or closer than delaunay_guard (0.5) times the circumradius to one (TooSmall:
// in a Delaunay mesh every vertex of the cavity is at least the circumradius away; the cycle's
// meshes are not Delaunay after their moves, collapses and smoothing, and such points cascaded). A
// too-large tetrahedron whose circumcenter is refused as OutsideDomain or
// Encroachment gets its centroid instead (centroid_fallback) when its longest edge exceeds
// size_factor * rho (a flat one, large only by its circumradius, is left to sliver removal: its
// centroid would make flatter ones). A circumcenter farther than 1e4 edge lengths from its
// tetrahedron is taken as outside without a walk. The centroid, a quarter of the height from each
// face, is not tested for encroachment. Like the 2D guard, a tetrahedron whose shortest edge is
// below guard_fraction * rho is not refined for shape, and no boundary edge shorter than 2
// guard_fraction * rho is split. max_insertions caps insertions plus splits.
//
// Delaunay refinement leaves slivers (flat tetrahedra of good radius-edge ratio); when the queue is
// empty the driver runs a SliverRemover on the mesh (unless remove_slivers is false), then moves the
// vertices whose edges are far from rho nearer it (core3d/size_smoothing.h, unless smooth_to_rho is
// false; without the sliver removal right after the refinement: the 3D refine recipe removes the
// slivers in a stage of its own, after it).
//
// The driver is resumable: step() makes exactly one elementary attempt (an insertion, a boundary
// split, or one sliver-removal attempt, applied or refused) and reports it to the observer; run()
// loops over step(): enrichment, then sliver removal, then smoothing to rho.
#pragma once

#include "common/element_quality.h"
#include "common/operation_log.h"
#include "core3d/boundary_enrichment.h"
#include "core3d/size_smoothing.h"
#include "core3d/sliver_removal.h"
#include "core3d/length_density.h"
#include "core3d/tet_mesh.h"
#include "core3d/vertex_insert.h"

#include <array>
#include <cstdint>
#include <memory>
#include <queue>
#include <vector>

namespace evomesh::core3d {

struct EnrichmentOptions {
  double size_factor = 1.2;       // too large when R > size_factor * rho * sqrt(6) / 4
  double size_edge_factor = 1.2;  // ... and the longest edge > size_edge_factor * size_factor * rho
                                  // (0: the circumradius alone, the rule before)
  double boundary_factor = 1.35;  // a boundary edge longer than boundary_factor * rho is split
  double max_radius_edge = 2.0;   // shape bound: R / shortest edge > this (Shewchuk)
  double guard_fraction = 0.05;   // termination guard, relative to rho (see above)
  double delaunay_guard = 0.5;    // a circumcenter closer than this times its circumradius to a
                                  // vertex of its cavity is refused (the mesh is not Delaunay there)
  double outside_split_fraction = 0.9;  // for a point outside, split the face's longest edge only
                                        // when it is longer than this times rho (else OutsideDomain)
  std::size_t max_insertions = 100000000;  // hard cap on insertions plus boundary splits
  bool split_encroached = true;   // a point in the diametral ball of a boundary face of its cavity
                                  // splits that face's longest edge instead (same length rule)
  bool centroid_fallback = true;  // a tetrahedron with an edge above size_factor * rho whose
                                  // circumcenter is refused (outside, encroaching) gets its centroid
  bool remove_slivers = true;     // run the SliverRemover when refinement is done
  SliverRemovalOptions sliver;    // its options
  bool smooth_to_rho = true;      // then the SizeSmoother (core3d/size_smoothing.h)
  SizeSmoothingOptions size;      // its options
  SurfacePointOptions surface;    // where a boundary split puts its point (boundary_enrichment.h)
};

/// The size test of a tetrahedron of quality q whose corners' mean rho is rho: the smaller of
/// circumradius / (size_factor rho sqrt(6) / 4) and longest edge / (size_edge_factor size_factor
/// rho) (the circumradius alone when size_edge_factor is 0); too large when above 1.
double tetrahedron_size_ratio(const TetrahedronQuality& q, double rho, const EnrichmentOptions& options);

class Enricher {
public:
  /// rho must be set on every vertex (TetMesh::set_rho) and positive.
  Enricher(TetMesh& mesh, const EnrichmentOptions& options = {}, OperationObserver* observer = nullptr, const char* stage = "enrich");
  StepStatus step();
  void run();
  /// Whether refinement is over and sliver removal has begun.
  bool removing_slivers() const { return slivers_ != nullptr; }
  std::size_t n_insertions() const { return n_insertions_; }
  std::size_t n_boundary_splits() const { return n_boundary_splits_; }
  std::size_t n_refused() const { return n_refused_; }
  /// Boundary splits whose point was placed by `placement` (surface_split_point).
  std::size_t n_placed(SplitPlacement placement) const { return placed_[static_cast<std::size_t>(placement)]; }
  /// The sliver remover (null before sliver removal began).
  const SliverRemover* sliver_remover() const { return slivers_.get(); }
  /// Whether sliver removal is over and the smoothing to rho has begun.
  bool smoothing_to_rho() const { return sizes_ != nullptr; }
  /// Vertices moved by the smoothing to rho so far.
  std::size_t n_size_moves() const { return sizes_ ? sizes_->n_moves() : 0; }
  /// The size bound of tetrahedron t: size_factor * (mean rho) * sqrt(6) / 4.
  double size_bound(int t) const;
  /// tetrahedron_size_ratio of tetrahedron t.
  double size_ratio(int t) const;

private:
  struct Entry {
    double priority;
    int element;               // tetrahedron, or boundary face for a boundary edge
    bool boundary_edge;
    std::array<int, 4> v;      // the tetrahedron's vertices, or the edge's ends (v[0], v[1])
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };
  double tet_priority(int t, double* circumradius) const;
  void push_tet(int t);
  void push_boundary_edges_of_face(int f);
  void push_around(const std::vector<int>& tets);
  StepStatus split_boundary_edge(int face, int u, int v, const Point3* tried_point, double tried_radius);
  StepStatus split_longest_edge(int face, const Point3& tried_point, double tried_radius);
  StepStatus refine_tet(int t);
  StepStatus refine_at(int t, const Point3& p, bool centroid);
  StepStatus centroid_or_refuse(int t, bool centroid, Refusal why, const Point3& p, double radius, const std::array<std::int64_t, 4>& ids);
  StepStatus refuse(OperationKind kind, Refusal why, const Point3& p, double radius, const std::array<std::int64_t, 4>& ids);

  TetMesh& mesh_;
  EnrichmentOptions options_;
  OperationObserver* observer_;
  const char* stage_;
  CavityInserter inserter_;
  std::priority_queue<Entry> queue_;
  std::unique_ptr<SliverRemover> slivers_;
  std::unique_ptr<SizeSmoother> sizes_;
  std::vector<int> new_tets_;
  std::size_t n_insertions_ = 0;
  std::size_t n_boundary_splits_ = 0;
  std::size_t n_refused_ = 0;
  std::array<std::size_t, kSplitPlacements> placed_{};
};

/// What enrich_surface_then_volume did.
struct SurfaceThenVolumeReport {
  std::size_t boundary_splits = 0;  // by the BoundaryEnricher
  int boundary_passes = 0;
  LaplaceReport density;            // the rho solve
  std::size_t insertions = 0;       // by the volume Enricher
  std::size_t volume_boundary_splits = 0;
};

/// Section 7 in order: the boundary surface is enriched (BoundaryEnricher with `boundary`), rho is
/// recomputed on the boundary and spread through the volume by the Laplace solve
/// (compute_boundary_density: it replaces any rho the mesh had), then the volume is enriched (Enricher
/// with `volume`, sliver removal included when volume.remove_slivers). Every attempt goes to the
/// observer (stages "boundary", "enrich", "sliver").
SurfaceThenVolumeReport enrich_surface_then_volume(TetMesh& mesh, const BoundaryEnrichmentOptions& boundary = {},
                                                   const EnrichmentOptions& volume = {}, OperationObserver* observer = nullptr);

}  // namespace evomesh::core3d
