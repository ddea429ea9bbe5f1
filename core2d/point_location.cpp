#include "core2d/point_location.h"

#include "common/error.h"
#include "common/predicates.h"

namespace evomesh::core2d {

namespace {

// Classifies p against the (counter-clockwise) face f: which halfedges have p strictly on their
// right (Negative), and whether p is on an edge or a vertex.
Location classify(const TriMesh& mesh, const Vec3& p, FaceHandle f, HalfedgeHandle (&h)[3], Orientation (&o)[3]) {
  Location loc;
  loc.face = f;
  h[0] = mesh.halfedge_handle(f);
  h[1] = mesh.next_halfedge_handle(h[0]);
  h[2] = mesh.next_halfedge_handle(h[1]);
  for (int k = 0; k < 3; ++k)
    o[k] = orient2d(mesh.point(mesh.from_vertex_handle(h[k])).data(), mesh.point(mesh.to_vertex_handle(h[k])).data(), p.data());
  return loc;
}

bool finish_inside(const TriMesh& mesh, const Vec3& p, HalfedgeHandle (&h)[3], Orientation (&o)[3], Location& loc) {
  for (int k = 0; k < 3; ++k)
    if (o[k] == Orientation::Negative) return false;
  int zeros = 0, zk = -1;
  for (int k = 0; k < 3; ++k)
    if (o[k] == Orientation::Zero) { ++zeros; zk = k; }
  if (zeros == 0) {
    loc.kind = LocationKind::InFace;
  } else if (zeros == 1) {
    loc.kind = LocationKind::OnEdge;
    loc.halfedge = h[zk];
  } else {
    // On two edge lines: the vertex where they meet.
    loc.kind = LocationKind::OnVertex;
    for (int k = 0; k < 3; ++k) {
      const VertexHandle v = mesh.to_vertex_handle(h[k]);
      if (mesh.point(v) == p) loc.vertex = v;
    }
    EVOMESH_ASSERT(loc.vertex.is_valid());
  }
  return true;
}

}  // namespace

Location locate_point(const TriMesh& mesh, const Vec3& p, FaceHandle start, std::uint32_t seed, WalkLimit limit_at) {
  EVOMESH_ASSERT(start.is_valid() && !mesh.status(start).deleted());
  HalfedgeHandle h[3];
  Orientation o[3];
  FaceHandle f = start;
  std::uint32_t state = seed * 2654435761u + 1u;
  const std::size_t limit = mesh.n_faces() + 16;
  for (std::size_t steps = 0; steps < limit; ++steps) {
    Location loc = classify(mesh, p, f, h, o);
    loc.steps = steps;
    if (finish_inside(mesh, p, h, o, loc)) return loc;
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    const int first = static_cast<int>(state % 3u);
    HalfedgeHandle cross;
    for (int j = 0; j < 3; ++j) {
      const int k = (first + j) % 3;
      if (o[k] == Orientation::Negative) { cross = h[k]; break; }
    }
    const HalfedgeHandle opposite = mesh.opposite_halfedge_handle(cross);
    if (mesh.is_boundary(opposite) || (limit_at == WalkLimit::Constraints && mesh.is_interface(mesh.edge_handle(cross)))) {
      loc.kind = LocationKind::Outside;
      loc.halfedge = cross;
      return loc;
    }
    f = mesh.face_handle(opposite);
  }
  // Fallback (never expected): scan every face.
  for (FaceHandle g : mesh.faces()) {
    Location loc = classify(mesh, p, g, h, o);
    loc.steps = limit;
    if (finish_inside(mesh, p, h, o, loc)) return loc;
  }
  Location loc;
  loc.kind = LocationKind::Outside;
  loc.face = start;
  loc.steps = limit;  // no boundary edge known: halfedge stays invalid
  return loc;
}

}  // namespace evomesh::core2d
