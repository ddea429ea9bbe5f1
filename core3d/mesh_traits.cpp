#include "core3d/mesh_traits.h"

#include "common/pipeline.h"

#include "common/element_quality.h"
#include "core3d/boundary_enrichment.h"
#include "core3d/boundary_ear.h"
#include "core3d/coarsening.h"
#include "core3d/enrichment.h"
#include "core3d/length_density.h"
#include "core3d/sliver_removal.h"

namespace evomesh {

using Traits3 = MeshTraits<core3d::TetMesh>;

void Traits3::for_each_constrained_edge(const Mesh& mesh, const std::function<void(int, int)>& visit) {
  core3d::for_each_boundary_edge(mesh, visit);
}

LaplaceReport Traits3::solve_density_interior(Mesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options) {
  return core3d::solve_density_interior(mesh, on_boundary, options);
}

Traits3::CollapseOptions Traits3::default_collapse() { return core3d::default_collapse(); }

CoarseningMarker<core3d::TetMesh> Traits3::size_marker(double size_factor, double short_edge_factor) {
  return core3d::size_marker(size_factor, short_edge_factor);
}

std::unique_ptr<Traits3::Swapper> Traits3::make_swapper(Mesh& mesh, const SwapOptions& options, OperationObserver* observer,
                                                        const char* stage, bool allow_insertion) {
  SwapOptions swaps = options;
  if (!allow_insertion) swaps.insert_points = false;
  return std::make_unique<Swapper>(mesh, swaps, observer, stage);
}

std::size_t Traits3::swap_insertions(const Swapper& swapper) { return swapper.n_insertions(); }

std::vector<std::pair<std::string, std::size_t>> Traits3::swap_details(const Swapper& swapper) {
  return {{"edge_removals", swapper.n_edge_removals()}, {"face_swaps", swapper.n_face_swaps()},
          {"sliver_insertions", swapper.n_insertions()}, {"boundary_swaps", swapper.n_boundary_swaps()},
          {"smoothings", swapper.n_smoothings()},        {"sliver_refused", swapper.n_refused()}};
}

void Traits3::refine_recipe(PipelineOptions<Mesh>& options) {
  options.stages = {PipelineStage::Rho, PipelineStage::Enrich, PipelineStage::Slivers};
  options.enrichment.remove_slivers = false;  // the slivers stage does it, after the mesh is reported
}

void Traits3::swap_recipe(PipelineOptions<Mesh>& options) {
  options.stages = {PipelineStage::Rho, PipelineStage::Swap};
  options.keep_rho = true;  // the insertion guard is not used: swaps only
}

Traits3::BoundaryEnrichmentOptions Traits3::cycle_boundary_options() {
  BoundaryEnrichmentOptions options;
  options.ratio_passes = 0;
  return options;
}

std::unique_ptr<Traits3::BoundaryEnricher> Traits3::make_boundary_enricher(Mesh& mesh, const BoundaryEnrichmentOptions& options,
                                                                           const BoundaryReference&, OperationObserver* observer,
                                                                           const char* stage) {
  return std::make_unique<BoundaryEnricher>(mesh, options, observer, stage);
}

std::unique_ptr<Traits3::Enricher> Traits3::make_enricher(Mesh& mesh, const EnrichmentOptions& options, OperationObserver* observer,
                                                          const char* stage) {
  return std::make_unique<Enricher>(mesh, options, observer, stage);
}

EnrichmentCounts Traits3::enrichment_counts(const Enricher& enricher) {
  EnrichmentCounts counts{enricher.n_insertions(), enricher.n_boundary_splits(), 0, enricher.n_refused()};
  if (const core3d::SliverRemover* slivers = enricher.sliver_remover()) {
    counts.insertions += slivers->n_insertions();
    counts.swaps += slivers->n_swaps();
    counts.refused += slivers->n_refused();
  }
  return counts;
}

void Traits3::after_enrichment(Mesh& mesh) { core3d::snap_to_exact_surfaces(mesh); }

std::size_t Traits3::remove_kept_surface_slivers(Mesh& mesh, double min_angle_deg) {
  std::size_t removed = 0;
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto& v = mesh.tet(t);
    if (!(mesh.is_pinned(v[0]) && mesh.is_pinned(v[1]) && mesh.is_pinned(v[2]) && mesh.is_pinned(v[3]))) continue;
    if (!(Traits3::min_angle_deg(mesh, t) < min_angle_deg)) continue;
    if (core3d::can_remove_ear(mesh, t) != Refusal::None) continue;
    core3d::remove_ear(mesh, t);
    ++removed;
  }
  return removed;
}

ElementSnapshot<3> Traits3::snapshot(const Mesh& mesh, int t) {
  ElementSnapshot<3> s;
  s.vertices = mesh.tet(t);
  return s;
}

double Traits3::min_angle_deg(const Mesh& mesh, int t) {
  const auto p = mesh.tet_points(t);
  return tetrahedron_worst(p[0], p[1], p[2], p[3]).min_dihedral_deg;
}

}  // namespace evomesh
