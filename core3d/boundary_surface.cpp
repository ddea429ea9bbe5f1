#include "core3d/boundary_surface.h"

#include <cmath>

namespace evomesh::core3d {

namespace {


// p's offset from the axis of a cylinder (the component orthogonal to the axis).
Point3 radial(const SurfaceShape& s, const Point3& p) {
  const Point3 d = sub(p, s.point);
  const double along = dot(d, s.axis);
  return {d[0] - along * s.axis[0], d[1] - along * s.axis[1], d[2] - along * s.axis[2]};
}

}  // namespace

Point3 project_to_surface(const SurfaceShape& s, const Point3& p) {
  switch (s.kind) {
    case SurfaceKind::None:
    case SurfaceKind::Faceted:
      return p;
    case SurfaceKind::Plane: {
      const double d = dot(sub(p, s.point), s.axis);
      return {p[0] - d * s.axis[0], p[1] - d * s.axis[1], p[2] - d * s.axis[2]};
    }
    case SurfaceKind::Sphere: {
      const Point3 d = sub(p, s.point);
      const double r = std::sqrt(dot(d, d));
      if (r == 0.0) return p;
      const double f = s.radius / r;
      return {s.point[0] + f * d[0], s.point[1] + f * d[1], s.point[2] + f * d[2]};
    }
    case SurfaceKind::Cylinder: {
      const Point3 q = radial(s, p);
      const double r = std::sqrt(dot(q, q));
      if (r == 0.0) return p;
      const double f = s.radius / r - 1.0;
      return {p[0] + f * q[0], p[1] + f * q[1], p[2] + f * q[2]};
    }
  }
  return p;
}

double surface_distance(const SurfaceShape& s, const Point3& p) {
  switch (s.kind) {
    case SurfaceKind::None:
    case SurfaceKind::Faceted:
      return 0.0;
    case SurfaceKind::Plane:
      return dot(sub(p, s.point), s.axis);
    case SurfaceKind::Sphere: {
      const Point3 d = sub(p, s.point);
      return std::sqrt(dot(d, d)) - s.radius;
    }
    case SurfaceKind::Cylinder: {
      const Point3 q = radial(s, p);
      return std::sqrt(dot(q, q)) - s.radius;
    }
  }
  return 0.0;
}

SurfaceShape moved_surface(const SurfaceShape& s, const std::array<double, 9>& R, const Point3& t) {
  SurfaceShape m = s;
  const Point3& x = s.point;
  m.point = {R[0] * x[0] + R[1] * x[1] + R[2] * x[2] + t[0], R[3] * x[0] + R[4] * x[1] + R[5] * x[2] + t[1],
             R[6] * x[0] + R[7] * x[1] + R[8] * x[2] + t[2]};
  const Point3& a = s.axis;
  m.axis = {R[0] * a[0] + R[1] * a[1] + R[2] * a[2], R[3] * a[0] + R[4] * a[1] + R[5] * a[2],
            R[6] * a[0] + R[7] * a[1] + R[8] * a[2]};
  return m;
}

}  // namespace evomesh::core3d
