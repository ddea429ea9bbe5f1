#include "core3d/edge_swap.h"
#include "core3d/check.h"

#include "common/element_quality.h"
#include "common/error.h"
#include "common/predicates.h"

#include <algorithm>

namespace evomesh::core3d {

namespace {

int local_of(const TetMesh& mesh, int t, int v) {
  const auto& tv = mesh.tet(t);
  for (int i = 0; i < 4; ++i)
    if (tv[static_cast<std::size_t>(i)] == v) return i;
  return -1;
}

Orientation orient(const TetMesh& mesh, const std::array<int, 4>& v) {
  return orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
}

// A tetrahedron a swap may make: positive (exact orient3d) and usable by the operators' arithmetic
// (core3d/check.h, usable_tetrahedron: the input check's floor holds after every operator).
bool usable(const TetMesh& mesh, const std::array<int, 4>& v) {
  return usable_tetrahedron(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
}
bool makeable(const TetMesh& mesh, const std::array<int, 4>& v) { return orient(mesh, v) == Orientation::Positive && usable(mesh, v); }

struct Swap32 {
  Refusal refusal = Refusal::None;
  std::array<int, 3> old_tets{};
  std::array<std::array<int, 4>, 2> tets{};
};

Swap32 plan(const TetMesh& mesh, int t, int edge) {
  EVOMESH_ASSERT(t >= 0 && static_cast<std::size_t>(t) < mesh.n_tet_slots() && !mesh.is_deleted(t) && edge >= 0 && edge < 6);
  Swap32 s;
  std::vector<int> ring_tets, ring_vertices;
  if (!edge_ring(mesh, t, edge, ring_tets, ring_vertices)) { s.refusal = Refusal::Boundary; return s; }
  if (ring_tets.size() != 3) { s.refusal = Refusal::Topology; return s; }
  const auto& tv = mesh.tet(t);
  const int a = tv[static_cast<std::size_t>(tet_edge_vertices[edge][0])];
  const int b = tv[static_cast<std::size_t>(tet_edge_vertices[edge][1])];
  const int r0 = ring_vertices[0], r1 = ring_vertices[1], r2 = ring_vertices[2];
  const Orientation side_a = orient(mesh, {r0, r1, r2, a});
  if (side_a == Orientation::Zero) { s.refusal = Refusal::NotConvex; return s; }
  if (side_a == Orientation::Positive) s.tets = {{{r0, r1, r2, a}, {r0, r2, r1, b}}};
  else s.tets = {{{r0, r2, r1, a}, {r0, r1, r2, b}}};
  // tets[0] is positive by side_a; both must be usable (core3d/check.h).
  if (!makeable(mesh, s.tets[1]) || !usable(mesh, s.tets[0])) { s.refusal = Refusal::NotConvex; return s; }
  for (int k = 0; k < 3; ++k) s.old_tets[static_cast<std::size_t>(k)] = ring_tets[static_cast<std::size_t>(k)];
  return s;
}

double shape_of(const TetMesh& mesh, const std::array<int, 4>& v) {
  return tetrahedron_shape(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
}

}  // namespace

EdgeRemover::EdgeRemover(const EdgeRemovalOptions& options) : options_(options) {
  EVOMESH_ASSERT(options.max_ring >= 3 && options.min_improvement >= 0);
}

// Klincsek's dynamic programme over the triangulations of the ring polygon.
const EdgeRemoval& EdgeRemover::plan(const TetMesh& mesh, int t, int edge) {
  EVOMESH_ASSERT(t >= 0 && static_cast<std::size_t>(t) < mesh.n_tet_slots() && !mesh.is_deleted(t) && edge >= 0 && edge < 6);
  result_ = EdgeRemoval{};
  new_tets_.clear();
  t_ = t;
  edge_ = edge;
  t_vertices_ = mesh.tet(t);
  if (!edge_ring(mesh, t, edge, ring_tets_, ring_vertices_)) {
    result_.refusal = Refusal::Boundary;
    return result_;
  }
  const int n = static_cast<int>(ring_tets_.size());
  result_.n_ring = n;
  if (n > options_.max_ring || n < 3) {
    result_.refusal = Refusal::Topology;
    return result_;
  }
  const auto& tv = mesh.tet(t);
  const int a = tv[static_cast<std::size_t>(tet_edge_vertices[edge][0])];
  const int b = tv[static_cast<std::size_t>(tet_edge_vertices[edge][1])];
  double old_quality = 1e300;
  for (int x : ring_tets_) old_quality = std::min(old_quality, shape_of(mesh, mesh.tet(x)));
  result_.old_quality = old_quality;

  auto ring = [&](int i) { return ring_vertices_[static_cast<std::size_t>(i)]; };
  // The ring is ordered so that (a, b, r_i, r_i+1) is positive: (a, ri, rj, rk) and (b, ri, rk, rj)
  // are then the positive orders for i < j < k.
  auto upper = [&](int i, int j, int k) { return std::array<int, 4>{a, ring(i), ring(j), ring(k)}; };
  auto lower = [&](int i, int j, int k) { return std::array<int, 4>{b, ring(i), ring(k), ring(j)}; };
  // The programme's tables, n x n by rows, in arrays kept between plans and grown to the largest
  // ring met: no ring size but options_.max_ring's is refused.
  const std::size_t cells = at(n) * at(n);
  if (best_.size() < cells) {
    best_.resize(cells);
    split_.resize(cells);
  }
  auto best = [&](int i, int j) -> double& { return best_[at(i * n + j)]; };
  auto split = [&](int i, int j) -> int& { return split_[at(i * n + j)]; };
  for (int i = 0; i + 1 < n; ++i) best(i, i + 1) = 1e300;
  for (int length = 2; length < n; ++length)
    for (int i = 0; i + length < n; ++i) {
      const int j = i + length;
      best(i, j) = -1e300;
      split(i, j) = -1;
      for (int k = i + 1; k < j; ++k) {
        const double bound = std::min(best(i, k), best(k, j));
        if (!(bound > best(i, j))) continue;  // this split cannot beat the best one so far
        const double q = std::min({bound, shape_of(mesh, upper(i, k, j)), shape_of(mesh, lower(i, k, j))});
        if (q > best(i, j)) {
          best(i, j) = q;
          split(i, j) = k;
        }
      }
    }
  result_.new_quality = best(0, n - 1);
  if (split(0, n - 1) < 0 || !(result_.new_quality > old_quality + options_.min_improvement)) {
    result_.refusal = Refusal::Quality;
    return result_;
  }
  // The chosen triangulation, from the interval (0, n - 1) down: a stack of (i, j) pairs.
  stack_.clear();
  stack_.push_back(0);
  stack_.push_back(n - 1);
  while (!stack_.empty()) {
    const int j = stack_.back();
    stack_.pop_back();
    const int i = stack_.back();
    stack_.pop_back();
    if (j - i < 2) continue;
    const int k = split(i, j);
    new_tets_.push_back(upper(i, k, j));
    new_tets_.push_back(lower(i, k, j));
    stack_.push_back(i);
    stack_.push_back(k);
    stack_.push_back(k);
    stack_.push_back(j);
  }
  for (const auto& x : new_tets_)
    if (!makeable(mesh, x)) {
      result_.refusal = Refusal::Inversion;
      return result_;
    }
  return result_;
}

const std::vector<int>& EdgeRemover::remove(TetMesh& mesh) {
  EVOMESH_ASSERT_MSG(result_.refusal == Refusal::None && !new_tets_.empty(), "remove_edge of an edge that cannot be removed");
  EVOMESH_ASSERT_MSG(!mesh.is_deleted(t_) && mesh.tet(t_) == t_vertices_, "remove_edge: the mesh changed since the plan");
  for (int x : ring_tets_) EVOMESH_ASSERT_MSG(!mesh.is_deleted(x), "remove_edge: the mesh changed since the plan");
  created_.resize(new_tets_.size());
  mesh.replace_tets(ring_tets_.data(), static_cast<int>(ring_tets_.size()), new_tets_.data(), static_cast<int>(new_tets_.size()), created_.data());
  result_.refusal = Refusal::Exhausted;  // a plan is performed once
  return created_;
}

EdgeRemoval can_remove_edge(const TetMesh& mesh, int t, int edge, const EdgeRemovalOptions& options) {
  EdgeRemover remover(options);
  return remover.plan(mesh, t, edge);
}

std::vector<int> remove_edge(TetMesh& mesh, int t, int edge, const EdgeRemovalOptions& options) {
  EdgeRemover remover(options);
  EVOMESH_ASSERT_MSG(remover.plan(mesh, t, edge).refusal == Refusal::None, "remove_edge of an edge that cannot be removed");
  return remover.remove(mesh);
}

bool edge_ring(const TetMesh& mesh, int t, int edge, std::vector<int>& ring_tets, std::vector<int>& ring_vertices) {
  ring_tets.clear();
  ring_vertices.clear();
  const auto& tv = mesh.tet(t);
  const int a = tv[static_cast<std::size_t>(tet_edge_vertices[edge][0])];
  const int b = tv[static_cast<std::size_t>(tet_edge_vertices[edge][1])];
  // The other two corners of t, c then d, in the order that makes (a, b, c, d) positive: the walk
  // then turns the same way around a-b whatever the local numbering.
  const int c = tv[static_cast<std::size_t>(tet_edge_vertices[5 - edge][0])];
  const int d = tv[static_cast<std::size_t>(tet_edge_vertices[5 - edge][1])];
  int from = c, to = d;
  if (orient(mesh, {a, b, c, d}) != Orientation::Positive) std::swap(from, to);
  ring_tets.push_back(t);
  ring_vertices.push_back(from);
  int current = t;
  const std::size_t limit = mesh.n_tet_slots() + 1;
  while (ring_tets.size() <= limit) {
    const int n = mesh.neighbours(current)[static_cast<std::size_t>(local_of(mesh, current, from))];
    if (!is_tet(n)) return false;
    if (n == t) return true;
    ring_vertices.push_back(to);
    ring_tets.push_back(n);
    int next = -1;
    for (int x : mesh.tet(n))
      if (x != a && x != b && x != to) next = x;
    EVOMESH_ASSERT(next >= 0);
    from = to;
    to = next;
    current = n;
  }
  EVOMESH_ASSERT_MSG(false, "edge_ring: the walk around an edge does not close");
  return false;
}

Refusal can_swap_32(const TetMesh& mesh, int t, int edge) { return plan(mesh, t, edge).refusal; }

std::array<int, 2> swap_32(TetMesh& mesh, int t, int edge) {
  const Swap32 s = plan(mesh, t, edge);
  EVOMESH_ASSERT_MSG(s.refusal == Refusal::None, "swap_32 of an edge that cannot be swapped");
  std::array<int, 2> created{};
  mesh.replace_tets(s.old_tets.data(), 3, s.tets.data(), 2, created.data());
  return created;
}

}  // namespace evomesh::core3d
