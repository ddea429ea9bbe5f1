#include "core2d/boundary_split.h"

#include "common/error.h"

#include <cmath>

namespace evomesh::core2d {

namespace {

// The normal at v for Hermite interpolation along the edge (v, other): at a corner the edge's own
// normal, else the averaged vertex normal of its curve on the same side. The halfedge with the face
// runs from -> to; on the boundary the one without (the domain on its right) runs to -> from, and
// its left perpendicular points out; on an interface the normals point away from that face.
Vec3 hermite_normal(const TriMesh& mesh, VertexHandle v, VertexHandle other, bool v_is_from) {
  const Vec3 d = v_is_from ? mesh.point(v) - mesh.point(other) : mesh.point(other) - mesh.point(v);
  Vec3 n(-d[1], d[0], 0.0);
  if (!mesh.is_corner(v)) return mesh.curve_normal(v, n);
  return n / n.norm();
}

}  // namespace

Vec3 boundary_split_point(const TriMesh& mesh, HalfedgeHandle h) {
  const EdgeHandle e = mesh.edge_handle(h);
  EVOMESH_ASSERT(mesh.is_constrained(e) && mesh.face_handle(h).is_valid());
  const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  const int curve = mesh.curve(e);
  EVOMESH_ASSERT(curve >= 0 && curve < static_cast<int>(mesh.curves().size()));
  return curve_midpoint(mesh.curves()[static_cast<std::size_t>(curve)], mesh.point(a), mesh.point(b), hermite_normal(mesh, a, b, true),
                        hermite_normal(mesh, b, a, false));
}

Refusal find_boundary_split(const TriMesh& mesh, CavityInserter& inserter, HalfedgeHandle h, Vec3* point) {
  return find_boundary_split(mesh, inserter, h, point, nullptr);
}

Refusal find_boundary_split(const TriMesh& mesh, CavityInserter& inserter, HalfedgeHandle h, Vec3* point, const Vec3* at) {
  // A constrained edge between two frozen vertices (a partition interface) is never split.
  if (mesh.is_frozen(mesh.from_vertex_handle(h)) && mesh.is_frozen(mesh.to_vertex_handle(h))) return Refusal::Boundary;
  const Vec3 chord_mid = 0.5 * (mesh.point(mesh.from_vertex_handle(h)) + mesh.point(mesh.to_vertex_handle(h)));
  *point = at ? *at : boundary_split_point(mesh, h);
  Refusal why = inserter.find_cavity(*point, mesh.face_handle(h), h);
  if (why != Refusal::None && !(*point == chord_mid)) {
    *point = chord_mid;
    why = inserter.find_cavity(*point, mesh.face_handle(h), h);
  }
  return why;
}

double shell_split_distance(double length, double unit) {
  EVOMESH_ASSERT(length > 0.0 && unit > 0.0);
  return unit * std::exp2(std::round(std::log2(0.5 * length / unit)));
}

bool shell_split_point(const TriMesh& mesh, HalfedgeHandle h, bool apex_is_from, Vec3* point) {
  const EdgeHandle e = mesh.edge_handle(h);
  const int c = mesh.curve(e);
  EVOMESH_ASSERT(c >= 0 && c < static_cast<int>(mesh.curves().size()));
  const BoundaryCurve& curve = mesh.curves()[static_cast<std::size_t>(c)];
  const Vec3 &pa = mesh.point(mesh.from_vertex_handle(h)), &pb = mesh.point(mesh.to_vertex_handle(h));
  if (curve.kind == CurveKind::Circle) return false;
  if (curve.kind == CurveKind::Polyline && (boundary_split_point(mesh, h) - 0.5 * (pa + pb)).norm() > 1e-9 * (pb - pa).norm()) return false;
  const Vec3& apex = apex_is_from ? pa : pb;
  const Vec3& other = apex_is_from ? pb : pa;
  const double length = (other - apex).norm();
  const double d = shell_split_distance(length);
  Vec3 p = apex + (d / length) * (other - apex);
  if (curve.kind == CurveKind::Segment) p = project_to_curve(curve, p);
  *point = p;
  return true;
}

}  // namespace evomesh::core2d
