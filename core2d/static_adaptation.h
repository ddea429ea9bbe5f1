// Static adaptation (paper section 4): the length density rho is modified by an error estimator E,
// then the mesh is coarsened and enriched to the new rho.
//
// Eqs (1)-(4) and the weighted statistics are dimension-free (common/adaptation.h, shared with
// core3d/static_adaptation.h); here E_bar and sigma are weighted by the vertices' dual areas (a third
// of the area of each incident triangle: the barycentric dual, so the statistics are those of the
// field over the domain, not of the vertex count, which adaptation itself changes). The formulas are
// applied to the base rho (the boundary-and-Laplace rho, or the user's), never to a rho already
// modified: passes do not compound. The base rho travels with the mesh as a hidden interpolated field.
#pragma once

#include "core2d/coarsening.h"
#include "common/adaptation.h"
#include "common/operation_log.h"
#include "core2d/enrichment.h"
#include "core2d/tri_mesh.h"

#include <functional>
#include <vector>

namespace evomesh::core2d {

using evomesh::AdaptationParameters;
using evomesh::ErrorStatistics;
using evomesh::adapted_density;

/// The dual-area weighted mean and standard deviation of per-vertex values (indexed by vertex idx;
/// deleted vertices skipped).
ErrorStatistics error_statistics(const TriMesh& mesh, const std::vector<double>& error);

struct StaticAdaptationOptions {
  AdaptationParameters parameters;
  int passes = 3;                  // rho from E, coarsen, swap, enrich; repeated
  CoarseningOptions coarsening;    // defaults of coarsening.h
  EnrichmentOptions enrichment;    // defaults of enrichment.h
};

/// Where E comes from at each pass: a vertex field of the mesh (interpolated onto new vertices), or
/// a callback evaluated at every vertex (an analytic estimator, exact on every new vertex).
struct ErrorSource {
  std::string field;                                  // a scalar vertex field, or empty
  std::function<double(const Vec3&)> function;        // used when field is empty
};

struct AdaptationCounts {
  std::size_t collapses = 0, swaps = 0, insertions = 0, boundary_splits = 0, refused = 0;
};

/// Adapts the mesh: `passes` times, E is evaluated, rho = eqs (1)-(4) applied to the base rho (the
/// mesh's rho when this is called, carried during the call as the hidden field "evomesh:base_rho",
/// removed at the end), then coarsening,
/// Delaunay swaps and enrichment to that rho. The mesh is compacted at the end. The mesh must have
/// rho set (a positive target edge length at every vertex).
AdaptationCounts adapt_to_error(TriMesh& mesh, const ErrorSource& source, const StaticAdaptationOptions& options = {},
                                OperationObserver* observer = nullptr);

}  // namespace evomesh::core2d
