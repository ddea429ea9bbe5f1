// The definitions of Pipeline<Mesh> (common/pipeline.h), included by the one translation unit of each
// dimension that instantiates it (core2d/pipeline.cpp, core3d/pipeline.cpp).
#pragma once

#include "common/coarsening_impl.h"
#include "common/error.h"
#include "common/pipeline.h"

namespace evomesh {

template <class Mesh>
Pipeline<Mesh>::Pipeline(Mesh& mesh, const Options& options, OperationObserver* observer, PipelineListener<Mesh>* listener)
    : mesh_(mesh), options_(options), observer_(observer), listener_(listener) {
  EVOMESH_ASSERT_MSG(options_.rho_scale > 0.0 && std::isfinite(options_.rho_scale), "rho_scale must be positive and finite");
  done_ = options_.stages.empty();
}

template <class Mesh>
Pipeline<Mesh>::~Pipeline() = default;

template <class Mesh>
void Pipeline<Mesh>::begin_stage() {
  const PipelineStage stage = options_.stages[index_];
  if (index_ == 0 && !options_.kept_tags.empty()) kept_.freeze(mesh_, options_.kept_tags);
  if (listener_) listener_->on_stage_begin(stage, mesh_);
  clock_ = std::chrono::steady_clock::now();
  current_ = PipelineRecord{};
  current_.stage = stage;
  switch (stage) {
    case PipelineStage::Swap: swapper_ = Traits::make_swapper(mesh_, options_.swaps, observer_, "swap", false); break;
    case PipelineStage::Slivers: swapper_ = Traits::make_swapper(mesh_, options_.swaps, observer_, "sliver", true); break;
    case PipelineStage::Rho: rho_done_ = false; break;
    case PipelineStage::Coarsen: coarsener_ = std::make_unique<Coarsener<Mesh>>(mesh_, options_.coarsening, observer_); break;
    case PipelineStage::Enrich: enricher_ = Traits::make_enricher(mesh_, options_.enrichment, observer_, "enrich"); break;
  }
}

template <class Mesh>
void Pipeline<Mesh>::end_stage() {
  switch (current_.stage) {
    case PipelineStage::Swap:
    case PipelineStage::Slivers:
      current_.swaps = swapper_->n_swaps();
      current_.refused = swapper_->n_refused();
      current_.insertions = Traits::swap_insertions(*swapper_);
      current_.details = Traits::swap_details(*swapper_);
      swapper_.reset();
      break;
    case PipelineStage::Rho: break;
    case PipelineStage::Coarsen:
      current_.collapses = coarsener_->n_collapses();
      current_.refused = coarsener_->n_refused();
      coarsener_.reset();
      break;
    case PipelineStage::Enrich: {
      const EnrichmentCounts c = Traits::enrichment_counts(*enricher_);
      current_.insertions = c.insertions;
      current_.boundary_splits = c.boundary_splits;
      current_.swaps = c.swaps;
      current_.refused = c.refused;
      current_.exhausted = c.exhausted;
      enricher_.reset();
      if (!kept_.empty()) current_.swaps += Traits::remove_kept_surface_slivers(mesh_, Traits::kCoarsenAngleDeg);
      break;
    }
  }
  current_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_).count();
  records_.push_back(current_);
  if (listener_) listener_->on_stage_end(current_, mesh_);
}

template <class Mesh>
StepStatus Pipeline<Mesh>::step() {
  while (!done_) {
    if (!started_) {
      begin_stage();
      started_ = true;
    }
    StepStatus s = StepStatus::Done;
    switch (current_.stage) {
      case PipelineStage::Swap:
      case PipelineStage::Slivers: s = swapper_->step(); break;
      case PipelineStage::Rho:
        if (!rho_done_) {
          rho_done_ = true;
          if (!(options_.keep_rho && mesh_.has_rho())) {
            compute_density(mesh_, options_.rho);
            if (options_.rho_scale != 1.0)
              for (int v = 0; v < static_cast<int>(mesh_.n_vertex_slots()); ++v)
                if (mesh_.is_vertex_live(v)) mesh_.set_rho(v, options_.rho_scale * mesh_.rho(v));
          }
          if (options_.max_elements > 0.0 && mesh_.has_rho()) require_size_within(mesh_, options_.max_elements);
          s = StepStatus::Applied;
        }
        break;
      case PipelineStage::Coarsen: s = coarsener_->step(); break;
      case PipelineStage::Enrich: s = enricher_->step(); break;
    }
    if (s != StepStatus::Done) return s;
    end_stage();
    started_ = false;
    if (++index_ == options_.stages.size()) {
      kept_.thaw(mesh_);
      mesh_.compact();
      done_ = true;
    }
  }
  return StepStatus::Done;
}

template <class Mesh>
void Pipeline<Mesh>::run() {
  while (step() != StepStatus::Done) {
  }
}

template <class Mesh>
PipelineRecord Pipeline<Mesh>::totals() const {
  PipelineRecord sum;
  for (const PipelineRecord& r : records_) {
    sum.seconds += r.seconds;
    sum.collapses += r.collapses;
    sum.swaps += r.swaps;
    sum.insertions += r.insertions;
    sum.boundary_splits += r.boundary_splits;
    sum.refused += r.refused;
  }
  return sum;
}

}  // namespace evomesh
