#include "core2d/boundary_enrichment.h"

#include "core2d/boundary_split.h"

#include <algorithm>
#include <limits>

namespace evomesh::core2d {

namespace {

std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) ^ lo;
}

}  // namespace

BoundaryEnricher::Reference BoundaryEnricher::reference(const TriMesh& mesh) {
  Reference lengths;
  for (EdgeHandle e : mesh.edges()) {
    if (!mesh.is_constrained(e)) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    lengths[pair_key(mesh.id(mesh.from_vertex_handle(h)), mesh.id(mesh.to_vertex_handle(h)))] = mesh.calc_edge_length(e);
  }
  return lengths;
}

BoundaryEnricher::BoundaryEnricher(TriMesh& mesh, const BoundaryEnrichmentOptions& options, const Reference* before,
                                   OperationObserver* observer, const char* stage)
    : mesh_(mesh), options_(options), before_(before), observer_(observer), stage_(stage), inserter_(mesh) {
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_constrained(e)) queue_.push_back(e);
}

StepStatus BoundaryEnricher::step() {
  while (!queue_.empty()) {
    const EdgeHandle e = queue_.back();
    queue_.pop_back();
    if (mesh_.status(e).deleted() || !mesh_.is_constrained(e)) continue;
    HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
    if (!mesh_.face_handle(h).is_valid()) h = mesh_.opposite_halfedge_handle(h);
    const double length = mesh_.calc_edge_length(e);
    // The neighbours on the same curve: the other constrained edges of its two ends on its curve.
    double shorter = std::numeric_limits<double>::infinity();
    for (VertexHandle end : {mesh_.from_vertex_handle(h), mesh_.to_vertex_handle(h)})
      for (HalfedgeHandle g : mesh_.voh_range(end)) {
        const EdgeHandle n = mesh_.edge_handle(g);
        if (n != e && mesh_.is_constrained(n) && mesh_.curve(n) == mesh_.curve(e)) shorter = std::min(shorter, mesh_.calc_edge_length(n));
      }
    const std::int64_t ia = mesh_.id(mesh_.from_vertex_handle(h)), ib = mesh_.id(mesh_.to_vertex_handle(h));
    bool stretched = false;
    if (before_) {
      const auto it = before_->find(pair_key(ia, ib));
      stretched = it != before_->end() && length > options_.stretch * it->second;
    }
    if (!(length > 2.0 * shorter) && !stretched) continue;
    Vec3 p(0, 0, 0);
    const Refusal why = find_boundary_split(mesh_, inserter_, h, &p);
    OperationEvent event;
    event.kind = OperationKind::BoundarySplit;
    event.refusal = why;
    event.stage = stage_;
    event.point = {p[0], p[1], 0.0};
    if (why != Refusal::None) {
      ++n_refused_;
      if (observer_) {
        event.vertices = {ia, ib, -1, -1};
        observer_->on_operation(event);
      }
      return StepStatus::Refused;
    }
    if (observer_) {
      const auto& ids = inserter_.cavity_ids();
      event.cavity = ids.data();
      event.n_cavity = ids.size() / 3;
    }
    const VertexHandle v = inserter_.insert(p);
    ++n_splits_;
    if (observer_) {
      event.vertices = {ia, ib, mesh_.id(v), -1};
      observer_->on_operation(event);
    }
    for (HalfedgeHandle g : mesh_.voh_range(v))
      if (mesh_.is_constrained(mesh_.edge_handle(g))) queue_.push_back(mesh_.edge_handle(g));
    return StepStatus::Applied;
  }
  return StepStatus::Done;
}

void BoundaryEnricher::run() {
  while (step() != StepStatus::Done) {
  }
}

}  // namespace evomesh::core2d
