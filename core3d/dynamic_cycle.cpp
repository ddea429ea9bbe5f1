#include "core3d/dynamic_cycle.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core3d/length_density.h"
#include "core3d/tet_mesher.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core3d {

DynamicCycle::DynamicCycle(TetMesh& mesh, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions& options,
                           OperationObserver* observer, CycleListener* listener)
    : mesh_(mesh), motion_(motion), n_cycles_(n_cycles), options_(options), observer_(observer), listener_(listener) {
  EVOMESH_ASSERT(n_cycles >= 0);
  finished_ = n_cycles == 0;
  options_.swaps.insert_points = false;
  if (!options_.rho_from_boundary) {
    EVOMESH_ASSERT_MSG(mesh.has_rho(), "the cycle needs rho when rho_from_boundary is false");
    for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
      if (!mesh.is_deleted(t))
        for (int v : mesh.tet(t)) EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "the cycle needs rho > 0 when rho_from_boundary is false");
  }
}

DynamicCycle::~DynamicCycle() = default;

double DynamicCycle::coarsen_priority(const TetMesh& m, int t) const {
  double q = 0.0;
  const std::size_t i = static_cast<std::size_t>(t);
  // Deformation since the move's start, only for tetrahedra the coarsening has not changed since.
  if (i < sigma_min_.size() && i < moved_.size() && moved_[i] == m.tet(t)) {
    const double s = sigma_min_[i];
    if (s < options_.coarsen_sigma) q = std::max(q, options_.coarsen_sigma / std::max(s, 1e-12));
  }
  const auto p = m.tet_points(t);
  const double dihedral = tetrahedron_worst(p[0], p[1], p[2], p[3]).min_dihedral_deg;
  if (dihedral < options_.coarsen_dihedral_deg) q = std::max(q, options_.coarsen_dihedral_deg / std::max(dihedral, 1e-9));
  q = std::max(q, size_marker(options_.coarsening.size_factor)(m, t));
  return q > 1.0 ? q : 0.0;
}

void DynamicCycle::begin_stage() {
  stage_clock_ = std::chrono::steady_clock::now();
  switch (stage_) {
    case CycleStage::Move:
      if (records_.empty() || records_.back().cycle != cycle_ + 1) {  // a new cycle, not a further round
        records_.push_back(CycleRecord{});
        records_.back().cycle = cycle_ + 1;
        round_motion_ = motion_;
      }
      ++records_.back().rounds;
      mover_ = std::make_unique<MeshMover<TetMesh>>(mesh_, round_motion_, options_.motion, observer_);
      break;
    case CycleStage::Coarsen: {
      CoarseningMarker<TetMesh> marker = [this](const TetMesh& m, int t) { return coarsen_priority(m, t); };
      coarsener_ = std::make_unique<Coarsener<TetMesh>>(mesh_, options_.coarsening, observer_, "coarsen", marker);
      break;
    }
    case CycleStage::Swap: swapper_ = std::make_unique<SliverRemover>(mesh_, options_.swaps, observer_, "swap"); break;
    case CycleStage::Boundary: boundary_ = std::make_unique<BoundaryEnricher>(mesh_, options_.boundary, observer_, "boundary"); break;
    case CycleStage::Rho: rho_done_ = false; break;
    case CycleStage::Enrich: enricher_ = std::make_unique<Enricher>(mesh_, options_.enrichment, observer_, "enrich"); break;
  }
}

void DynamicCycle::end_stage() {
  CycleRecord& r = records_.back();
  switch (stage_) {
    case CycleStage::Move:
      r.substeps += mover_->n_substeps();
      r.sigma_min = std::min(r.sigma_min, mover_->min_sigma());
      if (mover_->failed() && mover_->reached() > 0.0 && r.rounds < options_.max_rounds) {
        round_motion_ = remaining_motion(round_motion_, mover_->reached());
        partial_ = true;
      } else {
        r.move_failed = mover_->failed();
        partial_ = false;
      }
      sigma_min_ = mover_->sigma_min();
      moved_.resize(mesh_.n_tet_slots());
      for (int t = 0; t < static_cast<int>(mesh_.n_tet_slots()); ++t) moved_[static_cast<std::size_t>(t)] = mesh_.tet(t);
      mover_.reset();
      break;
    case CycleStage::Coarsen:
      r.collapses += coarsener_->n_collapses();
      r.refused += coarsener_->n_refused();
      coarsener_.reset();
      break;
    case CycleStage::Swap:
      r.swaps += swapper_->n_edge_removals() + swapper_->n_face_swaps();
      r.refused += swapper_->n_refused();
      swapper_.reset();
      mesh_.compact();
      break;
    case CycleStage::Boundary:
      r.boundary_splits += boundary_->n_splits();
      r.refused += boundary_->n_refused();
      boundary_.reset();
      break;
    case CycleStage::Rho: break;
    case CycleStage::Enrich:
      r.insertions += enricher_->n_insertions();
      r.boundary_splits += enricher_->n_boundary_splits();
      if (const SliverRemover* s = enricher_->sliver_remover()) {
        r.swaps += s->n_edge_removals() + s->n_face_swaps();
        r.insertions += s->n_insertions();
        r.refused += s->n_refused();
      }
      r.refused += enricher_->n_refused();
      enricher_.reset();
      mesh_.compact();
      // The split points that fell back towards the chord: onto the exact shape where valid now.
      snap_to_exact_surfaces(mesh_);
      break;
  }
  r.stage_seconds[static_cast<std::size_t>(stage_)] += std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_clock_).count();
  if (listener_) listener_->on_stage_end(cycle_ + 1, stage_, mesh_);
}

StepStatus DynamicCycle::step() {
  while (!finished_) {
    if (!stage_started_) {
      begin_stage();
      stage_started_ = true;
    }
    StepStatus s = StepStatus::Done;
    switch (stage_) {
      case CycleStage::Move: s = mover_->step(); break;
      case CycleStage::Coarsen: s = coarsener_->step(); break;
      case CycleStage::Swap: s = swapper_->step(); break;
      case CycleStage::Boundary: s = boundary_->step(); break;
      case CycleStage::Rho:
        if (!rho_done_) {
          if (options_.size > 0) {
            MesherOptions spacing;
            spacing.rho_from_boundary = true;
            set_mesher_density(mesh_, options_.size, options_.tag_size, spacing);
          } else if (options_.rho_from_boundary) {
            compute_boundary_density(mesh_);
          }
          rho_done_ = true;
          s = StepStatus::Applied;
        }
        break;
      case CycleStage::Enrich: s = enricher_->step(); break;
    }
    if (s != StepStatus::Done) return s;
    end_stage();
    const bool move_failed = stage_ == CycleStage::Move && records_.back().move_failed;
    stage_started_ = false;
    if (move_failed) {
      failed_ = true;
      finished_ = true;
      break;
    }
    if (stage_ == CycleStage::Enrich) {
      stage_ = CycleStage::Move;
      if (partial_) continue;
      if (++cycle_ >= n_cycles_) finished_ = true;
    } else {
      stage_ = static_cast<CycleStage>(static_cast<int>(stage_) + 1);
    }
  }
  return StepStatus::Done;
}

bool DynamicCycle::run() {
  while (step() != StepStatus::Done) {
  }
  return !failed_;
}

}  // namespace evomesh::core3d
