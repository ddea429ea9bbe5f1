#include "core2d/delaunay_swaps.h"

#include "core2d/edge_flip.h"

namespace evomesh::core2d {

DelaunaySwapper::DelaunaySwapper(TriMesh& mesh, OperationObserver* observer, const char* stage, bool queue_all)
    : mesh_(mesh), observer_(observer), stage_(stage) {
  queued_.assign(mesh.n_edges(), 0);
  record_flips_ = !queue_all;
  if (!queue_all) return;
  queue_.reserve(mesh.n_edges());
  for (EdgeHandle e : mesh.edges()) push(e);
}

void DelaunaySwapper::push(EdgeHandle e) {
  const std::size_t i = static_cast<std::size_t>(e.idx());
  if (i >= queued_.size()) queued_.resize(mesh_.n_edges(), 0);
  if (queued_[i] || mesh_.status(e).deleted() || mesh_.is_constrained(e)) return;
  queued_[i] = 1;
  queue_.push_back(e);
}

StepStatus DelaunaySwapper::step() {
  while (!queue_.empty()) {
    const EdgeHandle e = queue_.back();
    queue_.pop_back();
    queued_[static_cast<std::size_t>(e.idx())] = 0;
    if (mesh_.status(e).deleted() || !violates_delaunay(mesh_, e)) continue;
    const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
    const HalfedgeHandle o = mesh_.opposite_halfedge_handle(h);
    const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    const VertexHandle c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
    const VertexHandle d = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(o));
    const Refusal why = can_flip_edge(mesh_, e);
    if (observer_) {
      OperationEvent event;
      event.kind = OperationKind::Swap;
      event.refusal = why;
      event.vertices = {mesh_.id(a), mesh_.id(b), mesh_.id(c), mesh_.id(d)};
      event.stage = stage_;
      if (why != Refusal::None) observer_->on_operation(event);
      else {
        flip_edge(mesh_, e);
        observer_->on_operation(event);
      }
    } else if (why == Refusal::None) {
      flip_edge(mesh_, e);
    }
    if (why != Refusal::None) {
      ++n_refused_;
      return StepStatus::Refused;
    }
    ++n_swaps_;
    if (record_flips_) flipped_.push_back(e);
    // The four outer edges of the quadrilateral may now violate the criterion.
    for (HalfedgeHandle g : {mesh_.next_halfedge_handle(h), mesh_.prev_halfedge_handle(h), mesh_.next_halfedge_handle(o),
                             mesh_.prev_halfedge_handle(o)})
      push(mesh_.edge_handle(g));
    return StepStatus::Applied;
  }
  return StepStatus::Done;
}

std::size_t DelaunaySwapper::run() {
  const std::size_t before = n_swaps_;
  while (step() != StepStatus::Done) {
  }
  return n_swaps_ - before;
}

std::size_t make_delaunay(TriMesh& mesh, OperationObserver* observer) {
  DelaunaySwapper swapper(mesh, observer);
  return swapper.run();
}

bool is_constrained_delaunay(const TriMesh& mesh) {
  for (EdgeHandle e : mesh.edges())
    if (violates_delaunay(mesh, e)) return false;
  return true;
}

}  // namespace evomesh::core2d
