// What the generic drivers of common/ reach for a TriMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the planar operators and hooks, one entry per need. Only declarations
// here (the operators' own headers include this one); core2d/mesh_traits.cpp defines the hooks.
#pragma once

#include "common/boundary_motion.h"
#include "common/coarsening.h"
#include "common/coarsening_marker.h"
#include "common/cycle_stage.h"
#include "common/length_density.h"
#include "common/operation_log.h"
#include "common/simplex_mesh.h"
#include "core2d/boundary_curve.h"
#include "core2d/tri_mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <unordered_map>
#include <vector>

namespace evomesh::core2d {

/// Elements per unit of measure / rho^dim in a mesh refined to rho (MeshTraits::kElementsPerDensityUnit).
inline constexpr double kElementsPerDensityUnit2 = 2.5;
class ResolvedBoundaryMotion;  // core2d/boundary_motion.h
struct CollapseOptions;        // core2d/edge_collapse.h
class EdgeCollapser;           // core2d/edge_collapse.h
class DelaunaySwapper;         // core2d/delaunay_swaps.h
struct BoundaryEnrichmentOptions;  // core2d/boundary_enrichment.h
class BoundaryEnricher;
struct EnrichmentOptions;      // core2d/enrichment.h
class Enricher;
}  // namespace evomesh::core2d

namespace evomesh {

template <>
struct MeshTraits<core2d::TriMesh> {
  using Mesh = core2d::TriMesh;

  // --- movement (common/mesh_motion.h) ---
  /// Which boundary vertex takes which motion and slides along which curve (core2d/boundary_motion.h).
  using ResolvedBoundaryMotion = core2d::ResolvedBoundaryMotion;
  /// The exact boundary shapes that follow rigid motions: the mesh's curves.
  using Shapes = std::vector<core2d::BoundaryCurve>;
  static Shapes shapes(const Mesh& mesh) { return mesh.curves(); }
  /// The curves of the stage start carried to parameter s (core2d::moved_curve).
  static void move_shapes(Mesh& mesh, const Shapes& start, const BoundaryMotion& motion, double s);

  // --- the length density (common/length_density.h) ---
  /// visit(a, b) once for every constrained edge (boundary and interfaces), in edge order (from, to
  /// of its first halfedge).
  static void for_each_constrained_edge(const Mesh& mesh, const std::function<void(int, int)>& visit);
  /// The P1 Laplace solve of rho inside (the cotangent matrix), the rho of `on_boundary` vertices the
  /// Dirichlet data.
  static LaplaceReport solve_density_interior(Mesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options);

  // --- coarsening (common/coarsening.h) ---
  using CollapseOptions = core2d::CollapseOptions;
  static CollapseOptions default_collapse();
  struct FeatureOptions {};  // the planar boundary classification is the mesh's own (corners, curves)
  static constexpr double kCoarseningSizeFactor = 0.9;
  static constexpr double kCycleCoarseningSizeFactor = 0.8;  // (core2d/coarsening.h)
  static constexpr int kFirstCycleSettleRounds = 6;  // (common/dynamic_cycle.h)
  // DensitySource::Input: rho = (mean length of a vertex's edges) / this, so that a mesh made to rho
  // reads back as rho: a triangle mesh refined to a uniform rho has a mean edge length of 0.98 rho (the square at 0.05).
  static constexpr double kMeanEdgePerRho = 1.0;
  // estimated_elements (common/length_density.h): triangles per unit of area / rho^2 in a mesh
  // refined to rho (the equilateral triangle's 4 / sqrt(3) = 2.31 would be an exact tiling; refine
  // makes 2.4-2.7: gmsh's graded channel at its own rho and at 0.02, the inclusion at 0.01).
  static constexpr double kElementsPerDensityUnit = core2d::kElementsPerDensityUnit2;
  using EdgeCollapser = core2d::EdgeCollapser;
  static CoarseningMarker<Mesh> size_marker(double size_factor, double short_edge_factor);
  /// A queued triangle is the same when its vertices are, in the same cyclic order (OpenMesh may
  /// start a face at another halfedge after a collapse nearby).
  static bool same_element(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    for (int s = 0; s < 3; ++s)
      if (a[0] == b[s] && a[1] == b[(s + 1) % 3] && a[2] == b[(s + 2) % 3]) return true;
    return false;
  }

  // --- the dynamic cycle (common/dynamic_cycle.h) and static adaptation (common/static_adaptation.h) ---
  static constexpr double kCoarsenAngleDeg = 20.0;  // the marker's quality bound: the smallest angle
  /// Whether vertex v is locked (kept or frozen: core2d/tri_mesh.h).
  static bool is_kept(const Mesh& mesh, int v) { return mesh.is_kept(mesh.vertex_handle(v)); }
  /// A vertex of a rigid boundary the cycle keeps (keep_rigid_surfaces): frozen (a boundary edge is
  /// never swapped in 2D; frozen ends are never split).
  static void set_surface_kept(Mesh& mesh, int v, bool kept) { mesh.set_frozen(mesh.vertex_handle(v), kept); }
  static bool is_surface_kept(const Mesh& mesh, int v) { return mesh.is_frozen(mesh.vertex_handle(v)); }
  static void set_kept(Mesh& mesh, int v) { mesh.set_kept(mesh.vertex_handle(v), true); }
  /// 3D removes the slivers left on a kept surface; a triangle with three kept corners has none.
  static std::size_t remove_kept_surface_slivers(Mesh&, double) { return 0; }
  /// Where the drivers compact (see common/dynamic_cycle.h): the cycle after coarsening (and after
  /// enrichment), static adaptation after each pass only.
  static constexpr bool kCycleCompactsAfterCoarsening = true;
  static constexpr bool kAdaptationCompactsBeforeEnrichment = false;
  /// The swap stage: Delaunay swaps (nothing to choose).
  struct SwapOptions {};
  using Swapper = core2d::DelaunaySwapper;
  /// allow_insertion: the pipelines' slivers stage (3D: sliver removal inserts and smooths as its
  /// options say); otherwise swaps only.
  static std::unique_ptr<Swapper> make_swapper(Mesh& mesh, const SwapOptions& options, OperationObserver* observer, const char* stage,
                                               bool allow_insertion = false);
  /// What a swap stage reports besides its swaps and refusals (common/pipeline.h).
  static std::size_t swap_insertions(const Swapper& swapper);
  static std::vector<std::pair<std::string, std::size_t>> swap_details(const Swapper& swapper);
  /// The pipelines' recipes (common/pipeline.h).
  static void refine_recipe(PipelineOptions<Mesh>& options);
  static void swap_recipe(PipelineOptions<Mesh>& options);
  /// The boundary stage: stretched boundary edges split (core2d/boundary_enrichment.h), judged
  /// against the boundary edge lengths when the move began (by the stable ids of their vertices).
  using BoundaryEnrichmentOptions = core2d::BoundaryEnrichmentOptions;
  using BoundaryEnricher = core2d::BoundaryEnricher;
  using BoundaryReference = std::unordered_map<std::uint64_t, double>;
  static BoundaryReference boundary_reference(const Mesh& mesh);
  static std::unique_ptr<BoundaryEnricher> make_boundary_enricher(Mesh& mesh, const BoundaryEnrichmentOptions& options,
                                                                  const BoundaryReference& before, OperationObserver* observer,
                                                                  const char* stage);
  /// The cycle's boundary stage options: the defaults.
  static BoundaryEnrichmentOptions cycle_boundary_options();
  /// The enrich stage: CPI or Voronoi-segment insertion (core2d/enrichment.h).
  using EnrichmentOptions = core2d::EnrichmentOptions;
  using Enricher = core2d::Enricher;
  static std::unique_ptr<Enricher> make_enricher(Mesh& mesh, const EnrichmentOptions& options, OperationObserver* observer, const char* stage);
  static EnrichmentCounts enrichment_counts(const Enricher& enricher);
  static void after_enrichment(Mesh&) {}
  /// The cycle's marker (common/coarsening_marker.h): a triangle is unchanged since the move while
  /// its area is (to 1e-12); its quality is its smallest angle.
  static ElementSnapshot<2> snapshot(const Mesh& mesh, int f);
  static bool unchanged_since_move(const ElementSnapshot<2>& moved, const Mesh& mesh, int f);
  static double min_angle_deg(const Mesh& mesh, int f);
};

}  // namespace evomesh
