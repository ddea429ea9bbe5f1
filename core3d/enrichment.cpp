#include "core3d/enrichment.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "core3d/edge_split.h"
#include "core3d/point_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core3d {

namespace {

constexpr double kBoundaryFirst = 1e9;  // boundary edges are refined before tetrahedra
constexpr double kFarCircumcenter = 1e4;  // a circumcenter farther than this many edge lengths is outside
const double kRegularRadius = std::sqrt(6.0) / 4.0;  // circumradius of the regular tetrahedron of edge 1


double distance(const Point3& p, const Point3& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

double mean_rho(const TetMesh& mesh, int t) {
  double rho = 0;
  for (int v : mesh.tet(t)) rho += 0.25 * mesh.rho(v);
  return rho;
}

}  // namespace

double tetrahedron_size_ratio(const TetrahedronQuality& q, double rho, const EnrichmentOptions& o) {
  const double by_radius = q.circumradius / (o.size_factor * rho * kRegularRadius);
  if (o.size_edge_factor == 0) return by_radius;
  return std::min(by_radius, q.longest_edge / (o.size_edge_factor * o.size_factor * rho));
}

Enricher::Enricher(TetMesh& mesh, const EnrichmentOptions& options, OperationObserver* observer, const char* stage)
    : mesh_(mesh), options_(options), observer_(observer), stage_(stage), inserter_(mesh) {
  EVOMESH_ASSERT(options.size_factor > 0 && options.size_edge_factor >= 0 && options.boundary_factor > 0 && options.max_radius_edge > 0);
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t) {
    if (mesh.is_deleted(t)) continue;
    for (int v : mesh.tet(t)) EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "enrichment needs rho > 0 at every vertex");
  }
  for (int f = 0; f < static_cast<int>(mesh.n_boundary_faces()); ++f) push_boundary_edges_of_face(f);
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) push_tet(t);
}

double Enricher::size_bound(int t) const { return options_.size_factor * mean_rho(mesh_, t) * kRegularRadius; }

double Enricher::size_ratio(int t) const {
  const auto x = mesh_.tet_points(t);
  const TetrahedronQuality q = tetrahedron_quality(x[0], x[1], x[2], x[3]);
  return tetrahedron_size_ratio(q, mean_rho(mesh_, t), options_);
}

double Enricher::tet_priority(int t, double* circumradius) const {
  const auto x = mesh_.tet_points(t);
  const TetrahedronQuality q = tetrahedron_quality(x[0], x[1], x[2], x[3]);
  *circumradius = q.circumradius;
  const double rho = mean_rho(mesh_, t);
  const double size_ratio = tetrahedron_size_ratio(q, rho, options_);
  double shape_ratio = q.radius_edge_ratio / options_.max_radius_edge;
  if (q.shortest_edge < options_.guard_fraction * rho) shape_ratio = 0.0;  // termination guard
  const double priority = std::max(size_ratio, shape_ratio);
  return std::isfinite(priority) ? priority : 0.0;  // a flat tetrahedron is the sliver remover's
}

void Enricher::push_tet(int t) {
  if (mesh_.is_deleted(t)) return;
  double radius;
  const double priority = tet_priority(t, &radius);
  if (!(priority > 1.0)) return;
  queue_.push(Entry{priority, t, false, mesh_.tet(t)});
}

void Enricher::push_boundary_edges_of_face(int f) {
  const BoundaryFace& bf = mesh_.boundary_face(f);
  for (int i = 0; i < 3; ++i) {
    const int u = bf.v[at(i)], v = bf.v[at((i + 1) % 3)];
    if (u > v) continue;  // each boundary edge once: from the face holding it as u -> v with u < v
    const double length = distance(mesh_.point(u), mesh_.point(v));
    const double ratio = length / (options_.boundary_factor * 0.5 * (mesh_.rho(u) + mesh_.rho(v)));
    if (!(ratio > 1.0)) continue;
    queue_.push(Entry{kBoundaryFirst + ratio, f, true, {u, v, -1, -1}});
  }
}

void Enricher::push_around(const std::vector<int>& tets) {
  for (int t : tets) {
    push_tet(t);
    for (int n : mesh_.neighbours(t))
      if (!is_tet(n) && n != kNoNeighbour) push_boundary_edges_of_face(boundary_face_of(n));
  }
}

StepStatus Enricher::refuse(OperationKind kind, Refusal why, const Point3& p, double radius, const std::array<std::int64_t, 4>& ids) {
  ++n_refused_;
  if (observer_) {
    OperationEvent event;
    event.kind = kind;
    event.refusal = why;
    event.vertices = ids;
    event.point = p;
    event.radius = radius;
    event.stage = stage_;
    observer_->on_operation(event);
  }
  return StepStatus::Refused;
}

StepStatus Enricher::split_boundary_edge(int face, int u, int v, const Point3* tried_point, double tried_radius) {
  const Point3 &pu = mesh_.point(u), &pv = mesh_.point(v);
  const Point3 mid = {0.5 * (pu[0] + pv[0]), 0.5 * (pu[1] + pv[1]), 0.5 * (pu[2] + pv[2])};
  const std::array<std::int64_t, 4> ids = {mesh_.id(u), mesh_.id(v), -1, -1};
  const double rho = 0.5 * (mesh_.rho(u) + mesh_.rho(v));
  if (distance(pu, pv) < 2.0 * options_.guard_fraction * rho)
    return refuse(OperationKind::BoundarySplit, Refusal::TooSmall, tried_point ? *tried_point : mid, tried_radius, ids);
  const int t = mesh_.boundary_face(face).tet;
  const int k = local_edge(mesh_, t, u, v);
  EVOMESH_ASSERT(k >= 0);
  // Section 7: the new point on the tag's exact shape, or by Hermite interpolation (eqs 12-13).
  const SplitPoint sp = surface_split_point(mesh_, t, k, options_.surface);
  const Refusal why = can_split_edge(mesh_, t, k, &sp.point);
  if (why != Refusal::None) return refuse(OperationKind::BoundarySplit, why, mid, tried_radius, ids);
  const int m = split_edge(mesh_, t, k, &sp.point, &new_tets_);
  ++n_boundary_splits_;
  ++placed_[static_cast<std::size_t>(sp.placement)];
  if (observer_) {
    OperationEvent event;
    event.kind = OperationKind::BoundarySplit;
    event.vertices = {mesh_.id(u), mesh_.id(v), mesh_.id(m), -1};
    event.point = sp.point;
    event.radius = tried_radius;
    event.stage = stage_;
    event.detail = to_string(sp.placement);
    observer_->on_operation(event);
  }
  push_around(new_tets_);
  return StepStatus::Applied;
}

StepStatus Enricher::split_longest_edge(int face, const Point3& tried_point, double tried_radius) {
  const BoundaryFace& bf = mesh_.boundary_face(face);
  int best = 0;
  double best_length = -1;
  for (int i = 0; i < 3; ++i) {
    const double length = distance(mesh_.point(bf.v[at(i)]), mesh_.point(bf.v[at((i + 1) % 3)]));
    if (length > best_length) {
      best_length = length;
      best = i;
    }
  }
  return split_boundary_edge(face, bf.v[at(best)], bf.v[at((best + 1) % 3)], &tried_point, tried_radius);
}

StepStatus Enricher::refine_tet(int t) {
  const auto x = mesh_.tet_points(t);
  return refine_at(t, tetrahedron_circumcenter(x[0], x[1], x[2], x[3]), false);
}

StepStatus Enricher::centroid_or_refuse(int t, bool centroid, Refusal why, const Point3& p, double radius, const std::array<std::int64_t, 4>& ids) {
  // Only for a tetrahedron large by its edges: a flat one (large only by its circumradius) is the
  // sliver remover's, and its centroid would make flatter ones.
  const auto x = mesh_.tet_points(t);
  const TetrahedronQuality q = tetrahedron_quality(x[0], x[1], x[2], x[3]);
  const double rho = size_bound(t) / (options_.size_factor * kRegularRadius);
  if (centroid || !options_.centroid_fallback || !(q.longest_edge > options_.size_factor * rho)) return refuse(OperationKind::Insertion, why, p, radius, ids);
  return refine_at(t, tetrahedron_centroid(x), true);
}

StepStatus Enricher::refine_at(int t, const Point3& p_in, bool centroid) {
  const Point3 p = snap_tiny(p_in);
  const std::array<int, 4> tv = mesh_.tet(t);
  const std::array<std::int64_t, 4> ids = {mesh_.id(tv[0]), mesh_.id(tv[1]), mesh_.id(tv[2]), mesh_.id(tv[3])};
  double radius;
  tet_priority(t, &radius);
  {
    // A nearly flat tetrahedron has a circumcenter far away (possibly beyond the range of the exact
    // predicates): not walked to, taken as outside.
    const auto x = mesh_.tet_points(t);
    double longest = 0;
    for (int i = 1; i < 4; ++i) longest = std::max(longest, distance(x[0], x[at(i)]));
    const double d = distance(x[0], p);
    if (!(d <= kFarCircumcenter * longest)) return centroid_or_refuse(t, centroid, Refusal::OutsideDomain, p, radius, ids);
  }
  const PointLocation loc = locate_point(mesh_, p, t);
  if (loc.where == Location::Outside) {
    // Only boundary edges of a useful length are split for a point outside: a flat tetrahedron on
    // the boundary has a far circumcenter, and splitting for it would cascade along the boundary.
    const BoundaryFace& bf = mesh_.boundary_face(loc.boundary_face);
    double longest = 0, rho_face = 0;
    for (int i = 0; i < 3; ++i) {
      longest = std::max(longest, distance(mesh_.point(bf.v[at(i)]), mesh_.point(bf.v[at((i + 1) % 3)])));
      rho_face += mesh_.rho(bf.v[at(i)]) / 3;
    }
    if (longest < options_.outside_split_fraction * rho_face) return centroid_or_refuse(t, centroid, Refusal::OutsideDomain, p, radius, ids);
    const StepStatus s = split_longest_edge(loc.boundary_face, p, radius);
    if (s == StepStatus::Applied) push_tet(t);  // when it survived the split: try again
    return s;
  }
  if (loc.where == Location::OnVertex) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, ids);
  // The Delaunay guard (below) first on the tetrahedron holding p, which is in the cavity: most
  // such points are refused before the cavity is searched.
  if (!centroid)
    for (int v : mesh_.tet(loc.tet))
      if (distance(mesh_.point(v), p) < options_.delaunay_guard * radius) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, ids);
  const Refusal why = inserter_.find_cavity(p, loc.tet);
  if (why != Refusal::None) return refuse(OperationKind::Insertion, why, p, radius, ids);
  // Encroachment (Shewchuk): p inside the diametral ball of a boundary face of its cavity would make
  // a flat tetrahedron on that face; the face's longest edge is split instead when it is long enough.
  if (options_.split_encroached && !centroid) {  // the centroid is a quarter height from each face
    for (int c : inserter_.cavity())
      for (int n : mesh_.neighbours(c)) {
        if (is_tet(n) || n == kNoNeighbour) continue;
        const int f = boundary_face_of(n);
        const BoundaryFace& bf = mesh_.boundary_face(f);
        const Point3 center = triangle_circumcenter(mesh_.point(bf.v[0]), mesh_.point(bf.v[1]), mesh_.point(bf.v[2]));
        if (!(distance(center, p) < distance(center, mesh_.point(bf.v[0])))) continue;
        double longest = 0, rho_face = 0;
        for (int i = 0; i < 3; ++i) {
          longest = std::max(longest, distance(mesh_.point(bf.v[at(i)]), mesh_.point(bf.v[at((i + 1) % 3)])));
          rho_face += mesh_.rho(bf.v[at(i)]) / 3;
        }
        if (longest < options_.outside_split_fraction * rho_face) return centroid_or_refuse(t, centroid, Refusal::Encroachment, p, radius, ids);
        const StepStatus s = split_longest_edge(f, p, radius);
        if (s == StepStatus::Applied) push_tet(t);
        return s;
      }
  }
  // Termination guard: no point closer than the guard to a vertex of its cavity.
  double nearest = std::numeric_limits<double>::infinity(), rho = 0;
  for (int c : inserter_.cavity())
    for (int v : mesh_.tet(c)) {
      const double d = distance(mesh_.point(v), p);
      if (d < nearest) {
        nearest = d;
        rho = mesh_.rho(v);
      }
    }
  if (nearest < options_.guard_fraction * rho) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, ids);
  // Where the mesh is not Delaunay (the cycle's moves, collapses and smoothing leave it so), a
  // circumcenter may lie close to a vertex of its cavity; in a Delaunay mesh every one is at least
  // the circumradius away. Such a point is refused (the tetrahedron is left to the sliver removal):
  // inserted, its short edges make new tetrahedra bad by their radius-edge ratio, whose circumcenters
  // do the same (a cycle of the sphere moved a diameter: 435 insertions in one region, edges down to
  // 0.06 rho).
  if (!centroid && nearest < options_.delaunay_guard * radius) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, ids);
  OperationEvent event;
  if (observer_) {
    const auto& cavity = inserter_.cavity_ids();
    event.cavity = cavity.data();
    event.n_cavity = cavity.size() / 4;
    event.cavity_stride = 4;
  }
  const int v = inserter_.insert(p);
  ++n_insertions_;
  if (observer_) {
    event.kind = OperationKind::Insertion;
    event.vertices = {mesh_.id(v), -1, -1, -1};
    event.point = p;
    event.radius = radius;
    event.stage = stage_;
    observer_->on_operation(event);
  }
  new_tets_ = inserter_.new_tets();
  push_around(new_tets_);
  return StepStatus::Applied;
}

StepStatus Enricher::step() {
  // The phases: refinement, then sliver removal (unless the caller does it), then smoothing to rho.
  const auto smooth_to_rho = [this] {
    if (!options_.smooth_to_rho) return StepStatus::Done;
    sizes_ = std::make_unique<SizeSmoother>(mesh_, options_.size, observer_, "size");
    return sizes_->step();
  };
  if (sizes_) return sizes_->step();
  if (slivers_) {
    const StepStatus status = slivers_->step();
    return status == StepStatus::Done ? smooth_to_rho() : status;
  }
  while (!queue_.empty() && n_insertions_ + n_boundary_splits_ < options_.max_insertions) {
    const Entry entry = queue_.top();
    queue_.pop();
    if (entry.boundary_edge) {
      const BoundaryFace& bf = mesh_.boundary_face(entry.element);
      bool same = false;
      for (int i = 0; i < 3; ++i)
        if (bf.v[at(i)] == entry.v[0] && bf.v[at((i + 1) % 3)] == entry.v[1]) same = true;
      if (!same) continue;
      return split_boundary_edge(entry.element, entry.v[0], entry.v[1], nullptr, 0.0);
    }
    if (mesh_.is_deleted(entry.element) || mesh_.tet(entry.element) != entry.v) continue;
    double radius;
    if (!(tet_priority(entry.element, &radius) > 1.0)) continue;
    return refine_tet(entry.element);
  }
  if (!options_.remove_slivers) return smooth_to_rho();  // (the caller removes them, after)
  slivers_ = std::make_unique<SliverRemover>(mesh_, options_.sliver, observer_, "sliver");
  return slivers_->step();
}

void Enricher::run() {
  while (step() != StepStatus::Done) {
  }
}

SurfaceThenVolumeReport enrich_surface_then_volume(TetMesh& mesh, const BoundaryEnrichmentOptions& boundary, const EnrichmentOptions& volume,
                                                   OperationObserver* observer) {
  SurfaceThenVolumeReport report;
  BoundaryEnricher surface(mesh, boundary, observer, "boundary");
  surface.run();
  report.boundary_splits = surface.n_splits();
  report.boundary_passes = surface.n_passes();
  report.density = compute_boundary_density(mesh);
  Enricher enricher(mesh, volume, observer, "enrich");
  enricher.run();
  report.insertions = enricher.n_insertions();
  report.volume_boundary_splits = enricher.n_boundary_splits();
  return report;
}

}  // namespace evomesh::core3d
