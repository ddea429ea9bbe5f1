// What the generic drivers of common/ reach for a TetMesh beyond the simplex-mesh interface
// (common/simplex_mesh.h): the tetrahedral operators and hooks, one entry per need. Only
// declarations here (the operators' own headers include this one); core3d/mesh_traits.cpp defines
// the hooks.
#pragma once

#include "common/boundary_motion.h"
#include "common/coarsening.h"
#include "common/coarsening_marker.h"
#include "common/cycle_stage.h"
#include "common/length_density.h"
#include "common/operation_log.h"
#include "common/simplex_mesh.h"
#include "core3d/tet_mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace evomesh::core3d {

/// Elements per unit of measure / rho^dim in a mesh refined to rho (MeshTraits::kElementsPerDensityUnit).
inline constexpr double kElementsPerDensityUnit3 = 14.0;
class ResolvedBoundaryMotion;      // core3d/boundary_motion.h
struct CollapseOptions;            // core3d/edge_collapse.h
struct FeatureOptions;             // core3d/features.h
class EdgeCollapser;               // core3d/edge_collapse.h
struct SliverRemovalOptions;       // core3d/sliver_removal.h
class SliverRemover;
struct BoundaryEnrichmentOptions;  // core3d/boundary_enrichment.h
class BoundaryEnricher;
struct EnrichmentOptions;          // core3d/enrichment.h
class Enricher;
}  // namespace evomesh::core3d

namespace evomesh {

template <>
struct MeshTraits<core3d::TetMesh> {
  using Mesh = core3d::TetMesh;

  // --- movement (common/mesh_motion.h) ---
  /// Which boundary vertex takes which motion and slides along which wall (core3d/boundary_motion.h).
  using ResolvedBoundaryMotion = core3d::ResolvedBoundaryMotion;
  /// The exact boundary shapes that follow rigid motions: the mesh's surfaces, by tag.
  using Shapes = std::map<int, core3d::SurfaceShape>;
  static Shapes shapes(const Mesh& mesh) { return mesh.surfaces(); }
  /// The surfaces of the stage start carried to parameter s (core3d::moved_surface).
  static void move_shapes(Mesh& mesh, const Shapes& start, const BoundaryMotion& motion, double s);

  // --- the length density (common/length_density.h) ---
  /// visit(a, b) once for every edge of a constrained (so far: boundary) face, a < b, in increasing
  /// (a, b) order.
  static void for_each_constrained_edge(const Mesh& mesh, const std::function<void(int, int)>& visit);
  /// The P1 Laplace solve of rho inside (barycentric gradients), the rho of `on_boundary` vertices
  /// the Dirichlet data.
  static LaplaceReport solve_density_interior(Mesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options);

  // --- coarsening (common/coarsening.h) ---
  using CollapseOptions = core3d::CollapseOptions;
  static CollapseOptions default_collapse();
  using FeatureOptions = core3d::FeatureOptions;
  static constexpr double kCoarseningSizeFactor = 1.1;
  static constexpr double kCycleCoarseningSizeFactor = kCoarseningSizeFactor;
  static constexpr int kFirstCycleSettleRounds = 0;  // none beyond settle_rounds (common/dynamic_cycle.h)
  // DensitySource::Input: rho = (mean length of a vertex's edges) / this, so that a mesh made to rho
  // reads back as rho, or near. A tetrahedral mesh refined to a uniform rho has a mean edge of
  // 0.94-0.96 rho (sphere_hole.msh refined at 0.12 and 0.08), and a user's gmsh mesh read with 0.9
  // keeps its count through a cycle: tests/data/core3d/sphere_hole.msh (5753 tetrahedra) moved 0.25
  // has 5420 after one cycle (the later cycles grow, 6399 after 3 and 7329 after 5: the grading is
  // transported with the boundary, and the gap behind the sphere, 0.5 wide in the input, maps onto
  // its fine rho as it widens). Until the enrichment's size test asked for a long edge too
  // (core3d/enrichment.h) the value was 0.68: the cycle's coarsening and re-enrichment kept edges
  // at 0.65 rho (0.42 of them within [0.7, 1.4] rho; now 0.85). evomesh's own meshes carry their
  // rho in the file, which the commands keep (`--size-from edges` re-derives it).
  static constexpr double kMeanEdgePerRho = 0.9;
  // estimated_elements (common/length_density.h): tetrahedra per unit of volume / rho^3 in a mesh
  // refined to rho (the regular tetrahedron's 6 sqrt(2) = 8.5 would be an exact tiling; refine makes
  // 11.9-15.6 at uniform sizes: gmsh's two volumes at 0.1 and 0.06, sphere_hole at 0.1, the two
  // halves at 0.05).
  static constexpr double kElementsPerDensityUnit = core3d::kElementsPerDensityUnit3;
  using EdgeCollapser = core3d::EdgeCollapser;
  static CoarseningMarker<Mesh> size_marker(double size_factor, double short_edge_factor);
  /// A queued tetrahedron is the same when its slot holds the same four vertices in the same order.
  static bool same_element(const std::array<int, 4>& a, const std::array<int, 4>& b) { return a == b; }

  // --- the dynamic cycle (common/dynamic_cycle.h) and static adaptation (common/static_adaptation.h) ---
  static constexpr double kCoarsenAngleDeg = 10.0;  // the marker's quality bound: the smallest dihedral angle
  /// Whether vertex v is locked (kept, frozen or pinned: core3d/tet_mesh.h).
  static bool is_kept(const Mesh& mesh, int v) { return mesh.is_kept(v); }
  /// A vertex of a rigid surface the cycle keeps (keep_rigid_surfaces): pinned, so that its
  /// coplanar faces may still be swapped to remove a sliver on them.
  static void set_surface_kept(Mesh& mesh, int v, bool kept) { mesh.set_pinned(v, kept); }
  static bool is_surface_kept(const Mesh& mesh, int v) { return mesh.is_pinned(v); }  // (or frozen)
  static void set_kept(Mesh& mesh, int v) { mesh.set_kept(v, true); }
  /// Removes the slivers (a dihedral below `min_angle_deg`) whose four corners are all pinned and
  /// that are boundary ears (core3d/boundary_ear.h): nothing else may remove them. Returns how many.
  static std::size_t remove_kept_surface_slivers(Mesh& mesh, double min_angle_deg);
  /// Where the drivers compact (see common/dynamic_cycle.h): the cycle after the swaps (and after
  /// enrichment), static adaptation at its start and before enrichment (the enricher needs every
  /// slot live) and after each pass.
  static constexpr bool kCycleCompactsAfterCoarsening = false;
  static constexpr bool kAdaptationCompactsBeforeEnrichment = true;
  /// The swap stage: sliver removal by swaps only (core3d/sliver_removal.h; insertion forced off).
  using SwapOptions = core3d::SliverRemovalOptions;
  using Swapper = core3d::SliverRemover;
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
  /// The boundary stage: boundary faces bisected (core3d/boundary_enrichment.h); it needs nothing
  /// of the boundary before the move.
  using BoundaryEnrichmentOptions = core3d::BoundaryEnrichmentOptions;
  using BoundaryEnricher = core3d::BoundaryEnricher;
  struct BoundaryReference {};
  static BoundaryReference boundary_reference(const Mesh&) { return {}; }
  static std::unique_ptr<BoundaryEnricher> make_boundary_enricher(Mesh& mesh, const BoundaryEnrichmentOptions& options,
                                                                  const BoundaryReference& before, OperationObserver* observer,
                                                                  const char* stage);
  /// The cycle's boundary stage options: the size rule alone (ratio_passes 0). The paper's rule
  /// (a face whose longest edge is twice its shortest, section 7, "future developments will seek to
  /// enrich the boundary surface based on" its sizes) bisects long edges of stretched faces whatever
  /// their length, and the halves are then short for rho: the sphere moved 0.1 a cycle for 30
  /// cycles kept 9,582-8,544 tetrahedra without it against 10,310-8,723, and 0.81 of its edges within
  /// [0.7, 1.4] rho against 0.79 (scripts/soak.sh's sphere case).
  static BoundaryEnrichmentOptions cycle_boundary_options();
  /// The enrich stage: circumcenter insertion, then sliver removal (core3d/enrichment.h).
  using EnrichmentOptions = core3d::EnrichmentOptions;
  using Enricher = core3d::Enricher;
  static std::unique_ptr<Enricher> make_enricher(Mesh& mesh, const EnrichmentOptions& options, OperationObserver* observer, const char* stage);
  /// The enrichment's counts with those of the sliver removal that ends it.
  static EnrichmentCounts enrichment_counts(const Enricher& enricher);
  /// The split points that fell back towards the chord: onto their exact shape where valid now.
  static void after_enrichment(Mesh& mesh);
  /// The cycle's marker (common/coarsening_marker.h): a tetrahedron is unchanged since the move while
  /// its slot holds the same four vertices; its quality is its smallest dihedral angle.
  static ElementSnapshot<3> snapshot(const Mesh& mesh, int t);
  static bool unchanged_since_move(const ElementSnapshot<3>& moved, const Mesh& mesh, int t) { return moved.vertices == mesh.tet(t); }
  static double min_angle_deg(const Mesh& mesh, int t);
};

}  // namespace evomesh
