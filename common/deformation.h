// The deformation matrix of an element and its singular values (paper section 8, eqs 15-18).
//
// An element with edge matrix T_n (eq 14, see element_quality.h) is carried by a mesh movement to an
// element with edge matrix T~_n (same vertices, moved). The deformation matrix is the linear map that
// takes one onto the other,
//        T~_n = A_n T_n,   A_n = T~_n T_n^{-1}                                               (17)
// and it does not depend on the corner vertex n: with the column exchange matrix F, T_{n+1} = T_n F and
// T~_{n+1} = T~_n F (eq 16), so A_{n+1} = T~_n F F^{-1} T_n^{-1} = A_n (eq 18). For an affine motion
// x -> M x + t of the element's vertices, A is exactly M.
//
// Column exchange matrices (eqs 15, 16), T_{n+1} = T_n F:
//   tetrahedron, with the sign (-1)^n of eq (14):     triangle, no sign (see element_quality.h):
//          |  1  1  1 |                                 T_0 = (x1 - x0, x2 - x0) = (e1, e2)
//     F =  | -1  0  0 |                                 T_1 = (x2 - x1, x0 - x1) = (e2 - e1, -e1)
//          |  0 -1  0 |                                                           | -1 -1 |
//                                                       so  T_1 = T_0 F,    F =   |  1  0 |
//   det F = 1 and F^4 = I (tetrahedron), F^3 = I (triangle): going once round the corners is the identity.
//
// Singular values
//   By the polar decomposition A = P U (U a rotation, P symmetric positive definite, the dilatation) the
//   eigenvalues of P, i.e. the singular values of A, are the element's principal stretches: > 1
//   stretching, < 1 compression. A pure rotation has sigma_min = sigma_max = 1; a uniform scaling by mu has
//   sigma_min = sigma_max = mu. det A = det T~ / det T has the sign of the moved element's orientation
//   relative to the reference: det A < 0 means the movement inverted the element, det A = 0 that it
//   collapsed (sigma_min = 0). The paper repeats the movement with a smaller boundary deformation when
//   some sigma falls below 0.1; that policy belongs to the caller.
//   2x2: closed form (a hypot pair, no iteration; called per element per movement sub-step).
//   3x3: sigma_max from the largest eigenvalue of A^T A (Eigen's direct 3x3 solver), and
//   sigma_min = |det A| / sigma_max(cof A), since the cofactor matrix has singular values
//   sigma_2 sigma_3, sigma_1 sigma_3, sigma_1 sigma_2. Only largest eigenvalues are used, which the
//   direct solver gets to full relative accuracy (the smallest eigenvalue of A^T A would lose
//   (sigma_max / sigma_min)^2 in relative accuracy), and det A comes from Gaussian elimination with
//   partial pivoting, so sigma_min is as accurate as a backward-stable SVD's: relative error of order
//   1e-16 * sigma_max / sigma_min. About 0.2 us per call, a quarter of Eigen::JacobiSVD's time.
//   The sign of det is a floating-point value, not a predicate: a combinatorial decision on orientation
//   goes through the exact predicates (STYLE rule 10).
#pragma once

#include <Eigen/Core>

#include "common/element_quality.h"

namespace evomesh {

/// F of eq (15) for tetrahedra: edge_matrix_3d(v, n + 1) == edge_matrix_3d(v, n) * F (eq 16).
Eigen::Matrix3d column_exchange_matrix_3d();

/// The triangle's F = [[-1, -1], [1, 0]]: edge_matrix_2d(v, n + 1) == edge_matrix_2d(v, n) * F.
Eigen::Matrix2d column_exchange_matrix_2d();

/// eq (17): A = T~_n T_n^{-1} for the triangle `reference` moved to `moved` (same vertex order), x and y
/// only. By eq (18) the result does not depend on `corner` (up to rounding); the parameter is there so
/// that this can be checked. Precondition: the reference triangle is not degenerate (det T_n != 0;
/// asserted). The moved triangle may be degenerate or inverted.
Eigen::Matrix2d deformation_matrix_2d(const Point3 (&reference)[3], const Point3 (&moved)[3], int corner = 0);

/// eq (17) for a tetrahedron; same contract as deformation_matrix_2d.
Eigen::Matrix3d deformation_matrix_3d(const Point3 (&reference)[4], const Point3 (&moved)[4], int corner = 0);

struct SingularValues {
  double sigma_min = 0;  ///< smallest singular value (>= 0): the strongest compression
  double sigma_max = 0;  ///< largest singular value: the strongest stretch
  double det = 0;        ///< det A = +- product of the singular values; < 0 when the element is inverted
};

/// Singular values of a 2x2 matrix in closed form: with E = (a+d)/2, F = (a-d)/2, G = (c+b)/2,
/// H = (c-b)/2 for A = [[a, b], [c, d]], sigma_max = hypot(E, H) + hypot(F, G) and
/// sigma_min = |det A| / sigma_max (0 when A = 0).
SingularValues singular_values(const Eigen::Matrix2d& A);

/// Singular values of a 3x3 matrix (see the header essay for the method).
SingularValues singular_values(const Eigen::Matrix3d& A);

/// Accepts an Eigen expression (`singular_values(2.0 * A)`), which would otherwise be ambiguous between
/// the two overloads; evaluates it and calls the overload of its size.
template <typename Derived>
SingularValues singular_values(const Eigen::MatrixBase<Derived>& A) {
  return singular_values(typename Derived::PlainObject(A));
}

}  // namespace evomesh
