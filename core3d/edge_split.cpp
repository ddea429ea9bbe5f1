#include "core3d/edge_split.h"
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

Point3 split_point(const TetMesh& mesh, int a, int b, const Point3* point) {
  if (point) return *point;
  const Point3 &pa = mesh.point(a), &pb = mesh.point(b);
  return {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])};
}

bool positive_with(const TetMesh& mesh, const std::array<int, 4>& tv, int replaced, const Point3& p) {
  std::array<Point3, 4> x = {mesh.point(tv[0]), mesh.point(tv[1]), mesh.point(tv[2]), mesh.point(tv[3])};
  x[at(replaced)] = p;
  return orient3d(x[0], x[1], x[2], x[3]) == Orientation::Positive && usable_tetrahedron(x[0], x[1], x[2], x[3]);  // core3d/check.h
}

}  // namespace

int local_edge(const TetMesh& mesh, int t, int u, int v) {
  const auto& tv = mesh.tet(t);
  for (int k = 0; k < 6; ++k) {
    const int x = tv[at(tet_edge_vertices[k][0])], y = tv[at(tet_edge_vertices[k][1])];
    if ((x == u && y == v) || (x == v && y == u)) return k;
  }
  return -1;
}

bool edge_star(const TetMesh& mesh, int t, int edge, std::vector<int>& star) {
  EVOMESH_ASSERT(t >= 0 && at(t) < mesh.n_tet_slots() && !mesh.is_deleted(t) && edge >= 0 && edge < 6);
  const auto& tv = mesh.tet(t);
  const int a = tv[at(tet_edge_vertices[edge][0])], b = tv[at(tet_edge_vertices[edge][1])];
  star.clear();
  star.push_back(t);
  bool boundary = false;
  for (std::size_t k = 0; k < star.size(); ++k) {
    const auto& sv = mesh.tet(star[k]);
    for (int i = 0; i < 4; ++i) {
      if (sv[at(i)] == a || sv[at(i)] == b) continue;  // the faces holding a and b are opposite the others
      int n = mesh.neighbours(star[k])[at(i)];
      if (!is_tet(n)) {
        boundary = true;
        const int g = mesh.twin(boundary_face_of(n));  // an interface face: go on on the other side
        if (g < 0) continue;
        n = mesh.boundary_face(g).tet;
      }
      if (std::find(star.begin(), star.end(), n) == star.end()) star.push_back(n);
    }
  }
  return boundary;
}

bool is_boundary_edge(const TetMesh& mesh, int t, int edge) {
  std::vector<int> star;
  return edge_star(mesh, t, edge, star);
}

Refusal can_split_edge(const TetMesh& mesh, int t, int edge, const Point3* point) {
  std::vector<int> star;
  const bool boundary = edge_star(mesh, t, edge, star);
  const auto& tv = mesh.tet(t);
  const int a = tv[at(tet_edge_vertices[edge][0])], b = tv[at(tet_edge_vertices[edge][1])];
  // A boundary edge between two frozen vertices (a partition interface) or pinned ones (a rigid
  // surface the cycle keeps) is never split.
  if (boundary && mesh.is_pinned(a) && mesh.is_pinned(b)) return Refusal::Boundary;
  const Point3 p = split_point(mesh, a, b, point);
  for (int s : star) {
    const auto& sv = mesh.tet(s);
    if (!positive_with(mesh, sv, local_of(sv, b), p) || !positive_with(mesh, sv, local_of(sv, a), p)) return Refusal::Inversion;
  }
  return Refusal::None;
}

int split_edge(TetMesh& mesh, int t, int edge, const Point3* point, std::vector<int>* new_tets) {
  EVOMESH_ASSERT(can_split_edge(mesh, t, edge, point) == Refusal::None);
  std::vector<int> star;
  edge_star(mesh, t, edge, star);
  const int a = mesh.tet(t)[at(tet_edge_vertices[edge][0])], b = mesh.tet(t)[at(tet_edge_vertices[edge][1])];
  const Point3 p = split_point(mesh, a, b, point);

  // The new vertex and its attributes.
  const Point3 &pa = mesh.point(a), &pb = mesh.point(b);
  const double dx = pb[0] - pa[0], dy = pb[1] - pa[1], dz = pb[2] - pa[2];
  const double length2 = dx * dx + dy * dy + dz * dz;
  double s = length2 > 0 ? ((p[0] - pa[0]) * dx + (p[1] - pa[1]) * dy + (p[2] - pa[2]) * dz) / length2 : 0.5;
  s = std::clamp(s, 0.0, 1.0);
  const int m = mesh.add_vertex(p);
  mesh.set_rho(m, (1 - s) * mesh.rho(a) + s * mesh.rho(b));
  // The fields of space: m may lie off the chord (on a curved boundary), so the linear extension of
  // a tetrahedron around the edge (unclamped barycentric weights) gives what a linear field has there.
  std::array<double, 4> lambda{0, 0, 0, 0};
  const std::array<int, 4> tv = mesh.tet(t);
  {
    const auto x = mesh.tet_points(t);
    const double whole = tetrahedron_signed_volume(x[0], x[1], x[2], x[3]);
    for (int i = 0; i < 4; ++i) {
      auto y = x;
      y[at(i)] = p;
      lambda[at(i)] = whole != 0.0 ? tetrahedron_signed_volume(y[0], y[1], y[2], y[3]) / whole : (tv[at(i)] == a ? 1 - s : tv[at(i)] == b ? s : 0.0);
    }
  }
  for (int f = 0; f < mesh.n_fields(); ++f) {
    const TransferRule rule = mesh.field_info(f).rule;
    for (int c = 0; c < 3; ++c) {
      double value = 0;
      if (rule == TransferRule::Interpolate)
        for (int i = 0; i < 4; ++i) value += lambda[at(i)] * mesh.field(tv[at(i)], f, c);
      else if (rule == TransferRule::MoveWithVertex)  // a material quantity of the edge
        value = (1 - s) * mesh.field(a, f, c) + s * mesh.field(b, f, c);
      else if (rule == TransferRule::KeepSurvivor) value = mesh.field(s <= 0.5 ? a : b, f, c);
      mesh.field(m, f, c) = value;
    }
  }

  // Record the old star before deleting it: vertices, neighbours, the back faces of outside
  // neighbours, regions.
  const std::size_t n = star.size();
  std::vector<std::array<int, 4>> old_v(n), old_n(n), back(n);
  std::vector<int> region(n);
  for (std::size_t k = 0; k < n; ++k) {
    old_v[k] = mesh.tet(star[k]);
    old_n[k] = mesh.neighbours(star[k]);
    region[k] = mesh.region(star[k]);
    for (int i = 0; i < 4; ++i) {
      back[k][at(i)] = -1;
      const int nb = old_n[k][at(i)];
      if (is_tet(nb))
        for (int j = 0; j < 4; ++j)
          if (mesh.neighbours(nb)[at(j)] == star[k]) back[k][at(i)] = j;
    }
  }
  ElementPatch<TetMesh> patch(mesh);  // the element fields: the shell becomes its halves
  for (int x : star) patch.add_old(x);
  for (int x : star) mesh.delete_tet(x);
  std::vector<int> half_a(n), half_b(n);
  std::vector<std::pair<int, int>> split_faces;  // (the old face, now the a-half; its new b-half)
  for (std::size_t k = 0; k < n; ++k) {
    std::array<int, 4> va = old_v[k], vb = old_v[k];
    va[at(local_of(va, b))] = m;
    vb[at(local_of(vb, a))] = m;
    half_a[k] = mesh.add_tet(va, region[k]);
    half_b[k] = mesh.add_tet(vb, region[k]);
  }
  auto star_index = [&](int old_tet) {
    for (std::size_t k = 0; k < n; ++k)
      if (star[k] == old_tet) return k;
    EVOMESH_ASSERT_MSG(false, "split_edge: a neighbour around the edge is not in its star");
    return n;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const int ia = local_of(old_v[k], a), ib = local_of(old_v[k], b);
    // Faces not holding the edge: (b c d) goes to the b-half, (a c d) to the a-half.
    mesh.attach(half_b[k], ia, old_n[k][at(ia)], back[k][at(ia)]);
    mesh.attach(half_a[k], ib, old_n[k][at(ib)], back[k][at(ib)]);
    // The new face (m c d) between the halves.
    mesh.link_faces(half_a[k], ia, half_b[k], ib);
    // Faces holding the edge: split in two, each half facing the same half of the neighbour.
    for (int i = 0; i < 4; ++i) {
      if (i == ia || i == ib) continue;
      const int nb = old_n[k][at(i)];
      if (is_tet(nb)) {
        const std::size_t j = star_index(nb);
        const int lj = back[k][at(i)];
        mesh.link_faces(half_a[k], i, half_a[j], lj);
        mesh.link_faces(half_b[k], i, half_b[j], lj);
      } else {
        // A boundary face (a b x), outward: the a-half keeps the slot as (a m x), the b-half gets a new
        // face (m b x) with the same tag.
        const int f = boundary_face_of(nb);
        const BoundaryFace bf = mesh.boundary_face(f);
        std::array<int, 3> fa = bf.v, fb = bf.v;
        for (int c = 0; c < 3; ++c) {
          if (fa[at(c)] == b) fa[at(c)] = m;
          if (fb[at(c)] == a) fb[at(c)] = m;
        }
        mesh.set_boundary_face_vertices(f, fa);
        mesh.set_boundary_face(half_a[k], i, f);
        const int g = mesh.add_boundary_face(fb, bf.tag);
        mesh.set_boundary_face(half_b[k], i, g);
        split_faces.push_back({f, g});
      }
    }
  }
  // An interface face was split on both sides (edge_star crossed it): the a-halves stay twins in
  // their old slots, the new b-halves become twins.
  for (const auto& [f, g] : split_faces) {
    const int f_twin = mesh.twin(f);
    if (f_twin < 0 || f_twin < f) continue;
    for (const auto& [h, h_new] : split_faces)
      if (h == f_twin) mesh.set_twins(g, h_new);
  }
  half_a.insert(half_a.end(), half_b.begin(), half_b.end());  // every new tetrahedron, a-halves first
  patch.finish(half_a.data(), static_cast<int>(half_a.size()));
  if (new_tets) {
    new_tets->clear();
    for (std::size_t k = 0; k < n; ++k) {
      new_tets->push_back(half_a[k]);
      new_tets->push_back(half_a[n + k]);
    }
  }
  return m;
}

}  // namespace evomesh::core3d
