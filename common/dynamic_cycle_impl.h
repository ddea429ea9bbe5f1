// The definitions of DynamicCycle<Mesh> (common/dynamic_cycle.h), included by the one translation
// unit of each dimension that instantiates it (core2d/dynamic_cycle.cpp, core3d/dynamic_cycle.cpp).
#pragma once

#include "common/dynamic_cycle.h"
#include "common/error.h"
#include "common/length_density.h"

#include <algorithm>
#include <stdexcept>
#include <cmath>

namespace evomesh {

template <class Mesh>
DynamicCycle<Mesh>::DynamicCycle(Mesh& mesh, const BoundaryMotion& motion, int n_cycles, const Options& options,
                                 OperationObserver* observer, CycleListener<Mesh>* listener)
    : mesh_(mesh),
      motion_(motion),
      n_cycles_(n_cycles),
      options_(options),
      observer_(observer),
      listener_(listener),
      marker_(options.coarsen_sigma, options.coarsen_angle_deg, options.coarsening) {
  EVOMESH_ASSERT(n_cycles >= 0);
  finished_ = n_cycles == 0;
  validate_density_options(options_.rho);
  if (!(options_.time_step > 0.0) || !std::isfinite(options_.time_step))
    throw std::invalid_argument("the cycle's time_step must be positive and finite");
  if (options_.rho.source == DensitySource::Carried || options_.rho_continues)
    for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e)
      if (mesh.is_element_live(e))
        for (int v : mesh.element_vertices(e))
          EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "the cycle needs rho > 0 with DensitySource::Carried");
  if (!options_.rho_continues) compute_density(mesh_, options_.rho);  // Boundary, Input: the reference carried
  if (options_.rho.source != DensitySource::Input) {
    options_.input_reference.reset();
  } else if (!options_.rho_continues || !options_.input_reference) {
    // Input: this mesh, with its rho, is the reference, and each vertex's reference position is
    // where it is now (common/reference_grading.h).
    auto reference = std::make_shared<const ReferenceGrading<Mesh>>(mesh_);
    reference->attach(mesh_);
    options_.input_reference = std::move(reference);
  } else {
    EVOMESH_ASSERT_MSG(mesh_.find_field(kReferencePositionField) >= 0,
                       "DynamicCycleOptions::input_reference needs the mesh of the cycle it came from (its reference positions)");
  }
  if (options_.max_elements > 0.0) require_size_within(mesh_, options_.max_elements);
}

template <class Mesh>
DynamicCycle<Mesh>::~DynamicCycle() = default;

template <class Mesh>
void DynamicCycle<Mesh>::update_rho() {
  switch (options_.rho.source) {
    case DensitySource::Boundary:  // the carried boundary reference, Laplace inside
      apply_tag_sizes(mesh_, options_.rho.tag_size);
      solve_laplace_interior(mesh_, options_.rho.laplace);
      apply_size_bounds(mesh_, options_.rho);
      break;
    case DensitySource::Input:  // the reference grading, transported with the boundary
      // Every rho stage extends X again, the settling rounds' too: taking their interior X as
      // interpolated at the new vertices (they move nothing) saved two of W4's four extensions
      // but let the NACA 0012 soak creep to 10.1% (9.0% with every stage extended).
      options_.input_reference->evaluate(mesh_, options_.rho.laplace);
      apply_tag_sizes(mesh_, options_.rho.tag_size);
      apply_size_bounds(mesh_, options_.rho);
      break;
    case DensitySource::Carried:
      apply_tag_sizes(mesh_, options_.rho.tag_size);
      apply_size_bounds(mesh_, options_.rho);
      break;
    case DensitySource::Uniform:
    case DensitySource::Analytic:
    case DensitySource::Field: compute_density(mesh_, options_.rho); break;
  }
}

template <class Mesh>
void DynamicCycle<Mesh>::begin_stage() {
  stage_clock_ = std::chrono::steady_clock::now();
  switch (stage_) {
    case CycleStage::Move:
      if (records_.empty() || records_.back().cycle != cycle_ + 1) {  // a new cycle, not a further round
        records_.push_back(CycleRecord{});
        records_.back().cycle = cycle_ + 1;
        round_motion_ = motion_;
        if (!options_.velocity_field.empty() && !options_.velocity_continues) reset_velocity();
      }
      ++records_.back().rounds;
      boundary_reference_ = Traits::boundary_reference(mesh_);
      reference_positions_ = ReferenceGrading<Mesh>::save(mesh_);  // a vertex moved keeps its own
      mover_ = std::make_unique<MeshMover<Mesh>>(mesh_, round_motion_, options_.motion, observer_);
      break;
    case CycleStage::Coarsen:
      coarsener_ = std::make_unique<Coarsener<Mesh>>(mesh_, options_.coarsening, observer_, "coarsen",
                                                     [this](const Mesh& m, int e) { return marker_(m, e); });
      break;
    case CycleStage::Swap: swapper_ = Traits::make_swapper(mesh_, options_.swaps, observer_, "swap"); break;
    case CycleStage::Boundary:
      boundary_ = Traits::make_boundary_enricher(mesh_, options_.boundary, boundary_reference_, observer_, "boundary");
      break;
    case CycleStage::Rho: rho_done_ = false; break;
    case CycleStage::Enrich: enricher_ = Traits::make_enricher(mesh_, options_.enrichment, observer_, "enrich"); break;
  }
}

template <class Mesh>
void DynamicCycle<Mesh>::end_stage() {
  CycleRecord& r = records_.back();
  switch (stage_) {
    case CycleStage::Move:
      r.substeps += mover_->n_substeps();
      r.sigma_min = std::min(r.sigma_min, mover_->min_sigma());
      // Partial progress: the rest is moved in another round; no progress at all fails the cycle.
      if (mover_->failed() && mover_->reached() > 0.0 && (options_.one_round || r.rounds < options_.max_rounds)) {
        round_motion_ = remaining_motion(round_motion_, mover_->reached());
        partial_ = true;
      } else {
        r.move_failed = mover_->failed();
        partial_ = false;
      }
      marker_.record_move(mesh_, mover_->sigma_min());
      if (!options_.velocity_field.empty()) add_velocity(mover_->start_positions());
      ReferenceGrading<Mesh>::restore(mesh_, reference_positions_);  // undo the mover's resampling
      mover_.reset();
      if (options_.keep_rigid_surfaces) kept_.freeze(mesh_, motion_.rigid_tags());
      break;
    case CycleStage::Coarsen:
      r.collapses += coarsener_->n_collapses();
      r.refused += coarsener_->n_refused();
      coarsener_.reset();
      if (Traits::kCycleCompactsAfterCoarsening) mesh_.compact();
      break;
    case CycleStage::Swap:
      r.swaps += swapper_->n_swaps();
      r.refused += swapper_->n_refused();
      swapper_.reset();
      if (!Traits::kCycleCompactsAfterCoarsening) mesh_.compact();
      break;
    case CycleStage::Boundary:
      r.boundary_splits += boundary_->n_splits();
      r.refused += boundary_->n_refused();
      boundary_.reset();
      break;
    case CycleStage::Rho: break;
    case CycleStage::Enrich: {
      const EnrichmentCounts counts = Traits::enrichment_counts(*enricher_);
      r.insertions += counts.insertions;
      r.boundary_splits += counts.boundary_splits;
      r.swaps += counts.swaps;
      r.refused += counts.refused;
      enricher_.reset();
      // A sliver whose corners are all on a kept surface: nothing of the cycle could remove it (3D:
      // a boundary ear, removed by flipping the surface's diagonal under it, core3d/boundary_ear.h),
      // so it goes here, before anyone sees the stage's mesh (and before the thaw, which always
      // follows an enrich stage or a failed move, which makes no tetrahedron).
      if (!kept_.empty()) r.swaps += Traits::remove_kept_surface_slivers(mesh_, Traits::kCoarsenAngleDeg);
      mesh_.compact();
      Traits::after_enrichment(mesh_);
      break;
    }
  }
  r.stage_seconds[static_cast<std::size_t>(stage_)] += std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_clock_).count();
  if (listener_) listener_->on_stage_end(cycle_ + 1, stage_, mesh_);
}

template <class Mesh>
StepStatus DynamicCycle<Mesh>::step_stage() {
  switch (stage_) {
    case CycleStage::Move: return mover_->step();
    case CycleStage::Coarsen: return coarsener_->step();
    case CycleStage::Swap: return swapper_->step();
    case CycleStage::Boundary: return boundary_->step();
    case CycleStage::Rho:
      if (rho_done_) return StepStatus::Done;
      update_rho();
      if (options_.max_elements > 0.0) require_size_within(mesh_, options_.max_elements);
      rho_done_ = true;
      return StepStatus::Applied;
    case CycleStage::Enrich: return enricher_->step();
  }
  return StepStatus::Done;
}

template <class Mesh>
StepStatus DynamicCycle<Mesh>::step() {
  while (!finished_) {
    if (!stage_started_) {
      begin_stage();
      stage_started_ = true;
    }
    const StepStatus s = step_stage();
    if (s != StepStatus::Done) return s;
    end_stage();
    const bool move_failed = stage_ == CycleStage::Move && records_.back().move_failed;
    stage_started_ = false;
    if (move_failed) {
      kept_.thaw(mesh_);
      failed_ = true;
      finished_ = true;
      break;
    }
    if (stage_ == CycleStage::Enrich) {
      stage_ = CycleStage::Move;
      if (partial_ && options_.one_round) {  // the caller moves the rest (motion_left())
        kept_.thaw(mesh_);
        finished_ = true;
        break;
      }
      if (partial_) {  // another round of this cycle moves the rest
        kept_.thaw(mesh_);
        continue;
      }
      const bool first = cycle_ == 0 && !options_.rho_continues;
      if (settled_ < (first ? std::max(options_.settle_rounds, options_.first_settle_rounds) : options_.settle_rounds)) {
        // A settling round: coarsen, swap, boundary, rho, enrich again, with nothing moved (the
        // marker judges quality and size alone).
        ++settled_;
        ++records_.back().settle_rounds;
        marker_.record_move(mesh_, {});
        stage_ = CycleStage::Coarsen;
        continue;
      }
      kept_.thaw(mesh_);  // (frozen through the settling rounds too)
      settled_ = 0;
      if (++cycle_ >= n_cycles_) finished_ = true;
    } else {
      stage_ = static_cast<CycleStage>(static_cast<int>(stage_) + 1);
    }
  }
  return StepStatus::Done;
}

template <class Mesh>
bool DynamicCycle<Mesh>::run() {
  while (step() != StepStatus::Done) {
  }
  return !failed_;
}

template <class Mesh>
void DynamicCycle<Mesh>::reset_velocity() {
  int f = mesh_.find_field(options_.velocity_field);
  if (f < 0) f = mesh_.add_field(FieldInfo{options_.velocity_field, Mesh::dim, TransferRule::MoveWithVertex});
  for (int v = 0; v < static_cast<int>(mesh_.n_vertex_slots()); ++v)
    if (mesh_.is_vertex_live(v))
      for (int c = 0; c < 3; ++c) mesh_.field(v, f, c) = 0.0;
}

template <class Mesh>
void DynamicCycle<Mesh>::add_velocity(const std::vector<Point3>& start) {
  const int f = mesh_.find_field(options_.velocity_field);
  EVOMESH_ASSERT(f >= 0);
  for (int v = 0; v < static_cast<int>(mesh_.n_vertex_slots()) && static_cast<std::size_t>(v) < start.size(); ++v) {
    if (!mesh_.is_vertex_live(v)) continue;
    const Point3& p = mesh_.position(v);
    for (int c = 0; c < Mesh::dim; ++c) mesh_.field(v, f, c) += (p[static_cast<std::size_t>(c)] - start[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)]) / options_.time_step;
  }
}

}  // namespace evomesh
