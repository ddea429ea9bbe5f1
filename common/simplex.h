// The per-element kernels of the generic drivers, once per dimension: what a triangle (Dim = 2) and a
// tetrahedron (Dim = 3) compute from their corner points. Everything around them (the loops over
// elements, the assembly, the monitor) is written once in common/; only these differ in kind.
//
// Conventions
//  - An element is given by the pointers to its Dim + 1 corner points, positively oriented (2D:
//    counter-clockwise; 3D: right-handed, the paper's |T_0| > 0 of eq 14). Points are Point3; a
//    planar element has z == 0 and the 2D kernels read x and y only.
//  - The edge matrix at corner 0 is T = (x_1 - x_0, ..., x_Dim - x_0) (eq 14 with n = 0), stored
//    row-major: T[r * Dim + c] = x_{c+1}[r] - x_0[r].
//  - P1 stiffness: K_ij = tau |e| grad(lambda_i) . grad(lambda_j) for the barycentric functions
//    lambda_i (Laplace, eq 5's tau per element); the elastic block of eqs 6-9 couples component a of
//    vertex i with component c of vertex j. A kernel that meets a flat or inverted element returns
//    false and writes nothing; its caller asserts with the element's name.
//  - Each kernel is the arithmetic the schemes were measured and tested with, operation for
//    operation: the 2D stiffness in the (beta, gamma) form of the triangle's edge vectors, the 3D one
//    from the barycentric gradients.
#pragma once

#include "common/error.h"
#include "common/point.h"
#include "common/predicates.h"

#include <Eigen/Core>

#include <array>

namespace evomesh {

template <int Dim>
struct Simplex;

template <>
struct Simplex<2> {
  static constexpr int n_vertices = 3;
  using Matrix = Eigen::Matrix2d;

  /// The signed area (the measure V of eq 5).
  static double signed_measure(const Point3* const p[3]) {
    const Point3 &a = *p[0], &b = *p[1], &c = *p[2];
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  }

  /// Decided exactly (STYLE rule 10).
  static bool is_positive(const Point3* const p[3]) {
    return orient2d(p[0]->data(), p[1]->data(), p[2]->data()) == Orientation::Positive;
  }

  /// T^{-1} of the edge matrix (eq 17), row-major; asserts det T > 0.
  static std::array<double, 4> inverse_edge_matrix(const Point3* const p[3]) {
    const Point3 &a = *p[0], &b = *p[1], &c = *p[2];
    const double t00 = b[0] - a[0], t01 = c[0] - a[0], t10 = b[1] - a[1], t11 = c[1] - a[1];
    const double det = t00 * t11 - t01 * t10;
    EVOMESH_ASSERT_MSG(det > 0.0, "the mesh must be valid at the start of a movement stage");
    return {t11 / det, -t01 / det, -t10 / det, t00 / det};
  }

  /// Laplace: K[i][j]; false for a flat or inverted triangle.
  static bool laplace_stiffness(const Point3* const p[3], double tau, double (&k)[3][3]) {
    double beta[3], gamma[3];  // twice the area times grad(lambda_i)
    edge_gradients(p, beta, gamma);
    const double twice_area = gamma[2] * beta[1] - gamma[1] * beta[2];  // (p1 - p0) x (p2 - p0)
    if (!(twice_area > 0.0)) return false;
    const double scale = tau / (2.0 * twice_area);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) k[i][j] = scale * (beta[i] * beta[j] + gamma[i] * gamma[j]);
    return true;
  }

  /// Elasticity, plane strain (eqs 6-9 with u_3 = 0, d/dz = 0; mu = 1, `lambda` = lambda / mu): the
  /// 2x2 block of vertices i, j, row-major (a, c): block[i][j][2 a + c] = |e| B_i^T D B_j.
  static bool elastic_stiffness(const Point3* const p[3], double tau, double lambda, double (&block)[3][3][4]) {
    double beta[3], gamma[3];
    edge_gradients(p, beta, gamma);
    const double twice_area = gamma[2] * beta[1] - gamma[1] * beta[2];
    if (!(twice_area > 0.0)) return false;
    const double mu = 1.0;
    const double normal = lambda + 2.0 * mu;
    const double scale = tau / (2.0 * twice_area);  // |e| / (2|e|)^2, times tau
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        block[i][j][0] = scale * (normal * beta[i] * beta[j] + mu * gamma[i] * gamma[j]);
        block[i][j][1] = scale * (lambda * beta[i] * gamma[j] + mu * gamma[i] * beta[j]);
        block[i][j][2] = scale * (lambda * gamma[i] * beta[j] + mu * beta[i] * gamma[j]);
        block[i][j][3] = scale * (normal * gamma[i] * gamma[j] + mu * beta[i] * beta[j]);
      }
    return true;
  }

private:
  // (beta_i, gamma_i) = twice the area times grad(lambda_i), from the edge opposite vertex i.
  static void edge_gradients(const Point3* const p[3], double (&beta)[3], double (&gamma)[3]) {
    for (int i = 0; i < 3; ++i) {
      const Point3& pj = *p[(i + 1) % 3];
      const Point3& pk = *p[(i + 2) % 3];
      beta[i] = pj[1] - pk[1];
      gamma[i] = pk[0] - pj[0];
    }
  }
};

template <>
struct Simplex<3> {
  static constexpr int n_vertices = 4;
  using Matrix = Eigen::Matrix3d;

  /// The signed volume (the measure V of eq 5).
  static double signed_measure(const Point3* const p[4]) {
    const Point3 &a = *p[0], &b = *p[1], &c = *p[2], &d = *p[3];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double e3[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    return (e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) + e1[1] * (e2[2] * e3[0] - e2[0] * e3[2]) +
            e1[2] * (e2[0] * e3[1] - e2[1] * e3[0])) /
           6.0;
  }

  /// Decided exactly (STYLE rule 10).
  static bool is_positive(const Point3* const p[4]) {
    return orient3d(p[0]->data(), p[1]->data(), p[2]->data(), p[3]->data()) == Orientation::Positive;
  }

  /// T^{-1} = adj(T) / det T of the edge matrix (eq 17), row-major; asserts det T > 0.
  static std::array<double, 9> inverse_edge_matrix(const Point3* const p[4]) {
    const std::array<double, 9> m = edge_matrix(p);
    const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8], c02 = m[3] * m[7] - m[4] * m[6];
    const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    EVOMESH_ASSERT_MSG(det > 0.0, "the mesh must be valid at the start of a movement stage");
    const double f = 1.0 / det;
    return {c00 * f, (m[2] * m[7] - m[1] * m[8]) * f, (m[1] * m[5] - m[2] * m[4]) * f,
            c01 * f, (m[0] * m[8] - m[2] * m[6]) * f, (m[2] * m[3] - m[0] * m[5]) * f,
            c02 * f, (m[1] * m[6] - m[0] * m[7]) * f, (m[0] * m[4] - m[1] * m[3]) * f};
  }

  /// Laplace: K[i][j]; false for a flat or inverted tetrahedron.
  static bool laplace_stiffness(const Point3* const p[4], double tau, double (&k)[4][4]) {
    Point3 g[4];
    const double det = barycentric_gradients(p, g);
    if (!(det > 0.0)) return false;
    const double scale = tau * det / 6.0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) k[i][j] = scale * (g[i][0] * g[j][0] + g[i][1] * g[j][1] + g[i][2] * g[j][2]);
    return true;
  }

  /// Elasticity (eqs 6-9; mu = 1, `lambda` = lambda / mu): the 3x3 block of vertices i, j,
  /// row-major (a, c): tau |e| (lambda g_i[a] g_j[c] + mu g_i[c] g_j[a] + mu delta_ac g_i . g_j).
  static bool elastic_stiffness(const Point3* const p[4], double tau, double lambda, double (&block)[4][4][9]) {
    Point3 g[4];
    const double det = barycentric_gradients(p, g);
    if (!(det > 0.0)) return false;
    const double mu = 1.0;
    const double scale = tau * det / 6.0;  // tau |e|
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const Point3& gi = g[i];
        const Point3& gj = g[j];
        const double shear = mu * (gi[0] * gj[0] + gi[1] * gj[1] + gi[2] * gj[2]);
        for (std::size_t a = 0; a < 3; ++a)
          for (std::size_t c = 0; c < 3; ++c)
            block[i][j][3 * a + c] = scale * (lambda * gi[a] * gj[c] + mu * gi[c] * gj[a] + (a == c ? shear : 0.0));
      }
    return true;
  }

private:
  static std::array<double, 9> edge_matrix(const Point3* const p[4]) {
    const Point3 &a = *p[0], &b = *p[1], &c = *p[2], &d = *p[3];
    return {b[0] - a[0], c[0] - a[0], d[0] - a[0], b[1] - a[1], c[1] - a[1], d[1] - a[1], b[2] - a[2], c[2] - a[2], d[2] - a[2]};
  }

  // grad(lambda_a) of the four barycentric functions; returns det T (six times the volume).
  static double barycentric_gradients(const Point3* const p[4], Point3 (&gradient)[4]) {
    const Point3 e1 = {(*p[1])[0] - (*p[0])[0], (*p[1])[1] - (*p[0])[1], (*p[1])[2] - (*p[0])[2]};
    const Point3 e2 = {(*p[2])[0] - (*p[0])[0], (*p[2])[1] - (*p[0])[1], (*p[2])[2] - (*p[0])[2]};
    const Point3 e3 = {(*p[3])[0] - (*p[0])[0], (*p[3])[1] - (*p[0])[1], (*p[3])[2] - (*p[0])[2]};
    gradient[1] = cross(e2, e3);
    gradient[2] = cross(e3, e1);
    gradient[3] = cross(e1, e2);
    const double det = e1[0] * gradient[1][0] + e1[1] * gradient[1][1] + e1[2] * gradient[1][2];
    if (det == 0.0) return det;
    const double inverse = 1.0 / det;
    for (int a = 1; a < 4; ++a)
      for (std::size_t c = 0; c < 3; ++c) gradient[a][c] *= inverse;
    for (std::size_t c = 0; c < 3; ++c) gradient[0][c] = -(gradient[1][c] + gradient[2][c] + gradient[3][c]);
    return det;
  }
};

/// The deformation matrix A = T~ T^{-1} of eq (17), from the moved corners and the stage start's
/// inverse edge matrix (row-major): A(i, j) = sum_k T~(i, k) T^{-1}(k, j).
template <int Dim>
typename Simplex<Dim>::Matrix deformation_matrix(const Point3* const moved[Dim + 1], const std::array<double, Dim * Dim>& inverse) {
  typename Simplex<Dim>::Matrix a;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) {
      double sum = (*moved[1])[static_cast<std::size_t>(i)] - (*moved[0])[static_cast<std::size_t>(i)];
      sum *= inverse[static_cast<std::size_t>(j)];
      for (int k = 1; k < Dim; ++k)
        sum += ((*moved[k + 1])[static_cast<std::size_t>(i)] - (*moved[0])[static_cast<std::size_t>(i)]) *
               inverse[static_cast<std::size_t>(k * Dim + j)];
      a(i, j) = sum;
    }
  return a;
}

}  // namespace evomesh
