#include "core2d/mesh_traits.h"

#include "common/pipeline.h"

#include "core2d/boundary_enrichment.h"
#include "core2d/coarsening.h"
#include "core2d/delaunay_swaps.h"
#include "core2d/dynamic_cycle.h"
#include "core2d/enrichment.h"
#include "core2d/length_density.h"

#include <cmath>

namespace evomesh {

using Traits2 = MeshTraits<core2d::TriMesh>;

void Traits2::for_each_constrained_edge(const Mesh& mesh, const std::function<void(int, int)>& visit) {
  mesh.for_each_constrained_facet([&](const std::array<int, 2>& edge, int) { visit(edge[0], edge[1]); });
}

LaplaceReport Traits2::solve_density_interior(Mesh& mesh, const std::vector<std::uint8_t>& on_boundary, const LaplaceOptions& options) {
  return core2d::solve_density_interior(mesh, on_boundary, options);
}

Traits2::CollapseOptions Traits2::default_collapse() { return {}; }

CoarseningMarker<core2d::TriMesh> Traits2::size_marker(double size_factor, double short_edge_factor) {
  return core2d::size_marker(size_factor, short_edge_factor);
}

std::unique_ptr<Traits2::Swapper> Traits2::make_swapper(Mesh& mesh, const SwapOptions&, OperationObserver* observer, const char* stage,
                                                        bool) {
  return std::make_unique<Swapper>(mesh, observer, stage);
}

std::size_t Traits2::swap_insertions(const Swapper&) { return 0; }

std::vector<std::pair<std::string, std::size_t>> Traits2::swap_details(const Swapper&) { return {}; }

void Traits2::refine_recipe(PipelineOptions<Mesh>& options) {
  options.stages = {PipelineStage::Swap, PipelineStage::Rho, PipelineStage::Coarsen, PipelineStage::Swap, PipelineStage::Enrich};
}

void Traits2::swap_recipe(PipelineOptions<Mesh>& options) { options.stages = {PipelineStage::Swap}; }

Traits2::BoundaryReference Traits2::boundary_reference(const Mesh& mesh) { return BoundaryEnricher::reference(mesh); }

Traits2::BoundaryEnrichmentOptions Traits2::cycle_boundary_options() {
  return {};
}

std::unique_ptr<Traits2::BoundaryEnricher> Traits2::make_boundary_enricher(Mesh& mesh, const BoundaryEnrichmentOptions& options,
                                                                           const BoundaryReference& before, OperationObserver* observer,
                                                                           const char* stage) {
  return std::make_unique<BoundaryEnricher>(mesh, options, &before, observer, stage);
}

std::unique_ptr<Traits2::Enricher> Traits2::make_enricher(Mesh& mesh, const EnrichmentOptions& options, OperationObserver* observer,
                                                          const char* stage) {
  return std::make_unique<Enricher>(mesh, options, observer, stage);
}

EnrichmentCounts Traits2::enrichment_counts(const Enricher& enricher) {
  return {enricher.n_insertions(), enricher.n_boundary_splits(), enricher.n_swaps(), enricher.n_refused(), enricher.exhausted()};
}

ElementSnapshot<2> Traits2::snapshot(const Mesh& mesh, int f) {
  ElementSnapshot<2> s;
  if (mesh.is_element_live(f)) s.measure = mesh.element_measure(f);
  return s;
}

bool Traits2::unchanged_since_move(const ElementSnapshot<2>& moved, const Mesh& mesh, int f) {
  return std::fabs(mesh.element_measure(f) - moved.measure) <= 1e-12 * std::fabs(moved.measure);
}

double Traits2::min_angle_deg(const Mesh& mesh, int f) { return core2d::smallest_angle_deg(mesh, f); }

}  // namespace evomesh
