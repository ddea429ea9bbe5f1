#include "core3d/sliver_removal.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core3d/boundary_face_swap.h"
#include "core3d/edge_split.h"
#include "core3d/face_swap.h"
#include "core3d/point_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core3d {

namespace {


TetrahedronQuality quality_of(const TetMesh& mesh, int t) {
  const auto x = mesh.tet_points(t);
  return tetrahedron_quality(x[0], x[1], x[2], x[3]);
}

double distance(const Point3& p, const Point3& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

double shape_of(const TetMesh& mesh, const std::array<int, 4>& v) {
  return tetrahedron_shape(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
}

// Whether p lies in the closed tetrahedron t, not at one of its corners (a valid seed of a cavity).
bool holds(const TetMesh& mesh, int t, const Point3& p) {
  int zeros = 0;
  for (int i = 0; i < 4; ++i) {
    auto x = mesh.tet_points(t);
    x[at(i)] = p;
    const Orientation o = orient3d(x[0], x[1], x[2], x[3]);
    if (o == Orientation::Negative) return false;
    if (o == Orientation::Zero) ++zeros;
  }
  return zeros < 3;
}

std::array<int, 4> sorted(std::array<int, 4> v) {
  std::sort(v.begin(), v.end());
  return v;
}

constexpr double kDegreesToRadians = 0.017453292519943295769236907684886;

// Whether a dihedral angle of the tetrahedron lies below the angle of cosine cos_min or above the
// angle of cosine cos_max, from the cosines alone (no trigonometry: this runs on every tetrahedron):
// the interior dihedral angle at the edge where faces k and l meet has cosine -n_k . n_l (unit
// outward normals). A face of zero area counts as out of bounds (its dihedral angles are 0).
bool dihedral_out_of_bounds(const std::array<Point3, 4>& x, double cos_min, double cos_max) {
  Point3 normal[4];
  for (int m = 0; m < 4; ++m) {
    const Point3& x0 = x[at(kFaceVertices[m][0])];
    normal[m] = cross(sub(x[at(kFaceVertices[m][1])], x0), sub(x[at(kFaceVertices[m][2])], x0));
    const double length = std::sqrt(dot(normal[m], normal[m]));
    if (!(length > 0)) return true;
    for (double& c : normal[m]) c /= length;
  }
  for (int m = 0; m < 4; ++m)
    for (int n = m + 1; n < 4; ++n) {
      const double cosine = -dot(normal[m], normal[n]);
      if (cosine > cos_min || cosine < cos_max) return true;
    }
  return false;
}

}  // namespace

bool is_sliver_candidate(const TetMesh& mesh, int t, const SliverRemovalOptions& options) {
  return dihedral_out_of_bounds(mesh.tet_points(t), std::cos(options.min_dihedral_deg * kDegreesToRadians),
                                std::cos(options.max_dihedral_deg * kDegreesToRadians));
}

SliverRemover::SliverRemover(TetMesh& mesh, const SliverRemovalOptions& options, OperationObserver* observer, const char* stage)
    : mesh_(mesh),
      options_(options),
      observer_(observer),
      stage_(stage),
      cos_min_(std::cos(options.min_dihedral_deg * kDegreesToRadians)),
      cos_max_(std::cos(options.max_dihedral_deg * kDegreesToRadians)),
      inserter_(mesh),
      smoother_(options.smoothing),
      edge_remover_(options.edge_removal) {
  EVOMESH_ASSERT(options.max_attempts > 0 && options.max_passes >= 1 && options.max_attempts_per_tet >= 0 && options.guard_fraction >= 0);
  for (int t = 0; t < static_cast<int>(mesh.n_tet_slots()); ++t)
    if (!mesh.is_deleted(t)) push(t);
}

void SliverRemover::push(int t) {
  if (mesh_.is_deleted(t) || !dihedral_out_of_bounds(mesh_.tet_points(t), cos_min_, cos_max_)) return;
  const TetrahedronQuality q = quality_of(mesh_, t);
  const double priority = std::isfinite(q.radius_ratio) ? q.radius_ratio : std::numeric_limits<double>::max();
  queue_.push(Entry{priority, t, mesh_.tet(t)});
}

// The attempt table: open addressing with linear probing on the sorted vertex set, grown (doubled)
// at half load, so an attempt allocates nothing but the occasional growth.
SliverRemover::AttemptSlot& SliverRemover::attempt_slot(const std::array<int, 4>& key) {
  if (2 * (attempts_used_ + 1) > attempts_.size()) {
    std::vector<AttemptSlot> old(std::max<std::size_t>(1024, 2 * attempts_.size()));
    old.swap(attempts_);
    attempts_used_ = 0;
    for (const AttemptSlot& slot : old)
      if (slot.key[0] >= 0) attempt_slot(slot.key) = slot;
  }
  const std::size_t mask = attempts_.size() - 1;
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int v : key) h = (h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(v))) * 0xBF58476D1CE4E5B9ull;
  for (std::size_t i = (h ^ (h >> 31)) & mask;; i = (i + 1) & mask) {
    AttemptSlot& slot = attempts_[i];
    if (slot.key == key) return slot;
    if (slot.key[0] < 0) {
      slot.key = key;
      ++attempts_used_;
      return slot;
    }
  }
}

void SliverRemover::push_all(const std::vector<int>& tets) {
  for (int t : tets) push(t);
}

StepStatus SliverRemover::report(OperationKind kind, Refusal why, const std::array<std::int64_t, 4>& ids, const Point3& p,
                                 const std::vector<std::int64_t>* ring) {
  if (why != Refusal::None) ++n_refused_;
  if (observer_) {
    OperationEvent event;
    event.kind = kind;
    event.refusal = why;
    event.vertices = ids;
    event.point = p;
    event.stage = stage_;
    event.cavity_stride = 4;
    if (ring) {
      event.cavity = ring->data();
      event.n_cavity = ring->size() / 4;
    }
    observer_->on_operation(event);
  }
  return why == Refusal::None ? StepStatus::Applied : StepStatus::Refused;
}

bool SliverRemover::try_boundary_swap(int t, int edge) {
  if (can_swap_22(mesh_, t, edge) != Refusal::None) return false;
  const BoundarySwap22 plan = plan_swap_22(mesh_, t, edge);
  double old_worst = std::min(shape_of(mesh_, plan.old_tets[0]), shape_of(mesh_, plan.old_tets[1]));
  double new_worst = std::min(shape_of(mesh_, plan.new_tets[0]), shape_of(mesh_, plan.new_tets[1]));
  if (plan.both_sides) {  // an interface: both sides change, and both count
    old_worst = std::min({old_worst, shape_of(mesh_, plan.other_old_tets[0]), shape_of(mesh_, plan.other_old_tets[1])});
    new_worst = std::min({new_worst, shape_of(mesh_, plan.other_new_tets[0]), shape_of(mesh_, plan.other_new_tets[1])});
  }
  if (!(new_worst > old_worst + options_.edge_removal.min_improvement)) return false;
  ring_ids_.clear();
  if (observer_)
    for (const auto& old : plan.old_tets)
      for (int v : old) ring_ids_.push_back(mesh_.id(v));
  const std::array<std::int64_t, 4> ids = {mesh_.id(plan.corners[0]), mesh_.id(plan.corners[1]), mesh_.id(plan.corners[2]), mesh_.id(plan.corners[3])};
  std::array<int, 2> other{-1, -1};
  const auto made = swap_22(mesh_, t, edge, plan.both_sides ? &other : nullptr);
  touched_.assign(made.begin(), made.end());
  if (plan.both_sides) touched_.insert(touched_.end(), other.begin(), other.end());
  ++n_boundary_swaps_;
  report(OperationKind::Swap, Refusal::None, ids, {0, 0, 0}, &ring_ids_);
  push_all(touched_);
  return true;
}

bool SliverRemover::try_face_swap(int t) {
  for (int i = 0; i < 4; ++i) {
    const int n = mesh_.neighbours(t)[at(i)];
    if (!is_tet(n) || can_swap_23(mesh_, t, i) != Refusal::None) continue;
    int e = -1;
    for (int j = 0; j < 4; ++j)
      if (mesh_.neighbours(n)[at(j)] == t) e = mesh_.tet(n)[at(j)];
    EVOMESH_ASSERT(e >= 0);
    const double old_worst = std::min(shape_of(mesh_, mesh_.tet(t)), shape_of(mesh_, mesh_.tet(n)));
    double new_worst = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      std::array<int, 4> v = mesh_.tet(t);
      v[at(kFaceVertices[i][k])] = e;
      new_worst = std::min(new_worst, shape_of(mesh_, v));
    }
    if (!(new_worst > old_worst + options_.edge_removal.min_improvement)) continue;
    ring_ids_.clear();
    if (observer_)
      for (int x : {t, n})
        for (int v : mesh_.tet(x)) ring_ids_.push_back(mesh_.id(v));
    const auto& tv = mesh_.tet(t);
    const std::array<std::int64_t, 4> ids = {mesh_.id(tv[at(kFaceVertices[i][0])]), mesh_.id(tv[at(kFaceVertices[i][1])]),
                                             mesh_.id(tv[at(kFaceVertices[i][2])]), mesh_.id(tv[at(i)])};
    const auto made = swap_23(mesh_, t, i);
    touched_.assign(made.begin(), made.end());
    ++n_face_swaps_;
    report(OperationKind::Swap, Refusal::None, ids, {0, 0, 0}, &ring_ids_);
    push_all(touched_);
    return true;
  }
  return false;
}

bool SliverRemover::try_insertion(int t, int worst_edge, Refusal* why, Point3* tried) {
  const std::array<int, 4> tv = mesh_.tet(t);
  const auto x = mesh_.tet_points(t);
  const Point3 centroid = tetrahedron_centroid(x);
  *tried = centroid;
  if (n_insertions_ >= options_.max_insertions) {
    *why = Refusal::Exhausted;
    return false;
  }
  Point3 p = centroid;
  int seed = t;
  {
    const Point3 center = tetrahedron_circumcenter(x[0], x[1], x[2], x[3]);
    edge_star(mesh_, t, worst_edge, star_);
    double longest = 0;
    for (int i = 1; i < 4; ++i) longest = std::max(longest, distance(x[at(i)], x[0]));
    if (distance(center, centroid) <= 10 * longest)  // a far (or infinite) circumcenter is outside the star anyway
      for (int s : star_)
        if (holds(mesh_, s, center)) {
          p = center;
          seed = s;
          break;
        }
  }
  p = snap_tiny(p);
  *tried = p;
  *why = inserter_.find_cavity(p, seed);
  if (*why != Refusal::None) return false;
  double nearest = std::numeric_limits<double>::infinity(), rho = 0;
  for (int c : inserter_.cavity())
    for (int v : mesh_.tet(c)) {
      const double d = distance(mesh_.point(v), p);
      if (d < nearest) {
        nearest = d;
        rho = mesh_.rho(v);
      }
    }
  if (nearest < options_.guard_fraction * rho) {
    *why = Refusal::TooSmall;
    return false;
  }
  {
    // Done only when the fan of p beats the cavity it replaces (worst mean ratio), like the swaps:
    // each new tetrahedron is a cavity tetrahedron with the corner opposite its boundary face replaced by p.
    const std::vector<int>& cavity = inserter_.cavity();
    double old_worst = std::numeric_limits<double>::infinity(), new_worst = std::numeric_limits<double>::infinity();
    for (int c : cavity) {
      old_worst = std::min(old_worst, shape_of(mesh_, mesh_.tet(c)));
      for (int i = 0; i < 4; ++i) {
        const int n = mesh_.neighbours(c)[at(i)];
        if (is_tet(n) && std::find(cavity.begin(), cavity.end(), n) != cavity.end()) continue;
        auto y = mesh_.tet_points(c);
        y[at(i)] = p;
        new_worst = std::min(new_worst, tetrahedron_shape(y[0], y[1], y[2], y[3]));
      }
    }
    if (!(new_worst > old_worst)) {
      *why = Refusal::Quality;
      return false;
    }
  }
  if (observer_) ring_ids_ = inserter_.cavity_ids();
  const int v = inserter_.insert(p);
  ++n_insertions_;
  touched_ = inserter_.new_tets();
  report(OperationKind::Insertion, Refusal::None, {mesh_.id(v), -1, -1, -1}, p, &ring_ids_);
  push_all(touched_);
  if (!mesh_.is_deleted(t) && mesh_.tet(t) == tv) push(t);  // the candidate survived: try again
  return true;
}

bool SliverRemover::try_smoothing(int t, Refusal* why, Point3* tried) {
  const std::array<int, 4> tv = mesh_.tet(t);
  int best = -1;
  double best_gain = 0;
  VertexSmoothing best_plan;
  *why = Refusal::Quality;
  for (int v : tv) {
    const VertexSmoothing& plan = smoother_.find_position(mesh_, v);
    ++n_smoothing_searches_;
    if (plan.refusal != Refusal::None) {
      if (best < 0 && plan.refusal != Refusal::Quality) *why = plan.refusal;
      continue;
    }
    const double gain = plan.new_quality - plan.old_quality;
    if (best < 0 || gain > best_gain) {
      best = v;
      best_gain = gain;
      best_plan = plan;
    }
  }
  *tried = mesh_.point(tv[0]);
  if (best < 0) return false;
  smoother_.adopt_position(mesh_, best_plan);  // the best corner's star again, without a second search
  const Point3 p = best_plan.point;
  touched_ = smoother_.star();
  ring_ids_.clear();
  if (observer_)
    for (int s : touched_)
      for (int v : mesh_.tet(s)) ring_ids_.push_back(mesh_.id(v));
  smoother_.smooth(mesh_, best);
  ++n_smoothings_;
  report(OperationKind::Smooth, Refusal::None, {mesh_.id(best), -1, -1, -1}, p, &ring_ids_);
  push_all(touched_);
  return true;
}

StepStatus SliverRemover::attempt(int t) {
  touched_.clear();
  const TetrahedronQuality q = quality_of(mesh_, t);
  std::array<int, 6> order = {0, 1, 2, 3, 4, 5};
  std::sort(order.begin(), order.end(), [&](int x, int y) { return q.dihedral_deg[at(x)] > q.dihedral_deg[at(y)]; });
  const std::array<int, 4> tv = mesh_.tet(t);
  auto edge_ids = [&](int k) {
    return std::array<std::int64_t, 4>{mesh_.id(tv[at(tet_edge_vertices[k][0])]), mesh_.id(tv[at(tet_edge_vertices[k][1])]), -1, -1};
  };

  // 1. The two edges with the largest dihedral angles: edge removal, or the 2-2 swap on the boundary.
  OperationKind last_kind = OperationKind::Swap;
  Refusal last_refusal = Refusal::None;
  for (int r = 0; r < 2; ++r) {
    const int k = order[at(r)];
    const EdgeRemoval& removal = edge_remover_.plan(mesh_, t, k);
    if (removal.refusal != Refusal::None) {
      if (r == 0) last_refusal = removal.refusal;
      if (removal.refusal == Refusal::Boundary && options_.boundary_swaps && try_boundary_swap(t, k)) return StepStatus::Applied;
      continue;
    }
    ring_ids_.clear();
    if (observer_)
      for (int s : edge_remover_.ring_tets())
        for (int v : mesh_.tet(s)) ring_ids_.push_back(mesh_.id(v));
    const auto ids = edge_ids(k);
    touched_ = edge_remover_.remove(mesh_);
    ++n_edge_removals_;
    report(OperationKind::Swap, Refusal::None, ids, {0, 0, 0}, &ring_ids_);
    push_all(touched_);
    return StepStatus::Applied;
  }

  // 2. A 2-3 face swap that raises the worst quality.
  if (try_face_swap(t)) return StepStatus::Applied;

  // 3. A point inside the ensemble.
  std::array<std::int64_t, 4> last_ids = edge_ids(order[0]);
  Point3 tried{0, 0, 0};
  if (options_.insert_points) {
    Refusal why = Refusal::None;
    if (try_insertion(t, order[0], &why, &tried)) return StepStatus::Applied;
    last_kind = OperationKind::Insertion;
    last_refusal = why;
    last_ids = {-1, -1, -1, -1};
  }

  // 4. A corner moved (smoothing) when the candidate is far out of bounds.
  if (options_.smooth_vertices && dihedral_score(mesh_.point(tv[0]), mesh_.point(tv[1]), mesh_.point(tv[2]), mesh_.point(tv[3])) < options_.smooth_below_deg) {
    Refusal why = Refusal::None;
    if (try_smoothing(t, &why, &tried)) return StepStatus::Applied;
    last_kind = OperationKind::Smooth;
    last_refusal = why;
    last_ids = {mesh_.id(tv[0]), mesh_.id(tv[1]), mesh_.id(tv[2]), mesh_.id(tv[3])};
  }
  return report(last_kind, last_refusal, last_ids, tried, nullptr);
}

// A further pass: the attempts are forgotten and the tetrahedra of dihedral score below
// smooth_below_deg queued again (the swaps and moves of the pass before changed their neighbourhood:
// a corner whose smoothing was refused may move now).
void SliverRemover::start_pass() {
  attempts_in_pass_ = 0;
  ++n_passes_;
  applied_in_pass_ = 0;
  std::fill(attempts_.begin(), attempts_.end(), AttemptSlot{});
  attempts_used_ = 0;
  const double cos_low = std::cos(options_.smooth_below_deg * kDegreesToRadians);
  const double cos_high = std::cos((180.0 - 2.0 * options_.smooth_below_deg) * kDegreesToRadians);
  for (int t = 0; t < static_cast<int>(mesh_.n_tet_slots()); ++t)
    if (!mesh_.is_deleted(t) && dihedral_out_of_bounds(mesh_.tet_points(t), cos_low, cos_high)) push(t);
}

StepStatus SliverRemover::step() {
  for (;;) {
    const StepStatus status = next_attempt();
    if (status != StepStatus::Done) {
      if (status == StepStatus::Applied) ++applied_in_pass_;
      return status;
    }
    if (applied_in_pass_ == 0 || n_passes_ >= options_.max_passes) return StepStatus::Done;
    start_pass();
  }
}

StepStatus SliverRemover::next_attempt() {
  while (!queue_.empty()) {
    // The work bound: a pass makes at most max_attempts_per_tet attempts per live tetrahedron (the
    // mesh grows only by insertions, which the guard and max_insertions bound).
    const double budget = options_.max_attempts_per_tet * static_cast<double>(mesh_.n_tets()) + options_.max_attempts;
    if (static_cast<double>(attempts_in_pass_) >= budget) {
      queue_ = std::priority_queue<Entry>();
      ++n_passes_cut_;
      break;
    }
    const Entry entry = queue_.top();
    queue_.pop();
    if (mesh_.is_deleted(entry.tet) || mesh_.tet(entry.tet) != entry.v) continue;
    if (!dihedral_out_of_bounds(mesh_.tet_points(entry.tet), cos_min_, cos_max_)) continue;
    AttemptSlot& slot = attempt_slot(sorted(entry.v));
    if (slot.count >= options_.max_attempts) continue;
    ++slot.count;
    ++attempts_in_pass_;
    ++n_attempts_;
    return attempt(entry.tet);
  }
  return StepStatus::Done;
}

void SliverRemover::run() {
  while (step() != StepStatus::Done) {
  }
}

}  // namespace evomesh::core3d
