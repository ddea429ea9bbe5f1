// Element quality measures and the deformation matrix (paper section 8, eqs 14-18).
#include <catch2/catch.hpp>

#include "tests/support/floating_point_trap.h"

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "common/deformation.h"
#include "common/element_quality.h"

using namespace evomesh;

namespace {

const double kPi = std::acos(-1.0);

using evomesh_test::FloatingPointTrap;

Point3 to_point(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d to_vector(const Point3& p) { return {p[0], p[1], p[2]}; }

// x -> M x + t on a planar point (z stays 0).
Point3 map_2d(const Eigen::Matrix2d& m, const Eigen::Vector2d& t, const Point3& p) {
  const Eigen::Vector2d q = m * Eigen::Vector2d(p[0], p[1]) + t;
  return {q.x(), q.y(), 0.0};
}

Point3 map_3d(const Eigen::Matrix3d& m, const Eigen::Vector3d& t, const Point3& p) {
  return to_point(m * to_vector(p) + t);
}

struct Random {
  std::mt19937 engine{20030101u};
  std::uniform_real_distribution<double> uniform{-1.0, 1.0};
  double operator()() { return uniform(engine); }
  Point3 point_2d() { return {(*this)(), (*this)(), 0.0}; }
  Point3 point_3d() { return {(*this)(), (*this)(), (*this)()}; }
  Eigen::Matrix2d matrix_2d() { return Eigen::Matrix2d::NullaryExpr([this] { return (*this)(); }); }
  Eigen::Matrix3d matrix_3d() { return Eigen::Matrix3d::NullaryExpr([this] { return (*this)(); }); }
  // A random triangle (tetrahedron) whose |area| (|volume|) is not tiny, so that comparisons are sharp.
  void triangle(Point3 (&v)[3]) {
    do {
      for (auto& p : v) p = point_2d();
    } while (std::fabs(triangle_signed_area(v[0], v[1], v[2])) < 0.1);
  }
  void tetrahedron(Point3 (&v)[4]) {
    do {
      for (auto& p : v) p = point_3d();
    } while (std::fabs(tetrahedron_signed_volume(v[0], v[1], v[2], v[3])) < 0.02);
  }
};

const Point3 kEquilateral[3] = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}};
const Point3 kRegular[4] = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0},
                            {0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0)}};

bool all_finite_or_inf(const TriangleQuality& q) {
  for (double x : {q.signed_area, q.area, q.min_angle_deg, q.max_angle_deg, q.circumradius, q.inradius,
                   q.radius_ratio, q.mean_edge_over_inradius, q.shortest_edge, q.longest_edge,
                   q.radius_edge_ratio, q.shape})
    if (std::isnan(x)) return false;
  return true;
}

bool all_finite_or_inf(const TetrahedronQuality& q) {
  for (double x : {q.signed_volume, q.min_dihedral_deg, q.max_dihedral_deg, q.circumradius, q.inradius,
                   q.radius_ratio, q.mean_edge_over_inradius, q.shortest_edge, q.longest_edge,
                   q.radius_edge_ratio, q.shape})
    if (std::isnan(x)) return false;
  for (double x : q.dihedral_deg)
    if (std::isnan(x)) return false;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Triangles
// ---------------------------------------------------------------------------------------------------

TEST_CASE("equilateral triangle: angles 60, R/r = 2, shape 1", "[quality]") {
  FloatingPointTrap trap;
  const TriangleQuality q = triangle_quality(kEquilateral[0], kEquilateral[1], kEquilateral[2]);
  CHECK(q.signed_area == Approx(std::sqrt(3.0) / 4).epsilon(1e-14));
  CHECK(q.area == Approx(std::sqrt(3.0) / 4).epsilon(1e-14));
  CHECK(q.min_angle_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.max_angle_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.circumradius == Approx(1.0 / std::sqrt(3.0)).epsilon(1e-14));
  CHECK(q.inradius == Approx(1.0 / (2.0 * std::sqrt(3.0))).epsilon(1e-14));
  CHECK(q.radius_ratio == Approx(2.0).epsilon(1e-14));
  CHECK(q.mean_edge_over_inradius == Approx(2.0 * std::sqrt(3.0)).epsilon(1e-14));
  CHECK(q.radius_edge_ratio == Approx(1.0 / std::sqrt(3.0)).epsilon(1e-14));
  CHECK(q.shortest_edge == Approx(1.0).epsilon(1e-15));
  CHECK(q.longest_edge == Approx(1.0).epsilon(1e-15));
  CHECK(q.shape == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("right isosceles triangle: angles 45 and 90", "[quality]") {
  FloatingPointTrap trap;
  const TriangleQuality q = triangle_quality({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  CHECK(q.signed_area == 0.5);
  CHECK(q.min_angle_deg == Approx(45.0).epsilon(1e-14));
  CHECK(q.max_angle_deg == Approx(90.0).epsilon(1e-14));
  CHECK(q.angle_deg[0] == Approx(90.0).epsilon(1e-14));  // at a, the right angle
  CHECK(q.angle_deg[1] == Approx(45.0).epsilon(1e-14));
  CHECK(q.angle_deg[2] == Approx(45.0).epsilon(1e-14));
  CHECK(q.circumradius == Approx(std::sqrt(2.0) / 2).epsilon(1e-14));  // half the hypotenuse
  CHECK(q.inradius == Approx(1.0 - std::sqrt(2.0) / 2).epsilon(1e-14));  // (a + b - c) / 2
  CHECK(q.shortest_edge == 1.0);
  CHECK(q.longest_edge == Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(q.shape == Approx(4.0 * std::sqrt(3.0) * 0.5 / 4.0).epsilon(1e-14));
}

TEST_CASE("triangle orientation: clockwise has negative area and negative shape", "[quality]") {
  FloatingPointTrap trap;
  const TriangleQuality ccw = triangle_quality(kEquilateral[0], kEquilateral[1], kEquilateral[2]);
  const TriangleQuality cw = triangle_quality(kEquilateral[0], kEquilateral[2], kEquilateral[1]);
  CHECK(ccw.signed_area > 0);
  CHECK(cw.signed_area == Approx(-ccw.signed_area).epsilon(1e-15));
  CHECK(cw.area == Approx(ccw.area).epsilon(1e-15));
  CHECK(cw.shape == Approx(-1.0).epsilon(1e-14));  // the mirrored equilateral
  CHECK(cw.radius_ratio == Approx(2.0).epsilon(1e-14));  // unsigned measures ignore orientation
  CHECK(triangle_shape(kEquilateral[0], kEquilateral[2], kEquilateral[1]) == Approx(-1.0).epsilon(1e-14));
}

TEST_CASE("degenerate triangles give no NaN", "[quality][degenerate]") {
  FloatingPointTrap trap;
  SECTION("collinear: angles 0 and 180, ratios infinite") {
    const TriangleQuality q = triangle_quality({0, 0, 0}, {1, 0, 0}, {3, 0, 0});
    CHECK(all_finite_or_inf(q));
    CHECK(q.signed_area == 0.0);
    CHECK(q.min_angle_deg == 0.0);
    CHECK(q.max_angle_deg == Approx(180.0).epsilon(1e-15));
    CHECK(q.circumradius == std::numeric_limits<double>::infinity());
    CHECK(q.inradius == 0.0);
    CHECK(q.radius_ratio == std::numeric_limits<double>::infinity());
    CHECK(q.mean_edge_over_inradius == std::numeric_limits<double>::infinity());
    CHECK(q.radius_edge_ratio == std::numeric_limits<double>::infinity());
    CHECK(q.shape == 0.0);
    CHECK(q.shortest_edge == 1.0);
    CHECK(q.longest_edge == 3.0);
  }
  SECTION("two coincident points: opposite angle 0, the other two 90") {
    const TriangleQuality q = triangle_quality({0, 0, 0}, {1, 2, 0}, {1, 2, 0});
    CHECK(all_finite_or_inf(q));
    CHECK(q.min_angle_deg == 0.0);
    CHECK(q.max_angle_deg == 90.0);
    CHECK(q.angle_deg[0] == 0.0);
    CHECK(q.shortest_edge == 0.0);
    CHECK(q.radius_ratio == std::numeric_limits<double>::infinity());
    CHECK(q.shape == 0.0);
  }
  SECTION("three coincident points") {
    const TriangleQuality q = triangle_quality({1, 1, 0}, {1, 1, 0}, {1, 1, 0});
    CHECK(all_finite_or_inf(q));
    CHECK(q.min_angle_deg == 0.0);
    CHECK(q.max_angle_deg == 0.0);
    CHECK(q.longest_edge == 0.0);
    CHECK(q.shape == 0.0);
    CHECK(triangle_shape({1, 1, 0}, {1, 1, 0}, {1, 1, 0}) == 0.0);
  }
  SECTION("a needle stays finite and reports a tiny angle") {
    const TriangleQuality q = triangle_quality({0, 0, 0}, {1, 0, 0}, {0.5, 1e-12, 0});
    CHECK(all_finite_or_inf(q));
    CHECK(q.min_angle_deg < 1e-9);
    CHECK(q.max_angle_deg == Approx(180.0 - 2.0 * std::atan(2e-12) * 180.0 / kPi).epsilon(1e-15));
    CHECK(std::isfinite(q.radius_ratio));
    CHECK(q.radius_ratio > 1e11);
    CHECK(q.shape > 0.0);
    CHECK(q.shape < 1e-11);
  }
  SECTION("circumcenter of collinear points is +infinity") {
    const Point3 o = triangle_circumcenter({0, 0, 0}, {1, 1, 0}, {2, 2, 0});
    CHECK(o[0] == std::numeric_limits<double>::infinity());
    CHECK(o[1] == std::numeric_limits<double>::infinity());
    CHECK(o[2] == std::numeric_limits<double>::infinity());
    const Point3 planar = triangle_circumcenter_2d({0, 0, 0}, {1, 1, 0}, {2, 2, 0});
    CHECK(planar[0] == std::numeric_limits<double>::infinity());
    CHECK(planar[1] == std::numeric_limits<double>::infinity());
    CHECK(planar[2] == 0.0);
  }
}

TEST_CASE("random triangles: bounds on angles, R/r and shape, both circumcenters are equidistant", "[quality]") {
  FloatingPointTrap trap;
  Random random;
  for (int trial = 0; trial < 200; ++trial) {
    Point3 v[3];
    random.triangle(v);
    const TriangleQuality q = triangle_quality(v[0], v[1], v[2]);
    CHECK(q.min_angle_deg <= 60.0 + 1e-12);
    CHECK(q.max_angle_deg >= 60.0 - 1e-12);
    CHECK(q.min_angle_deg + q.max_angle_deg < 180.0);
    CHECK(q.angle_deg[0] + q.angle_deg[1] + q.angle_deg[2] == Approx(180.0).epsilon(1e-14));
    CHECK(q.min_angle_deg == std::min({q.angle_deg[0], q.angle_deg[1], q.angle_deg[2]}));
    CHECK(q.radius_ratio >= 2.0 - 1e-12);  // Euler: R >= 2r
    CHECK(std::fabs(q.shape) <= 1.0 + 1e-14);
    double sum_squares = 0.0;
    for (int i = 0; i < 3; ++i) sum_squares += (to_vector(v[(i + 1) % 3]) - to_vector(v[i])).squaredNorm();
    CHECK(std::fabs(q.shape) == Approx(4.0 * std::sqrt(3.0) * q.area / sum_squares).epsilon(1e-14));
    const Point3 o = triangle_circumcenter(v[0], v[1], v[2]);
    for (const Point3& p : v)
      CHECK((to_vector(p) - to_vector(o)).norm() == Approx(q.circumradius).epsilon(1e-11));
    // The planar arithmetic: the same point up to rounding, in the plane.
    const Point3 planar = triangle_circumcenter_2d(v[0], v[1], v[2]);
    CHECK(planar[2] == 0.0);
    CHECK((to_vector(planar) - to_vector(o)).norm() <= 1e-12 * (1.0 + q.circumradius));
    for (const Point3& p : v)
      CHECK((to_vector(p) - to_vector(planar)).norm() == Approx(q.circumradius).epsilon(1e-11));
  }
}

TEST_CASE("a triangle in space: unsigned measures use the true area", "[quality]") {
  FloatingPointTrap trap;
  // The equilateral triangle rotated into a vertical plane: its xy-projection is a segment.
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Point3 v[3];
  for (int i = 0; i < 3; ++i) v[i] = to_point(rotation * to_vector(kEquilateral[i]));
  const TriangleQuality q = triangle_quality(v[0], v[1], v[2]);
  CHECK(std::fabs(q.signed_area) < 1e-15);
  CHECK(q.area == Approx(std::sqrt(3.0) / 4).epsilon(1e-14));
  CHECK(q.min_angle_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.radius_ratio == Approx(2.0).epsilon(1e-13));
  CHECK(std::fabs(q.shape) == Approx(1.0).epsilon(1e-13));
  const Point3 o = triangle_circumcenter(v[0], v[1], v[2]);
  for (const Point3& p : v) CHECK((to_vector(p) - to_vector(o)).norm() == Approx(q.circumradius).epsilon(1e-13));
}

// ---------------------------------------------------------------------------------------------------
// Tetrahedra
// ---------------------------------------------------------------------------------------------------

TEST_CASE("regular tetrahedron: dihedral acos(1/3), R/r = 3, shape 1", "[quality]") {
  FloatingPointTrap trap;
  const TetrahedronQuality q = tetrahedron_quality(kRegular[0], kRegular[1], kRegular[2], kRegular[3]);
  const double dihedral = std::acos(1.0 / 3.0) * 180.0 / kPi;
  CHECK(dihedral == Approx(70.5287793655).epsilon(1e-10));
  CHECK(q.signed_volume == Approx(1.0 / (6.0 * std::sqrt(2.0))).epsilon(1e-14));
  for (double angle : q.dihedral_deg) CHECK(angle == Approx(dihedral).epsilon(1e-13));
  CHECK(q.min_dihedral_deg == Approx(dihedral).epsilon(1e-13));
  CHECK(q.max_dihedral_deg == Approx(dihedral).epsilon(1e-13));
  CHECK(q.circumradius == Approx(std::sqrt(6.0) / 4).epsilon(1e-14));
  CHECK(q.inradius == Approx(std::sqrt(6.0) / 12).epsilon(1e-14));
  CHECK(q.radius_ratio == Approx(3.0).epsilon(1e-13));
  CHECK(q.mean_edge_over_inradius == Approx(2.0 * std::sqrt(6.0)).epsilon(1e-13));
  CHECK(q.radius_edge_ratio == Approx(std::sqrt(6.0) / 4).epsilon(1e-14));
  CHECK(q.shortest_edge == Approx(1.0).epsilon(1e-15));
  CHECK(q.longest_edge == Approx(1.0).epsilon(1e-15));
  CHECK(q.shape == Approx(1.0).epsilon(1e-14));
  CHECK(tetrahedron_shape(kRegular[0], kRegular[1], kRegular[2], kRegular[3]) == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("tetrahedron orientation and the dihedral edge order", "[quality]") {
  FloatingPointTrap trap;
  // The corner tetrahedron: right dihedral angles at the three edges from the origin.
  const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const TetrahedronQuality q = tetrahedron_quality(o, x, y, z);
  CHECK(q.signed_volume == Approx(1.0 / 6.0).epsilon(1e-15));
  const double face_angle = std::acos(1.0 / std::sqrt(3.0)) * 180.0 / kPi;  // 54.7356
  for (int k : {0, 1, 2}) CHECK(q.dihedral_deg[k] == Approx(90.0).epsilon(1e-14));     // (0,1) (0,2) (0,3)
  for (int k : {3, 4, 5}) CHECK(q.dihedral_deg[k] == Approx(face_angle).epsilon(1e-13));  // (1,2) (1,3) (2,3)
  CHECK(tet_edge_vertices[0][0] == 0);
  CHECK(tet_edge_vertices[5][1] == 3);
  // Swapping two vertices inverts it; the unsigned measures do not change.
  const TetrahedronQuality inverted = tetrahedron_quality(o, y, x, z);
  CHECK(inverted.signed_volume == Approx(-1.0 / 6.0).epsilon(1e-15));
  CHECK(inverted.shape == Approx(-q.shape).epsilon(1e-14));
  CHECK(inverted.shape < 0);
  CHECK(inverted.radius_ratio == Approx(q.radius_ratio).epsilon(1e-14));
  CHECK(inverted.min_dihedral_deg == Approx(q.min_dihedral_deg).epsilon(1e-14));
  CHECK(tetrahedron_shape(o, y, x, z) == Approx(inverted.shape).epsilon(1e-15));
  // d on the side of abc towards which (b - a) x (c - a) points: positive.
  CHECK(tetrahedron_signed_volume(o, x, y, {0.2, 0.3, 1e-3}) > 0);
  CHECK(tetrahedron_signed_volume(o, x, y, {0.2, 0.3, -1e-3}) < 0);
}

TEST_CASE("sliver: dihedral angles near 0 and 180, R/r huge", "[quality][degenerate]") {
  FloatingPointTrap trap;
  const double epsilon = 1e-6;
  // The four corners of the unit square, one diagonal lifted by epsilon.
  const Point3 a{0, 0, 0}, b{1, 1, 0}, c{1, 0, epsilon}, d{0, 1, epsilon};
  TetrahedronQuality q = tetrahedron_quality(a, b, c, d);
  if (q.signed_volume < 0) q = tetrahedron_quality(b, a, c, d);
  CHECK(all_finite_or_inf(q));
  CHECK(q.signed_volume > 0);
  CHECK(q.signed_volume == Approx(epsilon / 3).epsilon(1e-9));  // |det(b-a, c-a, d-a)| = 2 epsilon
  CHECK(q.min_dihedral_deg < 1e-3);
  CHECK(q.max_dihedral_deg > 180.0 - 1e-3);
  CHECK(q.circumradius == Approx(std::sqrt(2.0) / 2).epsilon(1e-6));
  CHECK(q.radius_ratio > 1e5);
  CHECK(q.shape > 0);
  CHECK(q.shape < 1e-3);
  CHECK(q.longest_edge == Approx(std::sqrt(2.0)).epsilon(1e-10));
}

TEST_CASE("degenerate tetrahedra give no NaN", "[quality][degenerate]") {
  FloatingPointTrap trap;
  SECTION("flat: dihedral angles 0 and 180, ratios infinite") {
    const TetrahedronQuality q = tetrahedron_quality({0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0});
    CHECK(all_finite_or_inf(q));
    CHECK(q.signed_volume == 0.0);
    CHECK(q.min_dihedral_deg == 0.0);
    CHECK(q.max_dihedral_deg == Approx(180.0).epsilon(1e-15));
    CHECK(q.circumradius == std::numeric_limits<double>::infinity());
    CHECK(q.inradius == 0.0);
    CHECK(q.radius_ratio == std::numeric_limits<double>::infinity());
    CHECK(q.mean_edge_over_inradius == std::numeric_limits<double>::infinity());
    CHECK(q.radius_edge_ratio == std::numeric_limits<double>::infinity());
    CHECK(q.shape == 0.0);
    CHECK(tetrahedron_shape({0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}) == 0.0);
    const Point3 o = tetrahedron_circumcenter({0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0});
    CHECK(o[0] == std::numeric_limits<double>::infinity());
  }
  SECTION("a collapsed edge and a point") {
    for (const auto& q : {tetrahedron_quality({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}),
                          tetrahedron_quality({2, 2, 2}, {2, 2, 2}, {2, 2, 2}, {2, 2, 2})}) {
      CHECK(all_finite_or_inf(q));
      CHECK(q.min_dihedral_deg == 0.0);
      CHECK(q.shortest_edge == 0.0);
      CHECK(q.radius_ratio == std::numeric_limits<double>::infinity());
      CHECK(q.shape == 0.0);
    }
  }
}

TEST_CASE("tetrahedron circumcenter is equidistant, R/r >= 3", "[quality]") {
  FloatingPointTrap trap;
  Random random;
  for (int trial = 0; trial < 200; ++trial) {
    Point3 v[4];
    random.tetrahedron(v);
    const TetrahedronQuality q = tetrahedron_quality(v[0], v[1], v[2], v[3]);
    const Point3 o = tetrahedron_circumcenter(v[0], v[1], v[2], v[3]);
    for (const Point3& p : v)
      CHECK((to_vector(p) - to_vector(o)).norm() == Approx(q.circumradius).epsilon(1e-10));
    CHECK(q.radius_ratio >= 3.0 - 1e-12);
    CHECK(std::fabs(q.shape) <= 1.0 + 1e-14);
    CHECK(q.min_dihedral_deg > 0.0);
    CHECK(q.max_dihedral_deg < 180.0);
    CHECK(q.min_dihedral_deg <= std::acos(1.0 / 3.0) * 180.0 / kPi + 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------------
// Edge matrices, eqs (14)-(16)
// ---------------------------------------------------------------------------------------------------

TEST_CASE("eq (14): det T_n = 2A (triangle), 6V (tetrahedron) for every corner", "[quality][eq14]") {
  FloatingPointTrap trap;
  Random random;
  for (int trial = 0; trial < 100; ++trial) {
    Point3 t[3];
    random.triangle(t);
    const double area = triangle_signed_area(t[0], t[1], t[2]);
    for (int n = 0; n < 3; ++n) CHECK(edge_matrix_2d(t, n).determinant() == Approx(2.0 * area).epsilon(1e-13));
    Point3 k[4];
    random.tetrahedron(k);
    const double volume = tetrahedron_signed_volume(k[0], k[1], k[2], k[3]);
    for (int n = 0; n < 4; ++n) CHECK(edge_matrix_3d(k, n).determinant() == Approx(6.0 * volume).epsilon(1e-12));
  }
  // The columns are the edges from the corner: T_1 of a tetrahedron is -(x2-x1, x3-x1, x0-x1).
  const Eigen::Matrix3d t1 = edge_matrix_3d(kRegular, 1);
  CHECK((t1.col(0) + (to_vector(kRegular[2]) - to_vector(kRegular[1]))).norm() == 0.0);
  CHECK((t1.col(2) + (to_vector(kRegular[0]) - to_vector(kRegular[1]))).norm() == 0.0);
  const Eigen::Matrix2d e1 = edge_matrix_2d(kEquilateral, 1);
  CHECK(e1(0, 0) == kEquilateral[2][0] - kEquilateral[1][0]);
  CHECK(e1(1, 1) == kEquilateral[0][1] - kEquilateral[1][1]);
}

TEST_CASE("eq (16): T_{n+1} = T_n F, F^(d+1) = I", "[quality][eq16]") {
  FloatingPointTrap trap;
  const Eigen::Matrix2d f2 = column_exchange_matrix_2d();
  const Eigen::Matrix3d f3 = column_exchange_matrix_3d();
  CHECK(f2.determinant() == 1.0);
  CHECK(f3.determinant() == Approx(1.0).epsilon(1e-15));
  CHECK((f2 * f2 * f2 - Eigen::Matrix2d::Identity()).norm() == 0.0);
  CHECK((f3 * f3 * f3 * f3 - Eigen::Matrix3d::Identity()).norm() == 0.0);
  Eigen::Matrix3d expected;
  expected << 1, 1, 1, -1, 0, 0, 0, -1, 0;  // eq (15)
  CHECK(f3 == expected);
  Random random;
  for (int trial = 0; trial < 100; ++trial) {
    Point3 t[3];
    random.triangle(t);
    for (int n = 0; n < 3; ++n)
      CHECK((edge_matrix_2d(t, (n + 1) % 3) - edge_matrix_2d(t, n) * f2).norm() < 1e-14);
    Point3 k[4];
    random.tetrahedron(k);
    for (int n = 0; n < 4; ++n)
      CHECK((edge_matrix_3d(k, (n + 1) % 4) - edge_matrix_3d(k, n) * f3).norm() < 1e-14);
    // T_n = T_0 F^n
    Eigen::Matrix3d power = Eigen::Matrix3d::Identity();
    for (int n = 0; n < 4; ++n, power = power * f3)
      CHECK((edge_matrix_3d(k, n) - edge_matrix_3d(k, 0) * power).norm() < 1e-14);
  }
}

// ---------------------------------------------------------------------------------------------------
// The shape measure
// ---------------------------------------------------------------------------------------------------

TEST_CASE("shape: the matrix form S = T_n W_n^{-1} matches the closed form for every corner", "[quality][shape]") {
  FloatingPointTrap trap;
  CHECK(equilateral_edge_matrix_2d(0).determinant() == Approx(std::sqrt(3.0) / 2).epsilon(1e-15));
  CHECK(regular_edge_matrix_3d(2).determinant() == Approx(1.0 / std::sqrt(2.0)).epsilon(1e-14));
  CHECK(mean_ratio(Eigen::Matrix2d::Zero()) == 0.0);
  CHECK(mean_ratio(Eigen::Matrix3d::Zero()) == 0.0);
  CHECK(mean_ratio(Eigen::Matrix3d(2.5 * Eigen::Matrix3d::Identity())) == Approx(1.0).epsilon(1e-15));
  Random random;
  for (int trial = 0; trial < 100; ++trial) {
    Point3 t[3];
    random.triangle(t);
    const double shape = triangle_quality(t[0], t[1], t[2]).shape;
    CHECK(triangle_shape(t[0], t[1], t[2]) == Approx(shape).epsilon(1e-15));
    for (int n = 0; n < 3; ++n) {
      const Eigen::Matrix2d s = edge_matrix_2d(t, n) * equilateral_edge_matrix_2d(n).inverse();
      CHECK(mean_ratio(s) == Approx(shape).epsilon(1e-12));
    }
    Point3 k[4];
    random.tetrahedron(k);
    const double tet_shape = tetrahedron_quality(k[0], k[1], k[2], k[3]).shape;
    CHECK(tetrahedron_shape(k[0], k[1], k[2], k[3]) == Approx(tet_shape).epsilon(1e-15));
    for (int n = 0; n < 4; ++n) {
      const Eigen::Matrix3d s = edge_matrix_3d(k, n) * regular_edge_matrix_3d(n).inverse();
      CHECK(mean_ratio(s) == Approx(tet_shape).epsilon(1e-12));
    }
  }
}

TEST_CASE("shape: invariant under rotation, translation, uniform scaling and vertex relabelling", "[quality][shape]") {
  FloatingPointTrap trap;
  Random random;
  for (int trial = 0; trial < 100; ++trial) {
    const double scale = std::exp(3.0 * random());  // 0.05 .. 20
    {
      Point3 t[3];
      random.triangle(t);
      const double angle = kPi * random();
      const Eigen::Matrix2d m = scale * Eigen::Rotation2Dd(angle).toRotationMatrix();
      const Eigen::Vector2d shift(10 * random(), 10 * random());
      Point3 moved[3];
      for (int i = 0; i < 3; ++i) moved[i] = map_2d(m, shift, t[i]);
      const TriangleQuality q = triangle_quality(t[0], t[1], t[2]);
      const TriangleQuality qm = triangle_quality(moved[0], moved[1], moved[2]);
      CHECK(qm.shape == Approx(q.shape).epsilon(1e-11));
      CHECK(qm.min_angle_deg == Approx(q.min_angle_deg).epsilon(1e-11));
      CHECK(qm.radius_ratio == Approx(q.radius_ratio).epsilon(1e-11));
      // Cyclic relabelling (another corner first) keeps the orientation and the shape.
      CHECK(triangle_quality(t[1], t[2], t[0]).shape == Approx(q.shape).epsilon(1e-13));
      CHECK(triangle_quality(t[2], t[0], t[1]).shape == Approx(q.shape).epsilon(1e-13));
    }
    {
      Point3 k[4];
      random.tetrahedron(k);
      const Eigen::Matrix3d rotation =
          Eigen::AngleAxisd(kPi * random(), Eigen::Vector3d(random(), random(), random()).normalized())
              .toRotationMatrix();
      const Eigen::Vector3d shift(10 * random(), 10 * random(), 10 * random());
      Point3 moved[4];
      for (int i = 0; i < 4; ++i) moved[i] = map_3d(scale * rotation, shift, k[i]);
      const TetrahedronQuality q = tetrahedron_quality(k[0], k[1], k[2], k[3]);
      const TetrahedronQuality qm = tetrahedron_quality(moved[0], moved[1], moved[2], moved[3]);
      CHECK(qm.shape == Approx(q.shape).epsilon(1e-11));
      CHECK(qm.min_dihedral_deg == Approx(q.min_dihedral_deg).epsilon(1e-10));
      CHECK(qm.radius_ratio == Approx(q.radius_ratio).epsilon(1e-10));
      // Even permutations keep the orientation and the shape; odd ones flip its sign.
      CHECK(tetrahedron_quality(k[1], k[2], k[0], k[3]).shape == Approx(q.shape).epsilon(1e-13));
      CHECK(tetrahedron_quality(k[1], k[0], k[3], k[2]).shape == Approx(q.shape).epsilon(1e-13));
      CHECK(tetrahedron_quality(k[1], k[0], k[2], k[3]).shape == Approx(-q.shape).epsilon(1e-13));
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// The deformation matrix, eqs (17)-(18), and its singular values
// ---------------------------------------------------------------------------------------------------

TEST_CASE("eq (18): the deformation matrix is independent of the corner and equals the affine map", "[deformation]") {
  FloatingPointTrap trap;
  Random random;
  for (int trial = 0; trial < 100; ++trial) {
    {
      Point3 reference[3], moved[3];
      random.triangle(reference);
      const Eigen::Matrix2d m = random.matrix_2d();
      const Eigen::Vector2d shift(random(), random());
      for (int i = 0; i < 3; ++i) moved[i] = map_2d(m, shift, reference[i]);
      const Eigen::Matrix2d a0 = deformation_matrix_2d(reference, moved);
      CHECK((a0 - m).norm() < 1e-12);
      for (int n = 1; n < 3; ++n) CHECK((deformation_matrix_2d(reference, moved, n) - a0).norm() < 1e-12);
      // eq (17): T~_n = A T_n
      for (int n = 0; n < 3; ++n) CHECK((edge_matrix_2d(moved, n) - a0 * edge_matrix_2d(reference, n)).norm() < 1e-12);
    }
    {
      Point3 reference[4], moved[4];
      random.tetrahedron(reference);
      const Eigen::Matrix3d m = random.matrix_3d();
      const Eigen::Vector3d shift(random(), random(), random());
      for (int i = 0; i < 4; ++i) moved[i] = map_3d(m, shift, reference[i]);
      const Eigen::Matrix3d a0 = deformation_matrix_3d(reference, moved);
      CHECK((a0 - m).norm() < 1e-11);
      for (int n = 1; n < 4; ++n) CHECK((deformation_matrix_3d(reference, moved, n) - a0).norm() < 1e-11);
      for (int n = 0; n < 4; ++n) CHECK((edge_matrix_3d(moved, n) - a0 * edge_matrix_3d(reference, n)).norm() < 1e-11);
    }
  }
}

TEST_CASE("singular values: rotation, uniform scaling, shear, inversion", "[deformation]") {
  FloatingPointTrap trap;
  Random random;
  SECTION("pure rotation: sigma_min = sigma_max = 1") {
    for (int trial = 0; trial < 100; ++trial) {
      const SingularValues s2 = singular_values(Eigen::Rotation2Dd(kPi * random()).toRotationMatrix());
      CHECK(std::fabs(s2.sigma_min - 1.0) < 1e-12);
      CHECK(std::fabs(s2.sigma_max - 1.0) < 1e-12);
      CHECK(s2.det == Approx(1.0).epsilon(1e-12));
      const Eigen::Matrix3d r3 =
          Eigen::AngleAxisd(kPi * random(), Eigen::Vector3d(random(), random(), random()).normalized())
              .toRotationMatrix();
      const SingularValues s3 = singular_values(r3);
      CHECK(std::fabs(s3.sigma_min - 1.0) < 1e-12);
      CHECK(std::fabs(s3.sigma_max - 1.0) < 1e-12);
      CHECK(s3.det == Approx(1.0).epsilon(1e-12));
    }
    // A rotated element through the deformation matrix.
    Point3 moved[4];
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    for (int i = 0; i < 4; ++i) moved[i] = map_3d(r, Eigen::Vector3d(5, -1, 2), kRegular[i]);
    const SingularValues s = singular_values(deformation_matrix_3d(kRegular, moved));
    CHECK(std::fabs(s.sigma_min - 1.0) < 1e-12);
    CHECK(std::fabs(s.sigma_max - 1.0) < 1e-12);
  }
  SECTION("uniform scaling by mu: (mu, mu)") {
    for (double mu : {0.05, 0.5, 1.0, 3.0, 100.0}) {
      const SingularValues s2 = singular_values(Eigen::Matrix2d(mu * Eigen::Rotation2Dd(0.3).toRotationMatrix()));
      CHECK(s2.sigma_min == Approx(mu).epsilon(1e-13));
      CHECK(s2.sigma_max == Approx(mu).epsilon(1e-13));
      CHECK(s2.det == Approx(mu * mu).epsilon(1e-13));
      const SingularValues s3 = singular_values(Eigen::Matrix3d(mu * Eigen::Matrix3d::Identity()));
      CHECK(s3.sigma_min == Approx(mu).epsilon(1e-13));
      CHECK(s3.sigma_max == Approx(mu).epsilon(1e-13));
      CHECK(s3.det == Approx(mu * mu * mu).epsilon(1e-13));
    }
  }
  SECTION("shear [[1, s], [0, 1]]: sigma = (sqrt(s^2 + 4) +- s) / 2") {
    for (double shear : {1e-3, 0.1, 1.0, 2.5, 40.0}) {
      const double root = std::sqrt(shear * shear + 4.0);
      Eigen::Matrix2d a2;
      a2 << 1, shear, 0, 1;
      const SingularValues s2 = singular_values(a2);
      CHECK(s2.sigma_max == Approx((root + shear) / 2).epsilon(1e-13));
      CHECK(s2.sigma_min == Approx((root - shear) / 2).epsilon(1e-13));
      CHECK(s2.det == 1.0);
      Eigen::Matrix3d a3 = Eigen::Matrix3d::Identity();
      a3(0, 1) = shear;
      const SingularValues s3 = singular_values(a3);
      CHECK(s3.sigma_max == Approx((root + shear) / 2).epsilon(1e-12));
      CHECK(s3.sigma_min == Approx((root - shear) / 2).epsilon(1e-12));
      CHECK(s3.det == 1.0);
    }
  }
  SECTION("an inverted element has det < 0") {
    Point3 flipped[3] = {kEquilateral[0], kEquilateral[1], {0.5, -std::sqrt(3.0) / 2, 0}};
    const SingularValues s2 = singular_values(deformation_matrix_2d(kEquilateral, flipped));
    CHECK(s2.det == Approx(-1.0).epsilon(1e-14));
    CHECK(s2.sigma_min == Approx(1.0).epsilon(1e-14));  // a reflection is no distortion
    Point3 pushed[4] = {kRegular[0], kRegular[1], kRegular[2], {0.5, std::sqrt(3.0) / 6, -0.2}};
    const SingularValues s3 = singular_values(deformation_matrix_3d(kRegular, pushed));
    CHECK(s3.det < 0);
    CHECK(s3.det == Approx(-0.2 / std::sqrt(2.0 / 3.0)).epsilon(1e-13));
  }
  SECTION("a collapsed element has sigma_min = 0") {
    Point3 flat[3] = {kEquilateral[0], kEquilateral[1], {0.5, 0, 0}};
    const SingularValues s2 = singular_values(deformation_matrix_2d(kEquilateral, flat));
    CHECK(s2.det == 0.0);
    CHECK(s2.sigma_min == 0.0);
    CHECK(singular_values(Eigen::Matrix2d(Eigen::Matrix2d::Zero())).sigma_max == 0.0);
    const SingularValues s3 = singular_values(Eigen::Matrix3d(Eigen::Matrix3d::Zero()));
    CHECK(s3.sigma_min == 0.0);
    CHECK(s3.sigma_max == 0.0);
  }
}

TEST_CASE("singular values agree with Eigen's JacobiSVD", "[deformation]") {
  FloatingPointTrap trap;
  Random random;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Matrix2d a2 = random.matrix_2d();
    const Eigen::Vector2d expected2 = Eigen::JacobiSVD<Eigen::Matrix2d>(a2).singularValues();
    const SingularValues s2 = singular_values(a2);
    CHECK(s2.sigma_max == Approx(expected2(0)).epsilon(1e-13));
    CHECK(s2.sigma_min == Approx(expected2(1)).epsilon(1e-11));
    CHECK(s2.det == Approx(a2.determinant()).epsilon(1e-12).margin(1e-15));
    // Random 3x3 with singular values spread over up to six decades (condition number up to 1e6).
    const Eigen::Matrix3d u = Eigen::AngleAxisd(kPi * random(), Eigen::Vector3d(random(), random(), random()).normalized())
                                  .toRotationMatrix();
    const Eigen::Matrix3d v = Eigen::AngleAxisd(kPi * random(), Eigen::Vector3d(random(), random(), random()).normalized())
                                  .toRotationMatrix();
    const Eigen::Vector3d sigma(std::pow(10.0, 3 * random()), std::pow(10.0, 3 * random()), std::pow(10.0, 3 * random()));
    const double sign = random() < 0 ? -1.0 : 1.0;
    const Eigen::Matrix3d a3 = sign * u * sigma.asDiagonal() * v.transpose();
    const SingularValues s3 = singular_values(a3);
    CHECK(s3.sigma_max == Approx(sigma.maxCoeff()).epsilon(1e-12));
    CHECK(s3.sigma_min == Approx(sigma.minCoeff()).epsilon(1e-8));
    CHECK(s3.det == Approx(sign * sigma.prod()).epsilon(1e-8));
    const Eigen::Matrix3d r3 = random.matrix_3d();
    const Eigen::Vector3d expected3 = Eigen::JacobiSVD<Eigen::Matrix3d>(r3).singularValues();
    const SingularValues t3 = singular_values(r3);
    CHECK(t3.sigma_max == Approx(expected3(0)).epsilon(1e-12));
    CHECK(t3.sigma_min == Approx(expected3(2)).epsilon(1e-9).margin(1e-13));
  }
}

TEST_CASE("tetrahedron_worst equals tetrahedron_quality's smallest dihedral and R/r", "[quality]") {
  FloatingPointTrap trap;
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 20000; ++n) {
    Point3 p[4];
    for (auto& x : p) x = {u(rng), u(rng), u(rng)};
    if (n % 4 == 1) p[3] = {0.5 * (p[0][0] + p[1][0]) + 1e-9 * u(rng), 0.5 * (p[0][1] + p[1][1]), 0.5 * (p[0][2] + p[1][2])};  // a sliver
    if (n % 4 == 2) p[3] = p[2];                                                                           // degenerate
    const TetrahedronQuality q = tetrahedron_quality(p[0], p[1], p[2], p[3]);
    const TetrahedronWorst w = tetrahedron_worst(p[0], p[1], p[2], p[3]);
    REQUIRE(w.min_dihedral_deg == q.min_dihedral_deg);
    REQUIRE(w.radius_ratio == q.radius_ratio);
  }
}
