// The definitions of Coarsener<Mesh> (common/coarsening.h), included by the one translation unit of
// each dimension that instantiates it (core2d/coarsening.cpp, core3d/coarsening.cpp).
#pragma once

#include "common/coarsening.h"

#include <algorithm>
#include <utility>

namespace evomesh {

template <class Mesh>
Coarsener<Mesh>::Coarsener(Mesh& mesh, const Options& options, OperationObserver* observer, const char* stage,
                           CoarseningMarker<Mesh> marker)
    : mesh_(mesh),
      options_(resolve_coarsening_options(mesh, options)),
      observer_(observer),
      stage_(stage),
      marker_(marker ? std::move(marker) : element_marker(options)),
      collapser_(mesh, options_),
      version_(mesh.n_vertex_slots(), 0) {
  for (int e = 0; e < static_cast<int>(mesh.n_element_slots()); ++e) push(e);
}

template <class Mesh>
void Coarsener<Mesh>::push(int element) {
  if (!mesh_.is_element_live(element)) return;
  const double priority = marker_(mesh_, element);
  if (!(priority > 0.0)) return;
  queue_.push(Entry{priority, element, mesh_.element_vertices(element)});
}

template <class Mesh>
StepStatus Coarsener<Mesh>::step() {
  constexpr int kEdges = Traits::EdgeCollapser::kEdgesPerElement;
  while (!queue_.empty()) {
    if (n_collapses_ >= options_.max_collapses) return StepStatus::Done;
    const Entry entry = queue_.top();
    queue_.pop();
    const int e = entry.element;
    if (!mesh_.is_element_live(e) || !Traits::same_element(mesh_.element_vertices(e), entry.vertices)) continue;
    if (!(marker_(mesh_, e) > 0.0)) continue;
    collapser_.begin_element();

    // Edges shortest first.
    double length2[kEdges];
    int order[kEdges];
    for (int k = 0; k < kEdges; ++k) {
      order[k] = k;
      const std::array<int, 2> ends = collapser_.edge(e, k);
      length2[k] = squared_distance(mesh_.position(ends[0]), mesh_.position(ends[1]));
    }
    std::stable_sort(order, order + kEdges, [&](int a, int b) { return length2[a] < length2[b]; });
    Refusal first_refusal = Refusal::None;
    for (int k : order) {
      const std::array<int, 2> ends = collapser_.edge(e, k);
      const std::uint64_t key = edge_key(ends[0], ends[1]);
      const std::uint32_t va = version_[static_cast<std::size_t>(std::min(ends[0], ends[1]))];
      const std::uint32_t vb = version_[static_cast<std::size_t>(std::max(ends[0], ends[1]))];
      if (const RefusedEdge* known = find_refused(key); known && known->version_a == va && known->version_b == vb) {
        if (first_refusal == Refusal::None) first_refusal = known->why;
        continue;
      }
      typename Traits::EdgeCollapser::Plan plan;
      const Refusal why = collapser_.plan(e, k, &plan);
      if (why != Refusal::None) {
        if (first_refusal == Refusal::None) first_refusal = why;
        remember_refused(key, va, vb, why);
        continue;
      }
      const std::int64_t removed_id = mesh_.id(collapser_.removed(plan)), survivor_id = mesh_.id(collapser_.survivor(plan));
      const Point3 position = collapser_.position(plan);
      collapser_.apply(e, k, plan, changed_, observer_ ? &ring_ids_ : nullptr);
      ++n_collapses_;
      if (observer_) {
        OperationEvent event;
        event.kind = OperationKind::Collapse;
        event.vertices = {removed_id, survivor_id, -1, -1};
        event.point = position;
        if (!ring_ids_.empty()) {
          event.cavity = ring_ids_.data();
          event.n_cavity = ring_ids_.size() / static_cast<std::size_t>(kNodes);
          event.cavity_stride = kNodes;
        }
        event.stage = stage_;
        observer_->on_operation(event);
      }
      for (int c : changed_)
        if (mesh_.is_element_live(c))
          for (int v : mesh_.element_vertices(c)) ++version_[static_cast<std::size_t>(v)];
      for (int c : changed_) push(c);
      return StepStatus::Applied;
    }
    ++n_refused_;
    if (observer_) {
      const std::array<int, 2> ends = collapser_.edge(e, order[0]);
      const Point3 a = mesh_.position(ends[0]), b = mesh_.position(ends[1]);
      OperationEvent event;
      event.kind = OperationKind::Collapse;
      event.refusal = first_refusal;
      event.vertices = {mesh_.id(ends[0]), mesh_.id(ends[1]), -1, -1};
      event.point = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
      event.stage = stage_;
      observer_->on_operation(event);
    }
    return StepStatus::Refused;
  }
  return StepStatus::Done;
}

template <class Mesh>
void Coarsener<Mesh>::run() {
  while (step() != StepStatus::Done) {
  }
}

}  // namespace evomesh
