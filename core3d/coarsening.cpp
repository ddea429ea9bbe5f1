#include "core3d/coarsening.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core3d/edge_split.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core3d {

CollapseOptions default_collapse() {
  CollapseOptions options;
  options.max_edge_factor = 1.3;
  return options;
}

CoarseningMarker size_marker(double size_factor) {
  return [size_factor](const TetMesh& m, int t) {
    const auto& tv = m.tet(t);
    double longest2 = 0.0, rho = 0.0;
    for (int k = 0; k < 6; ++k)
      longest2 = std::max(longest2, squared_distance(m.point(tv[at(tet_edge_vertices[k][0])]), m.point(tv[at(tet_edge_vertices[k][1])])));
    for (int v : tv) rho += 0.25 * m.rho(v);
    if (!(longest2 > 0.0)) return 0.0;
    const double ratio = size_factor * rho / std::sqrt(longest2);
    return ratio > 1.0 ? ratio : 0.0;
  };
}

Coarsener::Coarsener(TetMesh& mesh, const CoarseningOptions& options, OperationObserver* observer, const char* stage, CoarseningMarker marker)
    : mesh_(mesh),
      options_(options),
      observer_(observer),
      stage_(stage),
      marker_(marker ? std::move(marker) : size_marker(options.size_factor)),
      features_(mesh, options.features) {
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) push(t);
}

void Coarsener::push(int t) {
  if (mesh_.is_deleted(t)) return;
  const double priority = marker_(mesh_, t);
  if (!(priority > 0.0)) return;
  queue_.push(Entry{priority, t, mesh_.tet(t)});
}

StepStatus Coarsener::step() {
  while (!queue_.empty()) {
    if (n_collapses_ >= options_.max_collapses) return StepStatus::Done;
    const Entry entry = queue_.top();
    queue_.pop();
    const int t = entry.tet;
    if (mesh_.is_deleted(t) || mesh_.tet(t) != entry.v) continue;
    if (!(marker_(mesh_, t) > 0.0)) continue;

    // Edges shortest first.
    const std::array<int, 4> tv = mesh_.tet(t);
    double length2[6];
    int order[6];
    for (int k = 0; k < 6; ++k) {
      order[k] = k;
      length2[k] = squared_distance(mesh_.point(tv[at(tet_edge_vertices[k][0])]), mesh_.point(tv[at(tet_edge_vertices[k][1])]));
    }
    std::stable_sort(order, order + 6, [&](int a, int b) { return length2[a] < length2[b]; });
    Refusal first_refusal = Refusal::Applied;
    for (int k : order) {
      CollapsePlan plan;
      const Refusal why = plan_collapse(mesh_, features_, t, k, options_.collapse, &plan, &scratch_);
      if (why != Refusal::Applied) {
        if (first_refusal == Refusal::Applied) first_refusal = why;
        continue;
      }
      const std::int64_t removed_id = mesh_.id(plan.removed), survivor_id = mesh_.id(plan.survivor);
      if (observer_) {
        edge_star(mesh_, t, k, ring_);
        ring_ids_.clear();
        for (int r : ring_)
          for (int v : mesh_.tet(r)) ring_ids_.push_back(mesh_.id(v));
      }
      collapse_edge(mesh_, features_, plan, &changed_, &scratch_);
      ++n_collapses_;
      if (observer_) {
        OperationEvent event;
        event.kind = OperationKind::Collapse;
        event.vertices = {removed_id, survivor_id, -1, -1};
        event.point = plan.position;
        event.cavity = ring_ids_.data();
        event.n_cavity = ring_ids_.size() / 4;
        event.cavity_stride = 4;
        event.stage = stage_;
        observer_->on_operation(event);
      }
      for (int c : changed_) push(c);
      return StepStatus::Applied;
    }
    ++n_refused_;
    if (observer_) {
      const int a = tv[at(tet_edge_vertices[order[0]][0])], b = tv[at(tet_edge_vertices[order[0]][1])];
      const Point3 &pa = mesh_.point(a), &pb = mesh_.point(b);
      OperationEvent event;
      event.kind = OperationKind::Collapse;
      event.refusal = first_refusal;
      event.vertices = {mesh_.id(a), mesh_.id(b), -1, -1};
      event.point = {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])};
      event.stage = stage_;
      observer_->on_operation(event);
    }
    return StepStatus::Refused;
  }
  return StepStatus::Done;
}

void Coarsener::run() {
  while (step() != StepStatus::Done) {
  }
}

std::size_t coarsen(TetMesh& mesh, const CoarseningOptions& options, OperationObserver* observer) {
  Coarsener coarsener(mesh, options, observer);
  coarsener.run();
  SliverRemovalOptions sliver;
  sliver.insert_points = false;
  SliverRemover remover(mesh, sliver, observer);
  remover.run();
  return coarsener.n_collapses();
}

}  // namespace evomesh::core3d
