#include "core2d/boundary_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evomesh::core2d {

const char* to_string(CurveKind kind) {
  switch (kind) {
    case CurveKind::Polyline: return "polyline";
    case CurveKind::Segment: return "segment";
    case CurveKind::Circle: return "circle";
  }
  return "?";
}

Vec3 project_to_curve(const BoundaryCurve& curve, const Vec3& p) {
  switch (curve.kind) {
    case CurveKind::Segment: {
      const Vec3 d = curve.b - curve.a;
      const double t = ((p - curve.a) | d) / (d | d);
      Vec3 q = curve.a + t * d;
      q[2] = 0.0;
      return q;
    }
    case CurveKind::Circle: {
      const Vec3 d = p - curve.center;
      const double r = d.norm();
      if (r == 0.0) return p;  // the centre has no closest point; callers never ask for it
      Vec3 q = curve.center + (curve.radius / r) * d;
      q[2] = 0.0;
      return q;
    }
    case CurveKind::Polyline: {
      if (curve.points.size() < 2) break;
      Vec3 best = p;
      double best_d2 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i + 1 < curve.points.size(); ++i) {
        const Vec3& a = curve.points[i];
        const Vec3 d = curve.points[i + 1] - a;
        const double l2 = d | d;
        const double t = l2 > 0.0 ? std::clamp(((p - a) | d) / l2, 0.0, 1.0) : 0.0;
        const Vec3 q = a + t * d;
        const double d2 = (q - p).sqrnorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = q;
        }
      }
      best[2] = 0.0;
      return best;
    }
  }
  return p;
}

Vec3 hermite_midpoint(const Vec3& x0, const Vec3& x1, const Vec3& n0, const Vec3& n1) {
  const Vec3 mid = 0.5 * (x0 + x1);
  const Vec3 e = x1 - x0;
  const double length = e.norm();
  if (length == 0.0) return mid;
  const Vec3 e_hat = e / length;
  // The plane Gamma of section 7 is the plane of the mesh; its unit normal is taken as n = -e_z, so
  // that n x (x1 - x0) = length * p_hat with p_hat = e_hat x e_z, the chord's direction turned a
  // quarter turn clockwise. (With n = +e_z both p_hat and every m_i change sign, and c does not.)
  const Vec3 p_hat(e_hat[1], -e_hat[0], 0.0);  // n x (x1 - x0) / |x1 - x0|
  // eq (12): t_i = n_i x n / |n_i x n| = (-n_i[1], n_i[0], 0) for n = -e_z (|n_i x n| = 1: n_i is a
  // unit vector of the plane); t_i is flipped to point along the chord, which leaves m_i unchanged.
  // m_i = tan(alpha_i), alpha_i the angle from the chord to t_i counted towards p_hat:
  // m_i = (t_i . p_hat) / (t_i . e_hat) = across / along.
  auto slope = [&](const Vec3& n_i, double* m_i) {
    Vec3 t_i(-n_i[1], n_i[0], 0.0);
    double along = t_i | e_hat;
    if (along < 0) { t_i = -t_i; along = -along; }
    const double across = t_i | p_hat;
    if (!(along > 0) || std::fabs(across) > along) return false;  // |m_i| > 1: a corner
    *m_i = across / along;
    return true;
  };
  double m0 = 0.0, m1 = 0.0;
  if (!slope(n0, &m0) || !slope(n1, &m1)) return mid;
  // eq (13): the point Q = q = mid + c,  c = (m0 - m1) / 8 * n x (x1 - x0) = (m0 - m1) / 8 * length * p_hat.
  Vec3 q = mid + ((m0 - m1) / 8.0 * length) * p_hat;
  q[2] = 0.0;
  return q;
}

Vec3 curve_midpoint(const BoundaryCurve& curve, const Vec3& x0, const Vec3& x1, const Vec3& n0, const Vec3& n1) {
  const Vec3 mid = 0.5 * (x0 + x1);
  switch (curve.kind) {
    case CurveKind::Segment: return project_to_curve(curve, mid);
    case CurveKind::Circle: {
      // Radial projection of the chord midpoint is the midpoint of the shorter arc, which is the arc
      // the edge approximates (an edge never spans more than half the circle).
      if ((mid - curve.center).norm() == 0.0) return hermite_midpoint(x0, x1, n0, n1);
      return project_to_curve(curve, mid);
    }
    case CurveKind::Polyline: return project_to_curve(curve, hermite_midpoint(x0, x1, n0, n1));
  }
  return mid;
}

}  // namespace evomesh::core2d
