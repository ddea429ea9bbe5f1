#include "core2d/edge_flip.h"

#include "common/element_transfer.h"
#include "common/error.h"
#include "common/predicates.h"
#include "core2d/tri_mesh_editor.h"

namespace evomesh::core2d {

namespace {

struct Quad {
  VertexHandle a, b, c, d;
};

Quad quad_of(const TriMesh& mesh, EdgeHandle e) {
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
  const HalfedgeHandle o = mesh.opposite_halfedge_handle(h);
  return {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h), mesh.to_vertex_handle(mesh.next_halfedge_handle(h)),
          mesh.to_vertex_handle(mesh.next_halfedge_handle(o))};
}

}  // namespace

Refusal can_flip_edge(const TriMesh& mesh, EdgeHandle e) {
  if (mesh.is_constrained(e)) return Refusal::Boundary;  // the boundary and the interfaces
  if (!mesh.is_flip_ok(e)) return Refusal::Topology;
  const Quad q = quad_of(mesh, e);
  const double* a = mesh.point(q.a).data();
  const double* b = mesh.point(q.b).data();
  const double* c = mesh.point(q.c).data();
  const double* d = mesh.point(q.d).data();
  if (orient2d(a, d, c) != Orientation::Positive || orient2d(d, b, c) != Orientation::Positive) return Refusal::NotConvex;
  return Refusal::None;
}

bool violates_delaunay(const TriMesh& mesh, EdgeHandle e) {
  if (mesh.is_constrained(e)) return false;
  const Quad q = quad_of(mesh, e);
  return incircle(mesh.point(q.a).data(), mesh.point(q.b).data(), mesh.point(q.c).data(), mesh.point(q.d).data()) ==
         Orientation::Positive;
}

void flip_edge(TriMesh& mesh, EdgeHandle e) {
  EVOMESH_ASSERT(can_flip_edge(mesh, e) == Refusal::None);
  // The two triangles keep their handles (OpenMesh relinks them) and take the element fields of the
  // quadrilateral they share (common/element_transfer.h).
  const int faces[2] = {mesh.face_handle(mesh.halfedge_handle(e, 0)).idx(), mesh.face_handle(mesh.halfedge_handle(e, 1)).idx()};
  ElementPatch<TriMesh> patch(mesh);
  patch.add_old(faces[0]);
  patch.add_old(faces[1]);
  TriMeshEditor(mesh).flip(e);
  patch.finish(faces, 2);
}

}  // namespace evomesh::core2d
