#include "common/element_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "common/error.h"

namespace evomesh {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kRadiansToDegrees = 180.0 / 3.14159265358979323846;

struct Vec {
  double x, y, z;
};

Vec difference(const Point3& p, const Point3& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
double dot(const Vec& u, const Vec& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
Vec cross(const Vec& u, const Vec& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
double norm(const Vec& u) { return std::sqrt(dot(u, u)); }

// Unsigned angle between u and v in degrees; atan2 keeps full accuracy near 0 and 180 where acos does not.
double angle_deg(const Vec& u, const Vec& v) { return std::atan2(norm(cross(u, v)), dot(u, v)) * kRadiansToDegrees; }

// sign(s) * |s|^(2/3) without a NaN from pow of a negative base.
double signed_two_thirds(double s) {
  const double c = std::cbrt(std::fabs(s));
  return s < 0 ? -c * c : c * c;
}

Point3 reference_triangle_vertex(int i) {
  switch (i) {
    case 0: return {0.0, 0.0, 0.0};
    case 1: return {1.0, 0.0, 0.0};
    default: return {0.5, std::sqrt(3.0) / 2.0, 0.0};
  }
}

Point3 reference_tetrahedron_vertex(int i) {
  switch (i) {
    case 0: return {0.0, 0.0, 0.0};
    case 1: return {1.0, 0.0, 0.0};
    case 2: return {0.5, std::sqrt(3.0) / 2.0, 0.0};
    default: return {0.5, std::sqrt(3.0) / 6.0, std::sqrt(2.0 / 3.0)};
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Edge matrices, eq (14)
// ---------------------------------------------------------------------------------------------------

Eigen::Matrix2d edge_matrix_2d(const Point3 (&v)[3], int corner) {
  EVOMESH_ASSERT(corner >= 0 && corner <= 2);
  const Point3& x0 = v[corner];
  const Point3& x1 = v[(corner + 1) % 3];
  const Point3& x2 = v[(corner + 2) % 3];
  Eigen::Matrix2d t;
  t << x1[0] - x0[0], x2[0] - x0[0],
       x1[1] - x0[1], x2[1] - x0[1];
  return t;
}

Eigen::Matrix3d edge_matrix_3d(const Point3 (&v)[4], int corner) {
  EVOMESH_ASSERT(corner >= 0 && corner <= 3);
  const Point3& x0 = v[corner];
  Eigen::Matrix3d t;
  for (int column = 0; column < 3; ++column) {
    const Point3& xk = v[(corner + column + 1) % 4];
    for (int row = 0; row < 3; ++row) t(row, column) = xk[row] - x0[row];
  }
  // eq (14): (-1)^n makes det T_n = 6V for every corner (a 4-cycle is an odd permutation).
  if (corner % 2 == 1) t = -t;
  return t;
}

Eigen::Matrix2d equilateral_edge_matrix_2d(int corner) {
  const Point3 v[3] = {reference_triangle_vertex(0), reference_triangle_vertex(1), reference_triangle_vertex(2)};
  return edge_matrix_2d(v, corner);
}

Eigen::Matrix3d regular_edge_matrix_3d(int corner) {
  const Point3 v[4] = {reference_tetrahedron_vertex(0), reference_tetrahedron_vertex(1),
                       reference_tetrahedron_vertex(2), reference_tetrahedron_vertex(3)};
  return edge_matrix_3d(v, corner);
}

double mean_ratio(const Eigen::Matrix2d& S) {
  const double det = S.determinant();
  const double frobenius2 = S.squaredNorm();
  if (det == 0.0 || frobenius2 == 0.0) return 0.0;
  return 2.0 * det / frobenius2;
}

double mean_ratio(const Eigen::Matrix3d& S) {
  const double det = S.determinant();
  const double frobenius2 = S.squaredNorm();
  if (det == 0.0 || frobenius2 == 0.0) return 0.0;
  return 3.0 * signed_two_thirds(det) / frobenius2;
}

// ---------------------------------------------------------------------------------------------------
// Triangles
// ---------------------------------------------------------------------------------------------------

double triangle_signed_area(const Point3& a, const Point3& b, const Point3& c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

double triangle_shape(const Point3& a, const Point3& b, const Point3& c) {
  const Vec u = difference(b, a), v = difference(c, a), w = difference(c, b);
  const double area = 0.5 * norm(cross(u, v));
  if (area == 0.0) return 0.0;
  const double shape = 4.0 * std::sqrt(3.0) * area / (dot(u, u) + dot(v, v) + dot(w, w));
  return triangle_signed_area(a, b, c) < 0 ? -shape : shape;
}

Point3 triangle_circumcenter(const Point3& a, const Point3& b, const Point3& c) {
  const Vec u = difference(b, a), v = difference(c, a);
  const Vec n = cross(u, v);
  const double n2 = dot(n, n);
  if (n2 == 0.0) return {kInfinity, kInfinity, kInfinity};
  const double uu = dot(u, u), vv = dot(v, v);
  const Vec m = {uu * v.x - vv * u.x, uu * v.y - vv * u.y, uu * v.z - vv * u.z};
  const Vec offset = cross(m, n);
  const double s = 1.0 / (2.0 * n2);
  return {a[0] + s * offset.x, a[1] + s * offset.y, a[2] + s * offset.z};
}

Point3 triangle_circumcenter_2d(const Point3& a, const Point3& b, const Point3& c) {
  const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
  const double d = 2.0 * (bx * cy - by * cx);
  if (d == 0.0) return {kInfinity, kInfinity, 0.0};
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  return {a[0] + (cy * b2 - by * c2) / d, a[1] + (bx * c2 - cx * b2) / d, 0.0};
}

TriangleQuality triangle_quality(const Point3& a, const Point3& b, const Point3& c) {
  TriangleQuality q;
  const Point3* p[3] = {&a, &b, &c};
  // edge[i] is opposite vertex i: from p[i+1] to p[i+2].
  Vec edge[3];
  double length[3];
  for (int i = 0; i < 3; ++i) {
    edge[i] = difference(*p[(i + 2) % 3], *p[(i + 1) % 3]);
    length[i] = norm(edge[i]);
  }
  q.signed_area = triangle_signed_area(a, b, c);
  q.area = 0.5 * norm(cross(difference(b, a), difference(c, a)));
  q.shortest_edge = std::min({length[0], length[1], length[2]});
  q.longest_edge = std::max({length[0], length[1], length[2]});

  std::array<double, 3>& angle = q.angle_deg;
  if (q.longest_edge == 0.0) {
    angle[0] = angle[1] = angle[2] = 0.0;
  } else if (q.shortest_edge == 0.0) {
    // Two coincident points: the angle opposite the null edge is 0, the two at its ends are undefined.
    for (int i = 0; i < 3; ++i) angle[i] = length[i] == 0.0 ? 0.0 : 90.0;
  } else {
    for (int i = 0; i < 3; ++i) {
      // The edges leaving vertex i are edge[i+2] = p[i+1] - p[i] and -edge[i+1] = p[i+2] - p[i].
      const Vec& to_next = edge[(i + 2) % 3];
      const Vec& from_previous = edge[(i + 1) % 3];
      angle[i] = angle_deg(to_next, {-from_previous.x, -from_previous.y, -from_previous.z});
    }
  }
  q.min_angle_deg = std::min({angle[0], angle[1], angle[2]});
  q.max_angle_deg = std::max({angle[0], angle[1], angle[2]});

  const double perimeter = length[0] + length[1] + length[2];
  if (q.area == 0.0) {
    q.circumradius = kInfinity;
    q.inradius = 0.0;
    q.radius_ratio = kInfinity;
    q.mean_edge_over_inradius = kInfinity;
    q.radius_edge_ratio = kInfinity;
    q.shape = 0.0;
    return q;
  }
  q.circumradius = length[0] * length[1] * length[2] / (4.0 * q.area);
  q.inradius = 2.0 * q.area / perimeter;
  q.radius_ratio = q.circumradius / q.inradius;
  q.mean_edge_over_inradius = (perimeter / 3.0) / q.inradius;
  q.radius_edge_ratio = q.circumradius / q.shortest_edge;
  const double sum_squares = length[0] * length[0] + length[1] * length[1] + length[2] * length[2];
  q.shape = 4.0 * std::sqrt(3.0) * q.area / sum_squares;
  if (q.signed_area < 0) q.shape = -q.shape;
  return q;
}

// ---------------------------------------------------------------------------------------------------
// Tetrahedra
// ---------------------------------------------------------------------------------------------------

double tetrahedron_signed_volume(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return dot(difference(b, a), cross(difference(c, a), difference(d, a))) / 6.0;
}

double tetrahedron_shape(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Vec u = difference(b, a), v = difference(c, a), w = difference(d, a);
  const double det = dot(u, cross(v, w));
  if (det == 0.0) return 0.0;
  const Vec bc = difference(c, b), bd = difference(d, b), cd = difference(d, c);
  const double sum_squares = dot(u, u) + dot(v, v) + dot(w, w) + dot(bc, bc) + dot(bd, bd) + dot(cd, cd);
  // 12 (3V)^(2/3) / sum l^2 with 3V = det / 2.
  return 12.0 * signed_two_thirds(det / 2.0) / sum_squares;
}

Point3 tetrahedron_circumcenter(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Vec u = difference(b, a), v = difference(c, a), w = difference(d, a);
  const Vec vw = cross(v, w), wu = cross(w, u), uv = cross(u, v);
  const double det = dot(u, vw);
  if (det == 0.0) return {kInfinity, kInfinity, kInfinity};
  const double uu = dot(u, u), vv = dot(v, v), ww = dot(w, w);
  const double s = 1.0 / (2.0 * det);
  return {a[0] + s * (uu * vw.x + vv * wu.x + ww * uv.x), a[1] + s * (uu * vw.y + vv * wu.y + ww * uv.y),
          a[2] + s * (uu * vw.z + vv * wu.z + ww * uv.z)};
}

namespace {

// The sum of the four face areas of the tetrahedron p[0..3].
double tetrahedron_face_area_sum(const Point3* const p[4]) {
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Point3& x0 = *p[(k + 1) % 4];
    const Point3& x1 = *p[(k + 2) % 4];
    const Point3& x2 = *p[(k + 3) % 4];
    sum += 0.5 * norm(cross(difference(x1, x0), difference(x2, x0)));
  }
  return sum;
}

}  // namespace

TetrahedronWorst tetrahedron_worst(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  TetrahedronWorst w;
  const Point3* p[4] = {&a, &b, &c, &d};
  const double det = dot(difference(b, a), cross(difference(c, a), difference(d, a)));
  // (x, y) = (cos, sin) up to a positive factor for each edge, as in tetrahedron_quality; a degenerate
  // face gives the angle 0 there.
  double xs[6], ys[6];
  bool zero = false;
  for (int k = 0; k < 6; ++k) {
    const int i = tet_edge_vertices[k][0], j = tet_edge_vertices[k][1];
    const int others[2] = {tet_edge_vertices[5 - k][0], tet_edge_vertices[5 - k][1]};
    const Vec e = difference(*p[j], *p[i]);
    const Vec n1 = cross(e, difference(*p[others[0]], *p[i]));
    const Vec n2 = cross(e, difference(*p[others[1]], *p[i]));
    if (dot(n1, n1) == 0.0 || dot(n2, n2) == 0.0) zero = true;
    xs[k] = dot(n1, n2);
    ys[k] = std::sqrt(dot(e, e)) * std::fabs(det);
  }
  if (zero) {
    w.min_dihedral_deg = 0.0;
  } else {
    // The smallest angle of vectors in the closed upper half-plane: (x_k, y_k) is counter-clockwise of
    // the best so far when their cross product is negative.
    int best = 0;
    for (int k = 1; k < 6; ++k)
      if (xs[best] * ys[k] - ys[best] * xs[k] < 0.0) best = k;
    double smallest = std::atan2(ys[best], xs[best]);
    for (int k = 0; k < 6; ++k) {
      if (k == best) continue;
      const double c = xs[best] * ys[k] - ys[best] * xs[k];
      const double scale = std::fabs(xs[best] * ys[k]) + std::fabs(ys[best] * xs[k]);
      if (c <= 1e-12 * scale) smallest = std::min(smallest, std::atan2(ys[k], xs[k]));  // within rounding
    }
    w.min_dihedral_deg = smallest * kRadiansToDegrees;
  }
  if (det == 0.0) {
    w.radius_ratio = kInfinity;
    return w;
  }
  const Point3 center = tetrahedron_circumcenter(a, b, c, d);
  const double circumradius = norm(difference(center, a));
  const double face_area_sum = tetrahedron_face_area_sum(p);
  const double inradius = 3.0 * std::fabs(det / 6.0) / face_area_sum;
  w.radius_ratio = circumradius / inradius;
  return w;
}

TetrahedronQuality tetrahedron_quality(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  TetrahedronQuality q;
  const Point3* p[4] = {&a, &b, &c, &d};
  const double det = dot(difference(b, a), cross(difference(c, a), difference(d, a)));  // 6V = det T_0
  q.signed_volume = det / 6.0;

  double length[6];
  double sum_squares = 0.0;
  for (int k = 0; k < 6; ++k) {
    const int i = tet_edge_vertices[k][0], j = tet_edge_vertices[k][1];
    const int others[2] = {tet_edge_vertices[5 - k][0], tet_edge_vertices[5 - k][1]};
    const Vec e = difference(*p[j], *p[i]);
    const double e2 = dot(e, e);
    length[k] = std::sqrt(e2);
    sum_squares += e2;
    // The two face normals at the edge are both perpendicular to e, and the angle between them is the
    // dihedral angle; |n1 x n2| = |e| |det(e, x_k - x_i, x_l - x_i)| = |e| |6V|.
    const Vec n1 = cross(e, difference(*p[others[0]], *p[i]));
    const Vec n2 = cross(e, difference(*p[others[1]], *p[i]));
    if (dot(n1, n1) == 0.0 || dot(n2, n2) == 0.0) {
      q.dihedral_deg[k] = 0.0;
    } else {
      q.dihedral_deg[k] = std::atan2(length[k] * std::fabs(det), dot(n1, n2)) * kRadiansToDegrees;
    }
  }
  q.min_dihedral_deg = *std::min_element(q.dihedral_deg.begin(), q.dihedral_deg.end());
  q.max_dihedral_deg = *std::max_element(q.dihedral_deg.begin(), q.dihedral_deg.end());
  q.shortest_edge = *std::min_element(length, length + 6);
  q.longest_edge = *std::max_element(length, length + 6);

  if (det == 0.0) {
    q.circumradius = kInfinity;
    q.inradius = 0.0;
    q.radius_ratio = kInfinity;
    q.mean_edge_over_inradius = kInfinity;
    q.radius_edge_ratio = kInfinity;
    q.shape = 0.0;
    return q;
  }

  const Point3 center = tetrahedron_circumcenter(a, b, c, d);
  q.circumradius = norm(difference(center, a));
  const double face_area_sum = tetrahedron_face_area_sum(p);
  q.inradius = 3.0 * std::fabs(q.signed_volume) / face_area_sum;
  q.radius_ratio = q.circumradius / q.inradius;
  double perimeter = 0.0;
  for (double l : length) perimeter += l;
  q.mean_edge_over_inradius = (perimeter / 6.0) / q.inradius;
  q.radius_edge_ratio = q.circumradius / q.shortest_edge;
  q.shape = 12.0 * signed_two_thirds(det / 2.0) / sum_squares;
  return q;
}

}  // namespace evomesh
