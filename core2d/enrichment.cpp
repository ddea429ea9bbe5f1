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
constexpr double kFeatureCounts = 0.5;  // lfs is kept only where it is below this times rho (header)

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
  features_ = FeatureSize(mesh);
  const std::size_t nv = mesh.n_vertices();
  lfs_.assign(nv, std::numeric_limits<double>::infinity());
  apex_angle_.assign(nv, 0.0);
  apex_of_.assign(nv, -1);
  side_of_.assign(nv, -1);
  edge2input_.assign(mesh.n_edges(), -1);
  for (EdgeHandle e : mesh.edges()) edge2input_[static_cast<std::size_t>(e.idx())] = features_.input_edge(e);
  for (std::size_t i = 0; i < features_.n_input_edges(); ++i)
    for (int v : {features_.edge_from(static_cast<int>(i)), features_.edge_to(static_cast<int>(i))}) {
      double& l = lfs_[static_cast<std::size_t>(v)];
      if (l == std::numeric_limits<double>::infinity()) l = features_.at_vertex(VertexHandle(v), mesh.point(VertexHandle(v)), l);
    }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!(lfs_[v] < kFeatureCounts * mesh.rho(VertexHandle(static_cast<int>(v))))) lfs_[v] = std::numeric_limits<double>::infinity();
    else track_lfs_ = true;
  }
  find_apexes();
  compute_work_bound();
  for (EdgeHandle e : mesh.edges())
    if (mesh.is_constrained(e)) push_boundary_edge(e);
  for (FaceHandle f : mesh.faces()) push_face(f);
}

// The apexes: a constrained vertex where two consecutive constrained edges (around it, through its
// triangles) make an angle below small_angle_deg inside the domain. Each constrained edge at an apex
// starts a side (an id); the edge's other end lies on it.
void Enricher::find_apexes() {
  const double limit = options_.small_angle_deg * M_PI / 180.0;
  for (std::size_t i = 0; i < features_.n_input_edges(); ++i)
    for (int vi : {features_.edge_from(static_cast<int>(i)), features_.edge_to(static_cast<int>(i))}) {
      const VertexHandle v(vi);
      if (apex_angle_[static_cast<std::size_t>(vi)] != 0.0) continue;
      apex_angle_[static_cast<std::size_t>(vi)] = -1.0;  // visited, not an apex (for now)
      // Walk the fan counter-clockwise from each constrained outgoing halfedge to the next one.
      double smallest = std::numeric_limits<double>::infinity();
      for (HalfedgeHandle start : mesh_.voh_range(v)) {
        if (!mesh_.is_constrained(mesh_.edge_handle(start)) || !mesh_.face_handle(start).is_valid()) continue;
        double sector = 0.0;
        HalfedgeHandle h = start;
        for (std::size_t guard = 0; guard < 1024; ++guard) {
          const FaceHandle f = mesh_.face_handle(h);
          if (!f.is_valid()) { sector = std::numeric_limits<double>::infinity(); break; }
          const HalfedgeHandle back = mesh_.prev_halfedge_handle(h);  // ends at v
          const Vec3 d0 = mesh_.point(mesh_.to_vertex_handle(h)) - mesh_.point(v);
          const Vec3 d1 = mesh_.point(mesh_.from_vertex_handle(back)) - mesh_.point(v);
          sector += std::atan2(d0[0] * d1[1] - d0[1] * d1[0], d0[0] * d1[0] + d0[1] * d1[1]);
          h = mesh_.opposite_halfedge_handle(back);
          if (mesh_.is_constrained(mesh_.edge_handle(h)) || h == start) break;
        }
        smallest = std::min(smallest, sector);
      }
      if (smallest < limit) apex_angle_[static_cast<std::size_t>(vi)] = smallest;
    }
  for (double& a : apex_angle_)
    if (a < 0.0) a = 0.0;
  for (VertexHandle x : mesh_.vertices()) {
    if (!(apex_angle_[static_cast<std::size_t>(x.idx())] > 0.0)) continue;
    for (HalfedgeHandle h : mesh_.voh_range(x)) {
      if (!mesh_.is_constrained(mesh_.edge_handle(h))) continue;
      const std::size_t u = static_cast<std::size_t>(mesh_.to_vertex_handle(h).idx());
      if (apex_angle_[u] > 0.0 || apex_of_[u] >= 0) continue;  // another apex, or another apex's side
      apex_of_[u] = x.idx();
      side_of_[u] = n_sides_++;
    }
  }
}

// The work bound of the header: the integral along each input edge of 1 / h_e, h_e the tent of the
// ends' lfs clamped to [lo, rho], lo = min(rho, max(lfs over the edge, feature_fraction * rho)),
// in closed form: G below is the integral of 1 / clamp(x, lo, hi) from 0 to x.
void Enricher::compute_work_bound() {
  const auto integral = [](double x, double lo, double hi) {
    if (x <= lo) return x / lo;
    if (x <= hi) return 1.0 + std::log(x / lo);
    return 1.0 + std::log(hi / lo) + (x - hi) / hi;
  };
  double boundary = 0.0;
  for (std::size_t i = 0; i < features_.n_input_edges(); ++i) {
    const VertexHandle a(features_.edge_from(static_cast<int>(i))), b(features_.edge_to(static_cast<int>(i)));
    const double length = (mesh_.point(b) - mesh_.point(a)).norm();
    const double rho = 0.5 * (mesh_.rho(a) + mesh_.rho(b));
    const double hi = rho;
    const double lo = std::min(rho, std::max(features_.over_edge(static_cast<int>(i), rho), options_.feature_fraction * rho));
    const double la = std::min(lfs_[static_cast<std::size_t>(a.idx())], rho), lb = std::min(lfs_[static_cast<std::size_t>(b.idx())], rho);
    const double peak = std::clamp(0.5 * (lb + length - la), 0.0, length);  // where la + t = lb + length - t
    boundary += integral(la + peak, lo, hi) - integral(la, lo, hi) + integral(lb + length - peak, lo, hi) - integral(lb, lo, hi);
  }
  const double estimate = estimated_elements(mesh_);
  const double bound = options_.work_factor * (static_cast<double>(mesh_.n_faces()) + estimate + boundary) + 1000.0;
  work_bound_ = bound < static_cast<double>(options_.max_insertions) ? static_cast<std::size_t>(bound) : options_.max_insertions;
}

void Enricher::grow_vertex_arrays(VertexHandle v) {
  const std::size_t n = static_cast<std::size_t>(v.idx()) + 1;
  if (lfs_.size() >= n) return;
  const std::size_t capacity = std::max(n, lfs_.size() + lfs_.size() / 2);
  lfs_.resize(capacity, std::numeric_limits<double>::infinity());
  apex_angle_.resize(capacity, 0.0);
  apex_of_.resize(capacity, -1);
  side_of_.resize(capacity, -1);
}

// A split point v of the constrained edge a-b on input edge i: its lfs (on the input edge, and
// 1-Lipschitz from a and b), its apex side (the side of a and b, when they are on one), and the
// input edge of its two constrained edges.
void Enricher::after_split(VertexHandle v, VertexHandle a, VertexHandle b, int input_edge) {
  grow_vertex_arrays(v);
  const std::size_t iv = static_cast<std::size_t>(v.idx()), ia = static_cast<std::size_t>(a.idx()), ib = static_cast<std::size_t>(b.idx());
  const Vec3& p = mesh_.point(v);
  if (track_lfs_) {
    double l = std::min(lfs_[ia] + (p - mesh_.point(a)).norm(), lfs_[ib] + (p - mesh_.point(b)).norm());
    const double cutoff = kFeatureCounts * mesh_.rho(v);
    if (input_edge >= 0) l = std::min(l, features_.on_edge(input_edge, p, std::min(l, cutoff)));
    lfs_[iv] = l < cutoff ? l : std::numeric_limits<double>::infinity();
  }
  const bool apex_a = apex_angle_[ia] > 0.0, apex_b = apex_angle_[ib] > 0.0;
  if (apex_a && apex_b) {  // an edge between two apexes: the nearer one's, on a side of its own
    apex_of_[iv] = (p - mesh_.point(a)).sqrnorm() <= (p - mesh_.point(b)).sqrnorm() ? a.idx() : b.idx();
    side_of_[iv] = n_sides_++;
  } else if (apex_a || apex_b) {
    const std::size_t x = apex_a ? ia : ib, other = apex_a ? ib : ia;
    if (apex_of_[other] == static_cast<int>(x)) {
      apex_of_[iv] = static_cast<int>(x);
      side_of_[iv] = side_of_[other];
    }
  } else if (apex_of_[ia] >= 0 && apex_of_[ia] == apex_of_[ib] && side_of_[ia] == side_of_[ib]) {
    apex_of_[iv] = apex_of_[ia];
    side_of_[iv] = side_of_[ia];
  }
  if (edge2input_.size() < mesh_.n_edges()) edge2input_.resize(mesh_.n_edges() + mesh_.n_edges() / 2, -1);
  for (HalfedgeHandle h : mesh_.voh_range(v))
    if (mesh_.is_constrained(mesh_.edge_handle(h))) edge2input_[static_cast<std::size_t>(mesh_.edge_handle(h).idx())] = input_edge;
}

// The shortest edge u-w of a skinny triangle joins two sides of one apex at about the same distance
// from it (cluster rule 3 of the header).
bool Enricher::across_apex(VertexHandle u, VertexHandle w) const {
  const std::size_t iu = static_cast<std::size_t>(u.idx()), iw = static_cast<std::size_t>(w.idx());
  const int x = apex_of_[iu];
  if (x < 0 || apex_of_[iw] != x || side_of_[iu] == side_of_[iw]) return false;
  const Vec3& px = mesh_.point(VertexHandle(x));
  const double du = (mesh_.point(u) - px).norm(), dw = (mesh_.point(w) - px).norm();
  return std::max(du, dw) <= 1.5 * std::min(du, dw);
}

// The constrained edge a-b lies on a side of an apex (an end is the apex, or both are on one side).
bool Enricher::on_apex_side(VertexHandle a, VertexHandle b) const {
  const int xa = apex_of(a.idx()), xb = apex_of(b.idx());
  return xa >= 0 && xa == xb;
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
  if (shape_ratio > 1.0) {
    const double lfs = std::min({lfs_[static_cast<std::size_t>(a.idx())], lfs_[static_cast<std::size_t>(b.idx())], lfs_[static_cast<std::size_t>(c.idx())]});
    if (lmin < floor_length(rho, lfs)) shape_ratio = 0.0;  // the floor (protection 1)
    else if (lmin == lab ? across_apex(a, b) : lmin == lbc ? across_apex(b, c) : across_apex(c, a)) shape_ratio = 0.0;  // rule 3
  }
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
  last_refusal_ = why;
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
  const double lfs = std::min(lfs_[static_cast<std::size_t>(a.idx())], lfs_[static_cast<std::size_t>(b.idx())]);
  if ((pb - pa).norm() < 2.0 * floor_length(rho, lfs))
    return refuse(OperationKind::BoundarySplit, Refusal::TooSmall, tried_point ? *tried_point : chord_mid, tried_radius, mesh_.id(a), mesh_.id(b), -1);
  // Concentric shells (protection 2) when exactly one end is an apex.
  const bool apex_a = is_apex(a), apex_b = is_apex(b);
  Vec3 shell;
  const bool shelled = apex_a != apex_b && shell_split_point(mesh_, h, apex_a, &shell);
  Vec3 p;
  const Refusal why = find_boundary_split(mesh_, inserter_, h, &p, shelled ? &shell : nullptr);
  if (why != Refusal::None) return refuse(OperationKind::BoundarySplit, why, p, tried_radius, mesh_.id(a), mesh_.id(b), -1);
  OperationEvent event;
  if (observer_) {
    const auto& ids = inserter_.cavity_ids();
    event.cavity = ids.data();
    event.n_cavity = ids.size() / 3;
  }
  const std::int64_t ia = mesh_.id(a), ib = mesh_.id(b);
  const int input_edge = edge2input_[static_cast<std::size_t>(mesh_.edge_handle(h).idx())];
  const bool shrunk = inserter_.shrunk();
  const VertexHandle v = inserter_.insert(p);
  ++n_boundary_splits_;
  after_split(v, a, b, input_edge);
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

// The split a triangle's point asks for, at the constrained edge of h. Cluster rule 3: not for a
// triangle refined for shape alone when the edge is on a side of an apex and its half would be
// shorter than the triangle's shortest edge. The triangle is queued again only when the split was
// made (a refused split leaves everything as it was: queueing it again would loop).
StepStatus Enricher::split_for_face(FaceHandle f, HalfedgeHandle h, const Vec3& p, double radius, double shortest, bool for_shape_only) {
  const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
  if (for_shape_only && on_apex_side(a, b) && 0.5 * (mesh_.point(b) - mesh_.point(a)).norm() < shortest)
    return refuse(OperationKind::BoundarySplit, Refusal::TooSmall, p, radius, mesh_.id(a), mesh_.id(b), -1);
  const StepStatus s = split_boundary_edge(h, &p, radius);
  if (s == StepStatus::Applied) push_face(f);
  return s;
}

StepStatus Enricher::refine_face(FaceHandle f, double radius, double shortest) {
  auto h0 = mesh_.halfedge_handle(f);
  const VertexHandle a = mesh_.from_vertex_handle(h0), b = mesh_.to_vertex_handle(h0), c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0));
  const double rho = (mesh_.rho(a) + mesh_.rho(b) + mesh_.rho(c)) / 3.0;
  const bool sized = radius > options_.size_factor * rho / std::sqrt(3.0);
  const HalfedgeHandle front = options_.method == PlacementMethod::VoronoiSegment && sized ? front_edge(f) : HalfedgeHandle();
  const Vec3 p = refinement_point(mesh_, f, front, options_.off_centers && radius / shortest > shape_bound_, shape_bound_);
  const Location loc = locate_point(mesh_, p, f, walk_seed_++, WalkLimit::Constraints);
  if (loc.kind == LocationKind::Outside) {
    if (!loc.halfedge.is_valid()) return refuse(OperationKind::Insertion, Refusal::OutsideDomain, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
    return split_for_face(f, loc.halfedge, p, radius, shortest, !sized);
  }
  if (loc.kind == LocationKind::OnVertex) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
  if (loc.kind == LocationKind::OnEdge && mesh_.is_constrained(mesh_.edge_handle(loc.halfedge)))
    return split_for_face(f, loc.halfedge, p, radius, shortest, !sized);
  const Refusal why = inserter_.find_cavity(p, loc.face);
  if (why != Refusal::None) return refuse(OperationKind::Insertion, why, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
  const HalfedgeHandle encroached = inserter_.encroached_boundary_edge(p);
  if (encroached.is_valid()) return split_for_face(f, encroached, p, radius, shortest, !sized);
  // The floor (protection 1): no point closer than the floor to a vertex of its cavity; the new
  // point's lfs, 1-Lipschitz from the cavity's vertices.
  double lfs = std::numeric_limits<double>::infinity();
  {
    double nearest = std::numeric_limits<double>::infinity(), floor = 0;
    for (HalfedgeHandle h : inserter_.cavity_boundary()) {
      const VertexHandle u = mesh_.from_vertex_handle(h);
      const double d = (mesh_.point(u) - p).norm();
      const double lu = lfs_[static_cast<std::size_t>(u.idx())];
      if (d < nearest) { nearest = d; floor = floor_length(mesh_.rho(u), lu); }
      if (track_lfs_) lfs = std::min(lfs, lu + d);
    }
    if (nearest < floor) return refuse(OperationKind::Insertion, Refusal::TooSmall, p, radius, mesh_.id(a), mesh_.id(b), mesh_.id(c));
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
  grow_vertex_arrays(v);
  if (lfs < kFeatureCounts * mesh_.rho(v)) lfs_[static_cast<std::size_t>(v.idx())] = lfs;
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
  for (;;) {
    while (next_entry(&entry)) {
      StepStatus s;
      if (entry.boundary_edge) {
        const EdgeHandle e(entry.element);
        if (mesh_.status(e).deleted() || !mesh_.is_constrained(e)) continue;
        HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
        if (mesh_.is_boundary(h)) h = mesh_.opposite_halfedge_handle(h);
        const int a = mesh_.from_vertex_handle(h).idx(), b = mesh_.to_vertex_handle(h).idx();
        if (!((a == entry.v0 && b == entry.v1) || (a == entry.v1 && b == entry.v0))) continue;
        if (n_insertions_ + n_boundary_splits_ >= work_bound_) return exhaust();
        s = split_boundary_edge(h, nullptr, 0.0);
      } else {
        const FaceHandle f(entry.element);
        if (mesh_.status(f).deleted()) continue;
        auto h = mesh_.halfedge_handle(f);
        const int v[3] = {mesh_.from_vertex_handle(h).idx(), mesh_.to_vertex_handle(h).idx(), mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)).idx()};
        bool same = false;
        for (int k = 0; k < 3; ++k)
          if (v[k] == entry.v0 && v[(k + 1) % 3] == entry.v1 && v[(k + 2) % 3] == entry.v2) same = true;
        if (!same) continue;
        double radius, shortest;
        if (!(face_priority(f, &radius, &shortest) > 1.0)) continue;
        if (n_insertions_ + n_boundary_splits_ >= work_bound_) return exhaust();
        s = refine_face(f, radius, shortest);
      }
      // A refusal that a change elsewhere can lift (no valid cavity, a walk that left the domain)
      // is tried again once the queue is empty, if something was inserted since; the others are
      // final while the element stands (see the header).
      if (s == StepStatus::Refused && (last_refusal_ == Refusal::NoCavity || last_refusal_ == Refusal::OutsideDomain)) deferred_.push_back(entry);
      return s;
    }
    const std::size_t done = n_insertions_ + n_boundary_splits_;
    if (deferred_.empty() || done == retry_mark_) return StepStatus::Done;
    retry_mark_ = done;
    for (const Entry& e : deferred_) push(e);
    deferred_.clear();
  }
}

// The work bound (protection 4): one refusal says why the pass ends, then it is over.
StepStatus Enricher::exhaust() {
  exhausted_ = true;
  clear_queue();
  deferred_.clear();
  return refuse(OperationKind::Insertion, Refusal::Exhausted, Vec3(0, 0, 0), 0.0, -1, -1, -1);
}

void Enricher::clear_queue() {
  queue_ = std::priority_queue<Entry>();
  for (std::vector<Entry>& bucket : buckets_) bucket.clear();
  top_level_ = -1;
  batch_.clear();
  batch_next_ = 0;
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
