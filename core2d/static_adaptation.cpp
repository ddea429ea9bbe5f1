#include "core2d/static_adaptation.h"

#include "common/error.h"
#include "core2d/delaunay_swaps.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core2d {

namespace {

const char* const kBaseRho = "evomesh:base_rho";

double triangle_area(const TriMesh& m, FaceHandle f) {
  const HalfedgeHandle h = m.halfedge_handle(f);
  const Vec3& a = m.point(m.from_vertex_handle(h));
  const Vec3& b = m.point(m.to_vertex_handle(h));
  const Vec3& c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

}  // namespace

ErrorStatistics error_statistics(const TriMesh& mesh, const std::vector<double>& error) {
  EVOMESH_ASSERT(error.size() >= mesh.n_vertices());
  std::vector<double> dual(mesh.n_vertices(), 0.0);
  for (FaceHandle f : mesh.faces()) {
    const double third = triangle_area(mesh, f) / 3.0;
    for (VertexHandle v : mesh.fv_range(f)) dual[static_cast<std::size_t>(v.idx())] += third;
  }
  const std::vector<double> values(error.begin(), error.begin() + static_cast<std::ptrdiff_t>(mesh.n_vertices()));
  return weighted_statistics(dual, values);
}

AdaptationCounts adapt_to_error(TriMesh& mesh, const ErrorSource& source, const StaticAdaptationOptions& options, OperationObserver* observer) {
  int error_field = -1;
  if (!source.field.empty()) {
    error_field = mesh.find_field(source.field);
    if (error_field < 0 || mesh.field_info(error_field).components != 1)
      throw InputError("", 0, "no scalar vertex field '" + source.field + "' for the error estimator");
  } else {
    EVOMESH_ASSERT_MSG(static_cast<bool>(source.function), "an error source needs a field or a function");
  }
  // The base rho travels as an interpolated hidden field, so passes never compound.
  const int base = mesh.add_field(FieldInfo{kBaseRho, 1, TransferRule::Interpolate});
  for (VertexHandle v : mesh.vertices()) {
    EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "static adaptation needs rho > 0 at every vertex");
    mesh.field(v, base)[0] = mesh.rho(v);
  }
  AdaptationCounts counts;
  std::vector<double> error;
  for (int pass = 0; pass < options.passes; ++pass) {
    error.assign(mesh.n_vertices(), 0.0);
    for (VertexHandle v : mesh.vertices())
      error[static_cast<std::size_t>(v.idx())] = error_field >= 0 ? mesh.field(v, error_field)[0] : source.function(mesh.point(v));
    const ErrorStatistics stats = error_statistics(mesh, error);
    for (VertexHandle v : mesh.vertices())
      mesh.set_rho(v, adapted_density(mesh.field(v, base)[0], error[static_cast<std::size_t>(v.idx())], stats, options.parameters));
    Coarsener coarsener(mesh, options.coarsening, observer);
    coarsener.run();
    counts.collapses += coarsener.n_collapses();
    counts.refused += coarsener.n_refused();
    counts.swaps += make_delaunay(mesh, observer);
    Enricher enricher(mesh, options.enrichment, observer);
    enricher.run();
    counts.insertions += enricher.n_insertions();
    counts.boundary_splits += enricher.n_boundary_splits();
    counts.refused += enricher.n_refused();
    counts.swaps += enricher.n_swaps();
    mesh.compact();
  }
  mesh.remove_field(base);
  return counts;
}

}  // namespace evomesh::core2d
