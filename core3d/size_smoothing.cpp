#include "core3d/size_smoothing.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"

namespace evomesh::core3d {

SmoothingOptions SizeSmoothingOptions::default_vertex() {
  SmoothingOptions o;
  o.objective = SmoothingObjective::Size;
  o.move_curved_boundary = false;
  o.max_iterations = 0;  // no compass search after the spring steps: W6 at 1e6 tetrahedra, 98.3% of
                         // its edges in the band with the smoothing's 1.00 s, 98.6% with 2
                         // iterations in 1.67 s, the lowest dihedral the same (bench/README.md)
  o.initial_step = 0.1;
  o.final_step = 0.01;
  return o;
}

SizeSmoother::SizeSmoother(TetMesh& mesh, const SizeSmoothingOptions& options, OperationObserver* observer, const char* stage)
    : mesh_(mesh), options_(options), observer_(observer), stage_(stage), smoother_(options.vertex) {
  EVOMESH_ASSERT_MSG(mesh.has_rho(), "smoothing to rho needs rho");
  EVOMESH_ASSERT(options.vertex.objective == SmoothingObjective::Size && options.low > 0 && options.high > options.low);
}

void SizeSmoother::mark() {
  // 1: an edge outside the band; 2: a corner of a tetrahedron touching a curved surface (not moved).
  marked_.assign(mesh_.n_vertices(), 0);
  for (const BoundaryFace& face : mesh_.boundary_faces()) {
    const SurfaceKind kind = mesh_.surface(face.tag).kind;
    if (kind == SurfaceKind::Sphere || kind == SurfaceKind::Cylinder)
      for (int v : face.v) marked_[at(v)] = 2;
  }
  for (int t = 0; t < static_cast<int>(mesh_.n_tet_slots()); ++t) {
    if (mesh_.is_deleted(t)) continue;
    const auto& tv = mesh_.tet(t);
    bool curved = false;
    for (int v : tv) curved = curved || marked_[at(v)] == 2;
    if (curved)
      for (int v : tv) marked_[at(v)] = marked_[at(v)] == 2 ? 2 : 3;  // 3: beside the curved surface
  }
  for (auto& m : marked_) m = m >= 2 ? 2 : 0;
  for (int t = 0; t < static_cast<int>(mesh_.n_tet_slots()); ++t) {
    if (mesh_.is_deleted(t)) continue;
    const auto& tv = mesh_.tet(t);
    for (const auto& e : tet_edge_vertices) {
      const int a = tv[at(e[0])], b = tv[at(e[1])];
      const double r = norm(sub(mesh_.point(a), mesh_.point(b))) / (0.5 * (mesh_.rho(a) + mesh_.rho(b)));
      if (r >= options_.low && r <= options_.high) continue;
      if (marked_[at(a)] == 0) marked_[at(a)] = 1;
      if (marked_[at(b)] == 0) marked_[at(b)] = 1;
    }
  }
}

StepStatus SizeSmoother::step() {
  while (sweep_ < options_.sweeps) {
    if (next_ == 0) mark();
    while (next_ < static_cast<int>(marked_.size())) {
      const int v = next_++;
      if (marked_[at(v)] != 1 || mesh_.is_vertex_deleted(v) || mesh_.is_kept(v)) continue;
      const VertexSmoothing& plan = smoother_.find_position(mesh_, v);
      const Point3 p = plan.point;
      OperationEvent event;
      event.kind = OperationKind::Smooth;
      event.refusal = plan.refusal;
      event.vertices = {mesh_.id(v), -1, -1, -1};
      event.point = p;
      event.stage = stage_;
      event.detail = "to rho";
      event.cavity_stride = 4;
      if (plan.refusal != Refusal::None) {
        ++n_refused_;
        if (observer_) observer_->on_operation(event);
        return StepStatus::Refused;
      }
      if (observer_) {
        ring_ids_.clear();
        for (int s : smoother_.star())
          for (int x : mesh_.tet(s)) ring_ids_.push_back(mesh_.id(x));
        event.cavity = ring_ids_.data();
        event.n_cavity = ring_ids_.size() / 4;
      }
      smoother_.smooth(mesh_, v);
      ++n_moves_;
      if (observer_) observer_->on_operation(event);
      return StepStatus::Applied;
    }
    ++sweep_;
    next_ = 0;
  }
  return StepStatus::Done;
}

void SizeSmoother::run() {
  while (step() != StepStatus::Done) {
  }
}

}  // namespace evomesh::core3d
