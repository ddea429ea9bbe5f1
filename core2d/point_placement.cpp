#include "core2d/point_placement.h"

#include "common/element_quality.h"
#include "common/error.h"

#include <algorithm>
#include <cmath>

namespace evomesh::core2d {

Vec3 face_circumcenter(const TriMesh& mesh, FaceHandle f) {
  const HalfedgeHandle h = mesh.halfedge_handle(f);
  const Vec3 &a = mesh.point(mesh.from_vertex_handle(h)), &b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  const Point3 o = triangle_circumcenter_2d({a[0], a[1], a[2]}, {b[0], b[1], b[2]}, {c[0], c[1], c[2]});
  return Vec3(o[0], o[1], o[2]);
}

Vec3 off_center(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double shape_bound) {
  const double lab = (b - a).norm(), lbc = (c - b).norm(), lca = (a - c).norm();
  const double shortest = std::min({lab, lbc, lca});
  const Vec3* e0 = &a;
  const Vec3* e1 = &b;
  if (lbc == shortest) { e0 = &b; e1 = &c; }
  else if (lca == shortest) { e0 = &c; e1 = &a; }
  const Vec3 m = 0.5 * (*e0 + *e1);
  const double to_center = (center - m).norm();
  const double off = shortest * (shape_bound + std::sqrt(shape_bound * shape_bound - 0.25));
  return to_center > off ? m + (off / to_center) * (center - m) : center;
}

Vec3 voronoi_segment_point(const Vec3& e0, const Vec3& e1, double rho, const Vec3& center) {
  const Vec3 m = 0.5 * (e0 + e1);
  const Vec3 d = e1 - e0;
  Vec3 inward(-d[1], d[0], 0.0);  // left of e0 -> e1: into the triangle
  inward /= inward.norm();
  const double half = 0.5 * d.norm();
  const double q = (center - m) | inward;
  double target = std::max(rho / std::sqrt(3.0), half);
  if (q > 0) target = std::min(target, (half * half + q * q) / (2.0 * q));
  const double distance = target + std::sqrt(std::max(0.0, target * target - half * half));
  // Inside the triangle's circumcircle (radius R, its far point along the bisector at q + R), or the
  // circumcenter: a point outside would leave the triangle in place.
  const double radius = (center - e0).norm();
  if (!(distance < q + radius)) return center;
  return m + distance * inward;
}

Vec3 refinement_point(const TriMesh& mesh, FaceHandle f, HalfedgeHandle front, bool use_off_center, double shape_bound) {
  const Vec3 center = face_circumcenter(mesh, f);
  if (front.is_valid()) {
    EVOMESH_ASSERT(mesh.face_handle(front) == f);
    const VertexHandle u = mesh.from_vertex_handle(front), w = mesh.to_vertex_handle(front);
    return voronoi_segment_point(mesh.point(u), mesh.point(w), 0.5 * (mesh.rho(u) + mesh.rho(w)), center);
  }
  if (!use_off_center) return center;
  const HalfedgeHandle h = mesh.halfedge_handle(f);
  return off_center(mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h)),
                    mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))), center, shape_bound);
}

}  // namespace evomesh::core2d
