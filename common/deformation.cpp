#include "common/deformation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "common/error.h"

namespace evomesh {
namespace {

// Largest eigenvalue of a symmetric positive semi-definite 3x3 matrix.
double largest_eigenvalue(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(m, Eigen::EigenvaluesOnly);
  return std::max(solver.eigenvalues().maxCoeff(), 0.0);  // ascending order; the max guards rounding
}

Eigen::Matrix3d cofactor_matrix(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d c;
  c.col(0) = a.col(1).cross(a.col(2));
  c.col(1) = a.col(2).cross(a.col(0));
  c.col(2) = a.col(0).cross(a.col(1));
  return c;  // the columns of a^{-T} det a; its singular values are the pairwise products of a's
}

// det a by Gaussian elimination with partial pivoting: backward stable, so its relative error is of the
// order of eps * cond(a). The cofactor expansion a0 . (a1 x a2) can be worse by the ratio of the product
// of the column lengths to |det a|, which for a strongly distorted element loses several digits.
double pivoted_determinant(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d m = a;
  double det = 1.0;
  for (int k = 0; k < 2; ++k) {
    int pivot = k;
    for (int i = k + 1; i < 3; ++i)
      if (std::fabs(m(i, k)) > std::fabs(m(pivot, k))) pivot = i;
    if (m(pivot, k) == 0.0) return 0.0;
    if (pivot != k) {
      m.row(pivot).swap(m.row(k));
      det = -det;
    }
    det *= m(k, k);
    for (int i = k + 1; i < 3; ++i) {
      const double factor = m(i, k) / m(k, k);
      for (int j = k + 1; j < 3; ++j) m(i, j) -= factor * m(k, j);
    }
  }
  return det * m(2, 2);
}

}  // namespace

Eigen::Matrix3d column_exchange_matrix_3d() {
  Eigen::Matrix3d f;
  f << 1, 1, 1,
      -1, 0, 0,
       0, -1, 0;
  return f;
}

Eigen::Matrix2d column_exchange_matrix_2d() {
  Eigen::Matrix2d f;
  f << -1, -1,
        1, 0;
  return f;
}

Eigen::Matrix2d deformation_matrix_2d(const Point3 (&reference)[3], const Point3 (&moved)[3], int corner) {
  const Eigen::Matrix2d t = edge_matrix_2d(reference, corner);
  const Eigen::Matrix2d moved_t = edge_matrix_2d(moved, corner);
  const double det = t(0, 0) * t(1, 1) - t(0, 1) * t(1, 0);
  EVOMESH_ASSERT(det != 0.0);
  Eigen::Matrix2d adjugate;
  adjugate << t(1, 1), -t(0, 1),
             -t(1, 0), t(0, 0);
  return moved_t * adjugate / det;  // eq (17)
}

Eigen::Matrix3d deformation_matrix_3d(const Point3 (&reference)[4], const Point3 (&moved)[4], int corner) {
  const Eigen::Matrix3d t = edge_matrix_3d(reference, corner);
  const Eigen::Matrix3d moved_t = edge_matrix_3d(moved, corner);
  const Eigen::Matrix3d cofactor = cofactor_matrix(t);
  const double det = t.col(0).dot(cofactor.col(0));
  EVOMESH_ASSERT(det != 0.0);
  return moved_t * cofactor.transpose() / det;  // eq (17): T^{-1} = cof(T)^T / det T
}

SingularValues singular_values(const Eigen::Matrix2d& A) {
  const double a = A(0, 0), b = A(0, 1), c = A(1, 0), d = A(1, 1);
  SingularValues s;
  s.det = a * d - b * c;
  const double q = std::hypot(0.5 * (a + d), 0.5 * (c - b));  // the rotation-like part
  const double r = std::hypot(0.5 * (a - d), 0.5 * (c + b));  // the reflection-like part
  s.sigma_max = q + r;
  // |q - r| suffers cancellation when the element is nearly collapsed; |det| / sigma_max does not.
  s.sigma_min = s.sigma_max > 0 ? std::fabs(s.det) / s.sigma_max : 0.0;
  return s;
}

SingularValues singular_values(const Eigen::Matrix3d& A) {
  SingularValues s;
  const Eigen::Matrix3d cofactor = cofactor_matrix(A);
  s.det = pivoted_determinant(A);
  s.sigma_max = std::sqrt(largest_eigenvalue(A.transpose() * A));
  const double sigma_12 = std::sqrt(largest_eigenvalue(cofactor.transpose() * cofactor));
  s.sigma_min = sigma_12 > 0 ? std::min(std::fabs(s.det) / sigma_12, s.sigma_max) : 0.0;
  return s;
}

}  // namespace evomesh
