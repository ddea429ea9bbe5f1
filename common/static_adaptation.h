// Static adaptation (paper section 4), written once for triangles and tetrahedra: the length density
// rho is modified by an error estimator E, then the mesh is coarsened and enriched to the new rho.
// "Extra refinement at any mesh position can be achieved by locally reducing the length density
// function rho to a value lower than the actual length scale h. Mesh coarsening can be achieved in
// a similar way by increasing the length density function rho to a value larger than the actual
// mesh length scale h."
//
// One pass, in this order (each stage a resumable operator of the dimension):
//   estimate  E at every vertex (a scalar vertex field, or a function of the position), its mean and
//             standard deviation weighted by the vertices' dual measures (a third of the area of each
//             incident triangle, a quarter of the volume of each incident tetrahedron: the statistics
//             of the field over the domain, not of the vertex count, which adaptation itself
//             changes), and rho from eqs (1)-(4) (common/adaptation.h) applied to the BASE rho: the
//             mesh's rho when adaptation began, carried during the call as the hidden interpolated
//             field "evomesh:base_rho", so passes never compound;
//   coarsen   edge collapse where the mesh is finer than the new rho (common/coarsening.h);
//   swap      2D Delaunay swaps, 3D sliver swaps (no insertion), as after any coarsening;
//   enrich    insertion to rho (CPI or Voronoi segments in 2D; in 3D circumcenters then sliver
//             removal);
// then the mesh is compacted. `passes` passes are made (the cylinder-channel demo: 2 per time step).
//
// The driver is resumable (STYLE rule 8): step() makes one elementary attempt (the estimate of a
// pass is one attempt; a collapse, a swap, an insertion), crossing into the next stage and the next
// pass when one is finished; run() loops over step() and returns the counts. Where it compacts is
// each dimension's (MeshTraits<Mesh>::kAdaptationCompactsBeforeEnrichment: 3D compacts at the start
// and before enrichment too, its enricher needing every slot live).
#pragma once

#include "common/adaptation.h"
#include "common/coarsening.h"
#include "common/cycle_stage.h"
#include "common/operation_log.h"
#include "common/point.h"
#include "common/simplex_mesh.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace evomesh {

template <class Mesh>
struct StaticAdaptationOptions {
  using Traits = MeshTraits<Mesh>;
  AdaptationParameters parameters;                // lambda = mu = alpha = 1 (common/adaptation.h)
  int passes = 3;                                 // estimate, coarsen, swap, enrich; repeated
  CoarseningOptions<Mesh> coarsening;  // the dimension's defaults
  typename Traits::SwapOptions swaps;             // 3D: the sliver swaps after coarsening
  typename Traits::EnrichmentOptions enrichment;  // CPI by default
};

/// Where E comes from at each pass: a scalar vertex field of the mesh (carried by its rule onto new
/// vertices), or a function evaluated at every vertex (an analytic estimator, exact on every new
/// vertex).
struct ErrorSource {
  std::string field;                              // a scalar vertex field, or empty
  std::function<double(const Point3&)> function;  // used when field is empty
};

struct AdaptationCounts {
  std::size_t collapses = 0, swaps = 0, insertions = 0, boundary_splits = 0, refused = 0;
};

enum class AdaptationStage { Estimate, Coarsen, Swap, Enrich };
const char* to_string(AdaptationStage stage);

/// The dual-measure weighted mean and standard deviation of per-vertex values (indexed by vertex;
/// deleted vertices and vertices of no live element count for nothing).
template <class Mesh>
ErrorStatistics error_statistics(const Mesh& mesh, const std::vector<double>& error) {
  constexpr double kCorners = Mesh::dim + 1;
  std::vector<double> dual(mesh.n_vertex_slots(), 0.0);
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) {
    if (!mesh.is_element_live(e)) continue;
    const double share = mesh.element_measure(e) / kCorners;
    for (int v : mesh.element_vertices(e)) dual[static_cast<std::size_t>(v)] += share;
  }
  const std::vector<double> values(error.begin(), error.begin() + static_cast<std::ptrdiff_t>(dual.size()));
  return weighted_statistics(dual, values);
}

/// Hears the end of every stage of every pass (the mesh may hold deleted elements).
template <class Mesh>
class AdaptationListener {
public:
  virtual ~AdaptationListener() = default;
  virtual void on_stage_end(int pass, AdaptationStage stage, const Mesh& mesh) = 0;
};

template <class Mesh>
class StaticAdaptation {
public:
  using Traits = MeshTraits<Mesh>;
  using Options = StaticAdaptationOptions<Mesh>;

  /// The mesh must have rho > 0 at every vertex of a live element (the base rho). Throws
  /// InputError when source.field names no scalar vertex field.
  StaticAdaptation(Mesh& mesh, ErrorSource source, const Options& options = {}, OperationObserver* observer = nullptr,
                   AdaptationListener<Mesh>* listener = nullptr);
  StaticAdaptation(StaticAdaptation&&) noexcept;
  ~StaticAdaptation();
  /// One elementary attempt; Done when every pass is over (the hidden base field is then removed).
  StepStatus step();
  /// Runs every pass; returns the counts.
  AdaptationCounts run();
  bool done() const { return done_; }
  int pass() const { return pass_; }                 // 0-based, == passes() when done
  int passes() const { return options_.passes; }
  AdaptationStage stage() const { return stage_; }
  const AdaptationCounts& counts() const { return counts_; }

private:
  void begin_stage();
  void end_stage();
  void estimate();

  Mesh& mesh_;
  ErrorSource source_;
  Options options_;
  OperationObserver* observer_;
  AdaptationListener<Mesh>* listener_;
  int error_field_ = -1;
  int base_field_ = -1;
  int pass_ = 0;
  AdaptationStage stage_ = AdaptationStage::Estimate;
  bool stage_started_ = false;
  bool estimated_ = false;
  bool done_ = false;
  std::vector<double> error_;
  std::unique_ptr<Coarsener<Mesh>> coarsener_;
  std::unique_ptr<typename Traits::Swapper> swapper_;
  std::unique_ptr<typename Traits::Enricher> enricher_;
  AdaptationCounts counts_;
};

/// Adapts the mesh: StaticAdaptation(mesh, source, options, observer).run(). The mesh is compacted.
template <class Mesh>
AdaptationCounts adapt_to_error(Mesh& mesh, const ErrorSource& source, const StaticAdaptationOptions<Mesh>& options = {},
                                OperationObserver* observer = nullptr) {
  StaticAdaptation<Mesh> adaptation(mesh, source, options, observer);
  return adaptation.run();
}

}  // namespace evomesh
