// The static pipelines, written once for triangles and tetrahedra: refine, coarsen and swap a mesh
// to a length density rho (paper sections 2 and 3), as a sequence of stages, each a resumable
// operator of the dimension. The command (evomesh refine, coarsen, swap), the viewer (stepping a
// user's file) and the notebooks all run these; none holds an algorithm of its own.
//
// The stages
//   swap     2D: Delaunay swaps to the constrained Delaunay triangulation; 3D: sliver removal by
//            swaps only (edge removal, 3-2, 2-3, 2-2 on flat boundary faces);
//   rho      the length density (common/length_density.h: options.rho, a uniform size, a vertex
//            field, or the paper's rho from the boundary), times rho_scale; with keep_rho a mesh
//            that already has rho keeps it; then the size guard (options.max_elements);
//   coarsen  edge collapse where the mesh is finer than rho (common/coarsening.h);
//   enrich   insertion to rho through the constrained Delaunay cavity (2D: CPI or Voronoi
//            segments; 3D: circumcenters, then sliver removal unless enrichment.remove_slivers is
//            off);
//   slivers  3D: sliver removal with point insertion and smoothing (options.swaps, insertion
//            allowed); 2D: Delaunay swaps.
// The recipes (the dimension's, MeshTraits<Mesh>::*_recipe):
//   refine   2D: swap, rho, coarsen, swap, enrich (the output is constrained Delaunay and at rho);
//            3D: rho, enrich (without its sliver removal), slivers (so the mesh before sliver
//            removal can be reported);
//   coarsen  rho, coarsen, swap;
//   swap     2D: swap; 3D: rho (kept when the mesh has one: the insertion guard needs it), swap.
// The mesh is compacted at the end (and nowhere else: the element numbering decides the order in
// which ties are taken).
//
// The driver is resumable (STYLE rule 8): step() makes one elementary attempt (rho is one attempt),
// crossing into the next stage when one is finished; run() loops over step(). A listener hears the
// beginning and the end of every stage; records() says what each stage did.
#pragma once

#include "common/coarsening.h"
#include "common/kept_surfaces.h"
#include "common/length_density.h"
#include "common/operation_log.h"
#include "common/simplex_mesh.h"

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace evomesh {

enum class PipelineStage { Swap, Rho, Coarsen, Enrich, Slivers };
const char* to_string(PipelineStage stage);

template <class Mesh>
struct PipelineOptions {
  using Traits = MeshTraits<Mesh>;
  std::vector<PipelineStage> stages;              // in order (the recipes fill it)
  LengthDensityOptions rho;                       // the rho stage's source (Boundary by default)
  double rho_scale = 1.0;                         // the rho stage multiplies rho by this (> 0)
  bool keep_rho = false;                          // the rho stage leaves a mesh that has rho alone
  CoarseningOptions<Mesh> coarsening;             // the coarsen stage
  typename Traits::SwapOptions swaps;             // the swap and slivers stages (3D)
  typename Traits::EnrichmentOptions enrichment;  // the enrich stage
  std::vector<int> kept_tags;                     // the constrained facets of these tags keep their
                                                  // mesh through the stages (common/kept_surfaces.h;
                                                  // 3D: a sliver with every corner on them is removed
                                                  // after the enrich stage, as in the dynamic cycle)
  double max_elements = 0.0;                      // > 0: the size guard: right after the rho stage,
                                                  // a RequestError (nothing inserted) when
                                                  // estimated_elements (common/length_density.h)
                                                  // exceeds it
};

/// What one stage did.
struct PipelineRecord {
  PipelineStage stage = PipelineStage::Swap;
  double seconds = 0.0;
  std::size_t collapses = 0, swaps = 0, insertions = 0, boundary_splits = 0, refused = 0;
  bool exhausted = false;  // Enrich: the pass ended at its work bound (core2d/enrichment.h), the mesh
                           // valid but not refined to rho everywhere
  std::vector<std::pair<std::string, std::size_t>> details;  // the dimension's own counts (3D sliver removal)
};

/// The recipes (see the header essay).
template <class Mesh>
PipelineOptions<Mesh> refine_pipeline() {
  PipelineOptions<Mesh> options;
  MeshTraits<Mesh>::refine_recipe(options);
  return options;
}
template <class Mesh>
PipelineOptions<Mesh> coarsen_pipeline() {
  PipelineOptions<Mesh> options;
  options.stages = {PipelineStage::Rho, PipelineStage::Coarsen, PipelineStage::Swap};
  return options;
}
template <class Mesh>
PipelineOptions<Mesh> swap_pipeline() {
  PipelineOptions<Mesh> options;
  MeshTraits<Mesh>::swap_recipe(options);
  return options;
}

template <class Mesh>
class PipelineListener {
public:
  virtual ~PipelineListener() = default;
  virtual void on_stage_begin(PipelineStage, const Mesh&) {}
  virtual void on_stage_end(const PipelineRecord&, const Mesh&) {}
};

template <class Mesh>
class Pipeline {
public:
  using Traits = MeshTraits<Mesh>;
  using Options = PipelineOptions<Mesh>;

  Pipeline(Mesh& mesh, const Options& options, OperationObserver* observer = nullptr, PipelineListener<Mesh>* listener = nullptr);
  ~Pipeline();
  /// One elementary attempt; Done when every stage is over (the mesh is then compacted).
  StepStatus step();
  void run();
  bool done() const { return done_; }
  /// The stage now running (the last one when done).
  PipelineStage stage() const { return options_.stages.empty() ? PipelineStage::Swap : options_.stages[index_ < options_.stages.size() ? index_ : options_.stages.size() - 1]; }
  const std::vector<PipelineRecord>& records() const { return records_; }
  /// The sums over the stages (details left out).
  PipelineRecord totals() const;

private:
  void begin_stage();
  void end_stage();

  Mesh& mesh_;
  Options options_;
  OperationObserver* observer_;
  PipelineListener<Mesh>* listener_;
  std::size_t index_ = 0;
  bool started_ = false;
  bool rho_done_ = false;
  bool done_ = false;
  std::unique_ptr<Coarsener<Mesh>> coarsener_;
  std::unique_ptr<typename Traits::Swapper> swapper_;
  std::unique_ptr<typename Traits::Enricher> enricher_;
  KeptSurfaces<Mesh> kept_;
  PipelineRecord current_;
  std::vector<PipelineRecord> records_;
  std::chrono::steady_clock::time_point clock_;
};

}  // namespace evomesh
