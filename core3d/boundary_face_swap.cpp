#include "core3d/boundary_face_swap.h"
#include "core3d/check.h"

#include "common/element_quality.h"
#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"

#include <algorithm>

namespace evomesh::core3d {

namespace {


int local_of(const std::array<int, 4>& tv, int v) {
  for (int i = 0; i < 4; ++i)
    if (tv[at(i)] == v) return i;
  return -1;
}

std::array<int, 4> replaced(std::array<int, 4> tv, int from, int to) {
  tv[at(local_of(tv, from))] = to;
  return tv;
}

std::array<int, 3> replaced(std::array<int, 3> fv, int from, int to) {
  for (int& x : fv)
    if (x == from) x = to;
  return fv;
}

// The face of neighbour n that faces t (n a tetrahedron).
int back_of(const TetMesh& mesh, int n, int t) {
  const int j = mesh.face_towards(n, t);
  EVOMESH_ASSERT_MSG(j >= 0, "a neighbour does not name its tetrahedron back");
  return j;
}

// The configuration around the edge: t1 = (a b c x) with boundary face f1 on (a b c), t2 = (a b d x)
// with boundary face f2 on (a b d), sharing (a b x). ok is false unless the edge is a boundary edge
// held by exactly these two tetrahedra.
struct Config {
  bool ok = false;
  int t1 = -1, t2 = -1;
  int a = -1, b = -1, c = -1, d = -1, x = -1;
  int f1 = -1, f2 = -1;
};

Config find(const TetMesh& mesh, int t, int edge) {
  EVOMESH_ASSERT(t >= 0 && at(t) < mesh.n_tet_slots() && !mesh.is_deleted(t) && edge >= 0 && edge < 6);
  Config s;
  const auto& tv = mesh.tet(t);
  s.a = tv[at(tet_edge_vertices[edge][0])];
  s.b = tv[at(tet_edge_vertices[edge][1])];
  const int p = tv[at(tet_edge_vertices[5 - edge][0])], q = tv[at(tet_edge_vertices[5 - edge][1])];
  // The two faces of t holding a-b are the ones opposite p and q.
  const int across_p = mesh.neighbours(t)[at(local_of(tv, p))], across_q = mesh.neighbours(t)[at(local_of(tv, q))];
  int n = -1;
  if (!is_tet(across_p) && is_tet(across_q)) {
    s.c = q;
    s.x = p;
    s.f1 = boundary_face_of(across_p);
    n = across_q;
  } else if (is_tet(across_p) && !is_tet(across_q)) {
    s.c = p;
    s.x = q;
    s.f1 = boundary_face_of(across_q);
    n = across_p;
  } else {
    return s;
  }
  const auto& nv = mesh.tet(n);
  for (int y : nv)
    if (y != s.a && y != s.b && y != s.x) s.d = y;
  const int across_x = mesh.neighbours(n)[at(local_of(nv, s.x))];  // n's other face holding a-b
  if (is_tet(across_x)) return s;
  s.f2 = boundary_face_of(across_x);
  s.t1 = t;
  s.t2 = n;
  s.ok = true;
  return s;
}

// On an interface the same quadrilateral bounds the other side: its configuration there, found from
// the twin of f1 (ok false when that side is not two tetrahedra on the twins of f1 and f2).
Config other_side(const TetMesh& mesh, const Config& s) {
  Config none;
  const int g1 = mesh.twin(s.f1), g2 = mesh.twin(s.f2);
  if (g1 < 0 || g2 < 0) return none;
  const int u = mesh.boundary_face(g1).tet;
  const auto& uv = mesh.tet(u);
  int k = -1;
  for (int e = 0; e < 6; ++e) {
    const int x = uv[at(tet_edge_vertices[e][0])], y = uv[at(tet_edge_vertices[e][1])];
    if ((x == s.a && y == s.b) || (x == s.b && y == s.a)) k = e;
  }
  if (k < 0) return none;
  Config o = find(mesh, u, k);
  if (!o.ok || !((o.f1 == g1 && o.f2 == g2) || (o.f1 == g2 && o.f2 == g1))) return none;
  return o;
}

Refusal check_one(const TetMesh& mesh, const Config& s) {
  if (!s.ok || mesh.region(s.t1) != mesh.region(s.t2)) return Refusal::Topology;
  if (mesh.boundary_face(s.f1).tag != mesh.boundary_face(s.f2).tag) return Refusal::Boundary;
  // A face of three frozen vertices (a partition interface: core3d/tet_mesh.h) is never swapped.
  if (mesh.is_frozen(s.a) + mesh.is_frozen(s.b) + mesh.is_frozen(s.c) + mesh.is_frozen(s.d) >= 3) return Refusal::Boundary;
  if (orient3d(mesh.point(s.a), mesh.point(s.b), mesh.point(s.c), mesh.point(s.d)) != Orientation::Zero) return Refusal::Boundary;
  const auto& tv = mesh.tet(s.t1);
  for (const auto& nv : {replaced(tv, s.b, s.d), replaced(tv, s.a, s.d)})
    if (orient3d(mesh.point(nv[0]), mesh.point(nv[1]), mesh.point(nv[2]), mesh.point(nv[3])) != Orientation::Positive ||
        !usable_tetrahedron(mesh.point(nv[0]), mesh.point(nv[1]), mesh.point(nv[2]), mesh.point(nv[3])))  // core3d/check.h
      return Refusal::NotConvex;
  return Refusal::None;
}

// An interface quadrilateral is swapped on both sides at once (the two sides stay conforming); one
// face on an interface and the other not is a junction of surfaces, never swapped.
Refusal check(const TetMesh& mesh, const Config& s) {
  const Refusal here = check_one(mesh, s);
  if (here != Refusal::None) return here;
  const bool i1 = mesh.is_interface_face(s.f1), i2 = mesh.is_interface_face(s.f2);
  if (!i1 && !i2) return Refusal::None;
  if (i1 != i2) return Refusal::Boundary;
  const Config o = other_side(mesh, s);
  if (!o.ok) return Refusal::Topology;
  return check_one(mesh, o);
}

}  // namespace

Refusal can_swap_22(const TetMesh& mesh, int t, int edge) { return check(mesh, find(mesh, t, edge)); }

BoundarySwap22 plan_swap_22(const TetMesh& mesh, int t, int edge) {
  const Config s = find(mesh, t, edge);
  EVOMESH_ASSERT_MSG(s.ok, "plan_swap_22: not a boundary edge held by exactly two tetrahedra");
  BoundarySwap22 plan;
  plan.corners = {s.a, s.b, s.c, s.d};
  plan.old_tets = {mesh.tet(s.t1), mesh.tet(s.t2)};
  plan.new_tets = {replaced(mesh.tet(s.t1), s.b, s.d), replaced(mesh.tet(s.t1), s.a, s.d)};
  if (mesh.is_interface_face(s.f1) && mesh.is_interface_face(s.f2)) {
    const Config o = other_side(mesh, s);
    if (o.ok) {
      plan.both_sides = true;
      plan.other_old_tets = {mesh.tet(o.t1), mesh.tet(o.t2)};
      plan.other_new_tets = {replaced(mesh.tet(o.t1), o.b, o.d), replaced(mesh.tet(o.t1), o.a, o.d)};
    }
  }
  return plan;
}

namespace {
std::array<int, 2> swap_one(TetMesh& mesh, const Config& s);
std::array<int, 3> sorted_face(std::array<int, 3> v) {
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

std::array<int, 2> swap_22(TetMesh& mesh, int t, int edge, std::array<int, 2>* other) {
  const Config s = find(mesh, t, edge);
  EVOMESH_ASSERT_MSG(check(mesh, s) == Refusal::None, "swap_22 of an edge that cannot be swapped");
  if (!mesh.is_interface_face(s.f1)) return swap_one(mesh, s);
  // Both sides (the other side's configuration taken before this side changes anything).
  const Config o = other_side(mesh, s);
  const std::array<int, 2> here = swap_one(mesh, s), there = swap_one(mesh, o);
  if (other) *other = there;
  for (int f : {s.f1, s.f2})
    for (int g : {o.f1, o.f2})
      if (sorted_face(mesh.boundary_face(f).v) == sorted_face(mesh.boundary_face(g).v)) mesh.set_twins(f, g);
  return here;
}

namespace {

std::array<int, 2> swap_one(TetMesh& mesh, const Config& s) {
  const std::array<int, 4> t1v = mesh.tet(s.t1), t2v = mesh.tet(s.t2);
  // The four outer faces: t1 opposite b (a c x) and opposite a (b c x), t2 opposite b (a d x) and
  // opposite a (b d x); their values and, for tetrahedra, the face that looks back.
  struct Outer {
    int value;
    int back;
  };
  auto outer = [&](int tet, const std::array<int, 4>& tv, int opposite) {
    const int value = mesh.neighbours(tet)[at(local_of(tv, opposite))];
    return Outer{value, is_tet(value) ? back_of(mesh, value, tet) : -1};
  };
  const Outer t1_b = outer(s.t1, t1v, s.b), t1_a = outer(s.t1, t1v, s.a);
  const Outer t2_b = outer(s.t2, t2v, s.b), t2_a = outer(s.t2, t2v, s.a);
  const std::array<int, 3> f1v = mesh.boundary_face(s.f1).v;
  const int region = mesh.region(s.t1);

  const std::array<int, 4> av = replaced(t1v, s.b, s.d);  // (a d c x)
  const std::array<int, 4> bv = replaced(t1v, s.a, s.d);  // (d b c x)
  ElementPatch<TetMesh> patch(mesh);  // the element fields of the pair go to the new pair
  patch.add_old(s.t1);
  patch.add_old(s.t2);
  mesh.delete_tet(s.t1);
  mesh.delete_tet(s.t2);
  const int ta = mesh.add_tet(av, region);
  const int tb = mesh.add_tet(bv, region);
  mesh.attach(ta, local_of(av, s.d), t1_b.value, t1_b.back);  // (a c x)
  mesh.attach(ta, local_of(av, s.c), t2_b.value, t2_b.back);  // (a d x)
  mesh.attach(tb, local_of(bv, s.d), t1_a.value, t1_a.back);  // (b c x)
  mesh.attach(tb, local_of(bv, s.c), t2_a.value, t2_a.back);  // (d b x)
  mesh.link_faces(ta, local_of(av, s.a), tb, local_of(bv, s.b));  // (d c x)
  mesh.set_boundary_face_vertices(s.f1, replaced(f1v, s.b, s.d));  // (a d c)
  mesh.set_boundary_face_vertices(s.f2, replaced(f1v, s.a, s.d));  // (d b c)
  mesh.set_boundary_face(ta, local_of(av, s.x), s.f1);
  mesh.set_boundary_face(tb, local_of(bv, s.x), s.f2);
  const int created[2] = {ta, tb};
  patch.finish(created, 2);
  return {ta, tb};
}

}  // namespace

}  // namespace evomesh::core3d
