// The door through which the operators of core2d change a TriMesh's connectivity. Not part of the
// public API (it is not installed): everyone else mutates a mesh through the operators themselves.
//
// Why a door: TriMesh inherits OpenMesh privately (tri_mesh.h), because OpenMesh's mutators know
// nothing of what evomesh carries on every element. add_face leaves a new edge's tag and curve and a
// new face's region as whatever the property arrays held; split leaves every new element's
// properties undefined; add_vertex gives no stable id, rho or field values; collapse merges edges
// and may keep either tag; garbage_collection renumbers the vertices without telling anyone. Each
// operator below calls exactly the mutators it needs and then restores the attributes itself:
//
//   tri_mesh.cpp           from_data: add_face (a member, so it needs no door), then every region,
//                          tag and curve is set; compact: garbage_collection, returning old2new by id.
//   rectangle_mesh.cpp     add_face on vertices from new_vertex, then every region, tag and curve.
//   delaunay_mesher.cpp    add_face for the enclosing triangle (tags and curves set at once), then
//                          delete_face of the exterior and the holes, compacted before it returns.
//   vertex_insert.cpp      relinks the cavity in place as the fan (new_edge, new_face, the next,
//                          face, vertex and outgoing halfedges, set_boundary); the new vertex comes
//                          from new_vertex with rho and fields interpolated, every spoke gets its tag
//                          and curve, every fan face the region of the old face it replaces
//                          (STYLE rule 9).
//   edge_flip.cpp          flip of an unconstrained edge (same region on both sides, no tag): the
//                          edge stays unconstrained (tag 0, curve -1), the vertices and their
//                          attributes are untouched.
//   edge_collapse.cpp      collapse, after can_collapse_edge; the survivor keeps its id, rho and
//                          fields (KeepSurvivor) and moves to the plan's position; the constrained
//                          edges around it (boundary and interfaces) get back the tags and curves
//                          saved before OpenMesh merged them.
//
// A test may use the door only to build a state that the operators refuse on purpose (for example
// a hole left uncompacted, to show that a driver skips deleted elements), and says so where it does.
//
// The editor is a reference to the mesh and one inline forwarding function per mutator: it compiles
// to the OpenMesh call itself. Adding a mutator here is adding a way to corrupt a mesh: the operator
// that needs it says in its header how it keeps ids, tags, curves, rho and fields consistent.
#pragma once

#include "core2d/tri_mesh.h"

namespace evomesh::core2d {

class TriMeshEditor {
public:
  explicit TriMeshEditor(TriMesh& mesh) : mesh_(mesh), kernel_(mesh) {}

  // --- whole elements -------------------------------------------------------------------------------
  // A new face gets a fresh element id at once (its element fields are the operator's to set).
  FaceHandle add_face(VertexHandle a, VertexHandle b, VertexHandle c) {
    const FaceHandle f = kernel_.add_face(a, b, c);
    if (f.is_valid()) mesh_.assign_element_id(f.idx());
    return f;
  }
  void delete_face(FaceHandle f, bool delete_isolated_vertices) { kernel_.delete_face(f, delete_isolated_vertices); }
  void flip(EdgeHandle e) { kernel_.flip(e); }
  void collapse(HalfedgeHandle h) { kernel_.collapse(h); }

  // --- low-level relinking (vertex_insert.cpp) ------------------------------------------------------
  HalfedgeHandle new_edge(VertexHandle from, VertexHandle to) { return kernel_.new_edge(from, to); }
  FaceHandle new_face() {
    const FaceHandle f = kernel_.new_face();
    mesh_.assign_element_id(f.idx());
    return f;
  }
  void set_vertex_handle(HalfedgeHandle h, VertexHandle to) { kernel_.set_vertex_handle(h, to); }
  void set_next_halfedge_handle(HalfedgeHandle h, HalfedgeHandle next) { kernel_.set_next_halfedge_handle(h, next); }
  void set_face_handle(HalfedgeHandle h, FaceHandle f) { kernel_.set_face_handle(h, f); }
  void set_halfedge_handle(VertexHandle v, HalfedgeHandle outgoing) { kernel_.set_halfedge_handle(v, outgoing); }
  void set_halfedge_handle(FaceHandle f, HalfedgeHandle h) { kernel_.set_halfedge_handle(f, h); }
  void set_boundary(HalfedgeHandle h) { kernel_.set_boundary(h); }

private:
  TriMesh& mesh_;
  OpenMeshTriMesh& kernel_;  // the private base of the mesh: reachable because TriMesh befriends us
};

}  // namespace evomesh::core2d
