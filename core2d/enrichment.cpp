#include "core2d/enrichment.h"

#include "common/error.h"
#include "core2d/boundary_split.h"
#include "core2d/point_location.h"
#include "core2d/point_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core2d {

namespace {

constexpr double kBoundaryFirst = 1e9;  // boundary edges are refined before triangles
constexpr double kFrontFirst = 1e6;     // Voronoi-segment method: front triangles before the others

}  // namespace

Enricher::Enricher(TriMesh& mesh, const EnrichmentOptions& options, OperationObserver* observer, const char* stage)
    : mesh_(mesh), options_(options), observer_(observer), stage_(stage), inserter_(mesh), swapper_(mesh, observer, stage, false) {
  EVOMESH_ASSERT(options.min_angle_deg > 0 && options.min_angle_deg < 60);
  EVOMESH_ASSERT(options.size_factor > 0 && options.boundary_factor > 0);
  shape_bound_ = 1.0 / (2.0 * std::sin(options.min_angle_deg * M_PI / 180.0));
  batch_ratio_ = options.method == PlacementMethod::VoronoiSegment ? 1.0 : std::max(1.0, options.batch_ratio);
  if (batch_ratio_ > 1.0) {
    inv_log_ratio_ = 1.0 / std::log(batch_ratio_);
    buckets_.resize(2 * kLevels);
  }
  std::array<double, 2> lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  std::array<double, 2> hi = {-lo[0], -lo[1]};
  for (VertexHandle v : mesh.vertices()) {
    EVOMESH_ASSERT_MSG(mesh.rho(v) > 0, "enrichment needs rho > 0 at every vertex");
    for (std::size_t c = 0; c < 2; ++c) {
      lo[c] = std::min(lo[c], mesh.point(v)[static_cast<int>(c)]);
      hi[c] = std::max(hi[c], mesh.point(v)[static_cast<int>(c)]);
    }
  }
  if (lo[0] <= hi[0]) grid_ = HilbertGrid(lo, hi);
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_constrained(e)) push_boundary_edge(e);
  for (FaceHandle f : mesh.faces()) push_face(f);
}

double Enricher::face_priority(FaceHandle f, double* circumradius, double* shortest) const {
  auto h = mesh_.halfedge_handle(f);
  const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h), c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
  const Vec3 &pa = mesh_.point(a), &pb = mesh_.point(b), &pc = mesh_.point(c);
  const double lab = (pb - pa).norm(), lbc = (pc - pb).norm(), lca = (pa - pc).norm();
  const double twice_area = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]);
  const double radius = lab * lbc * lca / (2.0 * twice_area);
  const double lmin = std::min({lab, lbc, lca});
  const double rho = (mesh_.rho(a) + mesh_.rho(b) + mesh_.rho(c)) / 3.0;
  *circumradius = radius;
  *shortest = lmin;
  const double size_ratio = radius / (options_.size_factor * rho / std::sqrt(3.0));
  double shape_ratio = radius / lmin / shape_bound_;
  if (lmin < options_.guard_fraction * rho) shape_ratio = 0.0;  // termination guard
  return std::max(size_ratio, shape_ratio);
}

HalfedgeHandle Enricher::front_edge(FaceHandle f) const {
  // Rebay's front: an edge of an active (too large) triangle whose other side is the boundary or an
  // accepted triangle. The longest such edge is the one the new point is built on.
  HalfedgeHandle best;
  double best_length = -1.0;
  for (HalfedgeHandle h : mesh_.fh_range(f)) {
    const FaceHandle g = mesh_.face_handle(mesh_.opposite_halfedge_handle(h));
    double radius, shortest;
    if (g.is_valid() && face_priority(g, &radius, &shortest) > 1.0) continue;
    const double length = mesh_.calc_edge_length(h);
    if (length > best_length) { best_length = length; best = h; }
  }
  return best;
}

bool Enricher::size_marked(FaceHandle f) const {
  double radius, shortest;
  face_priority(f, &radius, &shortest);
  auto h = mesh_.halfedge_handle(f);
  const double rho = (mesh_.rho(mesh_.from_vertex_handle(h)) + mesh_.rho(mesh_.to_vertex_handle(h)) +
                      mesh_.rho(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)))) / 3.0;
  return radius > options_.size_factor * rho / std::sqrt(3.0);
}

void Enricher::push_face(FaceHandle f) {
  if (mesh_.status(f).deleted()) return;
  double radius, shortest;
  double priority = face_priority(f, &radius, &shortest);
  if (!(priority > 1.0)) return;
  if (options_.method == PlacementMethod::VoronoiSegment && size_marked(f) && front_edge(f).is_valid()) priority += kFrontFirst;
  const HalfedgeHandle h = mesh_.halfedge_handle(f);
  const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h), c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
  const Vec3 centroid = (mesh_.point(a) + mesh_.point(b) + mesh_.point(c)) / 3.0;
  push(Entry{priority, f.idx(), a.idx(), b.idx(), c.idx(), grid_.key(centroid[0], centroid[1]), false});
}

void Enricher::push_boundary_edge(EdgeHandle e) {
  if (mesh_.status(e).deleted() || !mesh_.is_constrained(e)) return;
  const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
  const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
  const double length = (mesh_.point(b) - mesh_.point(a)).norm();
  const double rho = 0.5 * (mesh_.rho(a) + mesh_.rho(b));
  const double ratio = length / (options_.boundary_factor * rho);
  if (!(ratio > 1.0)) return;
  push(Entry{kBoundaryFirst + ratio, e.idx(), a.idx(), b.idx(), -1, grid_.key(0.5 * (mesh_.point(a)[0] + mesh_.point(b)[0]), 0.5 * (mesh_.point(a)[1] + mesh_.point(b)[1])), true});
}

void Enricher::push_around(const std::vector<FaceHandle>& faces) {
  for (FaceHandle f : faces) {
    push_face(f);
    for (HalfedgeHandle h : mesh_.fh_range(f)) {
      if (mesh_.is_constrained(mesh_.edge_handle(h))) push_boundary_edge(mesh_.edge_handle(h));
      else if (options_.method == PlacementMethod::VoronoiSegment) push_face(mesh_.face_handle(mesh_.opposite_halfedge_handle(h)));
    }
  }
}

StepStatus Enricher::refuse(OperationKind kind, Refusal why, const Vec3& p, double radius, std::int64_t a, std::int64_t b, std::int64_t c) {
  ++n_refused_;
  if (observer_) {
    OperationEvent event;
    event.kind = kind;
    event.refusal = why;
    event.vertices = {a, b, c, -1};
    event.point = {p[0], p[1], 0.0};
    event.radius = radius;
    event.stage = stage_;
    observer_->on_operation(event);
  }
  return StepStatus::Refused;
}

void Enricher::restore_delaunay_after_shrink(VertexHandle v) {
  for (HalfedgeHandle h : mesh_.voh_range(v)) swapper_.push(mesh_.edge_handle(mesh_.next_halfedge_handle(h)));
  swapper_.run();
  touched_.clear();
  for (EdgeHandle e : swapper_.take_flipped())
    for (int k = 0; k < 2; ++k) {
      const FaceHandle f = mesh_.face_handle(mesh_.halfedge_handle(e, static_cast<unsigned>(k)));
      if (f.is_valid()) touched_.push_back(f);
    }
  push_around(touched_);
}

StepStatus Enricher::split_boundary_edge(HalfedgeHandle h, const Vec3* tried_point, double tried_radius) {
  const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
  const Vec3 &pa = mesh_.point(a), &pb = mesh_.point(b);
  const double rho = 0.5 * (mesh_.rho(a) + mesh_.rho(b));
  const Vec3 chord_mid = 0.5 * (pa + pb);
  if ((pb - pa).norm() < 2.0 * options_.guard_fraction * rho)
    return refuse(OperationKind::BoundarySplit, Refusal::TooSmall, tried_point ? *tried_point : chord_mid, tried_radius, mesh_.id(a), mesh_.id(b), -1);
  Vec3 p;
  const Refusal why = find_boundary_split(mesh_, inserter_, h, &p);
  if (why != Refusal::None) return refuse(OperationKind::BoundarySplit, why, p, tried_radius, mesh_.id(a), mesh_.id(b), -1);
  OperationEvent event;
  if (observer_) {
    const auto& ids = inserter_.cavity_ids();
    event.cavity = ids.data();
    event.n_cavity = ids.size() / 3;
  }
  const std::int64_t ia = mesh_.id(a), ib = mesh_.id(b);
  const bool shrunk = inserter_.shrunk();
  const VertexHandle v = inserter_.insert(p);
  ++n_boundary_splits_;
  if (observer_) {
    event.kind = OperationKind::BoundarySplit;
    event.vertices = {ia, ib, mesh_.id(v), -1};
    event.point = {p[0], p[1], 0.0};
    event.radius = tried_radius;
    event.stage = stage_;
    observer_->on_operation(event);
  }
  push_around(inserter_.new_faces());
  if (shrunk) restore_delaunay_after_shrink(v);
  return StepStatus::Applied;
}

StepStatus Enricher::refine_face(FaceHandle f, double radius, double shortest) {
  auto h0 = mesh_.halfedge_handle(f);
  const VertexHandle a = mesh_.from_vertex_handle(h0), b = mesh_.to_vertex_handle(h0), c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0));
  const HalfedgeHandle front = options_.method == PlacementMethod::VoronoiSegment && size_marked(f) ? front_edge(f) : HalfedgeHandle();
  const Vec3 p = refinement_point(mesh_, f, front, options_.off_centers && radius / shortest > shape_bound_, shape_bound_);
  const Location loc = locate_point(mesh_, p, f, walk_seed_++, WalkLimit::Constraints);
  if (loc.kind == LocationKind::Outside) {
    if (!loc.halfedge.is_valid()) return refuse(OperationKind::Insertion, Refusal::OutsideDomain, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
    const StepStatus s = split_boundary_edge(loc.halfedge, &p, radius);
    push_face(f);
    return s;
  }
  if (loc.kind == LocationKind::OnVertex) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
  if (loc.kind == LocationKind::OnEdge && mesh_.is_constrained(mesh_.edge_handle(loc.halfedge))) {
    const StepStatus s = split_boundary_edge(loc.halfedge, &p, radius);
    push_face(f);
    return s;
  }
  const Refusal why = inserter_.find_cavity(p, loc.face);
  if (why != Refusal::None) return refuse(OperationKind::Insertion, why, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
  const HalfedgeHandle encroached = inserter_.encroached_boundary_edge(p);
  if (encroached.is_valid()) {
    const StepStatus s = split_boundary_edge(encroached, &p, radius);
    push_face(f);
    return s;
  }
  // Termination guard: no point closer than the guard to a vertex of its cavity.
  {
    double nearest = std::numeric_limits<double>::infinity(), rho = 0;
    for (HalfedgeHandle h : inserter_.cavity_boundary()) {
      const VertexHandle u = mesh_.from_vertex_handle(h);
      const double d = (mesh_.point(u) - p).norm();
      if (d < nearest) { nearest = d; rho = mesh_.rho(u); }
    }
    if (nearest < options_.guard_fraction * rho) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
  }
  OperationEvent event;
  if (observer_) {
    const auto& ids = inserter_.cavity_ids();
    event.cavity = ids.data();
    event.n_cavity = ids.size() / 3;
  }
  const bool shrunk = inserter_.shrunk();
  const VertexHandle v = inserter_.insert(p);
  ++n_insertions_;
  if (observer_) {
    event.kind = OperationKind::Insertion;
    event.vertices = {mesh_.id(v), -1, -1, -1};
    event.point = {p[0], p[1], 0.0};
    event.radius = radius;
    event.stage = stage_;
    observer_->on_operation(event);
  }
  push_around(inserter_.new_faces());
  if (shrunk) restore_delaunay_after_shrink(v);
  return StepStatus::Applied;
}

void Enricher::push(const Entry& entry) {
  if (batch_ratio_ <= 1.0) {
    queue_.push(entry);
    return;
  }
  // Bucket of the priority without its class offset: floor(log_ratio(raw)), raw > 1; boundary edges
  // above every triangle.
  const double raw = entry.boundary_edge ? entry.priority - kBoundaryFirst : entry.priority;
  const double x = std::log(raw) * inv_log_ratio_;
  int level = x < static_cast<double>(kLevels - 1) ? std::max(0, static_cast<int>(x)) : kLevels - 1;
  if (entry.boundary_edge) level += kLevels;
  std::vector<Entry>& bucket = buckets_[static_cast<std::size_t>(level)];
  if (bucket.capacity() == 0 && !spare_.empty()) {  // storage of a finished batch, not a fresh array
    bucket.swap(spare_.back());
    spare_.pop_back();
  }
  bucket.push_back(entry);
  top_level_ = std::max(top_level_, level);
}

// The next element to try (see the header): one worse than the current batch first, else the batch's
// next in Hilbert order; an empty batch is refilled from the worst bucket (or, strictly, from the
// equally worst entries of the heap).
bool Enricher::next_entry(Entry* entry) {
  const bool in_batch = batch_next_ < batch_.size();
  if (batch_ratio_ <= 1.0) {
    if (in_batch && !queue_.empty() && queue_.top().priority > batch_worst_) {
      *entry = queue_.top();
      queue_.pop();
      return true;
    }
    if (!in_batch) {
      batch_.clear();
      batch_next_ = 0;
      if (queue_.empty()) return false;
      batch_worst_ = queue_.top().priority;
      while (!queue_.empty() && queue_.top().priority == batch_worst_) {
        batch_.push_back(queue_.top());
        queue_.pop();
      }
      sort_batch();
    }
  } else {
    while (top_level_ >= 0 && buckets_[static_cast<std::size_t>(top_level_)].empty()) --top_level_;
    if (in_batch && top_level_ > batch_level_) {
      std::vector<Entry>& worse = buckets_[static_cast<std::size_t>(top_level_)];
      *entry = worse.back();
      worse.pop_back();
      return true;
    }
    if (!in_batch) {
      batch_.clear();
      batch_next_ = 0;
      if (top_level_ < 0) return false;
      if (batch_.capacity() > 0) spare_.push_back(std::move(batch_));
      batch_ = std::move(buckets_[static_cast<std::size_t>(top_level_)]);
      buckets_[static_cast<std::size_t>(top_level_)] = std::vector<Entry>();
      batch_level_ = top_level_;
      sort_batch();
    }
  }
  *entry = batch_[batch_next_++];
  return true;
}

// Stable sort of the batch by Hilbert key (ties keep the order they were queued in): insertion sort
// for a few entries, else a least-significant-digit radix sort, 8 bits per pass, through a scratch
// array kept between batches.
void Enricher::sort_batch() {
  const std::size_t n = batch_.size();
  if (n < 32) {
    for (std::size_t i = 1; i < n; ++i)
      for (std::size_t j = i; j > 0 && batch_[j - 1].key > batch_[j].key; --j) std::swap(batch_[j - 1], batch_[j]);
    return;
  }
  sort_scratch_.resize(n);
  for (unsigned shift = 0; shift < 32; shift += 8) {
    std::size_t start[257] = {};
    for (const Entry& e : batch_) ++start[((e.key >> shift) & 255u) + 1];
    if (*std::max_element(start + 1, start + 257) == n) continue;  // one digit for all: nothing to do
    for (int d = 0; d < 256; ++d) start[d + 1] += start[d];
    for (const Entry& e : batch_) sort_scratch_[start[(e.key >> shift) & 255u]++] = e;
    batch_.swap(sort_scratch_);
  }
}

StepStatus Enricher::step() {
  Entry entry;
  while (n_insertions_ + n_boundary_splits_ < options_.max_insertions && next_entry(&entry)) {
    if (entry.boundary_edge) {
      const EdgeHandle e(entry.element);
      if (mesh_.status(e).deleted() || !mesh_.is_constrained(e)) continue;
      HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
      if (mesh_.is_boundary(h)) h = mesh_.opposite_halfedge_handle(h);
      const int a = mesh_.from_vertex_handle(h).idx(), b = mesh_.to_vertex_handle(h).idx();
      if (!((a == entry.v0 && b == entry.v1) || (a == entry.v1 && b == entry.v0))) continue;
      return split_boundary_edge(h, nullptr, 0.0);
    }
    const FaceHandle f(entry.element);
    if (mesh_.status(f).deleted()) continue;
    auto h = mesh_.halfedge_handle(f);
    const int v[3] = {mesh_.from_vertex_handle(h).idx(), mesh_.to_vertex_handle(h).idx(), mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)).idx()};
    bool same = false;
    for (int s = 0; s < 3; ++s)
      if (v[s] == entry.v0 && v[(s + 1) % 3] == entry.v1 && v[(s + 2) % 3] == entry.v2) same = true;
    if (!same) continue;
    double radius, shortest;
    if (!(face_priority(f, &radius, &shortest) > 1.0)) continue;
    return refine_face(f, radius, shortest);
  }
  return StepStatus::Done;
}

void Enricher::run() {
  while (step() != StepStatus::Done) {
  }
}

std::pair<std::size_t, std::size_t> enrich(TriMesh& mesh, const EnrichmentOptions& options, OperationObserver* observer) {
  Enricher enricher(mesh, options, observer);
  enricher.run();
  return {enricher.n_insertions(), enricher.n_boundary_splits()};
}

}  // namespace evomesh::core2d
