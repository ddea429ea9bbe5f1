// Static adaptation of a tetrahedral mesh (paper section 4), the 3D counterpart of
// core2d/static_adaptation.h: the length density rho is modified by an error estimator E (eqs 1-4,
// common/adaptation.h, shared with 2D), then the mesh is coarsened (core3d/coarsening.h) and
// enriched (core3d/enrichment.h) to the new rho.
//
// E_bar and sigma are weighted by the vertices' dual volumes: a quarter of the volume of each incident
// tetrahedron (the barycentric dual), so the statistics are those of the field over the domain, not of
// the vertex count. The formulas are applied to the base rho (the mesh's rho when adaptation starts),
// never to a rho already modified: passes do not compound. The base rho travels with the mesh as the
// hidden interpolated field "evomesh:base_rho" during the call.
#pragma once

#include "common/adaptation.h"
#include "common/operation_log.h"
#include "core3d/coarsening.h"
#include "core3d/enrichment.h"
#include "core3d/tet_mesh.h"

#include <functional>
#include <string>
#include <vector>

namespace evomesh::core3d {

using evomesh::AdaptationParameters;
using evomesh::ErrorStatistics;
using evomesh::adapted_density;

/// The dual-volume weighted mean and standard deviation of per-vertex values (indexed by vertex;
/// deleted vertices and vertices of no live tetrahedron count for nothing).
ErrorStatistics error_statistics(const TetMesh& mesh, const std::vector<double>& error);

struct StaticAdaptationOptions {
  AdaptationParameters parameters;  // lambda = mu = alpha = 1 (common/adaptation.h)
  int passes = 3;                // rho from E, coarsen (with its sliver swaps), enrich; repeated
  CoarseningOptions coarsening;  // defaults of coarsening.h
  EnrichmentOptions enrichment;  // defaults of enrichment.h
};

/// Where E comes from at each pass: a scalar vertex field of the mesh (carried by its rule onto new
/// vertices), or a callback evaluated at every vertex (an analytic estimator, exact on every new
/// vertex).
struct ErrorSource {
  std::string field;                               // a scalar vertex field, or empty
  std::function<double(const Point3&)> function;  // used when field is empty
};

struct AdaptationCounts {
  std::size_t collapses = 0, swaps = 0, insertions = 0, boundary_splits = 0, refused = 0;
};

/// Adapts the mesh: `passes` times, E is evaluated, rho = eqs (1)-(4) applied to the base rho, then
/// coarsening (Coarsener, then edge removals and face swaps of the slivers it left) and enrichment
/// (Enricher, with its sliver removal) to that rho; the mesh is compacted after each pass. The mesh
/// must have rho > 0 at every vertex of a live tetrahedron. Throws InputError when source.field names
/// no scalar field.
AdaptationCounts adapt_to_error(TetMesh& mesh, const ErrorSource& source, const StaticAdaptationOptions& options = {},
                                OperationObserver* observer = nullptr);

}  // namespace evomesh::core3d
