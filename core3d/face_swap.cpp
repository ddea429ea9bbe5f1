#include "core3d/face_swap.h"
#include "core3d/check.h"

#include "common/error.h"
#include "common/predicates.h"

namespace evomesh::core3d {

namespace {

struct Swap23 {
  int n = -1;
  std::array<std::array<int, 4>, 3> tets{};
};

// The neighbour and the three new tetrahedra of the swap (without deciding anything).
Swap23 plan(const TetMesh& mesh, int t, int face) {
  Swap23 s;
  s.n = mesh.neighbours(t)[static_cast<std::size_t>(face)];
  if (!is_tet(s.n)) return s;
  const auto& tv = mesh.tet(t);
  const auto& nv = mesh.tet(s.n);
  int e = -1;
  for (int x : nv)
    if (x != tv[0] && x != tv[1] && x != tv[2] && x != tv[3]) e = x;
  EVOMESH_ASSERT(e >= 0);
  for (int k = 0; k < 3; ++k) {
    s.tets[static_cast<std::size_t>(k)] = tv;
    s.tets[static_cast<std::size_t>(k)][static_cast<std::size_t>(kFaceVertices[face][k])] = e;
  }
  return s;
}

}  // namespace

Refusal can_swap_23(const TetMesh& mesh, int t, int face) {
  EVOMESH_ASSERT(t >= 0 && static_cast<std::size_t>(t) < mesh.n_tet_slots() && !mesh.is_deleted(t) && face >= 0 && face < 4);
  const Swap23 s = plan(mesh, t, face);
  if (!is_tet(s.n)) return Refusal::Boundary;
  for (const auto& v : s.tets)
    if (orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])) != Orientation::Positive ||
        !usable_tetrahedron(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])))  // core3d/check.h
      return Refusal::NotConvex;
  return Refusal::None;
}

std::array<int, 3> swap_23(TetMesh& mesh, int t, int face) {
  EVOMESH_ASSERT_MSG(can_swap_23(mesh, t, face) == Refusal::None, "swap_23 of a face that cannot be swapped");
  const Swap23 s = plan(mesh, t, face);
  const int old_tets[2] = {t, s.n};
  std::array<int, 3> created{};
  mesh.replace_tets(old_tets, 2, s.tets.data(), 3, created.data());
  return created;
}

}  // namespace evomesh::core3d
