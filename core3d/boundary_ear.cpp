// Removal of a boundary ear: see boundary_ear.h.
#include "core3d/boundary_ear.h"

#include "common/error.h"

#include <array>

namespace evomesh::core3d {

namespace {

struct Ear {
  bool ok = false;
  int boundary[2] = {-1, -1};  // the locals of t whose faces are boundary faces
  int inner[2] = {-1, -1};     // the locals whose faces have tetrahedra behind them
};

Ear classify(const TetMesh& mesh, int t) {
  Ear ear;
  const auto& nb = mesh.neighbours(t);
  int nbnd = 0, nin = 0;
  for (int i = 0; i < 4; ++i) {
    const int n = nb[static_cast<std::size_t>(i)];
    if (is_tet(n)) {
      if (nin == 2) return ear;
      ear.inner[nin++] = i;
    } else {
      if (n == kNoNeighbour || nbnd == 2) return ear;
      ear.boundary[nbnd++] = i;
    }
  }
  ear.ok = nbnd == 2 && nin == 2;
  return ear;
}

}  // namespace

Refusal can_remove_ear(const TetMesh& mesh, int t) {
  if (t < 0 || static_cast<std::size_t>(t) >= mesh.n_tet_slots() || mesh.is_deleted(t)) return Refusal::Stale;
  const Ear ear = classify(mesh, t);
  if (!ear.ok) return Refusal::Boundary;
  const auto& nb = mesh.neighbours(t);
  const int f0 = boundary_face_of(nb[static_cast<std::size_t>(ear.boundary[0])]);
  const int f1 = boundary_face_of(nb[static_cast<std::size_t>(ear.boundary[1])]);
  if (mesh.is_interface_face(f0) || mesh.is_interface_face(f1)) return Refusal::Boundary;
  if (mesh.boundary_face(f0).tag != mesh.boundary_face(f1).tag) return Refusal::Boundary;
  const int n0 = nb[static_cast<std::size_t>(ear.inner[0])], n1 = nb[static_cast<std::size_t>(ear.inner[1])];
  if (n0 == n1 || mesh.face_towards(n0, t) < 0 || mesh.face_towards(n1, t) < 0) return Refusal::Topology;
  // x and y: the corners opposite the boundary faces (each boundary face misses one of them).
  const auto& v = mesh.tet(t);
  const int x = v[static_cast<std::size_t>(ear.boundary[0])], y = v[static_cast<std::size_t>(ear.boundary[1])];
  for (const BoundaryFace& f : mesh.boundary_faces()) {
    int found = 0;
    for (int w : f.v) found += (w == x) + (w == y);
    if (found == 2) return Refusal::Topology;  // x-y is a surface edge already
  }
  return Refusal::None;
}

void remove_ear(TetMesh& mesh, int t) {
  EVOMESH_ASSERT_MSG(can_remove_ear(mesh, t) == Refusal::None, "remove_ear of a tetrahedron that is not a removable ear");
  const Ear ear = classify(mesh, t);
  const std::array<int, 4> v = mesh.tet(t);
  const auto nb = mesh.neighbours(t);
  int faces[2], tets[2], backs[2];
  for (int k = 0; k < 2; ++k) {
    faces[k] = boundary_face_of(nb[static_cast<std::size_t>(ear.boundary[k])]);
    tets[k] = nb[static_cast<std::size_t>(ear.inner[k])];
    backs[k] = mesh.face_towards(tets[k], t);
  }
  // The tetrahedron behind inner face k sees it with the opposite orientation of t's: its outward
  // face is t's face reversed, which is kFaceVertices of its own local `back` (its outward face).
  mesh.delete_tet(t);
  for (int k = 0; k < 2; ++k) {
    const auto& w = mesh.tet(tets[k]);
    const int b = backs[k];
    mesh.set_boundary_face_vertices(faces[k], {w[static_cast<std::size_t>(kFaceVertices[b][0])], w[static_cast<std::size_t>(kFaceVertices[b][1])],
                                               w[static_cast<std::size_t>(kFaceVertices[b][2])]});
    mesh.set_boundary_face(tets[k], b, faces[k]);
  }
  // The corners' seeds: each corner lies on a tetrahedron behind one of the inner faces.
  for (int corner : v) {
    if (mesh.vertex_tet(corner) != t) continue;
    for (int k = 0; k < 2; ++k) {
      const auto& w = mesh.tet(tets[k]);
      if (w[0] == corner || w[1] == corner || w[2] == corner || w[3] == corner) {
        mesh.set_vertex_tet(corner, tets[k]);
        break;
      }
    }
  }
}

}  // namespace evomesh::core3d
