// The definitions of StaticAdaptation<Mesh> (common/static_adaptation.h), included by the one
// translation unit of each dimension that instantiates it (core2d/static_adaptation.cpp,
// core3d/static_adaptation.cpp).
#pragma once

#include "common/coarsening_impl.h"
#include "common/error.h"
#include "common/field_set.h"
#include "common/static_adaptation.h"

#include <utility>

namespace evomesh {

namespace detail {
inline const char* const kBaseRho = "evomesh:base_rho";
}  // namespace detail

template <class Mesh>
StaticAdaptation<Mesh>::StaticAdaptation(Mesh& mesh, ErrorSource source, const Options& options, OperationObserver* observer,
                                         AdaptationListener<Mesh>* listener)
    : mesh_(mesh), source_(std::move(source)), options_(options), observer_(observer), listener_(listener) {
  if (!source_.field.empty()) {
    error_field_ = mesh.find_field(source_.field);
    if (error_field_ < 0 || mesh.field_info(error_field_).components != 1)
      throw InputError("", 0, "no scalar vertex field '" + source_.field + "' for the error estimator" + field_list(mesh));
  } else {
    EVOMESH_ASSERT_MSG(static_cast<bool>(source_.function), "an error source needs a field or a function");
  }
  if (Traits::kAdaptationCompactsBeforeEnrichment) mesh_.compact();  // from here on every vertex slot is live
  // The base rho travels as an interpolated hidden field, so passes never compound.
  base_field_ = mesh_.add_field(FieldInfo{detail::kBaseRho, 1, TransferRule::Interpolate});
  for (int e = 0; e < static_cast<int>(mesh_.n_element_slots()); ++e) {
    if (!mesh_.is_element_live(e)) continue;
    for (int v : mesh_.element_vertices(e)) {
      EVOMESH_ASSERT_MSG(mesh_.rho(v) > 0, "static adaptation needs rho > 0 at every vertex");
      mesh_.field(v, base_field_, 0) = mesh_.rho(v);
    }
  }
  done_ = options_.passes <= 0;
  if (done_) mesh_.remove_field(base_field_);
}

template <class Mesh>
StaticAdaptation<Mesh>::StaticAdaptation(StaticAdaptation&&) noexcept = default;

template <class Mesh>
StaticAdaptation<Mesh>::~StaticAdaptation() = default;

template <class Mesh>
void StaticAdaptation<Mesh>::estimate() {
  const int n = static_cast<int>(mesh_.n_vertex_slots());
  error_.assign(mesh_.n_vertex_slots(), 0.0);
  for (int v = 0; v < n; ++v)
    if (mesh_.is_vertex_live(v))
      error_[static_cast<std::size_t>(v)] = error_field_ >= 0 ? mesh_.field(v, error_field_, 0) : source_.function(mesh_.position(v));
  const ErrorStatistics stats = error_statistics(mesh_, error_);
  for (int v = 0; v < n; ++v)
    if (mesh_.is_vertex_live(v))
      mesh_.set_rho(v, adapted_density(mesh_.field(v, base_field_, 0), error_[static_cast<std::size_t>(v)], stats, options_.parameters));
}

template <class Mesh>
void StaticAdaptation<Mesh>::begin_stage() {
  switch (stage_) {
    case AdaptationStage::Estimate: estimated_ = false; break;
    case AdaptationStage::Coarsen: coarsener_ = std::make_unique<Coarsener<Mesh>>(mesh_, options_.coarsening, observer_); break;
    case AdaptationStage::Swap: swapper_ = Traits::make_swapper(mesh_, options_.swaps, observer_, "swap"); break;
    case AdaptationStage::Enrich:
      if (Traits::kAdaptationCompactsBeforeEnrichment) mesh_.compact();
      enricher_ = Traits::make_enricher(mesh_, options_.enrichment, observer_, "enrich");
      break;
  }
}

template <class Mesh>
void StaticAdaptation<Mesh>::end_stage() {
  switch (stage_) {
    case AdaptationStage::Estimate: break;
    case AdaptationStage::Coarsen:
      counts_.collapses += coarsener_->n_collapses();
      counts_.refused += coarsener_->n_refused();
      coarsener_.reset();
      break;
    case AdaptationStage::Swap:
      counts_.swaps += swapper_->n_swaps();
      counts_.refused += swapper_->n_refused();
      swapper_.reset();
      break;
    case AdaptationStage::Enrich: {
      const EnrichmentCounts c = Traits::enrichment_counts(*enricher_);
      counts_.insertions += c.insertions;
      counts_.boundary_splits += c.boundary_splits;
      counts_.swaps += c.swaps;
      counts_.refused += c.refused;
      enricher_.reset();
      mesh_.compact();
      break;
    }
  }
}

template <class Mesh>
StepStatus StaticAdaptation<Mesh>::step() {
  while (!done_) {
    if (!stage_started_) {
      begin_stage();
      stage_started_ = true;
    }
    StepStatus s = StepStatus::Done;
    switch (stage_) {
      case AdaptationStage::Estimate:
        if (!estimated_) {
          estimate();
          estimated_ = true;
          s = StepStatus::Applied;
        }
        break;
      case AdaptationStage::Coarsen: s = coarsener_->step(); break;
      case AdaptationStage::Swap: s = swapper_->step(); break;
      case AdaptationStage::Enrich: s = enricher_->step(); break;
    }
    if (s != StepStatus::Done) return s;
    end_stage();
    if (listener_) listener_->on_stage_end(pass_, stage_, mesh_);
    stage_started_ = false;
    if (stage_ == AdaptationStage::Enrich) {
      stage_ = AdaptationStage::Estimate;
      if (++pass_ >= options_.passes) {
        done_ = true;
        mesh_.remove_field(base_field_);
      }
    } else {
      stage_ = static_cast<AdaptationStage>(static_cast<int>(stage_) + 1);
    }
  }
  return StepStatus::Done;
}

template <class Mesh>
AdaptationCounts StaticAdaptation<Mesh>::run() {
  while (step() != StepStatus::Done) {
  }
  return counts_;
}

}  // namespace evomesh
