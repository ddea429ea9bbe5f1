#include "core3d/static_adaptation.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core3d/sliver_removal.h"

namespace evomesh::core3d {

namespace {

const char* const kBaseRho = "evomesh:base_rho";

}  // namespace

ErrorStatistics error_statistics(const TetMesh& mesh, const std::vector<double>& error) {
  EVOMESH_ASSERT(error.size() >= mesh.n_vertices());
  std::vector<double> dual(mesh.n_vertices(), 0.0);
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    const auto x = mesh.tet_points(t);
    const double quarter = tetrahedron_signed_volume(x[0], x[1], x[2], x[3]) / 4.0;
    for (int v : mesh.tet(t)) dual[static_cast<std::size_t>(v)] += quarter;
  }
  const std::vector<double> values(error.begin(), error.begin() + static_cast<std::ptrdiff_t>(mesh.n_vertices()));
  return weighted_statistics(dual, values);
}

AdaptationCounts adapt_to_error(TetMesh& mesh, const ErrorSource& source, const StaticAdaptationOptions& options, OperationObserver* observer) {
  int error_field = -1;
  if (!source.field.empty()) {
    error_field = mesh.find_field(source.field);
    if (error_field < 0 || mesh.field_info(error_field).components != 1)
      throw InputError("", 0, "no scalar vertex field '" + source.field + "' for the error estimator");
  } else {
    EVOMESH_ASSERT_MSG(static_cast<bool>(source.function), "an error source needs a field or a function");
  }
  mesh.compact();  // from here on every vertex slot is live
  // The base rho travels as an interpolated hidden field, so passes never compound.
  const int base = mesh.add_field(FieldInfo{kBaseRho, 1, TransferRule::Interpolate});
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    for (int v : mesh.tet(t)) {
      EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "static adaptation needs rho > 0 at every vertex");
      mesh.field(v, base, 0) = mesh.rho(v);
    }
  }
  AdaptationCounts counts;
  std::vector<double> error;
  for (int pass = 0; pass < options.passes; ++pass) {
    const int n = static_cast<int>(mesh.n_vertices());
    error.assign(mesh.n_vertices(), 0.0);
    for (int v = 0; v < n; ++v) error[static_cast<std::size_t>(v)] = error_field >= 0 ? mesh.field(v, error_field, 0) : source.function(mesh.point(v));
    const ErrorStatistics stats = error_statistics(mesh, error);
    for (int v = 0; v < n; ++v) mesh.set_rho(v, adapted_density(mesh.field(v, base, 0), error[static_cast<std::size_t>(v)], stats, options.parameters));
    Coarsener coarsener(mesh, options.coarsening, observer);
    coarsener.run();
    counts.collapses += coarsener.n_collapses();
    counts.refused += coarsener.n_refused();
    {
      SliverRemovalOptions sliver = options.enrichment.sliver;
      sliver.insert_points = false;
      SliverRemover remover(mesh, sliver, observer, "coarsen");
      remover.run();
      counts.swaps += remover.n_edge_removals() + remover.n_face_swaps();
      counts.refused += remover.n_refused();
    }
    mesh.compact();
    Enricher enricher(mesh, options.enrichment, observer);
    enricher.run();
    counts.insertions += enricher.n_insertions();
    counts.boundary_splits += enricher.n_boundary_splits();
    counts.refused += enricher.n_refused();
    if (const SliverRemover* remover = enricher.sliver_remover()) {
      counts.insertions += remover->n_insertions();
      counts.swaps += remover->n_edge_removals() + remover->n_face_swaps();
    }
    mesh.compact();
  }
  mesh.remove_field(base);
  return counts;
}

}  // namespace evomesh::core3d
