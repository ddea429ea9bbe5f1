#include "core2d/dynamic_cycle.h"

#include "core2d/boundary_split.h"
#include "common/error.h"
#include "core2d/length_density.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core2d {

namespace {

std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) ^ lo;
}

double face_area(const TriMesh& m, FaceHandle f) {
  const HalfedgeHandle h = m.halfedge_handle(f);
  const Vec3& a = m.point(m.from_vertex_handle(h));
  const Vec3& b = m.point(m.to_vertex_handle(h));
  const Vec3& c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

double face_min_angle_deg(const TriMesh& m, FaceHandle f) {
  const HalfedgeHandle h = m.halfedge_handle(f);
  const Vec3 p[3] = {m.point(m.from_vertex_handle(h)), m.point(m.to_vertex_handle(h)), m.point(m.to_vertex_handle(m.next_halfedge_handle(h)))};
  double smallest = M_PI;
  for (int k = 0; k < 3; ++k) {
    const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
    smallest = std::min(smallest, std::atan2(std::fabs(u[0] * w[1] - u[1] * w[0]), u | w));
  }
  return smallest * 180.0 / M_PI;
}

// The boundary halfedge (no face) that follows / precedes the boundary halfedge g around its loop.
HalfedgeHandle boundary_of(const TriMesh& m, HalfedgeHandle interior) { return m.opposite_halfedge_handle(interior); }

}  // namespace

DynamicCycle::DynamicCycle(TriMesh& mesh, const BoundaryMotion& motion, int n_cycles, const DynamicCycleOptions& options,
                           OperationObserver* observer, CycleListener* listener)
    : mesh_(mesh), motion_(motion), n_cycles_(n_cycles), options_(options), observer_(observer), listener_(listener) {
  EVOMESH_ASSERT(n_cycles >= 0);
  finished_ = n_cycles == 0;
  if (!options_.rho_from_boundary)
    for (VertexHandle v : mesh.vertices()) EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "the cycle needs rho > 0 when rho_from_boundary is false");
}

DynamicCycle::~DynamicCycle() = default;

double DynamicCycle::coarsen_priority(const TriMesh& m, FaceHandle f) const {
  double q = 0.0;
  const std::size_t i = static_cast<std::size_t>(f.idx());
  // Deformation since the move's start; only for faces the coarsening has not changed since.
  if (i < sigma_min_.size() && i < area_after_move_.size() && std::fabs(face_area(m, f) - area_after_move_[i]) <= 1e-12 * std::fabs(area_after_move_[i])) {
    const double s = sigma_min_[i];
    if (s < options_.coarsen_sigma) q = std::max(q, options_.coarsen_sigma / std::max(s, 1e-12));
  }
  const double angle = face_min_angle_deg(m, f);
  if (angle < options_.coarsen_angle_deg) q = std::max(q, options_.coarsen_angle_deg / std::max(angle, 1e-9));
  q = std::max(q, size_marker(options_.coarsening.size_factor)(m, f.idx()));
  return q > 1.0 ? q : 0.0;
}

void DynamicCycle::begin_stage() {
  stage_clock_ = std::chrono::steady_clock::now();
  switch (stage_) {
    case CycleStage::Move: {
      if (records_.empty() || records_.back().cycle != cycle_ + 1) {  // a new cycle, not a further round
        records_.push_back(CycleRecord{});
        records_.back().cycle = cycle_ + 1;
        round_motion_ = motion_;
      }
      ++records_.back().rounds;
      length_before_.clear();
      for (EdgeHandle e : mesh_.edges()) {
        if (!mesh_.is_boundary(e)) continue;
        const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
        length_before_[pair_key(mesh_.id(mesh_.from_vertex_handle(h)), mesh_.id(mesh_.to_vertex_handle(h)))] = mesh_.calc_edge_length(e);
      }
      mover_ = std::make_unique<MeshMover<TriMesh>>(mesh_, round_motion_, options_.motion, observer_);
      break;
    }
    case CycleStage::Coarsen: {
      // (sigma_min_ and area_after_move_ were taken at the end of the move)
      CoarseningMarker<TriMesh> marker = [this](const TriMesh& m, int f) { return coarsen_priority(m, FaceHandle(f)); };
      coarsener_ = std::make_unique<Coarsener<TriMesh>>(mesh_, options_.coarsening, observer_, "coarsen", marker);
      break;
    }
    case CycleStage::Swap: swapper_ = std::make_unique<DelaunaySwapper>(mesh_, observer_, "swap"); break;
    case CycleStage::Boundary: {
      inserter_ = std::make_unique<CavityInserter>(mesh_);
      boundary_queue_.clear();
      for (EdgeHandle e : mesh_.edges())
        if (mesh_.is_boundary(e)) boundary_queue_.push_back(e);
      break;
    }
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
      // Partial progress: the rest is moved in another round; no progress at all fails the cycle.
      if (mover_->failed() && mover_->reached() > 0.0 && r.rounds < options_.max_rounds) {
        round_motion_ = remaining_motion(round_motion_, mover_->reached());
        partial_ = true;
      } else {
        r.move_failed = mover_->failed();
        partial_ = false;
      }
      sigma_min_ = mover_->sigma_min();
      area_after_move_.assign(mesh_.n_faces(), 0.0);
      for (FaceHandle f : mesh_.faces()) area_after_move_[static_cast<std::size_t>(f.idx())] = face_area(mesh_, f);
      mover_.reset();
      break;
    case CycleStage::Coarsen:
      r.collapses += coarsener_->n_collapses();
      r.refused += coarsener_->n_refused();
      coarsener_.reset();
      mesh_.compact();
      break;
    case CycleStage::Swap:
      r.swaps += swapper_->n_swaps();
      r.refused += swapper_->n_refused();
      swapper_.reset();
      break;
    case CycleStage::Boundary: inserter_.reset(); break;
    case CycleStage::Rho: break;
    case CycleStage::Enrich:
      r.insertions += enricher_->n_insertions();
      r.boundary_splits += enricher_->n_boundary_splits();
      r.swaps += enricher_->n_swaps();
      r.refused += enricher_->n_refused();
      enricher_.reset();
      mesh_.compact();
      break;
  }
  r.stage_seconds[static_cast<std::size_t>(stage_)] += std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_clock_).count();
  if (listener_) listener_->on_stage_end(cycle_ + 1, stage_, mesh_);
}

StepStatus DynamicCycle::step_boundary() {
  while (!boundary_queue_.empty()) {
    const EdgeHandle e = boundary_queue_.back();
    boundary_queue_.pop_back();
    if (mesh_.status(e).deleted() || !mesh_.is_boundary(e)) continue;
    HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
    if (!mesh_.face_handle(h).is_valid()) h = mesh_.opposite_halfedge_handle(h);
    const double length = mesh_.calc_edge_length(e);
    // The neighbours on the same curve, along the boundary loop.
    const HalfedgeHandle b = boundary_of(mesh_, h);
    const HalfedgeHandle next = mesh_.next_halfedge_handle(b), prev = mesh_.prev_halfedge_handle(b);
    double shorter = std::numeric_limits<double>::infinity();
    for (HalfedgeHandle n : {next, prev})
      if (mesh_.curve(mesh_.edge_handle(n)) == mesh_.curve(e)) shorter = std::min(shorter, mesh_.calc_edge_length(mesh_.edge_handle(n)));
    const auto before = length_before_.find(pair_key(mesh_.id(mesh_.from_vertex_handle(h)), mesh_.id(mesh_.to_vertex_handle(h))));
    const bool stretched = before != length_before_.end() && length > options_.boundary_stretch * before->second;
    if (!(length > 2.0 * shorter) && !stretched) continue;
    Vec3 p;
    const std::int64_t ia = mesh_.id(mesh_.from_vertex_handle(h)), ib = mesh_.id(mesh_.to_vertex_handle(h));
    const Refusal why = find_boundary_split(mesh_, *inserter_, h, &p);
    OperationEvent event;
    event.kind = OperationKind::BoundarySplit;
    event.refusal = why;
    event.stage = "boundary";
    event.point = {p[0], p[1], 0.0};
    if (why != Refusal::Applied) {
      ++records_.back().refused;
      if (observer_) {
        event.vertices = {ia, ib, -1, -1};
        observer_->on_operation(event);
      }
      return StepStatus::Refused;
    }
    if (observer_) {
      const auto& ids = inserter_->cavity_ids();
      event.cavity = ids.data();
      event.n_cavity = ids.size() / 3;
    }
    const VertexHandle v = inserter_->insert(p);
    ++records_.back().boundary_splits;
    if (observer_) {
      event.vertices = {ia, ib, mesh_.id(v), -1};
      observer_->on_operation(event);
    }
    // The two halves and their neighbours may need splitting in turn; halves keep the old length
    // record out (they are new edges), so only the neighbour rule applies to them.
    for (HalfedgeHandle g : mesh_.voh_range(v))
      if (mesh_.is_boundary(mesh_.edge_handle(g))) boundary_queue_.push_back(mesh_.edge_handle(g));
    return StepStatus::Applied;
  }
  return StepStatus::Done;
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
      case CycleStage::Boundary: s = step_boundary(); break;
      case CycleStage::Rho:
        if (!rho_done_) {
          if (options_.rho_from_boundary) compute_boundary_density(mesh_);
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
      if (partial_) continue;  // another round of this cycle moves the rest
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

}  // namespace evomesh::core2d
